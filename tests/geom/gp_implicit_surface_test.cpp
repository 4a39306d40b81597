// GPIS from contacts: surface accuracy on closed forms, the sigma field, the NURBS fit.
#include "tactile/geom/gp_implicit_surface.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tactile/geom/analytic_surface.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/gpis_fill.hpp"
#include "tactile/geom/gpis_reconstruction.hpp"
#include "tactile/geom/patch_grid.hpp"

namespace tactile::geom {
namespace {

const SphereSurface kSphere({0, 0, 0}, 60.0);

std::vector<Contact> sphere_contacts(double noise = 0.0) {
  return sample_contact_grid(kSphere, -40, -40, 20, 5, 5, noise, 1).contacts();
}

TEST(GpImplicitSurface, ZeroAtTheContactsWithTheirNormalsAsGradient) {
  const std::vector<Contact> contacts = sphere_contacts();
  const GpImplicitSurface s(contacts);
  for (const Contact& c : contacts) {
    Eigen::Vector3d gradient;
    EXPECT_NEAR(s.mean(c.position, &gradient), 0.0, 0.05);
    EXPECT_LT((gradient - c.normal).norm(), 0.05);
    EXPECT_LT(s.stddev(c.position), 0.1);
  }
  // Less known between contacts and off the footprint than at them.
  EXPECT_GT(s.stddev(Eigen::Vector3d(-30, -30, kSphere.height(-30, -30))),
            s.stddev(contacts.front().position));
  EXPECT_GT(s.stddev(Eigen::Vector3d(-80, -80, 10)), 1.0);
}

TEST(GpImplicitSurface, SphereCapIsReconstructedWithinATenthOfAMillimetre) {
  const GpImplicitSurface s(sphere_contacts());
  const GpisReconstruction r = reconstruct_gpis(s);
  ASSERT_FALSE(r.mesh.empty());
  ASSERT_EQ(r.sigma.size(), r.mesh.vertices.size());
  double sum = 0.0;
  for (const Eigen::Vector3d& v : r.mesh.vertices) sum += kSphere.distance(v);
  const double mean = sum / static_cast<double>(r.mesh.vertices.size());
  EXPECT_LT(mean, 0.1);
  EXPECT_EQ(edge_report(r.mesh).non_manifold_edges, 0u);
  // Oriented like the contacts (up).
  for (const Eigen::Vector3d& n : r.mesh.normals) EXPECT_GT(n.z(), 0.0);
  // The NURBS follows the mean's zero set and covers the footprint.
  EXPECT_LT(r.nurbs->max_error, 0.02);
  const Eigen::Vector3d corner = r.nurbs->surface.point(0, 0);
  EXPECT_NEAR(std::abs(corner.x()), 40.0, 1e-6);
  EXPECT_NEAR(std::abs(corner.y()), 40.0, 1e-6);
  EXPECT_LT(kSphere.distance(r.nurbs->surface.point(0.5, 0.5)), 0.05);
  EXPECT_GT(r.nurbs->surface.normal(0.3, 0.6).z(), 0.0);
}

TEST(GpImplicitSurface, ContactsAllAroundASphereGiveAClosedWatertightSurface) {
  // 60 contacts spread over a whole sphere of radius 30 (Fibonacci lattice).
  const Eigen::Vector3d centre(5, -3, 40);
  std::vector<Contact> contacts;
  const int n = 60;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n;
    const double phi = 2.399963229728653 * i;
    const Eigen::Vector3d d(std::sqrt(1 - z * z) * std::cos(phi),
                            std::sqrt(1 - z * z) * std::sin(phi), z);
    Contact c;
    c.position = centre + 30.0 * d;
    c.normal = d;
    contacts.push_back(c);
  }
  const GpImplicitSurface s(contacts);
  EXPECT_EQ(s.prior(), GpisPrior::Sphere);
  GpisReconstructionOptions o;
  o.step = 1.5;
  const GpisReconstruction r = reconstruct_gpis(s, o);
  EXPECT_FALSE(r.nurbs.has_value());
  EXPECT_TRUE(edge_report(r.mesh).watertight());
  double worst = 0.0;
  for (const Eigen::Vector3d& v : r.mesh.vertices) {
    worst = std::max(worst, std::abs((v - centre).norm() - 30.0));
  }
  EXPECT_LT(worst, 0.1);
  EXPECT_GT(signed_volume(r.mesh), 0.0);
}

TEST(GpImplicitSurface, SigmaGrowsWithNormalNoiseOnlyWhenTheNoiseModelSaysSo) {
  GpImplicitSurfaceOptions quiet;
  quiet.gradient_noise = 0.005;
  GpImplicitSurfaceOptions noisy;
  noisy.gradient_noise = 0.05;
  const Eigen::Vector3d between(-30, -30, kSphere.height(-30, -30));
  EXPECT_LT(GpImplicitSurface(sphere_contacts(), quiet).stddev(between),
            GpImplicitSurface(sphere_contacts(), noisy).stddev(between));
}

TEST(GpImplicitSurface, GivenHyperparametersAreKept) {
  GpImplicitSurfaceOptions o;
  o.length_scale = 33.0;
  o.signal_std = 4.0;
  const GpImplicitSurface s(sphere_contacts(), o);
  EXPECT_DOUBLE_EQ(s.gp().hyperparameters().length_scale, 33.0);
  EXPECT_DOUBLE_EQ(s.gp().hyperparameters().signal_std, 4.0);
}

TEST(GpImplicitSurface, RejectsBadContacts) {
  std::vector<Contact> c = sphere_contacts();
  c.resize(2);
  EXPECT_THROW(GpImplicitSurface{c}, InputError);
  c = sphere_contacts();
  c[4].normal = Eigen::Vector3d::Zero();
  EXPECT_THROW(GpImplicitSurface{c}, InputError);
  c = sphere_contacts();
  c[2].position.x() = std::nan("");
  EXPECT_THROW(GpImplicitSurface{c}, InputError);
  GpisReconstructionOptions bad;
  bad.step = 0.0;
  EXPECT_THROW(reconstruct_gpis(GpImplicitSurface(sphere_contacts()), bad), InputError);
}

}  // namespace
}  // namespace tactile::geom

