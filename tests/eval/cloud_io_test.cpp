#include "tactile/eval/cloud_io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "eval_test_support.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/mesh_io.hpp"

namespace tactile::eval {
namespace {

namespace fs = std::filesystem;

using testing::reason_of;

class CloudIoTest : public testing::TempDirTest {};

// Doubles that a lossy writer would not return unchanged.
geom::PointCloud awkward_cloud(std::size_t n, bool normals, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto value = [&] {
    const double mantissa = static_cast<double>(rng() >> 11) * 0x1.0p-53 - 0.5;
    return std::ldexp(mantissa, static_cast<int>(rng() % 80) - 40);
  };
  geom::PointCloud cloud;
  for (std::size_t i = 0; i < n; ++i) {
    cloud.points.emplace_back(value(), value(), value());
    if (normals) cloud.normals.push_back(Eigen::Vector3d(value(), value(), value()).normalized());
    cloud.scalars["c2m_signed"].push_back(value());
    cloud.scalars["c2c"].push_back(std::abs(value()));
  }
  cloud.points[0] = Eigen::Vector3d(0.1, -1e-300, 1e300);
  return cloud;
}

void expect_identical(const geom::PointCloud& a, const geom::PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.normals.size(), b.normals.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.points[i], b.points[i]) << "point " << i;
    if (a.has_normals()) {
      ASSERT_EQ(a.normals[i], b.normals[i]) << "normal " << i;
    }
  }
  ASSERT_EQ(a.scalars.size(), b.scalars.size());
  for (const auto& [name, values] : a.scalars) {
    ASSERT_EQ(b.scalars.count(name), 1u) << name;
    EXPECT_EQ(values, b.scalars.at(name)) << name;
  }
}

// ---- binary encoding helpers for hand-made files ----
template <typename T>
void put(std::string* out, T value, bool big_endian = false) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  // The tests run on little-endian hosts (x86-64, arm64).
  if (big_endian) std::reverse(bytes, bytes + sizeof(T));
  out->append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

// ---- PLY ----

TEST_F(CloudIoTest, PlyRoundTrip_BinaryIsExact) {
  const geom::PointCloud cloud = awkward_cloud(200, true, 1);
  write_cloud_ply(path("c.ply"), cloud);
  expect_identical(cloud, read_cloud(path("c.ply")));
}

TEST_F(CloudIoTest, PlyRoundTrip_AsciiIsExact) {
  const geom::PointCloud cloud = awkward_cloud(200, true, 2);
  write_cloud_ply(path("c.ply"), cloud, /*binary=*/false);
  expect_identical(cloud, read_cloud(path("c.ply")));
}

TEST_F(CloudIoTest, PlyRoundTrip_WithoutNormalsOrScalars) {
  geom::PointCloud cloud;
  cloud.points = {{1, 2, 3}, {4, 5, 6}};
  write_cloud_ply(path("c.ply"), cloud);
  const geom::PointCloud back = read_cloud(path("c.ply"));
  expect_identical(cloud, back);
  EXPECT_FALSE(back.has_normals());
}

TEST_F(CloudIoTest, PlyWrite_ScalarFieldsGetCloudComparePrefix) {
  const geom::PointCloud cloud = awkward_cloud(3, false, 3);
  write_cloud_ply(path("c.ply"), cloud, false);
  std::ifstream in(path("c.ply"));
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("property double scalar_c2m_signed\n"), std::string::npos);
  EXPECT_NE(text.find("property double scalar_c2c\n"), std::string::npos);
}

