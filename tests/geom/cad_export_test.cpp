#include "tactile/geom/cad_export.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "mesh_io_test_support.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

using testing_support::expect_input_error;
using testing_support::read_bytes;
using testing_support::ScratchDir;
using testing_support::write_bytes;

constexpr double kPointTolerance = 1e-9;  // mm

// Biquadratic rational patch: a bumped square, weights != 1 away from the corners.
NurbsSurface rational_biquadratic() {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> weights;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      points.emplace_back(10.0 * i, 10.0 * j, (i == 1 && j == 1) ? 8.0 : 0.5 * i * j);
      weights.push_back(1.0 + 0.25 * i + 0.5 * j * (2 - j));
    }
  }
  return NurbsSurface::bezier(2, 2, points, weights);
}

// Exact quarter cylinder of radius 5 mm and height 20 mm: a rational quadratic arc in u
// (weights 1, sqrt(2)/2, 1) swept linearly along z in v.
constexpr double kRadius = 5.0;
NurbsSurface quarter_cylinder() {
  const Eigen::Vector3d arc[3] = {{kRadius, 0, 0}, {kRadius, kRadius, 0}, {0, kRadius, 0}};
  const double arc_weights[3] = {1.0, std::sqrt(2.0) / 2.0, 1.0};
  std::vector<Eigen::Vector3d> points;
  std::vector<double> weights;
  for (int i = 0; i < 3; ++i) {
    for (double z : {0.0, 20.0}) {
      points.push_back(arc[i] + Eigen::Vector3d(0, 0, z));
      weights.push_back(arc_weights[i]);
    }
  }
  return NurbsSurface::bezier(2, 1, points, weights);
}

// Bicubic Bezier patch with seeded pseudo-random heights, not rational.
NurbsSurface bicubic_bezier() {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> height(-3.0, 3.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) points.emplace_back(5.0 * i, 4.0 * j - 6.0, height(rng));
  }
  return NurbsSurface::bezier(3, 3, points);
}

// Several spans, a double interior knot and a parameter range other than [0, 1].
NurbsSurface multi_span_patch() {
  const std::vector<double> knots_u = {2, 2, 2, 2, 2.5, 3.75, 3.75, 5, 5, 5, 5};  // 7 points
  const std::vector<double> knots_v = {-1, -1, -1, 0.125, 1, 1, 1};               // 4 points
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  std::uniform_real_distribution<double> weight(0.5, 2.0);
  std::vector<Eigen::Vector3d> points;
  std::vector<double> weights;
  for (int i = 0; i < 7; ++i) {
    for (int j = 0; j < 4; ++j) {
      points.emplace_back(3.0 * i + jitter(rng), 2.0 * j + jitter(rng), jitter(rng));
      weights.push_back(weight(rng));
    }
  }
  return NurbsSurface(3, 2, knots_u, knots_v, 7, 4, points, weights);
}

std::vector<NurbsSurface> test_patches() {
  return {rational_biquadratic(), quarter_cylinder(), bicubic_bezier(), multi_span_patch()};
}

// A grid of parameters over the patch, edges included.
std::vector<Eigen::Vector2d> parameter_grid(const NurbsSurface& s, int n = 9) {
  std::vector<Eigen::Vector2d> uv;
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      uv.emplace_back(s.u_min() + (s.u_max() - s.u_min()) * a / (n - 1),
                      s.v_min() + (s.v_max() - s.v_min()) * b / (n - 1));
    }
  }
  return uv;
}

void expect_identical(const NurbsSurface& expected, const NurbsSurface& actual) {
  EXPECT_EQ(actual.degree_u(), expected.degree_u());
  EXPECT_EQ(actual.degree_v(), expected.degree_v());
  EXPECT_EQ(actual.count_u(), expected.count_u());
  EXPECT_EQ(actual.count_v(), expected.count_v());
  EXPECT_EQ(actual.knots_u(), expected.knots_u());
  EXPECT_EQ(actual.knots_v(), expected.knots_v());
  EXPECT_EQ(actual.points(), expected.points());
  EXPECT_EQ(actual.weights(), expected.weights());
}

