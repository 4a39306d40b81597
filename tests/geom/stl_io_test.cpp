#include "tactile/geom/stl_io.hpp"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <string>

#include "mesh_io_test_support.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

using testing_support::expect_input_error;
using testing_support::read_bytes;
using testing_support::ScratchDir;
using testing_support::write_bytes;

// Unit cube as 8 shared vertices and 12 outward triangles.
Mesh unit_cube() {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

// A triangle soup whose coordinates are floats of every kind (random bit patterns across
// the whole finite range, subnormals, extremes, -0), vertices listed in order of first use
// so that read_stl must reproduce the vertex array itself.
Mesh awkward_float_soup() {
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<std::uint32_t> bits;
  auto random_float = [&] {
    for (;;) {
      const std::uint32_t b = bits(rng);
      float f;
      std::memcpy(&f, &b, sizeof f);
      if (std::isfinite(f) && f != 0.0f) return f;
    }
  };
  const float specials[] = {0.1f,         -0.0f,       FLT_MAX,     -FLT_MAX, FLT_MIN,
                            FLT_TRUE_MIN, 1.0f / 3.0f, 16777215.0f, 123.456f};
  Mesh m;
  for (float s : specials) m.vertices.emplace_back(s, random_float(), 1.5);
  for (int i = 0; i < 60; ++i)
    m.vertices.emplace_back(random_float(), random_float(), random_float());
  for (int i = 0; i + 2 < static_cast<int>(m.vertices.size()); i += 3) {
    m.triangles.emplace_back(i, i + 1, i + 2);
  }
  return m;
}

void expect_bitwise_equal(const Mesh& expected, const Mesh& actual) {
  ASSERT_EQ(expected.triangles, actual.triangles);
  ASSERT_EQ(expected.vertices.size(), actual.vertices.size());
  for (std::size_t i = 0; i < expected.vertices.size(); ++i) {
    EXPECT_EQ(
        std::memcmp(expected.vertices[i].data(), actual.vertices[i].data(), 3 * sizeof(double)), 0)
        << "vertex " << i << ": " << expected.vertices[i].transpose() << " vs "
        << actual.vertices[i].transpose();
  }
}

std::string binary_header_and_count(std::uint32_t count, const std::string& header = "") {
  std::string bytes = header;
  bytes.resize(80, '\0');
  for (int k = 0; k < 4; ++k) bytes += static_cast<char>((count >> (8 * k)) & 0xff);
  return bytes;
}

void put_float(std::string& bytes, std::size_t offset, float f) {
  std::memcpy(&bytes[offset], &f, sizeof f);  // tests run on little-endian machines
}

const char* const kOneFacetAscii =
    "solid one\n"
    "  facet normal 0 0 1\n"
    "    outer loop\n"
    "      vertex 0 0 0\n"
    "      vertex 1 0 0\n"
    "      vertex 0 1 0\n"
    "    endloop\n"
    "  endfacet\n"
    "endsolid one\n";

TEST(StlRoundTrip, BinaryIsBitExactForFloatCoordinates) {
  ScratchDir dir;
  const Mesh mesh = awkward_float_soup();
  write_stl(dir.file("soup.stl"), mesh, StlFormat::Binary);
  expect_bitwise_equal(mesh, read_stl(dir.file("soup.stl")));
}

TEST(StlRoundTrip, AsciiIsBitExactForFloatCoordinates) {
  ScratchDir dir;
  const Mesh mesh = awkward_float_soup();
  write_stl(dir.file("soup.stl"), mesh, StlFormat::Ascii);
  expect_bitwise_equal(mesh, read_stl(dir.file("soup.stl")));
}

TEST(StlRoundTrip, DoubleCoordinatesComeBackRoundedToNearestFloat) {
  Mesh mesh;
  mesh.vertices = {{0.1, 0.2, 0.3}, {1.0 / 3.0, 0, 0}, {0, 1e-300, 2.0}};
  mesh.triangles = {{0, 1, 2}};
  for (StlFormat format : {StlFormat::Binary, StlFormat::Ascii}) {
    const Mesh back = parse_stl(stl_to_bytes(mesh, format), "mem");
    for (int i = 0; i < 3; ++i) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(back.vertices[i][c],
                  static_cast<double>(static_cast<float>(mesh.vertices[i][c])));
      }
    }
  }
}