// Coordinates that are all exactly floats (a cloud read from a float file) are written as
// float, losslessly; one coordinate that is not keeps them all double. Scalars stay double.
TEST_F(CloudIoTest, PlyWrite_FloatCoordinatesWhereLossless) {
  geom::PointCloud cloud;
  cloud.points = {{0.1f, -2.5f, 3e7f}, {1.0f / 3.0f, 5.0f, -6.25f}};
  cloud.scalars["d"] = {0.5, 0.25};
  for (const bool binary : {true, false}) {
    write_cloud_ply(path("f.ply"), cloud, binary);
    std::ifstream in(path("f.ply"), std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_NE(text.find("property float x\nproperty float y\nproperty float z\n"),
              std::string::npos);
    EXPECT_NE(text.find("property double scalar_d\n"), std::string::npos);
    expect_identical(cloud, read_cloud(path("f.ply")));
  }
  cloud.points[1].x() = 0.1;  // not a float
  write_cloud_ply(path("d.ply"), cloud);
  std::ifstream in(path("d.ply"), std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("property double x\nproperty double y\nproperty double z\n"),
            std::string::npos);
  expect_identical(cloud, read_cloud(path("d.ply")));
}

// The same vertices with mixed property types, in both byte orders.
std::string mixed_type_ply(bool big_endian) {
  std::string ply = std::string("ply\nformat ") +
                    (big_endian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\ncomment mixed\nelement vertex 2\nproperty float x\nproperty double y\n"
                    "property int z\nproperty uchar red\nproperty short temp\n"
                    "property list uchar int tags\nproperty ushort id\nend_header\n";
  put<float>(&ply, 1.5f, big_endian);
  put<double>(&ply, -2.25, big_endian);
  put<std::int32_t>(&ply, -7, big_endian);
  put<std::uint8_t>(&ply, 200, big_endian);
  put<std::int16_t>(&ply, -300, big_endian);
  put<std::uint8_t>(&ply, 2, big_endian);
  put<std::int32_t>(&ply, 11, big_endian);
  put<std::int32_t>(&ply, 12, big_endian);
  put<std::uint16_t>(&ply, 65000, big_endian);
  put<float>(&ply, 0.1f, big_endian);
  put<double>(&ply, 1e-9, big_endian);
  put<std::int32_t>(&ply, 100000, big_endian);
  put<std::uint8_t>(&ply, 0, big_endian);
  put<std::int16_t>(&ply, 5, big_endian);
  put<std::uint8_t>(&ply, 0, big_endian);
  put<std::uint16_t>(&ply, 1, big_endian);
  return ply;
}

TEST_F(CloudIoTest, PlyRead_BinaryBigAndLittleEndianGiveTheSameValues) {
  for (const bool big : {false, true}) {
    SCOPED_TRACE(big ? "big endian" : "little endian");
    const geom::PointCloud c = read_cloud(write("m.ply", mixed_type_ply(big)));
    ASSERT_EQ(c.size(), 2u);
    EXPECT_EQ(c.points[0], Eigen::Vector3d(1.5, -2.25, -7));
    EXPECT_EQ(c.points[1], Eigen::Vector3d(static_cast<double>(0.1f), 1e-9, 100000));
    EXPECT_EQ(c.scalars.at("red"), (std::vector<double>{200, 0}));
    EXPECT_EQ(c.scalars.at("temp"), (std::vector<double>{-300, 5}));
    EXPECT_EQ(c.scalars.at("id"), (std::vector<double>{65000, 1}));
    EXPECT_EQ(c.scalars.count("tags"), 0u);  // list properties are skipped
  }
}

TEST_F(CloudIoTest, PlyRead_FloatVerticesAndUcharColors) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0.5 1 -2 255 128 0\n3 4 5 1 2 3\n3 0 1 1\n";
  const geom::PointCloud c = read_cloud(write("c.ply", ply));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[0], Eigen::Vector3d(0.5, 1, -2));
  EXPECT_EQ(c.scalars.at("red"), (std::vector<double>{255, 1}));
  EXPECT_EQ(c.scalars.at("green"), (std::vector<double>{128, 2}));
  EXPECT_EQ(c.scalars.at("blue"), (std::vector<double>{0, 3}));
  EXPECT_FALSE(c.has_normals());
}

TEST_F(CloudIoTest, PlyRead_PclNormalNamesAndScalarPrefix) {
  const std::string ply =
      "ply\r\nformat ascii 1.0\r\nelement vertex 1\r\nproperty double x\r\nproperty double y\r\n"
      "property double z\r\nproperty float normal_x\r\nproperty float normal_y\r\n"
      "property float normal_z\r\nproperty float scalar_c2m\r\nproperty float curvature\r\n"
      "end_header\r\n1 2 3 0 0 1 -0.25 0.5\r\n";
  const geom::PointCloud c = read_cloud(write("c.ply", ply));
  ASSERT_EQ(c.size(), 1u);
  ASSERT_TRUE(c.has_normals());
  EXPECT_EQ(c.normals[0], Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(c.scalars.at("c2m"), std::vector<double>{-0.25});
  EXPECT_EQ(c.scalars.at("curvature"), std::vector<double>{0.5});
}

TEST_F(CloudIoTest, PlyRead_SkipsElementsBeforeTheVertices) {
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement camera 2\nproperty float f\n"
      "property list uchar float k\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  for (int cam = 0; cam < 2; ++cam) {
    put<float>(&ply, 1.0f);
    put<std::uint8_t>(&ply, 3);
    for (int i = 0; i < 3; ++i) put<float>(&ply, 9.0f);
  }
  put<float>(&ply, 7.0f);
  put<float>(&ply, 8.0f);
  put<float>(&ply, 9.0f);
  const geom::PointCloud c = read_cloud(write("c.ply", ply));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.points[0], Eigen::Vector3d(7, 8, 9));
  EXPECT_TRUE(c.scalars.empty());
}