void expect_same_surface(const NurbsSurface& expected, const NurbsSurface& actual) {
  for (const Eigen::Vector2d& uv : parameter_grid(expected)) {
    EXPECT_LE((expected.point(uv.x(), uv.y()) - actual.point(uv.x(), uv.y())).norm(),
              kPointTolerance)
        << "at (u, v) = " << uv.transpose();
  }
}

void expect_round_trip(const std::string& path,
                       void (*write)(const std::string&, const std::vector<NurbsSurface>&)) {
  const std::vector<NurbsSurface> patches = test_patches();
  write(path, patches);
  const std::vector<NurbsSurface> back = read_cad_surfaces(path);
  ASSERT_EQ(back.size(), patches.size());
  for (std::size_t k = 0; k < patches.size(); ++k) {
    SCOPED_TRACE("patch " + std::to_string(k));
    expect_identical(patches[k], back[k]);
    expect_same_surface(patches[k], back[k]);
  }
}

TEST(CadExport, OpenCascadeEvaluatesOurPatchesLikeWeDo) {
  for (const NurbsSurface& patch : test_patches()) {
    const std::vector<Eigen::Vector2d> uv = parameter_grid(patch);
    const std::vector<Eigen::Vector3d> theirs = evaluate_with_opencascade(patch, uv);
    ASSERT_EQ(theirs.size(), uv.size());
    for (std::size_t k = 0; k < uv.size(); ++k) {
      EXPECT_LE((patch.point(uv[k].x(), uv[k].y()) - theirs[k]).norm(), kPointTolerance)
          << "at (u, v) = " << uv[k].transpose();
    }
  }
}

TEST(CadExport, QuarterCylinderIsExactInBothEvaluators) {
  const NurbsSurface cylinder = quarter_cylinder();
  const std::vector<Eigen::Vector2d> uv = parameter_grid(cylinder);
  const std::vector<Eigen::Vector3d> theirs = evaluate_with_opencascade(cylinder, uv);
  for (std::size_t k = 0; k < uv.size(); ++k) {
    EXPECT_NEAR(cylinder.point(uv[k].x(), uv[k].y()).head<2>().norm(), kRadius, 1e-12);
    EXPECT_NEAR(theirs[k].head<2>().norm(), kRadius, 1e-12);
  }
}

TEST(CadExport, IgesRoundTripKeepsKnotsPointsAndWeightsExactly) {
  ScratchDir dir;
  expect_round_trip(dir.file("patches.igs"), write_iges);
}

TEST(CadExport, StepRoundTripKeepsKnotsPointsAndWeightsExactly) {
  ScratchDir dir;
  expect_round_trip(dir.file("patches.step"), write_step);
}

// Entity type numbers of an IGES file's directory entries (section letter 'D' in column
// 73; the type is in columns 1-8 of the first of each pair of lines).
std::vector<int> iges_entity_types(const std::string& text) {
  std::vector<int> types;
  std::size_t start = 0;
  bool first_of_pair = true;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    if (line.size() >= 73 && line[72] == 'D') {
      if (first_of_pair) types.push_back(std::stoi(line.substr(0, 8)));
      first_of_pair = !first_of_pair;
    }
    start = end + 1;
  }
  return types;
}

TEST(CadExport, IgesHasOneRationalBSplineSurfaceEntityPerPatchInMillimetres) {
  ScratchDir dir;
  write_iges(dir.file("p.igs"), test_patches());
  const std::string text = read_bytes(dir.file("p.igs"));
  const std::vector<int> types = iges_entity_types(text);
  EXPECT_EQ(std::count(types.begin(), types.end(), 128), 4);  // rational B-spline surface
  EXPECT_EQ(std::count(types.begin(), types.end(), 144), 4);  // trimmed surface (face)
  EXPECT_NE(text.find("2HMM"), std::string::npos) << "unit name MM in the global section";
  EXPECT_NE(text.find("5Hp.igs"), std::string::npos) << "final file name, not the temporary";
}