TEST(StlRead, MergesEqualPositionsSoTheCubeIsWatertight) {
  ScratchDir dir;
  const Mesh cube = unit_cube();
  write_stl(dir.file("cube.stl"), cube);
  const Mesh back = read_stl(dir.file("cube.stl"));
  EXPECT_EQ(back.vertex_count(), 8u);
  EXPECT_EQ(back.triangle_count(), 12u);
  EXPECT_TRUE(edge_report(back).watertight());
  EXPECT_DOUBLE_EQ(signed_volume(back), 1.0);
  // Triangle order and winding are the file's: triangle t has the same corners.
  for (std::size_t t = 0; t < 12; ++t) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(back.vertices[back.triangles[t][k]], cube.vertices[cube.triangles[t][k]]);
    }
  }
}

TEST(StlRead, MergesNegativeAndPositiveZero) {
  Mesh mesh;
  mesh.vertices = {{0.0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-0.0, 0, 0}};
  mesh.triangles = {{0, 1, 2}, {3, 2, 1}};
  EXPECT_EQ(parse_stl(stl_to_bytes(mesh), "mem").vertex_count(), 3u);
}

TEST(StlRead, BinaryWhoseHeaderStartsWithSolidIsReadAsBinary) {
  ScratchDir dir;
  write_stl(dir.file("solid.stl"), unit_cube(), StlFormat::Binary, "solid cube made by a CAD tool");
  ASSERT_EQ(read_bytes(dir.file("solid.stl")).substr(0, 5), "solid");
  const Mesh back = read_stl(dir.file("solid.stl"));
  EXPECT_EQ(back.triangle_count(), 12u);
  EXPECT_TRUE(edge_report(back).watertight());
}

TEST(StlRead, TruncatedBinaryStartingWithSolidReportsTruncationNotAsciiSyntax) {
  ScratchDir dir;
  const std::string bytes = stl_to_bytes(unit_cube(), StlFormat::Binary, "solid x");
  write_bytes(dir.file("cut.stl"), bytes.substr(0, bytes.size() - 10));
  expect_input_error([&] { read_stl(dir.file("cut.stl")); }, dir.file("cut.stl"),
                     "truncated binary STL: header says 12 triangles (needs 684 bytes), file "
                     "has 674 bytes");
}

TEST(StlRead, AsciiKeywordsAreCaseInsensitiveAndSolidsConcatenate) {
  const std::string two = std::string(kOneFacetAscii) +
                          "SOLID two\nFACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 1 0 0\n"
                          "VERTEX 1 1 0\nVERTEX 0 1 0\nENDLOOP\nENDFACET\nENDSOLID\n";
  const Mesh mesh = parse_stl(two, "mem");
  EXPECT_EQ(mesh.triangle_count(), 2u);
  EXPECT_EQ(mesh.vertex_count(), 4u);
}