TEST_F(CloudIoTest, PlyRead_EmptyVertexElementIsNoPoints) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  EXPECT_EQ(reason_of([&] { read_cloud(write("e.ply", ply)); }), "no points");
}

TEST_F(CloudIoTest, PlyRead_TruncatedBinarySaysWhereItEnds) {
  geom::PointCloud cloud;
  // x is not a float, so the coordinates are written as double: 24 bytes a vertex.
  for (int i = 0; i < 10; ++i) cloud.points.emplace_back(i + 0.1, i, i);
  write_cloud_ply(path("full.ply"), cloud);
  std::ifstream in(path("full.ply"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  bytes.resize(bytes.size() - 7 * 24 - 5);  // 2 whole vertices and part of the third remain
  EXPECT_EQ(reason_of([&] { read_cloud(write("cut.ply", bytes)); }),
            "expected 10 vertices, file ends after 2");
}

TEST_F(CloudIoTest, PlyRead_TruncatedAsciiSaysWhereItEnds) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1 2 3\n";
  EXPECT_EQ(reason_of([&] { read_cloud(write("cut.ply", ply)); }),
            "expected 3 vertices, file ends after 1");
}

TEST_F(CloudIoTest, PlyRead_HugeCountWithoutDataFailsWithoutAllocating) {
  const std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 18446744073709551615\n"
      "property double x\nproperty double y\nproperty double z\nend_header\n";
  EXPECT_EQ(reason_of([&] { read_cloud(write("huge.ply", ply)); }),
            "expected 18446744073709551615 vertices, file ends after 0");
}

TEST_F(CloudIoTest, PlyRead_BadHeadersAreNamed) {
  const std::string vertex =
      "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
  const std::pair<std::string, std::string> cases[] = {
      {"plx\n", "bad header: not a PLY file (no 'ply' first line)"},
      {"ply\nformat ascii 1.0\n" + vertex, "bad header: no 'end_header' line"},
      {"ply\n" + vertex + "end_header\n", "bad header: no 'format' line"},
      {"ply\nformat binary_middle_endian 1.0\n" + vertex + "end_header\n",
       "bad header: unknown format 'binary_middle_endian'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n",
       "bad header: unknown property type 'float128'"},
      {"ply\nformat ascii 1.0\nelement vertex -1\nend_header\n",
       "bad header: bad count '-1' of element 'vertex'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n",
       "bad header: vertex element has no scalar property 'z'"},
      {"ply\nformat ascii 1.0\nelement face 0\nend_header\n", "bad header: no 'vertex' element"},
      {"ply\nformat ascii 1.0\n" + vertex +
           "property float scalar_a\nproperty float a\nend_header\n",
       "bad header: two vertex properties give the scalar field 'a'"},
  };
  for (const auto& [text, reason] : cases) {
    EXPECT_EQ(reason_of([&] { read_cloud(write("bad.ply", text)); }), reason) << text;
  }
}

TEST_F(CloudIoTest, PlyRead_AsciiLineWithWrongValueCount) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1 2 3\n4 5 6 7\n";
  EXPECT_EQ(reason_of([&] { read_cloud(write("c.ply", ply)); }),
            "vertex 1: 4 values, the header gives 3");
  const std::string bad_number =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1 two 3\n";
  EXPECT_EQ(reason_of([&] { read_cloud(write("c.ply", bad_number)); }),
            "vertex 0: bad number 'two' for property 'y'");
}

TEST_F(CloudIoTest, NonFinite_RejectedByDefault_DroppedOnRequest) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
      "property double z\nproperty double scalar_d\nend_header\n"
      "1 2 3 10\nnan 0 0 11\n4 inf 6 12\n7 8 9 13\n";
  const std::string file = write("nan.ply", ply);
  EXPECT_EQ(reason_of([&] { read_cloud(file); }), "point 1 has a non-finite coordinate");
  CloudReadOptions options;
  options.drop_non_finite = true;
  CloudReadReport report;
  const geom::PointCloud c = read_cloud(file, options, &report);
  EXPECT_EQ(report.dropped_non_finite, 2u);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[1], Eigen::Vector3d(7, 8, 9));
  EXPECT_EQ(c.scalars.at("d"), (std::vector<double>{10, 13}));
}

TEST_F(CloudIoTest, NonFinite_AllDroppedIsNoPoints) {
  const std::string file = write("nan.xyz", "nan 0 0\n0 nan 0\n");
  CloudReadOptions options;
  options.drop_non_finite = true;
  EXPECT_EQ(reason_of([&] { read_cloud(file, options); }),
            "no points (all 2 points have a non-finite coordinate or normal)");
}

