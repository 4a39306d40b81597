#include "tactile/eval/c2c_local_model.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "tactile/geom/closest_point_on_triangle.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Neighbourhoods whose second covariance eigenvalue is below this fraction of the largest
// are collinear (or one spot): no plane is defined, the point keeps its C2C distance.
constexpr double kCollinearRatio = 1e-12;

struct Plane {
  Eigen::Vector3d centroid;
  Eigen::Vector3d normal;  // unit
  Eigen::Vector3d u, v;    // unit, in-plane, (u, v, normal) right-handed
};

// Least-squares plane of `points`; false when they do not span a plane.
bool fit_plane(const std::vector<Eigen::Vector3d>& points, Plane& plane) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d d = p - centroid;
    covariance += d * d.transpose();
  }
  covariance /= static_cast<double>(points.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
  if (eigen.info() != Eigen::Success) return false;
  const Eigen::Vector3d values = eigen.eigenvalues();  // ascending
  if (!(values[2] > 0) || values[1] <= kCollinearRatio * values[2]) return false;
  plane.centroid = centroid;
  plane.normal = eigen.eigenvectors().col(0).normalized();
  plane.u = eigen.eigenvectors().col(2).normalized();
  plane.v = plane.normal.cross(plane.u);
  return true;
}

double plane_distance(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& p,
                      Eigen::Vector3d* closest) {
  Plane plane;
  if (!fit_plane(points, plane)) return kInf;
  const double signed_distance = (p - plane.centroid).dot(plane.normal);
  if (closest) *closest = p - signed_distance * plane.normal;
  return std::abs(signed_distance);
}

// 2-D Delaunay triangulation (Bowyer-Watson) of a few points; triangles as index triples,
// counter-clockwise. Points repeating an earlier one are skipped.
std::vector<std::array<int, 3>> delaunay_2d(std::vector<Eigen::Vector2d> pts) {
  const int n = static_cast<int>(pts.size());
  // Normalise to about [-1, 1] so that the in-circle determinants stay well scaled.
  Eigen::Vector2d lo = pts[0], hi = pts[0];
  for (const Eigen::Vector2d& p : pts) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector2d mid = 0.5 * (lo + hi);
  const double half = std::max(0.5 * (hi - lo).maxCoeff(), 1e-300);
  for (Eigen::Vector2d& p : pts) p = (p - mid) / half;
  // A super-triangle far outside, vertices n, n+1, n+2.
  pts.emplace_back(-1e4, -1e4);
  pts.emplace_back(1e4, -1e4);
  pts.emplace_back(0.0, 1e4);
  const auto orient = [&](int a, int b, int c) {
    return (pts[b] - pts[a]).x() * (pts[c] - pts[a]).y() -
           (pts[b] - pts[a]).y() * (pts[c] - pts[a]).x();
  };
  const auto in_circle = [&](const std::array<int, 3>& t, int d) {
    const Eigen::Vector2d a = pts[t[0]] - pts[d], b = pts[t[1]] - pts[d], c = pts[t[2]] - pts[d];
    const double det = (a.squaredNorm()) * (b.x() * c.y() - b.y() * c.x()) -
                       (b.squaredNorm()) * (a.x() * c.y() - a.y() * c.x()) +
                       (c.squaredNorm()) * (a.x() * b.y() - a.y() * b.x());
    return det > 0;  // strictly inside (t counter-clockwise)
  };
  std::vector<std::array<int, 3>> triangles{{n, n + 1, n + 2}};
  for (int i = 0; i < n; ++i) {
    bool repeated = false;
    for (int j = 0; j < i && !repeated; ++j) repeated = pts[j] == pts[i];
    if (repeated) continue;
    std::vector<std::array<int, 2>> edges;  // boundary of the cavity
    std::vector<std::array<int, 3>> kept;
    for (const std::array<int, 3>& t : triangles) {
      if (!in_circle(t, i)) {
        kept.push_back(t);
        continue;
      }
      for (int e = 0; e < 3; ++e) {
        const std::array<int, 2> edge{t[e], t[(e + 1) % 3]};
        const auto twin =
            std::find(edges.begin(), edges.end(), std::array<int, 2>{edge[1], edge[0]});
        if (twin != edges.end()) {
          edges.erase(twin);
        } else {
          edges.push_back(edge);
        }
      }
    }
    for (const std::array<int, 2>& e : edges) {
      if (orient(e[0], e[1], i) > 0) kept.push_back({e[0], e[1], i});
    }
    triangles.swap(kept);
  }
  std::vector<std::array<int, 3>> out;
  for (const std::array<int, 3>& t : triangles) {
    if (t[0] < n && t[1] < n && t[2] < n) out.push_back(t);
  }
  return out;
}

double triangulation_distance(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& p,
                              Eigen::Vector3d* closest) {
  Plane plane;
  if (!fit_plane(points, plane)) return kInf;
  std::vector<Eigen::Vector2d> projected;
  projected.reserve(points.size());
  for (const Eigen::Vector3d& q : points) {
    const Eigen::Vector3d d = q - plane.centroid;
    projected.emplace_back(d.dot(plane.u), d.dot(plane.v));
  }
  double best = kInf;
  for (const std::array<int, 3>& t : delaunay_2d(std::move(projected))) {
    const geom::TrianglePoint c =
        geom::closest_point_on_triangle(p, points[t[0]], points[t[1]], points[t[2]]);
    const double d = (p - c.point).norm();
    if (d < best) {
      best = d;
      if (closest) *closest = c.point;
    }
  }
  return best;
}

