// The everyday objects of Figure 4.13. The thesis gives only overall sizes (mug radii and
// height, bottle and comb bounding boxes, can radius); the shapes are our choice, kept
// simple and documented in doc/surfaces.md.
#include "reference_objects.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "extruded_polygon_solid.hpp"
#include "ring_stack_solid.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::geom::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kMaxVertices = 4'000'000;

// Number of equal pieces of a length so that each is at most `step` long (at least 1).
int pieces(double length, double step) {
  return std::max(1, static_cast<int>(std::ceil(length / step - 1e-9)));
}

// Section point count: a multiple of 4 (keeps the section symmetric about both axes),
// chords at most `step` on a closed curve of the given perimeter, at least 16.
int section_points(double perimeter, double step) {
  return std::max(16, 4 * pieces(perimeter / 4.0, step));
}

void check_vertex_budget(std::size_t section, std::size_t profile) {
  if (section * profile > kMaxVertices) {
    throw InputError("reference surface", "the resolution is too fine: the mesh would need " +
                                              std::to_string(section * profile) +
                                              " vertices (limit " + std::to_string(kMaxVertices) +
                                              ")");
  }
}

std::vector<Eigen::Vector2d> unit_circle(int n) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(n);
  for (int j = 0; j < n; ++j) {
    const double angle = 2.0 * kPi * j / n;
    points.emplace_back(std::cos(angle), std::sin(angle));
  }
  return points;
}

// Appends the points after `profile.back()` up to `to` (included) in equal steps of at
// most `step`.
void append_straight(std::vector<Eigen::Vector2d>& profile, const Eigen::Vector2d& to,
                     double step) {
  const Eigen::Vector2d from = profile.back();
  const int n = pieces((to - from).norm(), step);
  for (int k = 1; k < n; ++k) profile.push_back(from + (to - from) * (double(k) / n));
  profile.push_back(to);
}

// Profile of a body of revolution-like stack: bottom cap, side segments through
// `side` (scale, z), top cap back to the axis. `cap_radius` converts scale to mm so that
// the cap rings are spaced by at most `step` mm.
std::vector<Eigen::Vector2d> capped_profile(const std::vector<Eigen::Vector2d>& side,
                                            double cap_radius, double step) {
  std::vector<Eigen::Vector2d> profile{{0.0, side.front().y()}};
  append_straight(profile, side.front(), step / cap_radius);
  for (std::size_t k = 1; k < side.size(); ++k) profile.push_back(side[k]);
  append_straight(profile, Eigen::Vector2d(0.0, side.back().y()), step / cap_radius);
  return profile;
}

// Superellipse |x/a|^e + |y/b|^e = 1 at parameter t (e > 0).
Eigen::Vector2d superellipse_point(double a, double b, double e, double t) {
  const double c = std::cos(t);
  const double s = std::sin(t);
  return {a * std::copysign(std::pow(std::abs(c), 2.0 / e), c),
          b * std::copysign(std::pow(std::abs(s), 2.0 / e), s)};
}

// Superellipse section with points equally spaced in arc length (the angle parameter
// crowds points into the corners), starting at (a, 0), counter-clockwise, each point on
// the exact curve. Scaled so that scale 1 is the full section.
std::vector<Eigen::Vector2d> superellipse_section(double a, double b, double e, double step) {
  constexpr int kDense = 65536;
  std::vector<double> arc(kDense + 1, 0.0);
  Eigen::Vector2d previous = superellipse_point(a, b, e, 0.0);
  for (int i = 1; i <= kDense; ++i) {
    const Eigen::Vector2d p = superellipse_point(a, b, e, 2.0 * kPi * i / kDense);
    arc[i] = arc[i - 1] + (p - previous).norm();
    previous = p;
  }
  const int n = section_points(arc.back(), step);
  std::vector<Eigen::Vector2d> points;
  points.reserve(n);
  int i = 0;
  for (int j = 0; j < n; ++j) {
    const double target = arc.back() * j / n;
    while (arc[i + 1] < target) ++i;
    const double fraction = (target - arc[i]) / (arc[i + 1] - arc[i]);
    points.push_back(superellipse_point(a, b, e, 2.0 * kPi * (i + fraction) / kDense));
  }
  return points;
}

}  // namespace

Mesh make_mug(double step) {
  constexpr double kBottomRadius = 40.0, kTopRadius = 30.0, kHeight = 130.0;
  const std::vector<Eigen::Vector2d> section =
      unit_circle(section_points(2.0 * kPi * kBottomRadius, step));
  std::vector<Eigen::Vector2d> side{{kBottomRadius, 0.0}};
  append_straight(side, Eigen::Vector2d(kTopRadius, kHeight), step);
  const std::vector<Eigen::Vector2d> profile = capped_profile(side, 1.0, step);
  check_vertex_budget(section.size(), profile.size());
  return ring_stack_solid(section, profile);
}