TEST_F(CloudIoTest, NonFiniteNormal_IsNamedAsSuch) {
  const std::string file = write("n.xyz", "x y z nx ny nz\n0 0 0 nan 0 1\n");
  EXPECT_EQ(reason_of([&] { read_cloud(file); }), "point 0 has a non-finite normal");
}

TEST_F(CloudIoTest, Scale_MultipliesCoordinatesOnly) {
  const std::string file = write("s.xyz", "x y z nx ny nz d\n0.001 0.002 -0.003 0 0 1 0.5\n");
  CloudReadOptions options;
  options.scale = 1000;
  const geom::PointCloud c = read_cloud(file, options);
  EXPECT_EQ(c.points[0], Eigen::Vector3d(0.001 * 1000, 0.002 * 1000, -0.003 * 1000));
  EXPECT_EQ(c.normals[0], Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(c.scalars.at("d"), std::vector<double>{0.5});
  for (const double bad : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
    options.scale = bad;
    EXPECT_NE(reason_of([&] { read_cloud(file, options); }).find("bad scale"), std::string::npos);
  }
  options.scale = 1e300;
  EXPECT_EQ(reason_of([&] { read_cloud(write("big.xyz", "1e300 0 0\n"), options); }),
            "point 0 overflows when scaled by 1e+300");
}

TEST_F(CloudIoTest, Read_MissingFileAndUnknownExtension) {
  EXPECT_EQ(reason_of([&] { read_cloud(path("absent.ply")); }), "file not found");
  EXPECT_EQ(reason_of([&] { read_cloud(path("absent.pcd")); }), "file not found");
  EXPECT_EQ(reason_of([&] { read_cloud(write("c.las", "x")); }),
            "unknown cloud extension '.las' (expected .ply, .pcd, .xyz, .asc, .txt or .pts)");
  EXPECT_EQ(reason_of([&] { read_cloud(dir_.string() + "/"); }),
            "unknown cloud extension '' "
            "(expected .ply, .pcd, .xyz, .asc, .txt or .pts)");
  fs::create_directories(path("dir.ply"));
  EXPECT_EQ(reason_of([&] { read_cloud(path("dir.ply")); }), "is a directory, not a file");
}

TEST_F(CloudIoTest, Read_EmptyFilesAreNamedPerFormat) {
  EXPECT_EQ(reason_of([&] { read_cloud(write("e.ply", "")); }),
            "bad header: not a PLY file (no 'ply' first line)");
  EXPECT_EQ(reason_of([&] { read_cloud(write("e.pcd", "")); }), "bad header: no DATA line");
  EXPECT_EQ(reason_of([&] { read_cloud(write("e.xyz", "")); }), "no points");
}

TEST_F(CloudIoTest, Read_ExtensionIsCaseInsensitive) {
  const geom::PointCloud c = read_cloud(write("UP.XYZ", "1 2 3\n"));
  EXPECT_EQ(c.points[0], Eigen::Vector3d(1, 2, 3));
}

// ---- XYZ / ASC ----

TEST_F(CloudIoTest, Xyz_WithoutHeaderExtraColumnsAreNumbered) {
  const geom::PointCloud c = read_cloud(write("c.xyz", "1 2 3 4 5 6\n\n7,8,9,10,11,12\r\n"));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_FALSE(c.has_normals());
  EXPECT_EQ(c.points[1], Eigen::Vector3d(7, 8, 9));
  EXPECT_EQ(c.scalars.at("col4"), (std::vector<double>{4, 10}));
  EXPECT_EQ(c.scalars.at("col6"), (std::vector<double>{6, 12}));
}

TEST_F(CloudIoTest, Xyz_HeaderNamesNormalsAndScalars) {
  const geom::PointCloud c =
      read_cloud(write("c.txt", "x y z Nx Ny Nz intensity\n1 2 3 0 1 0 0.75\n"));
  ASSERT_TRUE(c.has_normals());
  EXPECT_EQ(c.normals[0], Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(c.scalars.at("intensity"), std::vector<double>{0.75});
}

TEST_F(CloudIoTest, Xyz_CloudCompareAscHeader) {
  const geom::PointCloud c =
      read_cloud(write("c.asc", "//X,Y,Z,C2M_signed_distances\n1.0,2.0,3.0,-0.5\n4,5,6,+0.25\n"));
  EXPECT_EQ(c.scalars.at("C2M_signed_distances"), (std::vector<double>{-0.5, 0.25}));
}

TEST_F(CloudIoTest, Xyz_PtsCountLineIsChecked) {
  EXPECT_EQ(read_cloud(write("c.pts", "2\n1 2 3\n4 5 6\n")).size(), 2u);
  EXPECT_EQ(reason_of([&] { read_cloud(write("c.pts", "3\n1 2 3\n4 5 6\n")); }),
            "the count line says 3 points, the file has 2");
}

TEST_F(CloudIoTest, XyzRoundTrip_IsExact) {
  const geom::PointCloud cloud = awkward_cloud(100, true, 4);
  write_cloud_xyz(path("c.xyz"), cloud);
  expect_identical(cloud, read_cloud(path("c.xyz")));
  std::ifstream in(path("c.xyz"));
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "x y z nx ny nz c2c c2m_signed");
}

TEST_F(CloudIoTest, Xyz_ErrorsNameTheLine) {
  const std::pair<std::string, std::string> cases[] = {
      {"1 2 3\n4 5\n", "line 2 has 2 fields, expected 3"},
      {"1 2\n", "line 1 has 2 fields, expected at least 3 (x y z)"},
      {"x y z d\n1 2 3\n", "line 2 has 3 fields, the header names 4"},
      {"1 2 3\n4 five 6\n", "line 2: bad number 'five'"},
      {"x y\n", "line 1: the header names 2 columns, at least 3 (x y z) are needed"},
      {"x y z d d\n1 2 3 4 5\n", "line 1: column name 'd' appears twice"},
      {"\n\n", "no points"},
  };
  for (const auto& [text, reason] : cases) {
    EXPECT_EQ(reason_of([&] { read_cloud(write("bad.xyz", text)); }), reason) << text;
  }
}

// ---- writers ----

TEST_F(CloudIoTest, Write_RejectsInconsistentCloudsAndLeavesNoFile) {
  geom::PointCloud cloud;
  cloud.points = {{0, 0, 0}, {1, 1, 1}};
  cloud.scalars["d"] = {1.0};
  EXPECT_EQ(reason_of([&] { write_cloud_ply(path("o.ply"), cloud); }),
            "scalar field 'd' has 1 values for 2 points");
  cloud.scalars = {{"two words", {1, 2}}};
  EXPECT_EQ(reason_of([&] { write_cloud_xyz(path("o.xyz"), cloud); }),
            "scalar field name 'two words' is empty or contains whitespace, ',' or ';'");
  cloud.scalars.clear();
  cloud.normals = {{0, 0, 1}};
  EXPECT_EQ(reason_of([&] { write_cloud_ply(path("o.ply"), cloud); }), "1 normals for 2 points");
  cloud.normals.clear();
  cloud.points[1].x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(reason_of([&] { write_cloud_ply(path("o.ply"), cloud); }),
            "point 1 has a non-finite coordinate");
  EXPECT_EQ(reason_of([&] { write_cloud_ply(path("o.ply"), geom::PointCloud{}); }),
            "no points to write");
  EXPECT_TRUE(fs::is_empty(dir_));
}

// ---- PCD ----

struct PcdField {
  const char* name;
  char type;
  int size;
};

std::string pcd_header(const std::vector<PcdField>& fields, std::size_t points,
                       const std::string& data) {
  std::ostringstream h;
  h << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  for (const auto& f : fields) h << ' ' << f.name;
  h << "\nSIZE";
  for (const auto& f : fields) h << ' ' << f.size;
  h << "\nTYPE";
  for (const auto& f : fields) h << ' ' << f.type;
  h << "\nCOUNT";
  for (std::size_t i = 0; i < fields.size(); ++i) h << " 1";
  h << "\nWIDTH " << points << "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << points << "\nDATA "
    << data << "\n";
  return h.str();
}

// Points (x, y, z as float, intensity as uint16, d as double) in PCL's three encodings.
// binary_compressed stores the fields one after the other (all x, then all y, ...) and
// compresses them with LZF; literal runs (control byte n < 32: n + 1 raw bytes follow) are
// valid LZF, which lets the test produce the format without a compressor.
std::string sample_pcd(const std::string& data) {
  const std::vector<PcdField> fields = {
      {"x", 'F', 4}, {"y", 'F', 4}, {"z", 'F', 4}, {"intensity", 'U', 2}, {"d", 'F', 8}};
  const float xyz[3][3] = {{0.5f, -1.25f, 2.0f}, {3.0f, 4.0f, 5.0f}, {-0.001f, 0.0f, 1e6f}};
  const std::uint16_t intensity[3] = {1, 65535, 300};
  const double d[3] = {0.1, -0.2, 1e-300};
  std::string out = pcd_header(fields, 3, data);
  if (data == "ascii") {
    out += "0.5 -1.25 2 1 0.10000000000000001\n3 4 5 65535 -0.20000000000000001\n";
    out += "-0.001 0 1e6 300 1e-300\n";
  } else if (data == "binary") {
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 3; ++k) put<float>(&out, xyz[i][k]);
      put<std::uint16_t>(&out, intensity[i]);
      put<double>(&out, d[i]);
    }
  } else {
    std::string raw;
    for (int k = 0; k < 3; ++k) {
      for (int i = 0; i < 3; ++i) put<float>(&raw, xyz[i][k]);
    }
    for (int i = 0; i < 3; ++i) put<std::uint16_t>(&raw, intensity[i]);
    for (int i = 0; i < 3; ++i) put<double>(&raw, d[i]);
    std::string lzf;
    for (std::size_t at = 0; at < raw.size(); at += 32) {
      const std::size_t n = std::min<std::size_t>(32, raw.size() - at);
      lzf.push_back(static_cast<char>(n - 1));
      lzf.append(raw, at, n);
    }
    put<std::uint32_t>(&out, static_cast<std::uint32_t>(lzf.size()));
    put<std::uint32_t>(&out, static_cast<std::uint32_t>(raw.size()));
    out += lzf;
  }
  return out;
}