TEST(StlRead, AsciiAcceptsPlusSignsNanNormalsAndUnderflow) {
  const std::string text =
      "solid s\nfacet normal nan nan nan\nouter loop\nvertex +1e-50 0 0\nvertex 1 0 0\n"
      "vertex 0 +1.5E+0 0\nendloop\nendfacet\nendsolid s";
  const Mesh mesh = parse_stl(text, "mem");
  EXPECT_EQ(mesh.vertices[0], Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(mesh.vertices[2], Eigen::Vector3d(0, 1.5, 0));
}

TEST(StlRead, BinaryTrailingPaddingBelowOneTriangleIsAccepted) {
  std::string bytes = stl_to_bytes(unit_cube());
  bytes.append(49, '\0');
  EXPECT_EQ(parse_stl(bytes, "mem").triangle_count(), 12u);
}

TEST(StlRead, DegenerateTrianglesAreKeptAndCounted) {
  Mesh mesh = unit_cube();
  mesh.vertices.emplace_back(2, 0, 0);
  mesh.triangles.emplace_back(0, 1, 8);  // collinear: (0,0,0) (1,0,0) (2,0,0)
  mesh.triangles.emplace_back(3, 3, 3);  // one point
  const Mesh back = parse_stl(stl_to_bytes(mesh), "mem");
  EXPECT_EQ(back.triangle_count(), 14u);
  EXPECT_EQ(count_degenerate_triangles(back), 2u);
  EXPECT_EQ(count_degenerate_triangles(unit_cube()), 0u);
}

TEST(StlWrite, BinaryLayoutHasPaddedHeaderGeometricNormalAndZeroAttribute) {
  Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {0, 2, 0}, {2, 0, 0}};  // clockwise from +z: normal -z
  mesh.triangles = {{0, 1, 2}};
  const std::string bytes = stl_to_bytes(mesh, StlFormat::Binary, "hdr");
  ASSERT_EQ(bytes.size(), 134u);
  EXPECT_EQ(bytes.substr(0, 3), "hdr");
  EXPECT_EQ(bytes.substr(3, 77), std::string(77, '\0'));
  EXPECT_EQ(bytes.substr(80, 4), std::string("\x01\0\0\0", 4));
  float normal[3];
  std::memcpy(normal, bytes.data() + 84, sizeof normal);
  EXPECT_EQ(normal[0], 0.0f);
  EXPECT_EQ(normal[1], 0.0f);
  EXPECT_EQ(normal[2], -1.0f);
  EXPECT_EQ(bytes.substr(132, 2), std::string(2, '\0'));
}

TEST(StlWrite, LongBinaryHeaderIsTruncatedTo80Bytes) {
  const std::string bytes = stl_to_bytes(unit_cube(), StlFormat::Binary, std::string(100, 'h'));
  EXPECT_EQ(bytes.size(), 84u + 50u * 12u);
  EXPECT_EQ(bytes.substr(0, 80), std::string(80, 'h'));
}

