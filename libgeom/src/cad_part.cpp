// The public CAD functions in every program: each call goes to the "cad" part, loaded on
// the first call (optional_part.hpp), so that OpenCASCADE's libraries are mapped only by
// the programs that export or read IGES/STEP.
#include "cad_part_api.hpp"
#include "tactile/geom/cad_export.hpp"
#include "tactile/geom/optional_part.hpp"

namespace tactile::geom {
namespace {
const detail::CadPartApi& cad(const std::string& what) {
  return load_part<detail::CadPartApi>("cad", what + ": IGES/STEP (OpenCASCADE)");
}
}  // namespace

void write_iges(const std::string& path, const std::vector<NurbsSurface>& patches) {
  cad(path).write_iges(path, patches);
}

void write_step(const std::string& path, const std::vector<NurbsSurface>& patches) {
  cad(path).write_step(path, patches);
}

std::vector<NurbsSurface> read_cad_surfaces(const std::string& path) {
  return cad(path).read_cad_surfaces(path);
}

std::vector<Eigen::Vector3d> evaluate_with_opencascade(const NurbsSurface& patch,
                                                       const std::vector<Eigen::Vector2d>& uv) {
  return cad("NURBS evaluation").evaluate_with_opencascade(patch, uv);
}

}  // namespace tactile::geom