TEST_F(CloudIoTest, Pcd_AsciiBinaryAndCompressedGiveTheSameCloud) {
  for (const std::string data : {"ascii", "binary", "binary_compressed"}) {
    SCOPED_TRACE(data);
    const geom::PointCloud c = read_cloud(write("c.pcd", sample_pcd(data)));
    ASSERT_EQ(c.size(), 3u);
    EXPECT_EQ(c.points[0], Eigen::Vector3d(0.5, -1.25, 2.0));
    EXPECT_EQ(c.points[2], Eigen::Vector3d(static_cast<double>(-0.001f), 0.0, 1e6));
    EXPECT_EQ(c.scalars.at("intensity"), (std::vector<double>{1, 65535, 300}));
    EXPECT_EQ(c.scalars.at("d"), (std::vector<double>{0.1, -0.2, 1e-300}));
    EXPECT_FALSE(c.has_normals());
  }
}

TEST_F(CloudIoTest, Pcd_ErrorsAreOneLine) {
  std::string truncated = sample_pcd("binary");
  truncated.resize(truncated.size() - 30);  // 22 bytes per point: 1 whole point remains
  std::string bad_block = sample_pcd("binary_compressed");
  const std::size_t block = bad_block.find("DATA binary_compressed\n") + 23;
  bad_block[block + 4] = 99;  // uncompressed size
  const std::pair<std::string, std::string> cases[] = {
      {truncated, "expected 3 points, file ends after 1"},
      {bad_block, "compressed block holds 99 bytes, 3 points need 66"},
      {pcd_header({{"x", 'F', 4}, {"y", 'F', 4}, {"w", 'F', 4}}, 1, "ascii") + "1 2 3\n",
       "no x, y, z fields"},
      {pcd_header({{"x", 'F', 4}, {"y", 'F', 4}, {"z", 'F', 4}}, 2, "ascii") + "1 2 3\n",
       "expected 2 points, file ends after 1"},
      {pcd_header({{"x", 'F', 4}, {"y", 'F', 4}, {"z", 'F', 4}}, 2, "ascii") + "1 2 3\n4 5\n",
       "line 13 has 2 values, expected 3"},
      {pcd_header({{"x", 'F', 4}, {"y", 'F', 4}, {"z", 'F', 4}}, 1, "ascii") + "1 2 abc\n",
       "line 12: bad number 'abc'"},
      {pcd_header({{"x", 'F', 4}, {"y", 'F', 4}, {"z", 'F', 4}}, 1, "ascii") + "1 2 3\n4 5 6\n",
       "line 13: more points than the 1 the header gives"},
      {pcd_header({{"x", 'F', 3}, {"y", 'F', 4}, {"z", 'F', 4}}, 1, "ascii"),
       "bad header: bad SIZE '3' (1, 2, 4 or 8)"},
      {pcd_header({{"x", 'F', 4}, {"y", 'F', 4}, {"z", 'F', 4}}, 1, "zip"),
       "bad header: unknown DATA 'zip'"},
      {"VERSION 0.7\nFIELDS x y z\nPOINTS 1\nDATA ascii\n1 2 3\n",
       "bad header: no SIZE and TYPE lines"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nPOINTS 1\nDATA ascii\n1 2 3\n",
       "bad header: WIDTH x HEIGHT = 2 x 1 is not POINTS = 1"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\nBOGUS\nDATA ascii\n",
       "bad header: unknown line starting with 'BOGUS'"},
      {"FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 1\n", "bad header: no DATA line"},
  };
  for (const auto& [text, reason] : cases) {
    EXPECT_EQ(reason_of([&] { read_cloud(write("bad.pcd", text)); }), reason) << text;
  }
}