Mesh make_shampoo_bottle(double step) {
  constexpr double kHalfWidth = 40.0, kHalfDepth = 15.0, kExponent = 4.0, kHeight = 110.0;
  const std::vector<Eigen::Vector2d> section =
      superellipse_section(kHalfWidth, kHalfDepth, kExponent, step);
  std::vector<Eigen::Vector2d> side{{1.0, 0.0}};
  // Scale 1 along the side: a straight prism, cut into pieces of at most `step` mm.
  const int n = pieces(kHeight, step);
  for (int k = 1; k <= n; ++k) side.emplace_back(1.0, kHeight * k / n);
  const std::vector<Eigen::Vector2d> profile = capped_profile(side, kHalfWidth, step);
  check_vertex_budget(section.size(), profile.size());
  return ring_stack_solid(section, profile);
}

Mesh make_aerosol_can(double step) {
  constexpr double kRadius = 20.0, kBodyHeight = 125.0, kDomeHeight = 25.0;
  const std::vector<Eigen::Vector2d> section =
      unit_circle(section_points(2.0 * kPi * kRadius, step));
  std::vector<Eigen::Vector2d> side{{kRadius, 0.0}};
  append_straight(side, Eigen::Vector2d(kRadius, kBodyHeight), step);
  // Dome: a quarter ellipse (r, z) = (R cos phi, H + h sin phi) in equal angle steps;
  // Ramanujan's perimeter (divided by 4) sizes the steps. It ends on the axis, the pole.
  const double a = kRadius, b = kDomeHeight;
  const double h = (a - b) * (a - b) / ((a + b) * (a + b));
  const double quarter = kPi * (a + b) * (1.0 + 3.0 * h / (10.0 + std::sqrt(4.0 - 3.0 * h))) / 4;
  const int n = pieces(quarter, step);
  for (int k = 1; k < n; ++k) {
    const double phi = 0.5 * kPi * k / n;
    side.emplace_back(a * std::cos(phi), kBodyHeight + b * std::sin(phi));
  }
  std::vector<Eigen::Vector2d> profile{{0.0, 0.0}};
  append_straight(profile, side.front(), step);
  for (std::size_t k = 1; k < side.size(); ++k) profile.push_back(side[k]);
  profile.emplace_back(0.0, kBodyHeight + kDomeHeight);
  check_vertex_budget(section.size(), profile.size());
  return ring_stack_solid(section, profile);
}

Mesh make_hair_comb(double /*step*/) {
  constexpr double kLength = 110.0, kDepth = 70.0, kSpineHeight = 15.0, kHeight = 50.0;
  constexpr int kTeeth = 11;
  constexpr double kToothPitch = 10.0, kToothWidth = 4.0;
  // Outline in (u, v) = (x, z): the bottom edge, cut at every tooth side so that the spine
  // can be triangulated as a strip of quads, then back along the top over the teeth.
  std::vector<double> xs{-kLength / 2};
  for (int k = 0; k < kTeeth; ++k) {
    const double centre = (k - (kTeeth - 1) / 2.0) * kToothPitch;
    xs.push_back(centre - kToothWidth / 2);
    xs.push_back(centre + kToothWidth / 2);
  }
  xs.push_back(kLength / 2);
  const int m = static_cast<int>(xs.size());

  std::vector<Eigen::Vector2d> outline;
  for (const double x : xs) outline.emplace_back(x, 0.0);
  std::vector<int> spine_top(m);  // outline index of (xs[i], kSpineHeight)
  const auto add = [&outline](double u, double v) {
    outline.emplace_back(u, v);
    return static_cast<int>(outline.size()) - 1;
  };
  std::vector<Eigen::Vector3i> cap;
  spine_top[m - 1] = add(xs[m - 1], kSpineHeight);
  for (int k = kTeeth - 1; k >= 0; --k) {
    const int right = 2 * k + 2, left = 2 * k + 1;
    spine_top[right] = add(xs[right], kSpineHeight);
    const int top_right = add(xs[right], kHeight);
    const int top_left = add(xs[left], kHeight);
    spine_top[left] = add(xs[left], kSpineHeight);
    cap.emplace_back(spine_top[left], spine_top[right], top_right);
    cap.emplace_back(spine_top[left], top_right, top_left);
  }
  spine_top[0] = add(xs[0], kSpineHeight);
  for (int i = 0; i + 1 < m; ++i) {
    cap.emplace_back(i, i + 1, spine_top[i + 1]);
    cap.emplace_back(i, spine_top[i + 1], spine_top[i]);
  }
  // u -> x, v -> z, w = u x v -> -y: sweep from y = +35 to y = -35.
  Eigen::Matrix3d frame;
  frame << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return extruded_polygon_solid(outline, cap, kDepth, frame, Eigen::Vector3d(0.0, kDepth / 2, 0.0));
}

}  // namespace tactile::geom::detail
