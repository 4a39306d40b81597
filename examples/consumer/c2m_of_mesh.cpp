// C2M of a compared mesh's vertices against a reference mesh, from an installed tactile.
//   c2m_of_mesh REFERENCE.stl COMPARED.stl   ->   "c2m mean 0.0123 std 0.0045 mm (n points)"
#include <cstdio>
#include <exception>

#include "tactile/eval/c2m.hpp"
#include "tactile/eval/distance_stats.hpp"
#include "tactile/geom/mesh_io.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s REFERENCE COMPARED\n", argv[0]);
    return 2;
  }
  try {
    using namespace tactile;
    const geom::Mesh reference = geom::read_mesh(argv[1]);
    const geom::Mesh compared = geom::read_mesh(argv[2]);
    eval::DistanceField field;
    eval::c2m_distances(compared.vertices, reference, eval::C2MOptions{}, field);
    const eval::DistanceStats stats = eval::compute_stats(field.c2m, field.c2m_valid);
    std::printf("c2m mean %.6f std %.6f mm (%zu points)\n", stats.mean, stats.std, stats.count);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
    return 2;
  }
}