TEST_F(CloudIoTest, Pcd_RealBunnyScanWithNormalsAndCurvature) {
  const std::string file = std::string(TACTILE_SHARED_DIR) + "/data/meshes/pcl/bun0.pcd";
  if (!fs::exists(file)) GTEST_SKIP() << "shared data absent: " << file;
  const geom::PointCloud c = read_cloud(file, CloudReadOptions{1000.0});
  ASSERT_EQ(c.size(), 397u);
  ASSERT_TRUE(c.has_normals());
  EXPECT_EQ(c.scalars.count("curvature"), 1u);
  // The bunny is ~150 mm tall once converted from metres.
  const double height = [&] {
    double lo = 1e9, hi = -1e9;
    for (const auto& p : c.points) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
    return hi - lo;
  }();
  EXPECT_GT(height, 50.0);
  EXPECT_LT(height, 250.0);
}

TEST_F(CloudIoTest, Pcd_RealKinectFrameHasInvalidPixelsAndColour) {
  const std::string file =
      std::string(TACTILE_SHARED_DIR) + "/data/kinect/pcl/frame_20121214T142255.814212.pcd";
  if (!fs::exists(file)) GTEST_SKIP() << "shared data absent: " << file;
  EXPECT_NE(reason_of([&] { read_cloud(file); }).find("has a non-finite coordinate"),
            std::string::npos);
  CloudReadOptions options;
  options.drop_non_finite = true;
  CloudReadReport report;
  const geom::PointCloud c = read_cloud(file, options, &report);
  EXPECT_GT(report.dropped_non_finite, 0u);
  EXPECT_EQ(c.size() + report.dropped_non_finite, 640u * 480u);
  for (const char* channel : {"red", "green", "blue", "alpha"}) {
    ASSERT_EQ(c.scalars.count(channel), 1u) << channel;
    const auto& v = c.scalars.at(channel);
    EXPECT_TRUE(std::all_of(v.begin(), v.end(), [](double x) { return x >= 0 && x <= 255; }));
  }
}

