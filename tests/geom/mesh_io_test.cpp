#include "tactile/geom/mesh_io.hpp"

#include <gtest/gtest.h>

#include <algorithm>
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

// Same triangles in the same order with the same corner positions (and normals, when
// `with_normals`), whatever the vertex numbering.
void expect_same_corners(const Mesh& expected, const Mesh& actual, bool with_normals = false) {
  ASSERT_EQ(expected.vertex_count(), actual.vertex_count());
  ASSERT_EQ(expected.triangle_count(), actual.triangle_count());
  if (with_normals) {
    ASSERT_EQ(actual.normals.size(), actual.vertices.size());
  }
  for (std::size_t t = 0; t < expected.triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int e = expected.triangles[t][k];
      const int a = actual.triangles[t][k];
      EXPECT_EQ(expected.vertices[e], actual.vertices[a]) << "triangle " << t << " corner " << k;
      if (with_normals) {
        EXPECT_EQ(expected.normals[e], actual.normals[a]);
      }
    }
  }
}

// A mesh with coordinates that need all 53 bits (seeded).
Mesh double_precision_mesh(bool with_normals) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> coordinate(-1000.0, 1000.0);
  Mesh m;
  for (int i = 0; i < 30; ++i) {
    m.vertices.emplace_back(coordinate(rng), coordinate(rng), coordinate(rng) / 3.0);
    if (with_normals) m.normals.push_back(m.vertices.back().normalized());
  }
  for (int i = 0; i < 28; ++i) m.triangles.emplace_back(i, i + 1, i + 2);
  return m;
}

std::string ply_header(const std::string& format, const std::string& body) {
  return "ply\nformat " + format + " 1.0\ncomment test\n" + body + "end_header\n";
}

template <class T>
void append_raw(std::string& out, T value, bool big_endian = false) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));  // the tests run on little-endian machines
  if (big_endian) std::reverse(bytes, bytes + sizeof(T));
  out.append(bytes, sizeof(T));
}

