#include "tactile/geom/patch_grid.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "tactile/geom/analytic_surface.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/reference_surfaces.hpp"

namespace tactile::geom {
namespace {

const PatchMethod kMethods[] = {PatchMethod::Thesis, PatchMethod::Coons, PatchMethod::Hermite};

PatchGrid make(const ContactGrid& grid, PatchMethod method) {
  PatchGridOptions options;
  options.method = method;
  return PatchGrid(grid, options);
}

// Sphere of radius 60 probed on a 5 x 5 grid at 20 mm (x, y in [-40, 40]).
const SphereSurface kSphere({0, 0, 0}, 60.0);
ContactGrid sphere_grid(double spacing = 20.0, int count = 5) {
  const double half = spacing * (count - 1) / 2;
  return sample_contact_grid(kSphere, -half, -half, spacing, count, count);
}

ContactGrid transformed(const ContactGrid& grid, const Eigen::Isometry3d& motion) {
  std::vector<Contact> contacts = grid.contacts();
  for (Contact& c : contacts) {
    c.position = motion * c.position;
    c.normal = motion.linear() * c.normal;
  }
  return ContactGrid(grid.rows(), grid.cols(), contacts);
}

TEST(PatchGrid, EveryPatchInterpolatesItsFourCornerContacts) {
  const ContactGrid grid = sphere_grid();
  for (PatchMethod method : kMethods) {
    const PatchGrid patches = make(grid, method);
    ASSERT_EQ(patches.patches().size(), 16u);
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) {
        for (int i = 0; i < 2; ++i) {
          for (int j = 0; j < 2; ++j) {
            EXPECT_EQ(patches.point(r, c, i, j), grid.at(r + i, c + j).position)
                << to_string(method) << " cell " << r << "," << c;
          }
        }
      }
    }
  }
}

TEST(PatchGrid, OnAPlaneEveryMethodReproducesThePlaneTo1e9) {
  // Tilted plane z = 3 + 0.2 x - 0.1 y, equal normals everywhere.
  const Eigen::Vector3d n = Eigen::Vector3d(-0.2, 0.1, 1.0).normalized();
  std::vector<Contact> contacts;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      Contact contact;
      contact.row = r;
      contact.col = c;
      const double x = 20.0 * c + 1.5 * r;  // a slightly sheared grid
      const double y = 20.0 * r;
      contact.position = {x, y, 3 + 0.2 * x - 0.1 * y};
      contact.normal = n;
      contacts.push_back(contact);
    }
  }
  const ContactGrid grid(3, 4, contacts);
  for (PatchMethod method : kMethods) {
    const PatchGrid patches = make(grid, method);
    if (method == PatchMethod::Thesis) {
      // Edge control points are the midpoints of their contacts.
      const NurbsSurface& p = patches.patch(0, 0);
      const Eigen::Vector3d mid = 0.5 * (grid.at(0, 0).position + grid.at(1, 0).position);
      const bool found =
          (p.point_at(1, 0) - mid).norm() < 1e-12 || (p.point_at(0, 1) - mid).norm() < 1e-12;
      EXPECT_TRUE(found);
    }
    for (int r = 0; r < patches.rows(); ++r) {
      for (int c = 0; c < patches.cols(); ++c) {
        for (double a : {0.0, 0.3, 0.5, 0.9}) {
          for (double b : {0.1, 0.5, 1.0}) {
            const Eigen::Vector3d p = patches.point(r, c, a, b);
            EXPECT_NEAR((p - grid.at(0, 0).position).dot(n), 0.0, 1e-9) << to_string(method);
            EXPECT_LT((patches.normal(r, c, a, b) - n).norm(), 1e-9) << to_string(method);
          }
        }
      }
    }
  }
}

TEST(PatchGrid, NeighbouringPatchesShareTheirBoundaryCurve) {
  const ContactGrid grid = sphere_grid();
  for (PatchMethod method : kMethods) {
    const PatchGrid patches = make(grid, method);
    for (double t : {0.0, 0.17, 0.5, 0.83, 1.0}) {
      EXPECT_LT((patches.point(1, 2, 1.0, t) - patches.point(2, 2, 0.0, t)).norm(), 1e-12);
      EXPECT_LT((patches.point(1, 2, t, 1.0) - patches.point(1, 3, t, 0.0)).norm(), 1e-12);
    }
  }
}

TEST(PatchGrid, HermiteIsTangentPlaneContinuousAndKeepsTheMeasuredNormals) {
  const ContactGrid grid = sphere_grid();
  const PatchGrid patches = make(grid, PatchMethod::Hermite);
  for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    EXPECT_LT((patches.normal(1, 2, 1.0, t) - patches.normal(2, 2, 0.0, t)).norm(), 1e-12);
    EXPECT_LT((patches.normal(1, 2, t, 1.0) - patches.normal(1, 3, t, 0.0)).norm(), 1e-12);
  }
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_LT((patches.normal(r, c, 0, 0) - grid.at(r, c).normal).norm(), 1e-12);
    }
  }
}

TEST(PatchGrid, PatchNormalsFaceTheContactNormalsWhateverTheGridOrder) {
  const ContactGrid grid = sphere_grid();
  // The same contacts with rows and columns exchanged: the other handedness.
  std::vector<Contact> swapped;
  for (int c = 0; c < grid.cols(); ++c) {
    for (int r = 0; r < grid.rows(); ++r) {
      Contact contact = grid.at(r, c);
      contact.row = c;
      contact.col = r;
      swapped.push_back(contact);
    }
  }
  const ContactGrid transposed(grid.cols(), grid.rows(), swapped);
  for (const ContactGrid* g : {&grid, &transposed}) {
    for (PatchMethod method : kMethods) {
      const PatchGrid patches = make(*g, method);
      const NurbsSurface& p = patches.patch(1, 1);
      EXPECT_GT(p.normal(0.5, 0.5).dot(g->at(2, 2).normal), 0.9) << to_string(method);
    }
  }
}