TEST_F(CloudIoTest, Pcd_RealCompressedMilkCarton) {
  const std::string file = std::string(TACTILE_SHARED_DIR) + "/data/kinect/pcl/milk.pcd";
  if (!fs::exists(file)) GTEST_SKIP() << "shared data absent: " << file;
  EXPECT_EQ(read_cloud(file).size(), 13704u);
}

// ---- read_geometry ----

TEST_F(CloudIoTest, ReadGeometry_CloudFilesHaveNoMesh) {
  const Geometry g = read_geometry(write("c.xyz", "1 2 3\nnan 0 0\n"), {1.0, true});
  EXPECT_FALSE(g.mesh.has_value());
  EXPECT_EQ(g.cloud.size(), 1u);
  EXPECT_EQ(g.dropped_non_finite, 1u);
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n"
      "1 2 3\n";
  const Geometry p = read_geometry(write("c.ply", ply), {2.0});
  EXPECT_FALSE(p.mesh.has_value());
  EXPECT_EQ(p.cloud.points[0], Eigen::Vector3d(2, 4, 6));
}

TEST_F(CloudIoTest, ReadGeometry_MeshFilesAndPlyWithFacesAreMeshes) {
  geom::Mesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  for (const char* name : {"m.ply", "m.obj", "m.stl"}) {
    SCOPED_TRACE(name);
    geom::write_mesh(path(name), mesh);
    const Geometry g = read_geometry(path(name), {1000.0});
    ASSERT_TRUE(g.mesh.has_value());
    EXPECT_EQ(g.mesh->triangle_count(), 4u);
    ASSERT_EQ(g.cloud.size(), g.mesh->vertex_count());
    const geom::BoundingBox box = geom::bounding_box(*g.mesh);
    EXPECT_EQ(box.max, Eigen::Vector3d(1000, 1000, 1000));
    EXPECT_EQ(g.cloud.points, g.mesh->vertices);
  }
}

// read_geometry decides mesh or cloud from the PLY header's "face" element. The header
// must outlive the element it looks at: with the element read from a destroyed header
// (the bug of issue 17's review), ASan reports a heap-use-after-free here, and without
// ASan the freed element's count can be anything. Many elements before "face" make the
// freed block large; a fresh allocation of the same size in between overwrites it.
TEST_F(CloudIoTest, ReadGeometry_FaceCountIsReadFromALiveHeader) {
  std::string header = "ply\nformat ascii 1.0\n";
  for (int e = 0; e < 40; ++e)
    header += "element extra" + std::to_string(e) + " 0\nproperty float v\n";
  header += "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n";
  const std::string no_faces =
      header + "element face 0\nproperty list uchar int vertex_indices\n" + "end_header\n" + body;
  const std::string with_faces = header +
                                 "element face 1\nproperty list uchar int vertex_indices\n" +
                                 "end_header\n" + body + "3 0 1 2\n";
  for (int round = 0; round < 3; ++round) {
    const Geometry cloud = read_geometry(write("c.ply", no_faces));
    EXPECT_FALSE(cloud.mesh.has_value());
    EXPECT_EQ(cloud.cloud.size(), 3u);
    const Geometry mesh = read_geometry(write("m.ply", with_faces));
    ASSERT_TRUE(mesh.mesh.has_value());
    EXPECT_EQ(mesh.mesh->triangle_count(), 1u);
  }
}

