#pragma once
// The entry table of the "cad" part (libtactile_part_cad.so: cad_export.cpp on
// OpenCASCADE). cad_part.cpp forwards the public functions of cad_export.hpp to it.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "tactile/geom/nurbs_surface.hpp"

namespace tactile::geom::detail {

struct CadPartApi {
  void (*write_iges)(const std::string& path, const std::vector<NurbsSurface>& patches);
  void (*write_step)(const std::string& path, const std::vector<NurbsSurface>& patches);
  std::vector<NurbsSurface> (*read_cad_surfaces)(const std::string& path);
  std::vector<Eigen::Vector3d> (*evaluate_with_opencascade)(const NurbsSurface& patch,
                                                            const std::vector<Eigen::Vector2d>& uv);
};

}  // namespace tactile::geom::detail
