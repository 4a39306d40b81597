// Entry point of libtactile_part_cad.so (see tactile/geom/optional_part.hpp).
#include "cad_part_api.hpp"
#include "tactile/geom/cad_export.hpp"

extern "C" __attribute__((visibility("default"))) const void* tactile_part_cad_v1() {
  using namespace tactile::geom;
  static const detail::CadPartApi api{&write_iges, &write_step, &read_cad_surfaces,
                                      &evaluate_with_opencascade};
  return &api;
}