// The fuzzers' seed corpora are meant to be valid files: each must parse to a cloud.
TEST_F(CloudIoTest, FuzzSeeds_AreValidClouds) {
  std::size_t seeds = 0;
  for (const char* corpus : {"cloud_ply", "pcd"}) {
    for (const auto& entry :
         fs::directory_iterator(std::string(TACTILE_TESTDATA_DIR) + "/fuzz/" + corpus)) {
      SCOPED_TRACE(entry.path().string());
      std::ifstream in(entry.path(), std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(in)), {});
      const geom::PointCloud c = entry.path().extension() == ".ply"
                                     ? parse_ply_cloud(bytes, entry.path().string())
                                     : parse_pcd_cloud(bytes, entry.path().string());
      EXPECT_GE(c.size(), 2u);
      ++seeds;
    }
  }
  EXPECT_GE(seeds, 8u);
}

TEST_F(CloudIoTest, Pcd_OrganizedWithPackedColourPaddingAndArrayField) {
  const geom::PointCloud c = read_cloud(
      std::string(TACTILE_TESTDATA_DIR) + "/fuzz/pcd/organized_rgba_padding.pcd", {1.0, true});
  ASSERT_EQ(c.size(), 3u);  // the NaN pixel is dropped
  EXPECT_EQ(c.points[2], Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(c.scalars.at("red"), (std::vector<double>{0x10, 0x10, 0x10}));
  EXPECT_EQ(c.scalars.at("green"), (std::vector<double>{0x20, 0x20, 0x20}));
  EXPECT_EQ(c.scalars.at("blue"), (std::vector<double>{0x30, 0x31, 0x33}));
  EXPECT_EQ(c.scalars.at("alpha"), (std::vector<double>{255, 255, 255}));
  EXPECT_EQ(c.scalars.at("h_2"), (std::vector<double>{0, 3, 9}));
  EXPECT_EQ(c.scalars.count("_"), 0u);
  EXPECT_EQ(c.scalars.size(), 7u);  // red green blue alpha h_0 h_1 h_2
}

// ---- CloudCompare interoperability ----

bool cloudcompare_available() {
  return std::system("command -v CloudCompare >/dev/null 2>&1") == 0;
}

TEST_F(CloudIoTest, CloudCompare_OpensOurScalarFieldsAndWeReadItsPly) {
  if (!cloudcompare_available()) GTEST_SKIP() << "CloudCompare not installed";
  geom::PointCloud cloud;
  for (int i = 0; i < 5; ++i) {
    cloud.points.emplace_back(i, 2.0 * i, -0.5 * i);
    cloud.scalars["c2m_signed"].push_back(0.25 * i - 0.5);
    cloud.scalars["c2c"].push_back(1.0 + i);
  }
  write_cloud_ply(path("ours.ply"), cloud);
  const std::string command = "cd '" + dir_.string() +
                              "' && QT_QPA_PLATFORM=offscreen CloudCompare -SILENT -NO_TIMESTAMP "
                              "-AUTO_SAVE OFF -O ours.ply -C_EXPORT_FMT PLY -PLY_EXPORT_FMT "
                              "BINARY_BE -SAVE_CLOUDS FILE cc.ply -C_EXPORT_FMT ASC -ADD_HEADER "
                              "-SAVE_CLOUDS FILE cc.asc >cc.log 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << "see " << path("cc.log");
  // CloudCompare writes floats, big-endian here, with its scalar_ prefix.
  const geom::PointCloud from_ply = read_cloud(path("cc.ply"));
  const geom::PointCloud from_asc = read_cloud(path("cc.asc"));
  for (const geom::PointCloud* back : {&from_ply, &from_asc}) {
    ASSERT_EQ(back->size(), 5u);
    for (const char* field : {"c2m_signed", "c2c"}) {
      ASSERT_EQ(back->scalars.count(field), 1u) << field;
      for (int i = 0; i < 5; ++i) {
        EXPECT_NEAR(back->scalars.at(field)[i], cloud.scalars.at(field)[i], 1e-6) << field;
      }
    }
    for (int i = 0; i < 5; ++i) EXPECT_TRUE(back->points[i].isApprox(cloud.points[i], 1e-6));
  }
}

}  // namespace
}  // namespace tactile::eval