// A unit square as a binary PLY of doubles whose first x is 0.1 (not a float).
std::string binary_double_square(bool big_endian) {
  std::string bytes =
      ply_header(big_endian ? "binary_big_endian" : "binary_little_endian",
                 "element vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
                 "property uchar red\nelement face 1\nproperty list uchar uint vertex_indices\n");
  const double xyz[4][3] = {{0.1, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (const auto& v : xyz) {
    for (double c : v) append_raw(bytes, c, big_endian);
    append_raw<std::uint8_t>(bytes, 200);
  }
  append_raw<std::uint8_t>(bytes, 4);
  for (std::uint32_t i = 0; i < 4; ++i) append_raw(bytes, i, big_endian);
  return bytes;
}

const char* const kAsciiQuadBody =
    "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\n";

class MeshIo : public ::testing::Test {
 protected:
  std::string put(const std::string& name, const std::string& bytes) {
    write_bytes(dir_.file(name), bytes);
    return dir_.file(name);
  }
  ScratchDir dir_;
};

// --- PLY (own reader) -------------------------------------------------------------------

TEST_F(MeshIo, PlyAsciiQuadIsFanTriangulated) {
  const std::string path = put(
      "quad.ply", ply_header("ascii", kAsciiQuadBody) + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  const Mesh mesh = read_mesh(path);
  ASSERT_EQ(mesh.vertex_count(), 4u);
  EXPECT_EQ(mesh.triangles, (std::vector<Eigen::Vector3i>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_DOUBLE_EQ(surface_area(mesh), 1.0);
}

TEST_F(MeshIo, PlyAsciiFloatPropertyIsReadAsFloat) {
  const std::string path =
      put("f.ply", ply_header("ascii", kAsciiQuadBody) + "0.1 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(read_mesh(path).vertices[0].x(), static_cast<double>(0.1f));
}

TEST_F(MeshIo, PlyBinaryDoubleKeepsFullPrecisionInBothByteOrders) {
  for (bool big_endian : {false, true}) {
    const Mesh mesh = read_mesh(put("d.PLY", binary_double_square(big_endian)));
    ASSERT_EQ(mesh.vertex_count(), 4u) << big_endian;
    EXPECT_EQ(mesh.vertices[0].x(), 0.1) << big_endian;  // exact: not rounded through float
    EXPECT_EQ(mesh.triangle_count(), 2u);
  }
}

TEST_F(MeshIo, PlySkipsOtherElementsAndKeepsNormals) {
  const std::string body =
      "element material 1\nproperty list uchar float ambient\nproperty int id\n"
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "element face 1\nproperty uchar flags\nproperty list uchar int vertex_index\n"
      "element edge 1\nproperty int vertex1\nproperty int vertex2\n";
  const std::string path = put("n.ply", ply_header("ascii", body) +
                                            "3 0.5 0.5 0.5 9\n"
                                            "0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n"
                                            "7 3 0 1 2\n0 1\n");
  const Mesh mesh = read_mesh(path);
  ASSERT_EQ(mesh.normals.size(), 3u);
  EXPECT_EQ(mesh.normals[2], Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(mesh.triangles, (std::vector<Eigen::Vector3i>{{0, 1, 2}}));
}

TEST_F(MeshIo, PlyPointCloudHasNoFaces) {
  const std::string path =
      put("cloud.ply", ply_header("ascii",
                                  "element vertex 2\nproperty float x\nproperty float y\n"
                                  "property float z\n") +
                           "0 0 0\n1 1 1\n");
  expect_input_error([&] { read_mesh(path); }, path, "has no faces (a point cloud?)");
}

TEST_F(MeshIo, PlyTruncatedHeaderIsAnErrorNotAHang) {
  const std::string path =
      put("h.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n");
  expect_input_error([&] { read_mesh(path); }, path, "bad header: no 'end_header' line");
}

TEST_F(MeshIo, PlyTruncatedBinaryDataNamesTheItem) {
  const std::string bytes = binary_double_square(false);
  const std::string path = put("t.ply", bytes.substr(0, bytes.size() - 5));
  expect_input_error([&] { read_mesh(path); }, path,
                     "truncated binary PLY: data ends in element 'face' item 0 (of 1)");
}

TEST_F(MeshIo, PlyCountBeyondFileSizeIsRefusedBeforeAllocating) {
  const std::string path =
      put("big.ply", ply_header("binary_little_endian",
                                "element vertex 4000000000\nproperty double x\nproperty double y\n"
                                "property double z\n") +
                         std::string(48, '\0'));
  expect_input_error([&] { read_mesh(path); }, path,
                     "PLY too short for its header: element 'vertex' declares 4000000000 items");
}

TEST_F(MeshIo, PlyErrorsNameTheProblem) {
  const std::string quad = ply_header("ascii", kAsciiQuadBody);
  const struct {
    const char* name;
    std::string bytes;
    const char* reason;
  } cases[] = {
      {"magic.ply", "plx\n", "not a PLY file"},
      {"format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n",
       "bad header: unknown format 'binary_middle_endian'"},
      {"type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\nend_header\n",
       "bad header: unknown property type 'real'"},
      {"index.ply", quad + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 4\n",
       "face index 0 refers to vertex index 4, but the file has 4 vertices"},
      {"nan.ply", quad + "0 0 0\n1 nan 0\n1 1 0\n0 1 0\n3 0 1 2\n",
       "vertex index 1 has a non-finite coordinate"},
      {"word.ply", quad + "0 0 0\n1 zero 0\n1 1 0\n0 1 0\n3 0 1 2\n",
       "line 12: expected a number in element 'vertex' item 1 (of 4), found 'zero'"},
      {"short.ply", quad + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1\n",
       "truncated ASCII PLY: data ends in element 'face' item 0 (of 1)"},
      {"line.ply", quad + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 1\n",
       "face index 0 has 2 vertices (a face needs 3 or more)"},
      {"noxyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n",
       "element 'vertex' has no property 'y'"},
      {"empty.ply", "", "empty file"},
      {"normal.ply",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
       "end_header\n0 0 0 inf 0 0\n",
       "vertex index 0 has a non-finite normal"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = put(c.name, c.bytes);
    expect_input_error([&] { read_mesh(path); }, path, c.reason);
  }
}

// --- OBJ, OFF (assimp) -------------------------------------------------------------------

TEST_F(MeshIo, ObjQuadIsTriangulatedByAssimp) {
  const Mesh mesh = read_mesh(put("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"));
  EXPECT_EQ(mesh.vertex_count(), 4u);
  EXPECT_EQ(mesh.triangle_count(), 2u);
  EXPECT_DOUBLE_EQ(surface_area(mesh), 1.0);
}

TEST_F(MeshIo, ObjFaceNormalsDoNotCutTheCubeOpen) {
  // Six face normals: assimp keeps one vertex per (position, normal); read_mesh merges by
  // position, so the cube is closed again, and drops the ambiguous normals.
  std::string obj;
  const Mesh cube = unit_cube();
  for (const auto& v : cube.vertices) {
    obj += "v " + std::to_string(v.x()) + " " + std::to_string(v.y()) + " " +
           std::to_string(v.z()) + "\n";
  }
  for (std::size_t t = 0; t < cube.triangles.size(); ++t) {
    const Eigen::Vector3d n = triangle_normal(cube, t);
    obj += "vn " + std::to_string(n.x()) + " " + std::to_string(n.y()) + " " +
           std::to_string(n.z()) + "\n";
  }
  for (std::size_t t = 0; t < cube.triangles.size(); ++t) {
    obj += "f";
    for (int k = 0; k < 3; ++k) {
      obj += " " + std::to_string(cube.triangles[t][k] + 1) + "//" + std::to_string(t + 1);
    }
    obj += "\n";
  }
  const Mesh mesh = read_mesh(put("cube.obj", obj));
  EXPECT_EQ(mesh.vertex_count(), 8u);
  EXPECT_EQ(mesh.triangle_count(), 12u);
  EXPECT_TRUE(edge_report(mesh).watertight());
  EXPECT_DOUBLE_EQ(signed_volume(mesh), 1.0);
  EXPECT_TRUE(mesh.normals.empty());
}

TEST_F(MeshIo, ObjObjectsAreMergedAndNegativeIndicesWork) {
  const Mesh mesh = read_mesh(put("two.obj",
                                  "o a\nv 0 0 0\nv 1 0 0\nv 1 1 0\nf -3 -2 -1\n"
                                  "o b\nv 5 5 5\nv 6 5 5\nv 6 6 5\nf 4 5 6\n"));
  EXPECT_EQ(mesh.vertex_count(), 6u);
  EXPECT_EQ(mesh.triangle_count(), 2u);
}

TEST_F(MeshIo, OffIsRead) {
  const Mesh mesh =
      read_mesh(put("quad.off", "OFF\n4 1 0\n0 0 0\n2 0 0\n2 1 0\n0 1 0\n4 0 1 2 3\n"));
  EXPECT_EQ(mesh.triangle_count(), 2u);
  EXPECT_DOUBLE_EQ(surface_area(mesh), 2.0);
}

TEST_F(MeshIo, AssimpErrorsBecomeOneLineInputErrors) {
  std::string path = put("bad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 9\n");
  expect_input_error([&] { read_mesh(path); }, path,
                     "cannot read mesh: OBJ: vertex index out of range");
  path = put("cloud.obj", "v 0 0 0\nv 1 0 0\n");
  expect_input_error([&] { read_mesh(path); }, path, "has no faces (a point cloud?)");
  path = put("junk.obj", "this is not\nan obj file\n");
  expect_input_error([&] { read_mesh(path); }, path, "no triangles");
  path = put("nan.obj", "v 0 0 0\nv nan 0 0\nv 1 1 0\nf 1 2 3\n");
  expect_input_error([&] { read_mesh(path); }, path, "has a non-finite vertex coordinate");
  path = put("empty.obj", "");
  expect_input_error([&] { read_mesh(path); }, path, "empty file");
  path = dir_.file("missing.obj");
  expect_input_error([&] { read_mesh(path); }, path, "file not found");
  path = put("mesh.xyz123", "1 2 3\n");
  expect_input_error([&] { read_mesh(path); }, path, "unsupported mesh format '.xyz123'");
}

// OFF has its own reader (off_io.hpp): fuzz_mesh_assimp crashed Debian's assimp with both of
// the first two files.
TEST_F(MeshIo, OffErrorsNameTheLine) {
  const auto expect_off_error = [&](const std::string& text, const std::string& reason) {
    const std::string path = put("bad.off", text);
    expect_input_error([&] { read_mesh(path); }, path, reason);
  };
  // An index far beyond the 4 vertices (assimp: SEGV).
  expect_off_error("OFF\n4 2 0\n0 0 5\n1 0 0\n0 1 0\n0 0 3 0\n 11 11 \n \n 2203  3\n",
                   "line 7: the face lists fewer than its 11 vertex indices");
  // Five numbers on a vertex line (assimp shifted the later lines and aborted).
  expect_off_error("OFF\n4 2 0\n0 00 0 10 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 2 3\n",
                   "line 7: the file ends after 1 of its faces");
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
                   "line 6: vertex index 3 is out of range (the file has 3 vertices)");
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n",
                   "line 4: has a non-finite vertex coordinate");
  expect_off_error("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "has no faces (a point cloud?)");
  expect_off_error("3 1 0\n0 0 0\n", "line 1: no OFF keyword");
  expect_off_error("OFF\n3 x 0\n", "line 2: 'x' is not a face count");
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 0\n", "line 4: a vertex needs x, y and z");
  expect_off_error("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "line 6: a face needs at least 3");
  expect_off_error("", "empty file");
}

TEST_F(MeshIo, OffVariantsCommentsAndTrailingValuesAreRead) {
  // Counts on the keyword's line, a comment, per-vertex colours and a face colour.
  const Mesh mesh = read_mesh(put("coloured.off",
                                  "COFF 4 1 0  # a unit square\n"
                                  "0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n"
                                  "\n1 1 0 0 0 255 255\n0 1 0 9 9 9 255\n"
                                  "4 0 1 2 3 200 200 200\n"));
  EXPECT_EQ(mesh.vertex_count(), 4u);
  EXPECT_EQ(mesh.triangle_count(), 2u);
  EXPECT_DOUBLE_EQ(surface_area(mesh), 1.0);
  EXPECT_EQ(mesh.vertices[2], Eigen::Vector3d(1, 1, 0));
}

// --- write_mesh ------------------------------------------------------------------------

TEST_F(MeshIo, PlyWriteReadRoundTripIsExactForDoubles) {
  for (bool with_normals : {false, true}) {
    const Mesh mesh = double_precision_mesh(with_normals);
    write_mesh(dir_.file("out.ply"), mesh);
    const Mesh back = read_mesh(dir_.file("out.ply"));
    EXPECT_EQ(back.vertices, mesh.vertices);
    EXPECT_EQ(back.normals, mesh.normals);
    EXPECT_EQ(back.triangles, mesh.triangles);
  }
}

TEST_F(MeshIo, PlyWriterHeaderIsBinaryLittleEndianDouble) {
  write_mesh(dir_.file("out.ply"), unit_cube());
  const std::string bytes = read_bytes(dir_.file("out.ply"));
  const std::string header = bytes.substr(0, bytes.find("end_header\n") + 11);
  EXPECT_NE(header.find("format binary_little_endian 1.0\n"), std::string::npos);
  EXPECT_NE(header.find("property double x\n"), std::string::npos);
  EXPECT_NE(header.find("property list uchar int vertex_indices\n"), std::string::npos);
  EXPECT_EQ(bytes.size(), header.size() + 8 * 24 + 12 * 13);
}

TEST_F(MeshIo, ObjWriterPrintsSeventeenDigitsAndOneBasedFaces) {
  Mesh mesh;
  mesh.vertices = {{0.1, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  write_mesh(dir_.file("out.obj"), mesh);
  const std::string text = read_bytes(dir_.file("out.obj"));
  EXPECT_NE(text.find("v 0.10000000000000001 0 0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("f 1 2 3\n"), std::string::npos) << text;
}

TEST_F(MeshIo, ObjRoundTripThroughAssimpIsExactForFloatCoordinates) {
  Mesh mesh = unit_cube();
  for (auto& v : mesh.vertices) {
    v = (v * 0.3 + Eigen::Vector3d(0.1, -2.7, 1e-3)).cast<float>().cast<double>();
  }
  write_mesh(dir_.file("cube.obj"), mesh);
  expect_same_corners(mesh, read_mesh(dir_.file("cube.obj")));
}

TEST_F(MeshIo, ObjWithNormalsRoundTripsTheNormals) {
  Mesh mesh = unit_cube();
  for (const auto& v : mesh.vertices)
    mesh.normals.push_back((v - Eigen::Vector3d::Constant(0.5)) * 2);
  write_mesh(dir_.file("cube.obj"), mesh);
  const Mesh back = read_mesh(dir_.file("cube.obj"));
  expect_same_corners(mesh, back, /*with_normals=*/true);
  EXPECT_TRUE(edge_report(back).watertight());
}

TEST_F(MeshIo, StlExtensionWritesBinaryStl) {
  write_mesh(dir_.file("cube.stl"), unit_cube());
  EXPECT_EQ(read_bytes(dir_.file("cube.stl")).size(), 84u + 50u * 12u);
  expect_same_corners(unit_cube(), read_mesh(dir_.file("cube.stl")));
}

TEST_F(MeshIo, RefusedWritesLeaveNoFile) {
  expect_input_error([&] { write_mesh(dir_.file("m.vtk"), unit_cube()); }, dir_.file("m.vtk"),
                     "unknown mesh format '.vtk' (write .stl, .ply or .obj)");
  Mesh bad = unit_cube();
  bad.triangles[2][0] = -1;
  expect_input_error([&] { write_mesh(dir_.file("m.ply"), bad); }, dir_.file("m.ply"),
                     "triangle index 2 refers to vertex index -1");
  bad = unit_cube();
  bad.vertices[5].z() = std::numeric_limits<double>::infinity();
  expect_input_error([&] { write_mesh(dir_.file("m.obj"), bad); }, dir_.file("m.obj"),
                     "vertex index 5 has a non-finite coordinate");
  expect_input_error([&] { write_mesh(dir_.file("m.obj"), Mesh{}); }, dir_.file("m.obj"),
                     "mesh has no triangles");
  EXPECT_TRUE(dir_.entries().empty());
}

}  // namespace
}  // namespace tactile::geom
