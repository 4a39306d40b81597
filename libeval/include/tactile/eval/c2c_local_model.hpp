#pragma once
// Cloud-to-cloud distances with a local surface model of the reference (CloudCompare's
// C2C "local modeling", command line `-MODEL LS|TRI|HF KNN|SPHERE n`). Plain C2C measures
// to the nearest reference SAMPLE, so it never goes below the sampling spacing (the
// "nearest-sample floor"); a local model fitted to the neighbours of that sample removes
// most of it. See doc/metrics.md, "C2C with a local model".
//
// For each compared point p:
//   1. q = the nearest reference point (exact, as c2c_distances; ties: lowest index);
//   2. N = the k nearest reference points of q (q included), or all reference points
//      within `radius` of q (CloudCompare builds the model around q, not around p);
//   3. when N holds at least min_neighbours(model) points, fit the model to N and
//      measure d_model(p); the distance is min(|p - q|, d_model(p)): a model can only
//      lower the nearest-neighbour distance, never raise it (CloudCompare's rule);
//   4. the split components are p - (the point the distance was measured to).
// Models:
//   LeastSquares   plane through the centroid G of N, normal = eigenvector of the smallest
//                  eigenvalue of N's covariance; d = |(p - G) . n|.
//   Triangulation  N projected onto that plane, 2-D Delaunay triangulation (Bowyer-Watson)
//                  of the projections, lifted back to N's 3-D points; d = distance to the
//                  closest of those triangles.
//   HeightFunction quadric z = a0 + a1 x + a2 y + a3 x^2 + a4 xy + a5 y^2 fitted (least
//                  squares) in the frame of the LS plane (origin G, z along n); d is the
//                  HEIGHT |z_p - z(x_p, y_p)| along n, not the orthogonal distance
//                  (CloudCompare's quadric model measures the same way).
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "tactile/eval/c2c.hpp"
#include "tactile/eval/distance_field.hpp"
#include "tactile/eval/nearest_neighbors.hpp"

namespace tactile::eval {

enum class LocalModel { None, LeastSquares, Triangulation, HeightFunction };

struct LocalModelOptions {
  LocalModel model = LocalModel::None;
  std::size_t neighbours = 6;  // k nearest reference points of q (q included), or
  double radius = 0.0;         // > 0: every reference point within this radius of q (mm)
};

// Fewest neighbours a model is fitted to: 3 for LeastSquares and Triangulation, 6 for
// HeightFunction (six coefficients). With fewer, the point keeps its plain C2C distance.
std::size_t min_neighbours(LocalModel model);

// "ls" | "tri" | "hf" (and "none"); throws InputError("--c2c-model", ...) otherwise.
LocalModel parse_local_model(const std::string& name);
const char* to_string(LocalModel model);

// Fills out.c2c, out.c2c_delta and out.c2c_valid like c2c_distances (model None: the
// same values). max_distance applies to the nearest reference point (step 1). Results do
// not depend on the thread count. Throws what c2c_distances throws, and
// InputError("c2c local model", ...) for neighbours < 1 with radius 0, or a negative/NaN
// radius.
void c2c_local_model_distances(const std::vector<Eigen::Vector3d>& compared,
                               const NearestNeighbors& reference, const LocalModelOptions& model,
                               const C2COptions& options, DistanceField& out);

// Distance from p to the model fitted to `neighbours` (at least min_neighbours(model)
// points); `closest` receives the model point it was measured to. Returns +infinity when
// the fit is degenerate (all points on one line or one spot). Exposed for tests.
double local_model_distance(LocalModel model, const std::vector<Eigen::Vector3d>& neighbours,
                            const Eigen::Vector3d& p, Eigen::Vector3d* closest);

}  // namespace tactile::eval