double height_function_distance(const std::vector<Eigen::Vector3d>& points,
                                const Eigen::Vector3d& p, Eigen::Vector3d* closest) {
  Plane plane;
  if (!fit_plane(points, plane)) return kInf;
  const auto local = [&](const Eigen::Vector3d& q) {
    const Eigen::Vector3d d = q - plane.centroid;
    return Eigen::Vector3d(d.dot(plane.u), d.dot(plane.v), d.dot(plane.normal));
  };
  const auto row = [](double x, double y) {
    Eigen::Matrix<double, 1, 6> r;
    r << 1.0, x, y, x * x, x * y, y * y;
    return r;
  };
  Eigen::MatrixXd a(static_cast<Eigen::Index>(points.size()), 6);
  Eigen::VectorXd b(static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d l = local(points[i]);
    a.row(static_cast<Eigen::Index>(i)) = row(l.x(), l.y());
    b[static_cast<Eigen::Index>(i)] = l.z();
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < 6) return kInf;
  const Eigen::Matrix<double, 6, 1> coefficients = qr.solve(b);
  const Eigen::Vector3d l = local(p);
  const double height = row(l.x(), l.y()).dot(coefficients);
  if (closest) {
    *closest = plane.centroid + l.x() * plane.u + l.y() * plane.v + height * plane.normal;
  }
  return std::abs(l.z() - height);
}

}  // namespace

std::size_t min_neighbours(LocalModel model) {
  switch (model) {
    case LocalModel::None:
      return 1;
    case LocalModel::LeastSquares:
    case LocalModel::Triangulation:
      return 3;
    case LocalModel::HeightFunction:
      return 6;
  }
  return 1;
}

LocalModel parse_local_model(const std::string& name) {
  if (name == "none") return LocalModel::None;
  if (name == "ls") return LocalModel::LeastSquares;
  if (name == "tri") return LocalModel::Triangulation;
  if (name == "hf") return LocalModel::HeightFunction;
  throw InputError("--c2c-model", "'" + name + "' is not one of none, ls, tri, hf");
}

const char* to_string(LocalModel model) {
  switch (model) {
    case LocalModel::None:
      return "none";
    case LocalModel::LeastSquares:
      return "ls";
    case LocalModel::Triangulation:
      return "tri";
    case LocalModel::HeightFunction:
      return "hf";
  }
  return "none";
}

double local_model_distance(LocalModel model, const std::vector<Eigen::Vector3d>& neighbours,
                            const Eigen::Vector3d& p, Eigen::Vector3d* closest) {
  if (model == LocalModel::None || neighbours.size() < min_neighbours(model)) return kInf;
  switch (model) {
    case LocalModel::LeastSquares:
      return plane_distance(neighbours, p, closest);
    case LocalModel::Triangulation:
      return triangulation_distance(neighbours, p, closest);
    case LocalModel::HeightFunction:
      return height_function_distance(neighbours, p, closest);
    case LocalModel::None:
      break;
  }
  return kInf;
}

void c2c_local_model_distances(const std::vector<Eigen::Vector3d>& compared,
                               const NearestNeighbors& reference, const LocalModelOptions& model,
                               const C2COptions& options, DistanceField& out) {
  if (!(model.radius >= 0)) throw InputError("c2c local model", "radius is negative or NaN");
  if (model.radius == 0 && model.neighbours < 1) {
    throw InputError("c2c local model", "fewer than one neighbour");
  }
  c2c_distances(compared, reference, options, out);
  if (model.model == LocalModel::None) return;
  const std::size_t n = compared.size();
  tbb::task_arena arena(options.threads == 0 ? tbb::task_arena::automatic : options.threads);
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, 1024),
        [&](const tbb::blocked_range<std::size_t>& range) {
          std::vector<Eigen::Vector3d> neighbourhood;
          for (std::size_t i = range.begin(); i != range.end(); ++i) {
            if (!out.c2c_valid[i]) continue;
            const Eigen::Vector3d& p = compared[i];
            const Eigen::Vector3d q = p - out.c2c_delta[i];  // the nearest reference point
            const std::vector<NearestNeighbors::Neighbor> found =
                model.radius > 0 ? reference.radius_search(q, model.radius)
                                 : reference.knn(q, model.neighbours);
            if (found.size() < min_neighbours(model.model)) continue;
            neighbourhood.clear();
            for (const NearestNeighbors::Neighbor& f : found) {
              neighbourhood.push_back(reference.point(f.index));
            }
            Eigen::Vector3d on_model;
            const double d = local_model_distance(model.model, neighbourhood, p, &on_model);
            if (d < out.c2c[i]) {
              out.c2c[i] = d;
              out.c2c_delta[i] = p - on_model;
            }
          }
        });
  });
}

}  // namespace tactile::eval
