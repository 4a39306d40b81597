// The GPIS options active probing uses (issue 21, item 2): a footprint wider than the
// contacts (the GP extrapolates over it), the mesh without sigma or NURBS, and a
// marginal-likelihood fit warm-started from earlier hyperparameters.
#include <gtest/gtest.h>

#include <cmath>

#include "tactile/geom/analytic_surface.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/gp_implicit_surface.hpp"
#include "tactile/geom/gpis_reconstruction.hpp"
#include "tactile/geom/mesh.hpp"
#include "tactile/geom/patch_grid.hpp"

namespace tactile::geom {
namespace {

const SphereSurface kSphere({0, 0, 0}, 60.0);

TEST(GpisActiveOptions, FootprintPointsWidenTheMeshWithoutSigmaOrNurbs) {
  // Contacts over [-20, 20]^2; the footprint asked for is [-40, 40]^2.
  const std::vector<Contact> contacts =
      sample_contact_grid(kSphere, -20, -20, 10, 5, 5, 0.0, 1).contacts();
  const GpImplicitSurface s(contacts);
  const GpisReconstruction plain = reconstruct_gpis(s);
  GpisReconstructionOptions wide;
  wide.sigma = false;
  wide.nurbs = false;
  for (double x : {-40.0, 40.0}) {
    for (double y : {-40.0, 40.0}) wide.footprint_points.emplace_back(x, y, 50.0);
  }
  const GpisReconstruction r = reconstruct_gpis(s, wide);
  EXPECT_TRUE(r.sigma.empty());
  EXPECT_FALSE(r.nurbs.has_value());
  ASSERT_FALSE(plain.sigma.empty());
  const BoundingBox a = bounding_box(plain.mesh), b = bounding_box(r.mesh);
  EXPECT_NEAR(a.max.x() - a.min.x(), 40.0, 1.5);
  EXPECT_NEAR(b.max.x() - b.min.x(), 80.0, 2.5);
  EXPECT_NEAR(b.max.y() - b.min.y(), 80.0, 2.5);
  // Inside the contacts' square both agree with the sphere.
  for (const Eigen::Vector3d& v : r.mesh.vertices) {
    if (std::abs(v.x()) < 15 && std::abs(v.y()) < 15) {
      EXPECT_NEAR(v.z(), kSphere.height(v.x(), v.y()), 0.2);
    }
  }
  GpisReconstructionOptions bad;
  bad.footprint_points.emplace_back(NAN, 0.0, 0.0);
  EXPECT_THROW(reconstruct_gpis(s, bad), InputError);
}

TEST(GpisActiveOptions, WarmStartedFitReachesTheColdFitsLikelihood) {
  const std::vector<Contact> contacts =
      sample_contact_grid(kSphere, -40, -40, 20, 5, 5, 0.0, 1).contacts();
  const GpImplicitSurface cold(contacts);
  GpImplicitSurfaceOptions warm;
  warm.initial_length_scale = 1.5 * cold.gp().hyperparameters().length_scale;
  warm.initial_signal_std = 0.7 * cold.gp().hyperparameters().signal_std;
  warm.fit.sweeps = 0;
  warm.fit.nelder_mead_steps = 40;
  const GpImplicitSurface s(contacts, warm);
  EXPECT_NEAR(s.gp().log_marginal_likelihood(), cold.gp().log_marginal_likelihood(),
              0.01 * std::abs(cold.gp().log_marginal_likelihood()) + 0.5);
}

}  // namespace
}  // namespace tactile::geom