namespace tactile::geom {
namespace {

TEST(GpisFill, HolesInASphereGridAreFilledOnTheSurface) {
  const ContactGrid full = sample_contact_grid(kSphere, -40, -40, 20, 5, 5, 0.0, 1);
  std::vector<Contact> holed;
  for (const Contact& c : full.contacts()) {
    if (!((c.row == 2 && c.col == 2) || (c.row == 0 && c.col == 4))) holed.push_back(c);
  }
  const FilledGrid f = fill_grid_with_gpis(holed, "test");
  ASSERT_EQ(f.filled.size(), 2u);
  EXPECT_EQ(f.grid.rows(), 5);
  EXPECT_EQ(f.grid.cols(), 5);
  // The interior hole lies on the surface, near where the grid puts it (its place along
  // the surface is the affine fit of the grid in the mean plane, projected along that
  // plane's normal, which the missing corner tilts).
  const Contact& centre = f.grid.at(2, 2);
  EXPECT_LT(kSphere.distance(centre.position), 0.05);
  EXPECT_LT((centre.position - full.at(2, 2).position).norm(), 1.5);
  EXPECT_LT((centre.normal - kSphere.normal(centre.position.x(), centre.position.y())).norm(),
            0.01);
  // The corner is an extrapolation, 40 mm down the sphere from the pole: within 2 mm.
  const Contact& corner = f.grid.at(0, 4);
  EXPECT_LT(kSphere.distance(corner.position), 2.0);
  EXPECT_GT(f.sigma[0], f.sigma[1]);  // (0, 4) first, then (2, 2): less known at the corner
  // The filled grid goes through the patch methods.
  EXPECT_NO_THROW(PatchGrid{f.grid});
}

TEST(GpisFill, RejectsDuplicatesAndDegenerateGrids) {
  std::vector<Contact> c = sample_contact_grid(kSphere, -40, -40, 20, 5, 5, 0.0, 1).contacts();
  c.push_back(c.front());
  EXPECT_THROW(fill_grid_with_gpis(c, "test"), InputError);
  std::vector<Contact> row;
  const ContactGrid grid = sample_contact_grid(kSphere, -40, -40, 20, 5, 5, 0.0, 1);
  for (const Contact& x : grid.contacts()) {
    if (x.row == 0) row.push_back(x);
  }
  EXPECT_THROW(fill_grid_with_gpis(row, "test"), InputError);
}

}  // namespace
}  // namespace tactile::geom
