// Example 07: C2M of a cloud too large to hold in memory against a reference mesh. The
// mesh is indexed once; the cloud is read from its binary PLY file a block of points at a
// time, and each block's distances are computed, written to the distances PLY and dropped.
// Only the per-point distances stay (17 bytes a point for C2M), so the statistics are
// exact: the same numbers and the same PLY file as evaluating the whole cloud at once.
//
//   example_07_evaluate_in_chunks REFERENCE_MESH CLOUD.ply POINTS_PER_BLOCK DISTANCES.ply
//
// The same as `tactile eval --reference REFERENCE_MESH --compared CLOUD.ply --metrics c2m
// --chunk POINTS_PER_BLOCK --ply DISTANCES.ply`.
#include <cstdio>
#include <string>

#include "tactile/eval/chunked_evaluation.hpp"
#include "tactile/geom/error.hpp"

int main(int argc, char** argv) try {
  if (argc != 5) {
    throw tactile::InputError(argv[0], "usage: REFERENCE_MESH CLOUD.ply POINTS_PER_BLOCK OUT.ply");
  }
  using namespace tactile::eval;
  EvaluationOptions options;
  options.c2c = options.hausdorff = options.thesis_octree = false;  // C2M only
  ChunkedInput cloud;
  cloud.path = argv[2];
  cloud.chunk_points = std::stoul(argv[3]);
  cloud.distances_ply = argv[4];  // written block by block, atomically
  const EvaluationResult result = evaluate_in_chunks(read_geometry(argv[1]), cloud, options);
  const DistanceStats& c2m = result.stats(Metric::C2MSigned);
  std::printf("%zu points: signed C2M %.4f ± %.4f mm, p95 of |C2M| %.4f mm\n",
              result.compared_count, c2m.mean, c2m.std, result.stats(Metric::C2M).p95);
} catch (const tactile::Error& e) {  // bad input: one line on stderr, exit code 2
  std::fprintf(stderr, "%s\n", e.what());
  return 2;
}
