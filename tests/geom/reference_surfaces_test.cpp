#include "tactile/geom/reference_surfaces.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "tactile/geom/contact_csv.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/stl_io.hpp"

namespace tactile::geom {
namespace {

constexpr double kPi = 3.14159265358979323846;

const std::vector<std::string> kHeightFields{"1", "2", "3", "4", "5", "3a", "3b", "3c", "3d"};
const std::vector<std::string> kObjects{"mug", "shampoo", "comb", "aerosol"};

// The resolution of the committed testdata/surfaces/*.stl (doc/surfaces.md).
constexpr double kCommittedResolution = 2.0;

Mesh make(const std::string& name, double resolution) {
  ReferenceSurfaceOptions options;
  options.resolution_mm = resolution;
  return make_reference_surface(name, options);
}

double smallest_triangle_area(const Mesh& m) {
  double smallest = INFINITY;
  for (const Eigen::Vector3i& t : m.triangles) {
    smallest = std::min(smallest, 0.5 * (m.vertices[t[1]] - m.vertices[t[0]])
                                            .cross(m.vertices[t[2]] - m.vertices[t[0]])
                                            .norm());
  }
  return smallest;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// Upper bound of the spectral norm of the Hessian of f over the footprint: its Frobenius
// norm, from differences of the analytic gradient on a 0.5 mm grid, with a 10 % margin for
// the points between the grid nodes.
double hessian_norm_bound(const HeightField& f) {
  constexpr double h = 1e-4;
  double bound = 0.0;
  const int nx = static_cast<int>(f.width() / 0.5), ny = static_cast<int>(f.depth() / 0.5);
  for (int i = 0; i <= nx; ++i) {
    for (int j = 0; j <= ny; ++j) {
      const double x = 0.5 * i, y = 0.5 * j;
      Eigen::Matrix2d hessian;
      hessian.col(0) = (f.gradient(x + h, y) - f.gradient(x - h, y)) / (2 * h);
      hessian.col(1) = (f.gradient(x, y + h) - f.gradient(x, y - h)) / (2 * h);
      bound = std::max(bound, hessian.norm());
    }
  }
  return 1.1 * bound;
}

// Composite Simpson rule of g over [0, W] x [0, D] with n x m (even) intervals.
template <typename G>
double simpson(G g, double W, double D, int n, int m) {
  const auto weight = [](int i, int last) { return i == 0 || i == last ? 1 : (i % 2 ? 4 : 2); };
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= m; ++j) sum += weight(i, n) * weight(j, m) * g(W * i / n, D * j / m);
  }
  return sum * (W / n) * (D / m) / 9.0;
}

TEST(ReferenceSurfaces, NamesAreTheThirteenOfTheThesisInOrder) {
  const std::vector<std::string> expected{"1",    "2",       "3",  "4",  "5",  "mug", "shampoo",
                                          "comb", "aerosol", "3a", "3b", "3c", "3d"};
  EXPECT_EQ(reference_surface_names(), expected);
  for (const std::string& name : kHeightFields) EXPECT_TRUE(is_height_field_surface(name));
  for (const std::string& name : kObjects) EXPECT_FALSE(is_height_field_surface(name));
  EXPECT_NE(reference_surface_description("5").find("200 x 160"), std::string::npos);
}

TEST(ReferenceSurfaces, UnknownNameThrowsInputErrorListingTheValidNames) {
  try {
    make_reference_surface("6");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_EQ(e.reason(),
              "unknown surface '6' (valid: 1, 2, 3, 4, 5, mug, shampoo, comb, aerosol, 3a, "
              "3b, 3c, 3d)");
  }
  EXPECT_THROW(reference_height_field("sphere"), InputError);
  EXPECT_THROW(reference_surface_description(""), InputError);
  EXPECT_THROW(reference_height_field("mug"), InputError);
}

TEST(ReferenceSurfaces, BadOrTooFineResolutionThrowsInputError) {
  EXPECT_THROW(make("1", 0.0), InputError);
  EXPECT_THROW(make("1", -1.0), InputError);
  EXPECT_THROW(make("mug", NAN), InputError);
  EXPECT_THROW(make("5", INFINITY), InputError);
  EXPECT_THROW(make("5", 0.01), InputError);     // 20001 x 16001 lattice
  EXPECT_THROW(make("mug", 0.001), InputError);  // 251328 x 170000 ring vertices
}

TEST(ReferenceSurfaces, EverySurfaceIsClosedOutwardAndWithoutDegenerateTriangles) {
  for (const std::string& name : reference_surface_names()) {
    const Mesh m = make(name, kCommittedResolution);
    const EdgeReport report = edge_report(m);
    EXPECT_TRUE(report.watertight()) << name << ": " << report.boundary_edges << " boundary, "
                                     << report.non_manifold_edges << " non-manifold";
    EXPECT_GT(signed_volume(m), 0.0) << name;
    EXPECT_GT(smallest_triangle_area(m), 1e-3) << name;
  }
}

TEST(ReferenceSurfaces, SameNameAndOptionsGiveTheSameBits) {
  for (const std::string& name : reference_surface_names()) {
    const Mesh a = make(name, 1.5);
    const Mesh b = make(name, 1.5);
    EXPECT_EQ(a.vertices, b.vertices) << name;
    EXPECT_EQ(a.triangles, b.triangles) << name;
  }
}

TEST(ReferenceSurfaces, HeightFieldSolidVolumeMatchesAnalyticWithinInterpolationError) {
  for (const std::string& name : kHeightFields) {
    const auto f = reference_height_field(name);
    const Mesh m = make(name, 1.0);
    // The top is the linear interpolant of f on right triangles of legs <= h (the lattice
    // step), circumradius^2 <= h^2 / 2, so |f - I f| <= |H| h^2 / 4 everywhere.
    const double h = std::min(1.0, f->shortest_period() / 8.0);
    const double tolerance = hessian_norm_bound(*f) * h * h / 4 * f->width() * f->depth();
    EXPECT_NEAR(signed_volume(m), f->volume(), tolerance) << name;
    EXPECT_LT(tolerance, 0.004 * f->volume()) << name;  // the check has teeth
  }
}

TEST(ReferenceSurfaces, HeightFieldSolidVolumeIsExactOverWholePeriods) {
  // The solid's volume is a lattice quadrature of f (trapezoid-like weights). For these
  // trigonometric surfaces, whose odd derivatives vanish or repeat at the borders, it is
  // exact up to rounding (Euler-Maclaurin): a much sharper check than the bound above.
  // 3b and 3d are left out: their textures do not fit a whole number of periods.
  for (const std::string name : {"1", "2", "3", "4", "5", "3a", "3c"}) {
    const auto f = reference_height_field(name);
    EXPECT_NEAR(signed_volume(make(name, kCommittedResolution)), f->volume(), 1e-12 * f->volume())
        << name;
  }
}

TEST(ReferenceSurfaces, AnalyticVolumesOfSurfacesOneToFive) {
  // From the formulas in doc/surfaces.md (full periods of the waves integrate to zero).
  EXPECT_NEAR(reference_height_field("1")->volume(), 80 * 80 * (2 + 8 / 4.0), 1e-6);
  EXPECT_NEAR(reference_height_field("2")->volume(), 80 * 80 * (20 - 10 / 4.0), 1e-6);
  EXPECT_NEAR(reference_height_field("3")->volume(), 160 * 50 * 17.5, 1e-6);
  EXPECT_NEAR(reference_height_field("4")->volume(), 190 * 40 * 17.5, 1e-6);
  EXPECT_NEAR(reference_height_field("5")->volume(), 200 * 160 * 8.0, 1e-6);
}

TEST(ReferenceSurfaces, TextureVolumesMatchSimpsonIntegration) {
  // The closed-form integrals of the textures against a fine midpoint rule.
  const auto base = reference_height_field("3");
  for (const std::string name : {"3a", "3b", "3c", "3d"}) {
    const auto f = reference_height_field(name);
    const auto texture = [&](double x, double y) { return f->height(x, y) - base->height(x, y); };
    // Simpson at 0.1 mm, observed within 2e-4 mm^3 (of ~2000); a wrong closed form would be
    // off by far more.
    const double numeric = simpson(texture, f->width(), f->depth(), 1600, 500);
    EXPECT_NEAR(f->volume() - base->volume(), numeric, 1e-3) << name;
  }
}

TEST(ReferenceSurfaces, HeightFieldFootprintsAndExtremesMatchTheThesis) {
  struct Expected {
    const char* name;
    double width, depth, lowest, highest;
  };
  for (const Expected& e :
       {Expected{"1", 80, 80, 2, 10}, Expected{"2", 80, 80, 10, 20}, Expected{"3", 160, 50, 10, 25},
        Expected{"4", 190, 40, 10, 25}, Expected{"5", 200, 160, 6, 10}}) {
    const auto f = reference_height_field(e.name);
    EXPECT_EQ(f->width(), e.width);
    EXPECT_EQ(f->depth(), e.depth);
    double lowest = INFINITY, highest = -INFINITY;
    for (double x = 0.0; x <= e.width; x += 0.25) {
      for (double y = 0.0; y <= e.depth; y += 0.25) {
        lowest = std::min(lowest, f->height(x, y));
        highest = std::max(highest, f->height(x, y));
      }
    }
    EXPECT_NEAR(lowest, e.lowest, 1e-3) << e.name;
    EXPECT_NEAR(highest, e.highest, 1e-9) << e.name;
  }
}

TEST(ReferenceSurfaces, GradientsMatchCentralDifferences) {
  std::mt19937 rng(20240613);
  for (const std::string& name : kHeightFields) {
    const auto f = reference_height_field(name);
    std::uniform_real_distribution<double> ux(0.0, f->width()), uy(0.0, f->depth());
    for (int i = 0; i < 200; ++i) {
      const double x = ux(rng), y = uy(rng);
      constexpr double h = 1e-5;
      const Eigen::Vector2d numeric((f->height(x + h, y) - f->height(x - h, y)) / (2 * h),
                                    (f->height(x, y + h) - f->height(x, y - h)) / (2 * h));
      EXPECT_LT((f->gradient(x, y) - numeric).norm(), 1e-7) << name << " at " << x << ", " << y;
    }
  }
}

TEST(ReferenceSurfaces, NormalsAreUnitUpwardAndPerpendicularToTheSurface) {
  std::mt19937 rng(7);
  for (const std::string& name : kHeightFields) {
    const auto f = reference_height_field(name);
    std::uniform_real_distribution<double> ux(0.0, f->width()), uy(0.0, f->depth());
    for (int i = 0; i < 100; ++i) {
      const double x = ux(rng), y = uy(rng);
      const Eigen::Vector3d n = f->normal(x, y);
      const Eigen::Vector2d g = f->gradient(x, y);
      EXPECT_NEAR(n.norm(), 1.0, 1e-15);
      EXPECT_GT(n.z(), 0.0);
      EXPECT_NEAR(n.dot(Eigen::Vector3d(1, 0, g.x())), 0.0, 1e-14) << name;
      EXPECT_NEAR(n.dot(Eigen::Vector3d(0, 1, g.y())), 0.0, 1e-14) << name;
    }
  }
}

TEST(ReferenceSurfaces, HeightFieldMeshTopLiesExactlyOnTheAnalyticSurface) {
  for (const std::string& name : kHeightFields) {
    const auto f = reference_height_field(name);
    const Mesh m = make(name, kCommittedResolution);
    const std::size_t top = m.vertex_count() / 2;  // top lattice, then its projection
    for (std::size_t i = 0; i < top; ++i) {
      const Eigen::Vector3d& v = m.vertices[i];
      ASSERT_EQ(v.z(), f->height(v.x(), v.y())) << name << " vertex " << i;
      ASSERT_EQ(m.vertices[top + i], Eigen::Vector3d(v.x(), v.y(), 0.0));
    }
    const BoundingBox box = bounding_box(m);
    EXPECT_EQ(box.min, Eigen::Vector3d::Zero()) << name;
    EXPECT_EQ(box.max.x(), f->width()) << name;
    EXPECT_EQ(box.max.y(), f->depth()) << name;
  }
}

TEST(ReferenceSurfaces, TexturesAreSampledAtLeastEightTimesPerPeriod) {
  // 3c (2 mm ridges) at the default 1 mm: 0.25 mm steps, a 641 x 201 lattice.
  EXPECT_EQ(make("3c", 1.0).vertex_count(), 2u * 641u * 201u);
  // 3d: shortest period sqrt(3)/2 * 5 mm, so steps <= 0.5413: ceil(160 / 0.5413) = 296
  // and ceil(50 / 0.5413) = 93 intervals.
  EXPECT_EQ(make("3d", 1.0).vertex_count(), 2u * 297u * 94u);
  // The untextured surface 3 follows the resolution.
  EXPECT_EQ(make("3", 1.0).vertex_count(), 2u * 161u * 51u);
}

TEST(ReferenceSurfaces, TexturesHaveTheirPitchAndAmplitude) {
  const auto base = reference_height_field("3");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(20.0, 140.0), uy(10.0, 40.0);
  for (const auto& [name, pitch] :
       std::vector<std::pair<std::string, double>>{{"3a", 5.0}, {"3b", 3.0}, {"3c", 2.0}}) {
    const auto f = reference_height_field(name);
    EXPECT_NEAR(f->shortest_period(), pitch, 1e-12);
    // Crests (t = 0.5 mm) at the centre x = 80 and every pitch; troughs (t = 0) between.
    EXPECT_NEAR(f->height(80, 25) - base->height(80, 25), 0.5, 1e-12) << name;
    EXPECT_NEAR(f->height(80 + pitch / 2, 25) - base->height(80 + pitch / 2, 25), 0.0, 1e-12);
    for (int i = 0; i < 50; ++i) {
      const double x = ux(rng), y = uy(rng);
      const double t = f->height(x, y) - base->height(x, y);
      EXPECT_GE(t, -1e-12);
      EXPECT_LE(t, 0.5 + 1e-12);
      EXPECT_NEAR(t, f->height(x + pitch, y + 3.0) - base->height(x + pitch, y + 3.0), 1e-9);
    }
  }
  // Hexagonal bumps: peaks on a triangular lattice of spacing 5 mm, rows along x.
  const auto hex = reference_height_field("3d");
  const Eigen::Vector2d a1(5.0, 0.0), a2(2.5, 2.5 * std::sqrt(3.0));
  EXPECT_NEAR(hex->height(80, 25) - base->height(80, 25), 0.5, 1e-12);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector2d p(ux(rng), uy(rng));
    const double t = hex->height(p.x(), p.y()) - base->height(p.x(), p.y());
    EXPECT_GE(t, -1e-12);
    EXPECT_LE(t, 0.5 + 1e-12);
    for (const Eigen::Vector2d& q : {Eigen::Vector2d(p + a1), Eigen::Vector2d(p + a2)}) {
      EXPECT_NEAR(t, hex->height(q.x(), q.y()) - base->height(q.x(), q.y()), 1e-9);
    }
  }
}

