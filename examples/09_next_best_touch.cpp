// Example 09: the next best touch (issue 21; doc/probing.md "Active probing"). A planner
// over a 5 mm lattice of approach points in front of the OpenMANIPULATOR-X picks each next
// touch where it most lowers the GP's posterior variance over the whole footprint, among
// the points the arm reaches with the tool within 10 degrees of straight down. Here each
// touch returns the exact height of a known wavy surface instead of a simulated contact
// (tactile probe --active runs the probing simulator), so the example shows the planner
// alone: the chosen points, the posterior std there before the touch, and the footprint's
// mean posterior variance after it, which falls with every touch.
//
//   example_09_next_best_touch [TOUCHES] [integrated|variance]
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tactile/geom/error.hpp"
#include "tactile/sense/active_probing.hpp"
#include "tactile/sense/omx_kinematics.hpp"

namespace {

// The surface touched (mm, the arm's base frame).
double surface_height(const Eigen::Vector2d& xy) {
  return 10.0 + 6.0 * std::sin(xy.x() / 15.0) * std::cos(xy.y() / 20.0);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace tactile;
  const int touches = argc > 1 ? std::atoi(argv[1]) : 20;
  const std::string criterion = argc > 2 ? argv[2] : "integrated";
  if (touches < 1 || (criterion != "integrated" && criterion != "variance")) {
    std::fprintf(stderr, "usage: %s [TOUCHES >= 1] [integrated|variance]\n", argv[0]);
    return 2;
  }
  try {
    std::vector<Eigen::Vector2d> candidates;
    for (double y = -40.0; y <= 40.0; y += 5.0) {
      for (double x = 150.0; x <= 230.0; x += 5.0) candidates.emplace_back(x, y);
    }
    geom::GpHyperparameters hyper;  // a GPIS would fit these by marginal likelihood
    hyper.length_scale = 20.0;
    hyper.signal_std = 5.0;
    const sense::OpenManipulatorX arm;
    sense::NextBestTouch planner(arm, candidates, /*z_top*/ 60.0, /*z_bottom*/ -10.0, hyper, {},
                                 criterion == "integrated"
                                     ? sense::TouchCriterion::IntegratedVariance
                                     : sense::TouchCriterion::Variance);
    // Where each descent is expected to meet the surface (the GPIS mean's zero crossing in
    // tactile probe --active); the footprint's mid height here.
    planner.set_heights(std::vector<double>(candidates.size(), 10.0));
    std::printf("touch x_mm y_mm std_before_mm mean_variance_after_mm2\n");
    for (int touch = 1; touch <= touches; ++touch) {
      const std::optional<std::size_t> next = planner.next();
      if (!next) break;  // every reachable point touched
      const Eigen::Vector2d& xy = candidates[*next];
      const double std_before = planner.last_stddev()[*next];
      planner.mark_used(*next);
      planner.add_contact({xy.x(), xy.y(), surface_height(xy)});
      std::printf("%d %.1f %.1f %.4f %.6f\n", touch, xy.x(), xy.y(), std_before,
                  planner.integrated_variance());
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
