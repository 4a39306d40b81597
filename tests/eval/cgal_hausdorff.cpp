#include "cgal_hausdorff.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Surface_mesh.h>

#include <vector>

namespace tactile::eval::testing {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

SurfaceMesh to_cgal(const geom::Mesh& mesh) {
  SurfaceMesh out;
  std::vector<SurfaceMesh::Vertex_index> vertices;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    vertices.push_back(out.add_vertex(Kernel::Point_3(v.x(), v.y(), v.z())));
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    out.add_face(vertices[t[0]], vertices[t[1]], vertices[t[2]]);
  }
  return out;
}

}  // namespace

double cgal_directed_hausdorff(const geom::Mesh& from, const geom::Mesh& to, double error_bound) {
  const SurfaceMesh a = to_cgal(from);
  const SurfaceMesh b = to_cgal(to);
  return CGAL::Polygon_mesh_processing::bounded_error_Hausdorff_distance<CGAL::Sequential_tag>(
      a, b, error_bound);
}

}  // namespace tactile::eval::testing
