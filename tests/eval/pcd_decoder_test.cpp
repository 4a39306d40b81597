// Our PCD decoder (libeval/src/pcd_io.cpp): value checks of the ASCII encoding, a corrupt
// LZF block, and PCL's reader as an independent reference on the same files (compiled
// only when PCL is found): identical points, normals and scalar fields.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tactile/eval/cloud_io.hpp"
#include "tactile/geom/error.hpp"

#ifdef TACTILE_HAVE_PCL
#pragma GCC diagnostic ignored "-Warray-bounds"  // Eigen inside PCL's templates (GCC 12)
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#endif

namespace tactile::eval {
namespace {

namespace fs = std::filesystem;

std::string reason_of(const std::string& bytes) {
  try {
    parse_pcd_cloud(bytes, "t.pcd");
  } catch (const InputError& e) {
    return e.reason();
  }
  return "(no InputError)";
}

std::string header(const std::string& fields, const std::string& sizes, const std::string& types,
                   int points, const std::string& data) {
  return "VERSION 0.7\nFIELDS " + fields + "\nSIZE " + sizes + "\nTYPE " + types +
         "\nCOUNT 1 1 1 1\nWIDTH " + std::to_string(points) + "\nHEIGHT 1\nPOINTS " +
         std::to_string(points) + "\nDATA " + data + "\n";
}

TEST(PcdDecoder, AsciiIntegersMustFitTheirField) {
  const std::string h = header("x y z i", "4 4 4 1", "F F F U", 1, "ascii");
  EXPECT_EQ(parse_pcd_cloud(h + "1 2 3 255\n", "t.pcd").scalars.at("i")[0], 255.0);
  EXPECT_EQ(parse_pcd_cloud(h + "1 2 3 7.0\n", "t.pcd").scalars.at("i")[0], 7.0);
  EXPECT_EQ(reason_of(h + "1 2 3 256\n"), "line 10: value '256' does not fit field 'i' (U1)");
  EXPECT_EQ(reason_of(h + "1 2 3 -1\n"), "line 10: value '-1' does not fit field 'i' (U1)");
  EXPECT_EQ(reason_of(h + "1 2 3 1.5\n"), "line 10: value '1.5' does not fit field 'i' (U1)");
  const std::string s = header("x y z i", "4 4 4 8", "F F F I", 1, "ascii");
  EXPECT_EQ(parse_pcd_cloud(s + "1 2 3 -9007199254740993\n", "t.pcd").scalars.at("i")[0],
            -9007199254740992.0);  // exact in the file's int64, rounded only on the way out
}

TEST(PcdDecoder, AsciiFloatsRoundToTheirFieldAndKeepNan) {
  const std::string h = header("x y z d", "4 4 4 8", "F F F F", 1, "ascii");
  const geom::PointCloud c = parse_pcd_cloud(h + "0.1 1e-50 nan 0.1\n", "t.pcd");
  EXPECT_EQ(c.points[0].x(), static_cast<double>(0.1f));
  EXPECT_EQ(c.points[0].y(), 0.0);  // below float's range
  EXPECT_TRUE(std::isnan(c.points[0].z()));
  EXPECT_EQ(c.scalars.at("d")[0], 0.1);
}

TEST(PcdDecoder, CorruptLzfBlockIsRefused) {
  std::string pcd = header("x y z w", "4 4 4 4", "F F F F", 2, "binary_compressed");
  const std::uint32_t compressed = 3, uncompressed = 32;
  pcd.append(reinterpret_cast<const char*>(&compressed), 4);
  pcd.append(reinterpret_cast<const char*>(&uncompressed), 4);
  pcd += std::string("\x1f\x00\x00", 3);  // a literal run of 32 bytes, cut after 2
  EXPECT_EQ(reason_of(pcd), "corrupt compressed block (LZF decodes 0 of 32 bytes)");
}

#ifdef TACTILE_HAVE_PCL
double pcl_value(const pcl::PCLPointCloud2& blob, const pcl::PCLPointField& f, std::size_t i,
                 std::size_t c) {
  const std::uint8_t* p =
      blob.data.data() + i * blob.point_step + f.offset + c * pcl::getFieldSize(f.datatype);
  const auto load = [p](auto v) {
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  };
  switch (f.datatype) {
    case pcl::PCLPointField::INT8:
      return load(std::int8_t{});
    case pcl::PCLPointField::UINT8:
      return load(std::uint8_t{});
    case pcl::PCLPointField::INT16:
      return load(std::int16_t{});
    case pcl::PCLPointField::UINT16:
      return load(std::uint16_t{});
    case pcl::PCLPointField::INT32:
      return load(std::int32_t{});
    case pcl::PCLPointField::UINT32:
      return load(std::uint32_t{});
    case pcl::PCLPointField::FLOAT32:
      return load(float{});
    case pcl::PCLPointField::FLOAT64:
      return load(double{});
    default:
      return load(std::int64_t{});
  }
}

bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// Every value of every non-padding field, ours against PCL's.
void expect_same_as_pcl(const std::string& path) {
  SCOPED_TRACE(path);
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  const geom::PointCloud ours = parse_pcd_cloud(bytes.str(), path);
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::PCLPointCloud2 blob;
  ASSERT_EQ(pcl::io::loadPCDFile(path, blob), 0);
  const std::size_t n = static_cast<std::size_t>(blob.width) * blob.height;
  ASSERT_EQ(ours.size(), n);
  std::size_t compared = 0;
  for (const pcl::PCLPointField& f : blob.fields) {
    if (f.name == "_" || f.name == "rgb" || f.name == "rgba") continue;  // rgb: unpacked
    for (std::size_t c = 0; c < f.count; ++c) {
      const std::vector<double>* column = nullptr;
      int axis = -1;
      bool normal = false;
      if (f.name == "x" || f.name == "y" || f.name == "z") {
        axis = f.name[0] - 'x';
      } else if (ours.has_normals() && f.name.rfind("normal_", 0) == 0) {
        axis = f.name[7] - 'x', normal = true;
      } else {
        const std::string name = f.count == 1 ? f.name : f.name + "_" + std::to_string(c);
        ASSERT_EQ(ours.scalars.count(name), 1u) << name;
        column = &ours.scalars.at(name);
      }
      for (std::size_t i = 0; i < n; ++i) {
        const double theirs = pcl_value(blob, f, i, c);
        const double mine = column != nullptr ? (*column)[i]
                            : normal          ? ours.normals[i][axis]
                                              : ours.points[i][axis];
        ASSERT_TRUE(same(mine, theirs))
            << f.name << "[" << c << "] of point " << i << ": " << mine << " vs PCL " << theirs;
        ++compared;
      }
    }
  }
  EXPECT_GE(compared, 3 * n);
}

TEST(PcdDecoder, AgreesWithPclOnTheFuzzSeedsAndRealFiles) {
  std::vector<std::string> files;
  for (const auto& entry :
       fs::directory_iterator(std::string(TACTILE_TESTDATA_DIR) + "/fuzz/pcd")) {
    files.push_back(entry.path().string());
  }
  for (const char* shared :
       {"/data/meshes/pcl/bun0.pcd", "/data/meshes/pcl/bun4.pcd", "/data/kinect/pcl/milk.pcd",
        "/data/kinect/pcl/frame_20121214T142255.814212.pcd"}) {
    const std::string path = std::string(TACTILE_SHARED_DIR) + shared;
    if (fs::exists(path)) files.push_back(path);
  }
  ASSERT_GE(files.size(), 6u);
  for (const std::string& f : files) expect_same_as_pcl(f);
}
#else
TEST(PcdDecoder, AgreesWithPclOnTheFuzzSeedsAndRealFiles) {
  GTEST_SKIP() << "PCL not found at configure time: no independent PCD reference";
}
#endif

}  // namespace
}  // namespace tactile::eval
