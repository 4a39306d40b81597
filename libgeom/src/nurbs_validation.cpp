#include "nurbs_validation.hpp"

#include <cmath>
#include <sstream>

#include "tactile/geom/error.hpp"

namespace tactile::geom::detail {
namespace {

std::string text(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

std::string index_text(std::size_t index, int row_length) {
  std::string s = std::to_string(index);
  if (row_length > 0) {
    s += " (i = " + std::to_string(index / row_length) +
         ", j = " + std::to_string(index % row_length) + ")";
  }
  return s;
}

}  // namespace

void validate_knot_vector(const std::string& where, const std::string& direction, int degree,
                          int count, const std::vector<double>& knots) {
  auto fail = [&](const std::string& reason) { throw InputError(where, reason); };
  const std::string& dir = direction;
  if (degree < 1) fail(dir + "degree is " + std::to_string(degree) + ", must be at least 1");
  if (count < degree + 1) {
    fail(dir + "degree " + std::to_string(degree) + " needs at least " +
         std::to_string(degree + 1) + " control points, got " + std::to_string(count));
  }
  const std::size_t expected = static_cast<std::size_t>(count) + degree + 1;
  if (knots.size() != expected) {
    fail("expected " + std::to_string(expected) + " " + dir + "knots (" + std::to_string(count) +
         " control points + degree " + std::to_string(degree) + " + 1), got " +
         std::to_string(knots.size()));
  }
  for (std::size_t k = 0; k < knots.size(); ++k) {
    if (!std::isfinite(knots[k])) fail(dir + "knot " + std::to_string(k) + " is " + text(knots[k]));
    if (k > 0 && knots[k] < knots[k - 1]) {
      fail(dir + "knots decrease at index " + std::to_string(k) + " (" + text(knots[k]) +
           " after " + text(knots[k - 1]) + ")");
    }
  }
  if (!(knots[degree] < knots[count])) {
    fail("empty " + dir + "parameter range: knots[" + std::to_string(degree) + "] == knots[" +
         std::to_string(count) + "] == " + text(knots[degree]));
  }
}

void validate_points_and_weights(const std::string& where,
                                 const std::vector<Eigen::Vector3d>& points,
                                 const std::vector<double>& weights, int row_length) {
  if (!weights.empty() && weights.size() != points.size()) {
    throw InputError(where, "expected " + std::to_string(points.size()) +
                                " weights (one per control point) or none, got " +
                                std::to_string(weights.size()));
  }
  for (std::size_t i = 0; i < weights.size(); ++i) {
    // Written as !(w > 0) so that NaN fails too.
    if (!(weights[i] > 0.0) || !std::isfinite(weights[i])) {
      throw InputError(where, "weight " + index_text(i, row_length) + " is " + text(weights[i]) +
                                  ", must be finite and > 0");
    }
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      const Eigen::Vector3d& p = points[i];
      throw InputError(where, "control point " + index_text(i, row_length) + " is not finite (" +
                                  text(p.x()) + ", " + text(p.y()) + ", " + text(p.z()) + ")");
    }
  }
}

}  // namespace tactile::geom::detail