// Number of section points: the vertices on the bottom rim (z = 0 at the largest radius).
int rim_points(const Mesh& m, double radius) {
  int count = 0;
  for (const Eigen::Vector3d& v : m.vertices) {
    if (v.z() == 0.0 && std::abs(v.head<2>().norm() - radius) < 1e-9) ++count;
  }
  return count;
}

TEST(ReferenceSurfaces, MugIsExactlyAPolygonalFrustum) {
  for (const double resolution : {1.0, 4.0}) {
    const Mesh m = make("mug", resolution);
    const int n = rim_points(m, 40.0);
    ASSERT_EQ(n % 4, 0);
    EXPECT_LE(2 * 40.0 * std::sin(kPi / n), resolution);  // chords within the resolution
    const double cone = kPi * 130.0 / 3.0 * (40.0 * 40.0 + 40.0 * 30.0 + 30.0 * 30.0);
    const double polygon_factor = n / (2 * kPi) * std::sin(2 * kPi / n);
    EXPECT_NEAR(signed_volume(m), polygon_factor * cone, 1e-9 * cone);
    EXPECT_NEAR(signed_volume(m), cone, (2 * kPi / n) * (2 * kPi / n) / 6 * cone * 1.01);
    const BoundingBox box = bounding_box(m);
    EXPECT_NEAR((box.min - Eigen::Vector3d(-40, -40, 0)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((box.max - Eigen::Vector3d(40, 40, 130)).norm(), 0.0, 1e-12);
  }
}

TEST(ReferenceSurfaces, AerosolCanIsACylinderWithAnEllipsoidalDome) {
  const Mesh m = make("aerosol", 1.0);
  const double exact = kPi * 20.0 * 20.0 * (125.0 + 2.0 / 3.0 * 25.0);
  // Inscribed in the smooth solid: slightly smaller, by the chord error (~1e-4).
  EXPECT_LT(signed_volume(m), exact);
  EXPECT_NEAR(signed_volume(m), exact, 1e-3 * exact);
  const BoundingBox box = bounding_box(m);
  EXPECT_NEAR((box.min - Eigen::Vector3d(-20, -20, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((box.max - Eigen::Vector3d(20, 20, 150)).norm(), 0.0, 1e-12);
}

TEST(ReferenceSurfaces, ShampooBottleIsASuperellipsePrism) {
  const Mesh m = make("shampoo", 1.0);
  // Area of |x/a|^4 + |y/b|^4 <= 1 is 4 a b Gamma(1 + 1/4)^2 / Gamma(1 + 2/4).
  const double area = 4 * 40.0 * 15.0 * std::pow(std::tgamma(1.25), 2) / std::tgamma(1.5);
  const double exact = area * 110.0;
  EXPECT_LT(signed_volume(m), exact);
  EXPECT_NEAR(signed_volume(m), exact, 1e-3 * exact);
  const BoundingBox box = bounding_box(m);
  EXPECT_NEAR((box.min - Eigen::Vector3d(-40, -15, 0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((box.max - Eigen::Vector3d(40, 15, 110)).norm(), 0.0, 1e-9);
}

TEST(ReferenceSurfaces, HairCombIsASpineWithElevenTeeth) {
  const Mesh m = make("comb", 1.0);
  // Spine 110 x 70 x 15 plus 11 teeth of 4 x 70 x 35.
  EXPECT_NEAR(signed_volume(m), 110.0 * 70.0 * 15.0 + 11 * 4.0 * 70.0 * 35.0, 1e-8);
  const BoundingBox box = bounding_box(m);
  EXPECT_EQ(box.min, Eigen::Vector3d(-55, -35, 0));
  EXPECT_EQ(box.max, Eigen::Vector3d(55, 35, 50));
  // Polygonal: the same solid at any resolution.
  EXPECT_EQ(make("comb", 0.3).vertices, m.vertices);
}

TEST(ReferenceSurfaces, ContactGridsHaveTheThesisCounts) {
  struct Expected {
    const char* name;
    int rows, cols;
    double x0, y0;
  };
  for (const Expected& e :
       {Expected{"1", 5, 5, 0, 0}, Expected{"2", 5, 5, 0, 0}, Expected{"3", 3, 9, 0, 5},
        Expected{"4", 3, 10, 5, 0}, Expected{"5", 9, 11, 0, 0}}) {
    const auto f = reference_height_field(e.name);
    const ContactGrid grid = sample_contact_grid(*f, 20.0);
    ASSERT_EQ(grid.rows(), e.rows) << e.name;
    ASSERT_EQ(grid.cols(), e.cols) << e.name;
    for (int r = 0; r < grid.rows(); ++r) {
      for (int c = 0; c < grid.cols(); ++c) {
        const Contact& contact = grid.at(r, c);
        const double x = e.x0 + 20.0 * c, y = e.y0 + 20.0 * r;
        EXPECT_EQ(contact.position, f->point(x, y)) << e.name << " " << r << "," << c;
        EXPECT_EQ(contact.normal, f->normal(x, y));
        EXPECT_FALSE(contact.orientation.has_value());
      }
    }
  }
  // Surface 5 covers its whole footprint: x 0..200, y 0..160.
  const ContactGrid five = sample_contact_grid(*reference_height_field("5"), 20.0);
  EXPECT_EQ(five.contacts().size(), 99u);
  EXPECT_EQ(five.at(8, 10).position.head<2>(), Eigen::Vector2d(200, 160));
}

TEST(ReferenceSurfaces, ContactGridMarginInsetsAndCentres) {
  const auto f = reference_height_field("5");
  const ContactGrid grid = sample_contact_grid(*f, 20.0, 15.0);
  // x: 170 mm usable -> 8 intervals, centred: 20..180; y: 130 -> 6 intervals: 20..140.
  EXPECT_EQ(grid.cols(), 9);
  EXPECT_EQ(grid.rows(), 7);
  EXPECT_EQ(grid.at(0, 0).position.head<2>(), Eigen::Vector2d(20, 20));
  EXPECT_EQ(grid.at(6, 8).position.head<2>(), Eigen::Vector2d(180, 140));
  EXPECT_THROW(sample_contact_grid(*f, 0.0), InputError);
  EXPECT_THROW(sample_contact_grid(*f, NAN), InputError);
  EXPECT_THROW(sample_contact_grid(*f, 20.0, -1.0), InputError);
  EXPECT_THROW(sample_contact_grid(*f, 20.0, 75.0), InputError);  // 10 mm left along y
  EXPECT_THROW(sample_contact_grid(*f, 300.0), InputError);
}

TEST(ReferenceSurfaces, CommittedStlsAreRegeneratedByteForByte) {
  for (const std::string name : {"1", "2", "3", "4", "5"}) {
    const std::string path =
        std::string(TACTILE_TESTDATA_DIR) + "/surfaces/surface" + name + ".stl";
    const std::string committed = read_bytes(path);
    ASSERT_FALSE(committed.empty()) << path;
    const std::string regenerated = stl_to_bytes(make(name, kCommittedResolution),
                                                 StlFormat::Binary, "tactile make-surface " + name);
    ASSERT_EQ(regenerated.size(), committed.size()) << path;
    EXPECT_TRUE(regenerated == committed) << path << " differs from the regenerated mesh";
  }
}

TEST(ReferenceSurfaces, CommittedContactsAreTheExactTwentyMillimetreGrids) {
  for (const std::string name : {"1", "2", "3", "4", "5"}) {
    const std::string path =
        std::string(TACTILE_TESTDATA_DIR) + "/contacts/surface" + name + ".csv";
    const ContactGrid grid = sample_contact_grid(*reference_height_field(name), 20.0);
    EXPECT_EQ(read_bytes(path), contacts_to_csv(grid)) << path << " differs from the exact grid";
    const ContactGrid committed = read_contacts_csv(path);
    ASSERT_EQ(committed.contacts().size(), grid.contacts().size());
    for (std::size_t i = 0; i < grid.contacts().size(); ++i) {
      EXPECT_EQ(committed.contacts()[i].position, grid.contacts()[i].position) << path;
      EXPECT_EQ(committed.contacts()[i].normal, grid.contacts()[i].normal) << path;
    }
  }
}

}  // namespace
}  // namespace tactile::geom