TEST(PatchGrid, TranslationAndRotationAboutTheVerticalMoveEveryMethodRigidly) {
  const ContactGrid grid = sphere_grid();
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.translate(Eigen::Vector3d(12.5, -40, 7));
  motion.rotate(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  const ContactGrid moved = transformed(grid, motion);
  for (PatchMethod method : kMethods) {
    const PatchGrid a = make(grid, method);
    const PatchGrid b = make(moved, method);
    for (double u : {0.2, 0.5}) {
      EXPECT_LT((motion * a.point(2, 1, u, 0.6) - b.point(2, 1, u, 0.6)).norm(), 1e-9)
          << to_string(method);
    }
  }
}

TEST(PatchGrid, UnderATiltOnlyHermiteMovesRigidly) {
  // The thesis projects onto the *vertical* plane through two contacts, so tilting the
  // object changes its reconstruction; the Hermite method uses no vertical.
  const ContactGrid grid = sphere_grid();
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.rotate(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized()));
  const ContactGrid moved = transformed(grid, motion);
  double thesis_gap = 0.0;
  for (PatchMethod method : kMethods) {
    const PatchGrid a = make(grid, method);
    const PatchGrid b = make(moved, method);
    const double gap = (motion * a.point(2, 1, 0.5, 0.5) - b.point(2, 1, 0.5, 0.5)).norm();
    if (method == PatchMethod::Hermite) {
      EXPECT_LT(gap, 1e-9);
    } else if (method == PatchMethod::Thesis) {
      thesis_gap = gap;
    }
  }
  EXPECT_GT(thesis_gap, 1e-4);
}

TEST(PatchGrid, ThesisRulesLeaveAboutFourTenthsOfAMillimetreOnTheSphere) {
  // The figure quoted in the issue for radius 60 mm at 20 mm spacing.
  const ReconstructionError thesis =
      reconstruction_error(make(sphere_grid(), PatchMethod::Thesis), kSphere);
  EXPECT_GT(thesis.mean, 0.2);
  EXPECT_LT(thesis.mean, 0.8);
}

TEST(PatchGrid, HermiteHalvesTheThesisErrorOnTheSphere) {
  const ReconstructionError thesis =
      reconstruction_error(make(sphere_grid(), PatchMethod::Thesis), kSphere);
  const ReconstructionError hermite =
      reconstruction_error(make(sphere_grid(), PatchMethod::Hermite), kSphere);
  EXPECT_LE(hermite.mean, 0.5 * thesis.mean);
  EXPECT_LT(hermite.max, thesis.max);
}

TEST(PatchGrid, HermiteHalvesTheThesisErrorOnThesisSurfacesOneAndThree) {
  for (const char* name : {"1", "3"}) {
    const auto field = reference_height_field(name);
    const HeightFieldSurface truth(*field);
    const ContactGrid grid = sample_contact_grid(*field, 20.0);
    const double thesis = reconstruction_error(make(grid, PatchMethod::Thesis), truth).mean;
    const double hermite = reconstruction_error(make(grid, PatchMethod::Hermite), truth).mean;
    EXPECT_LE(hermite, 0.5 * thesis) << "surface " << name;
  }
}

TEST(PatchGrid, ConvergenceOrderIsTwoForTheThesisAndAboutFourForHermite) {
  // Mean error on the sphere as the spacing halves from 5 to 2.5 mm (doc/results.md).
  const auto error = [](double spacing, PatchMethod method) {
    const int n = static_cast<int>(std::lround(80.0 / spacing)) + 1;
    return reconstruction_error(make(sample_contact_grid(kSphere, -40, -40, spacing, n, n), method),
                                kSphere, 5)
        .mean;
  };
  const double thesis_order =
      std::log2(error(5.0, PatchMethod::Thesis) / error(2.5, PatchMethod::Thesis));
  const double hermite_order =
      std::log2(error(5.0, PatchMethod::Hermite) / error(2.5, PatchMethod::Hermite));
  EXPECT_NEAR(thesis_order, 2.0, 0.2);
  EXPECT_GT(hermite_order, 3.2);
}

TEST(PatchGrid, NonFiniteContactIsAnInputError) {
  std::vector<Contact> contacts = sphere_grid().contacts();
  contacts[3].position.z() = NAN;
  EXPECT_THROW(make(ContactGrid(5, 5, contacts), PatchMethod::Hermite), InputError);
  EXPECT_THROW(parse_patch_method("bspline"), InputError);
}

TEST(PatchGrid, PatchMethodNamesRoundTripAndUnknownOnesListThem) {
  const std::vector<std::string> names = patch_method_names();
  ASSERT_EQ(names.size(), 3u);
  EXPECT_EQ(names.front(), "hermite");  // the default first
  for (const std::string& n : names) EXPECT_EQ(to_string(parse_patch_method(n)), n);
  try {
    parse_patch_method("Hermite", "reconstruction.method");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "reconstruction.method: unknown patch method 'Hermite' (valid: hermite, thesis, "
              "coons)");
  }
}

}  // namespace
}  // namespace tactile::geom
