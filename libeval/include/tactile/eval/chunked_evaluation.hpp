#pragma once
// evaluate() for a compared cloud too large to hold in memory (tactile eval --chunk): the
// reference is indexed once, then the compared cloud is read from its binary PLY file a
// block of points at a time (PlyChunkReader), each block's C2M and C2C computed and, when
// asked, its rows of the distances PLY written, and the block dropped. What is kept for
// the whole cloud are the per-point distances (17 bytes a point for C2M, 41 for C2C with
// its components), so that the statistics stay exact (percentiles included): the same
// numbers, and the same PLY file byte for byte, as evaluate() on the whole cloud.
// doc/metrics.md, "Large clouds in chunks".
#include <cstddef>
#include <string>

#include "tactile/eval/cloud_io.hpp"
#include "tactile/eval/evaluation.hpp"

namespace tactile::eval {

struct ChunkedInput {
  std::string path;              // binary PLY cloud (see PlyChunkReader)
  double scale = 1.0;            // multiplies its coordinates, as CloudReadOptions::scale
  std::size_t chunk_points = 0;  // points a block, >= 1
  std::string distances_ply;     // where to write the distances PLY; empty: nowhere
};

// C2M and C2C only, with no alignment: throws InputError("--chunk", ...) when `options`
// ask for an alignment, Hausdorff distances or the octree metrics (each needs the whole
// cloud at once), or for chunk_points == 0; PlyChunkReader's errors for the file; the
// kernels' errors otherwise. The result is evaluate()'s with compared_points left empty
// (compared_count says how many points there were). The distances PLY is written
// atomically: nothing is left at that path when anything fails.
// The option checks of evaluate_in_chunks alone, for callers that want them before any file
// is read.
void check_chunked_options(const EvaluationOptions& options, std::size_t chunk_points);

EvaluationResult evaluate_in_chunks(Geometry reference, const ChunkedInput& compared,
                                    const EvaluationOptions& options,
                                    const ProgressCallback& progress = {});

}  // namespace tactile::eval