TEST(StlWrite, AsciiPrintsNineSignificantDigits) {
  Mesh mesh;
  mesh.vertices = {{0.1, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  const std::string text = stl_to_bytes(mesh, StlFormat::Ascii, "name\nwith break");
  EXPECT_EQ(text.substr(0, 22), "solid name with break\n");
  EXPECT_NE(text.find("vertex 0.100000001 0 0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("facet normal 0 0 1\n"), std::string::npos) << text;
}

TEST(StlWrite, RejectedMeshLeavesNoFileAndKeepsTheOldOne) {
  ScratchDir dir;
  const std::string path = dir.file("out.stl");
  write_bytes(path, "old content");
  Mesh bad = unit_cube();
  bad.vertices[3].x() = std::numeric_limits<double>::quiet_NaN();
  expect_input_error([&] { write_stl(path, bad); }, path,
                     "vertex index 3 has a non-finite coordinate");
  bad.vertices[3].x() = 1e39;
  expect_input_error([&] { write_stl(path, bad); }, path, "outside the float range");
  bad = unit_cube();
  bad.triangles[5][1] = 8;
  expect_input_error([&] { write_stl(path, bad, StlFormat::Ascii); }, path,
                     "triangle index 5 refers to vertex index 8, but the mesh has 8 vertices");
  expect_input_error([&] { write_stl(path, Mesh{}); }, path, "mesh has no triangles");
  EXPECT_EQ(read_bytes(path), "old content");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.stl"});
}

TEST(StlWrite, UnwritableFolderThrowsAndLeavesNothing) {
  ScratchDir dir;
  const std::string path = dir.file("missing_folder/out.stl");
  EXPECT_THROW(write_stl(path, unit_cube()), Error);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(dir.entries().empty());
}

// --- errors, each through a file on disk ----------------------------------------------

class StlReadError : public ::testing::Test {
 protected:
  void expect_read_error(const std::string& bytes, const std::string& reason_part) {
    const std::string path = dir_.file("bad.stl");
    write_bytes(path, bytes);
    expect_input_error([&] { read_stl(path); }, path, reason_part);
  }
  ScratchDir dir_;
};

TEST_F(StlReadError, MissingFileIsNamed) {
  const std::string path = dir_.file("nope.stl");
  expect_input_error([&] { read_stl(path); }, path, "file not found");
}

TEST_F(StlReadError, DirectoryIsNotAFile) {
  std::filesystem::create_directory(dir_.file("d.stl"));
  expect_input_error([&] { read_stl(dir_.file("d.stl")); }, dir_.file("d.stl"), "is a directory");
}

TEST_F(StlReadError, EmptyFile) { expect_read_error("", "empty file"); }

TEST_F(StlReadError, ShortFileThatIsNeitherFormat) {
  expect_read_error("hello world", "not an STL file: too short for binary STL (11 bytes");
}

TEST_F(StlReadError, TruncatedBinaryStatesHeaderCountAndSizes) {
  const std::string bytes = stl_to_bytes(unit_cube());
  expect_read_error(bytes.substr(0, 300),
                    "truncated binary STL: header says 12 triangles (needs 684 bytes), file has "
                    "300 bytes");
}

TEST_F(StlReadError, BinaryWithAWholeUndeclaredTriangleIsRejected) {
  std::string bytes = stl_to_bytes(unit_cube());
  bytes.append(50, '\0');
  expect_read_error(bytes,
                    "binary STL longer than its triangle count: header says 12 triangles (needs "
                    "684 bytes), file has 734 bytes");
}

TEST_F(StlReadError, BinaryWithZeroTriangles) {
  expect_read_error(binary_header_and_count(0), "binary STL has no triangles");
}

TEST_F(StlReadError, BinaryNanCoordinateNamesTheTriangle) {
  std::string bytes = stl_to_bytes(unit_cube());
  put_float(bytes, 84 + 50 * 1 + 12 + 4 * 4, std::numeric_limits<float>::quiet_NaN());
  expect_read_error(bytes, "triangle 2 has a non-finite coordinate");
}

TEST_F(StlReadError, BinaryInfiniteCoordinateNamesTheTriangle) {
  std::string bytes = stl_to_bytes(unit_cube());
  put_float(bytes, 84 + 50 * 11 + 12 + 4 * 8, -std::numeric_limits<float>::infinity());
  expect_read_error(bytes, "triangle 12 has a non-finite coordinate");
}

TEST_F(StlReadError, AsciiNanCoordinateNamesLineAndTriangle) {
  std::string text = kOneFacetAscii;
  text.replace(text.find("vertex 1 0 0"), 12, "vertex 1 nan 0");
  expect_read_error(text, "line 4: triangle 1 has a non-finite coordinate");
}

TEST_F(StlReadError, AsciiMisspelledKeywordNamesLine) {
  std::string text = kOneFacetAscii;
  text.replace(text.find("outer loop"), 10, "outer lop");
  expect_read_error(text, "line 3: expected 'loop', found 'lop'");
}

TEST_F(StlReadError, AsciiBadNumberNamesLine) {
  std::string text = kOneFacetAscii;
  text.replace(text.find("vertex 0 1 0"), 12, "vertex 0 1,5 0");
  expect_read_error(text, "line 6: expected a number (float range), found '1,5'");
}

TEST_F(StlReadError, AsciiCoordinateBeyondFloatRange) {
  std::string text = kOneFacetAscii;
  text.replace(text.find("vertex 0 1 0"), 12, "vertex 0 1e39 0");
  expect_read_error(text, "line 6: expected a number (float range), found '1e39'");
}

TEST_F(StlReadError, AsciiMissingVertex) {
  std::string text = kOneFacetAscii;
  text.erase(text.find("      vertex 0 1 0\n"), 19);
  expect_read_error(text, "line 6: expected 'vertex', found 'endloop'");
}

TEST_F(StlReadError, AsciiCutShortReportsEndOfFile) {
  const std::string text = kOneFacetAscii;
  expect_read_error(text.substr(0, text.find("endloop")),
                    "line 7: expected 'endloop', found end of file");
  expect_read_error(text.substr(0, text.find("endsolid")),
                    "line 9: expected 'facet' or 'endsolid', found end of file");
}

TEST_F(StlReadError, AsciiWithoutFacets) {
  expect_read_error("solid empty\nendsolid empty\n", "ASCII STL has no triangles");
}

TEST_F(StlReadError, AsciiGarbageAfterEndsolid) {
  expect_read_error(std::string(kOneFacetAscii) + "trailing words\n",
                    "line 10: expected 'solid' or end of file, found 'trailing'");
}

}  // namespace
}  // namespace tactile::geom
