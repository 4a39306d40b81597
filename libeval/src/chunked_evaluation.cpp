#include "tactile/eval/chunked_evaluation.hpp"

#include <algorithm>
#include <limits>
#include <optional>
#include <ostream>
#include <utility>
#include <vector>

#include "evaluation_steps.hpp"
#include "tactile/eval/c2c_local_model.hpp"
#include "tactile/eval/mesh_sampling.hpp"
#include "tactile/eval/nearest_neighbors.hpp"
#include "tactile/eval/ply_chunk_reader.hpp"
#include "tactile/eval/unit_mismatch.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/huge_pages.hpp"

namespace tactile::eval {
namespace {

// The whole-cloud field grows by one block's field, at `offset`.
void append_block(DistanceField& all, const DistanceField& block, std::size_t offset) {
  const auto copy = [offset](auto& to, const auto& from) {
    std::copy(from.begin(), from.end(), to.begin() + static_cast<std::ptrdiff_t>(offset));
  };
  if (!block.c2m.empty()) {
    copy(all.c2m, block.c2m);
    copy(all.c2m_signed, block.c2m_signed);
    copy(all.c2m_valid, block.c2m_valid);
  }
  if (!block.c2c.empty()) {
    copy(all.c2c, block.c2c);
    copy(all.c2c_delta, block.c2c_delta);
    copy(all.c2c_valid, block.c2c_valid);
  }
}

// Whether every point of the file is exactly a float (as coordinate_columns decides for a
// whole cloud): known from the header for float32 coordinates at scale 1, else one pass.
bool all_exact_floats(PlyChunkReader& reader, std::size_t chunk_points) {
  if (reader.coordinates_are_float()) return true;
  std::vector<Eigen::Vector3d> block;
  bool exact = true;
  while (exact && reader.read(chunk_points, block) > 0) exact = detail::exactly_floats(block);
  reader.rewind();
  return exact;
}

// The indexes of the reference that the metrics need, built once.
struct ReferenceIndex {
  std::optional<C2MReference> mesh;
  std::optional<NearestNeighbors> points;
};

}  // namespace

void check_chunked_options(const EvaluationOptions& options, std::size_t chunk_points) {
  if (chunk_points == 0) throw InputError("--chunk", "must be at least 1 point");
  if (options.align != AlignMethod::None) {
    throw InputError("--chunk", "needs --align none: an alignment needs the whole cloud at once");
  }
  if (options.hausdorff || options.thesis_octree) {
    throw InputError("--chunk",
                     "computes c2m and c2c only (Hausdorff and the octree metrics "
                     "need the whole cloud at once): give --metrics c2m,c2c");
  }
  if (!options.c2m && !options.c2c) throw InputError("--chunk", "no metric to compute");
}

EvaluationResult evaluate_in_chunks(Geometry reference, const ChunkedInput& compared,
                                    const EvaluationOptions& options,
                                    const ProgressCallback& progress) {
  check_chunked_options(options, compared.chunk_points);
  EvaluationResult result;
  detail::StepTimer timer(result, progress);
  result.reference_is_mesh = reference.mesh.has_value();
  result.alignment.method = "none";
  result.alignment.converged = true;
  PlyChunkReader reader(compared.path, compared.scale);
  const std::size_t n = reader.size();
  result.compared_count = n;

  const bool c2m = options.c2m && reference.mesh;
  ReferenceIndex index;
  const geom::BoundingBox reference_box = reference.mesh
                                              ? geom::bounding_box(*reference.mesh)
                                              : bounding_box(detail::own_points(reference));
  if (!reference.mesh) result.reference_points = reference.cloud.size();
  if (options.c2c) {  // C2C searches the reference cloud, or samples of the mesh
    const geom::PointCloud samples = reference.mesh
                                         ? sample_mesh(*reference.mesh, options.reference_sampling)
                                         : geom::PointCloud{};
    const geom::PointCloud& cloud = reference.mesh ? samples : reference.cloud;
    result.reference_points = cloud.size();
    index.points.emplace(cloud.points);
  }
  if (c2m) {
    const bool robust = !options.c2m_unsigned_only && options.sign == SignRule::Robust;
    index.mesh.emplace(*reference.mesh, robust ? PseudoNormals::Build : PseudoNormals::Never);
  }
  reference = Geometry();  // indexed: the mesh or cloud itself is no longer needed
  timer.done("sampling");
  timer.done("alignment");

  DistanceField& all = result.field;
  if (c2m) {
    geom::detail::assign_on_huge_pages(all.c2m, n, 0.0);
    geom::detail::assign_on_huge_pages(all.c2m_signed, n, 0.0);
    geom::detail::assign_on_huge_pages(all.c2m_valid, n, std::uint8_t{0});
  }
  if (options.c2c) {
    geom::detail::assign_on_huge_pages(all.c2c, n, 0.0);
    geom::detail::assign_on_huge_pages(all.c2c_delta, n, Eigen::Vector3d::Zero().eval());
    geom::detail::assign_on_huge_pages(all.c2c_valid, n, std::uint8_t{0});
  }
  const bool as_float = all_exact_floats(reader, compared.chunk_points);
  const bool horizontal = options.c2c_split == C2CSplit::XY_Z;
  geom::BoundingBox compared_box{
      Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
      Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};

  // Each block: distances, then (when asked) its rows of the PLY. The kernels report
  // progress per block; the bar shows the whole cloud.
  EvaluationOptions block_options = options;
  std::size_t done = 0;
  block_options.kernel_progress = {};
  const auto evaluate_blocks = [&](std::ostream* out) {
    std::vector<Eigen::Vector3d> block;
    DistanceField field;  // reused: the kernels refill it without reallocating
    while (reader.read(compared.chunk_points, block) > 0) {
      if (c2m) c2m_distances(block, *index.mesh, detail::c2m_options(block_options), field);
      if (options.c2c) {
        const C2COptions c2c = detail::c2c_options(block_options);
        if (options.c2c_model.model == LocalModel::None) {
          c2c_distances(block, *index.points, c2c, field);
        } else {
          c2c_local_model_distances(block, *index.points, options.c2c_model, c2c, field);
        }
      }
      for (const Eigen::Vector3d& p : block) {
        compared_box.min = compared_box.min.cwiseMin(p);
        compared_box.max = compared_box.max.cwiseMax(p);
      }
      if (c2m) detail::clamp_c2m(field, options);  // so that the PLY rows are clamped too
      if (options.c2c) detail::clamp_c2c(field, options);
      append_block(all, field, done);
      if (out != nullptr) {
        if (options.c2m_unsigned_only) field.c2m_signed.clear();  // as evaluate() leaves it
        std::vector<detail::PlyColumn> columns =
            detail::coordinate_columns(block, {"x", "y", "z"}, as_float);
        std::vector<double> xy;
        for (auto& [name, column] : detail::distance_columns(field, horizontal, &xy)) {
          columns.push_back(std::move(column));
        }
        if (done == 0) detail::write_ply_header(*out, n, columns, true);
        detail::write_ply_rows(*out, block.size(), columns, true);
      }
      done += block.size();
      if (options.kernel_progress) options.kernel_progress("chunks", done, n);
    }
  };
  if (compared.distances_ply.empty()) {
    evaluate_blocks(nullptr);
  } else {
    geom::write_file_atomically(compared.distances_ply,
                                [&](std::ostream& out) { evaluate_blocks(&out); });
  }
  if (const auto warning = unit_mismatch_warning(reference_box, compared_box)) {
    result.warnings.insert(result.warnings.begin(), *warning);
  }
  timer.done("chunks");
  if (c2m) {
    detail::finish_c2m(result, options);
    timer.done("c2m");
  } else if (options.c2m) {
    result.warnings.push_back("C2M skipped: the reference is a cloud, not a mesh");
  }
  if (options.c2c) {
    detail::finish_c2c(result, options);
    timer.done("c2c");
  }
  if (options.fit_distributions) {
    detail::add_distribution_fits(result);
    timer.done("fits");
  }
  return result;
}

}  // namespace tactile::eval