TEST(CadExport, StepIsAp214InMillimetresWithBSplineSurfaces) {
  ScratchDir dir;
  write_step(dir.file("p.stp"), test_patches());
  const std::string text = read_bytes(dir.file("p.stp"));
  EXPECT_NE(text.find("AUTOMOTIVE_DESIGN"), std::string::npos);  // AP214's schema name
  EXPECT_NE(text.find("SI_UNIT(.MILLI.,.METRE.)"), std::string::npos);
  EXPECT_NE(text.find("B_SPLINE_SURFACE_WITH_KNOTS"), std::string::npos);
  EXPECT_NE(text.find("RATIONAL_B_SPLINE_SURFACE"), std::string::npos);
}

TEST(CadExport, WritersAndReaderPrintNothing) {
  ScratchDir dir;
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  write_iges(dir.file("p.igs"), test_patches());
  write_step(dir.file("p.stp"), test_patches());
  read_cad_surfaces(dir.file("p.igs"));
  read_cad_surfaces(dir.file("p.stp"));
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
}

TEST(CadExport, PatchOpenCascadeRejectsIsAnInputErrorAndNoFile) {
  // An interior knot of multiplicity degree + 1 (a break in the surface): legal for
  // NurbsSurface, not for Geom_BSplineSurface.
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 3; ++j) points.emplace_back(i, j, 0);
  }
  const NurbsSurface broken(2, 2, {0, 0, 0, 1, 1, 1, 2, 2, 2}, {0, 0, 0, 1, 1, 1}, 6, 3, points);
  ScratchDir dir;
  expect_input_error(
      [&] {
        write_iges(dir.file("b.igs"), {bicubic_bezier(), broken});
      },
      dir.file("b.igs"), "patch 1 rejected by OpenCASCADE");
  expect_input_error([&] { write_step(dir.file("b.stp"), {}); }, dir.file("b.stp"),
                     "no patches to write");
  std::vector<Eigen::Vector3d> tiny = bicubic_bezier().points();
  tiny[5].y() = -1e-120;  // would overflow OpenCASCADE's 24-character number buffer
  expect_input_error([&] { write_step(dir.file("t.stp"), {NurbsSurface::bezier(3, 3, tiny)}); },
                     dir.file("t.stp"),
                     "patch 0 has a coordinate (-1e-120) that is neither 0 nor of magnitude");
  EXPECT_TRUE(dir.entries().empty());
}

TEST(CadExport, UnwritableFolderLeavesNothing) {
  ScratchDir dir;
  EXPECT_THROW(write_step(dir.file("no/such/folder.stp"), test_patches()), Error);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(CadExport, ReaderErrorsNameTheFile) {
  ScratchDir dir;
  expect_input_error([&] { read_cad_surfaces(dir.file("missing.igs")); }, dir.file("missing.igs"),
                     "file not found");
  write_bytes(dir.file("junk.stp"), "this is not a STEP file\n");
  expect_input_error([&] { read_cad_surfaces(dir.file("junk.stp")); }, dir.file("junk.stp"),
                     "cannot read STEP file");
  write_bytes(dir.file("junk.igs"), "garbage\n");
  expect_input_error([&] { read_cad_surfaces(dir.file("junk.igs")); }, dir.file("junk.igs"),
                     "cannot read IGES file");
  write_bytes(dir.file("model.dxf"), "0\nSECTION\n");
  expect_input_error([&] { read_cad_surfaces(dir.file("model.dxf")); }, dir.file("model.dxf"),
                     "unknown CAD format '.dxf'");
}

}  // namespace
}  // namespace tactile::geom
