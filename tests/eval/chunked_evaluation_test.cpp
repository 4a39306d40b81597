// PlyChunkReader and evaluate_in_chunks: the blocks read must be read_cloud's points, and
// the chunked evaluation must give evaluate()'s fields, statistics and PLY file exactly,
// whatever the block size.
#include "tactile/eval/chunked_evaluation.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "eval_test_support.hpp"
#include "tactile/eval/cloud_io.hpp"
#include "tactile/eval/ply_chunk_reader.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/reference_surfaces.hpp"

namespace tactile::eval {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using testing::reason_of;

class ChunkedTest : public testing::TempDirTest {};

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Points near thesis surface 3 (so that C2M and C2C have work), with a scalar field so
// that the reader must skip a property, some of them exactly floats.
geom::PointCloud noisy_samples(const geom::Mesh& mesh, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::uniform_int_distribution<std::size_t> vertex(0, mesh.vertices.size() - 1);
  geom::PointCloud cloud;
  for (std::size_t i = 0; i < n; ++i) {
    cloud.points.push_back(mesh.vertices[vertex(rng)] +
                           Vector3d(noise(rng), noise(rng), noise(rng)));
    cloud.scalars["intensity"].push_back(static_cast<double>(i));
  }
  return cloud;
}

geom::Mesh surface3() {
  geom::ReferenceSurfaceOptions options;
  options.resolution_mm = 4.0;
  return geom::make_reference_surface("3", options);
}

std::vector<Vector3d> read_all(PlyChunkReader& reader, std::size_t block) {
  std::vector<Vector3d> all, part;
  while (reader.read(block, part) > 0) all.insert(all.end(), part.begin(), part.end());
  return all;
}

TEST_F(ChunkedTest, BlocksAreTheCloudReadWhole) {
  const geom::PointCloud cloud = noisy_samples(surface3(), 1000, 1);
  write_cloud_ply(path("c.ply"), cloud);
  for (const double scale : {1.0, 1000.0}) {
    CloudReadOptions read;
    read.scale = scale;
    const geom::PointCloud whole = read_cloud(path("c.ply"), read);
    for (const std::size_t block : {1, 7, 999, 1000, 5000}) {
      PlyChunkReader reader(path("c.ply"), scale);
      EXPECT_EQ(reader.size(), 1000u);
      EXPECT_FALSE(reader.coordinates_are_float());  // doubles in the file
      EXPECT_EQ(read_all(reader, block), whole.points) << "block " << block;
      EXPECT_EQ(reader.position(), 1000u);
      reader.rewind();
      EXPECT_EQ(read_all(reader, block), whole.points) << "again, block " << block;
    }
  }
}

TEST_F(ChunkedTest, BigEndianFloatCoordinatesAfterAnotherElement) {
  std::string body;
  const auto put_be_float = [&](float f) {
    unsigned char b[4];
    std::memcpy(b, &f, 4);
    for (int i = 3; i >= 0; --i) body.push_back(static_cast<char>(b[i]));
  };
  body += "ab";  // the two one-byte rows of element "before"
  const float values[2][3] = {{1.5f, -2.25f, 3.0f}, {0.1f, 1e20f, -7.0f}};
  for (const auto& p : values) {
    body.push_back('\x05');  // uchar property before x
    for (const float v : p) put_be_float(v);
  }
  const std::string header =
      "ply\nformat binary_big_endian 1.0\nelement before 2\nproperty char c\n"
      "element vertex 2\nproperty uchar tag\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  PlyChunkReader reader(write("be.ply", header + body));
  EXPECT_TRUE(reader.coordinates_are_float());
  std::vector<Vector3d> points;
  ASSERT_EQ(reader.read(10, points), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(points[i], Vector3d(values[i][0], values[i][1], values[i][2]).eval()) << i;
  }
  EXPECT_EQ(reader.read(10, points), 0u);
  EXPECT_TRUE(points.empty());
}

TEST_F(ChunkedTest, FilesItCannotStreamGetOneLineErrors) {
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  EXPECT_EQ(reason_of([&] {
              PlyChunkReader r(write("a.ply", "ply\nformat ascii 1.0\nelement vertex 1\n" + xyz +
                                                  "end_header\n1 2 3\n"));
            }),
            "an ASCII PLY: reading in chunks needs a binary one");
  EXPECT_EQ(reason_of([&] {
              PlyChunkReader r(write("l.ply",
                                     "ply\nformat binary_little_endian 1.0\nelement "
                                     "vertex 1\n" +
                                         xyz + "property list uchar int i\nend_header\n"));
            }),
            "the vertex element has list properties: reading in chunks needs fixed-size rows");
  EXPECT_EQ(reason_of([&] {
              PlyChunkReader r(write("t.ply",
                                     "ply\nformat binary_little_endian 1.0\nelement "
                                     "vertex 2\n" +
                                         xyz + "end_header\n" + std::string(13, '\0')));
            }),
            "expected 2 vertices, file ends after 1");
  EXPECT_EQ(reason_of([&] {
              PlyChunkReader r(write("m.ply",
                                     "ply\nformat binary_little_endian 1.0\nelement "
                                     "vertex 3\n" +
                                         xyz +
                                         "element face 1\nproperty list uchar int "
                                         "vertex_indices\nend_header\n" +
                                         std::string(36, '\0') + "\x03" + std::string(12, '\0')));
            }),
            "a mesh (it has faces): reading in chunks is for clouds");
  EXPECT_EQ(reason_of([&] { PlyChunkReader r(path("missing.ply")); }), "cannot open the file");
  EXPECT_EQ(reason_of([&] { PlyChunkReader r(path("missing.ply"), 0.0); }),
            "bad scale 0: it must be finite and > 0");
  geom::PointCloud cloud;
  cloud.points = {{0, 0, 0}, {1, 1, 1}, {2, std::nan(""), 2}};
  // write_cloud_ply refuses non-finite points: write the file by hand.
  std::string body;
  for (const Vector3d& p : cloud.points) {
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(p[k]);
      body.append(reinterpret_cast<const char*>(&f), 4);
    }
  }
  PlyChunkReader reader(write(
      "nan.ply",
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\n" + xyz + "end_header\n" + body));
  std::vector<Vector3d> block;
  EXPECT_EQ(reader.read(2, block), 2u);
  EXPECT_EQ(reason_of([&] { reader.read(2, block); }), "point 2 has a non-finite coordinate");
}

struct Case {
  const char* name;
  std::function<void(EvaluationOptions&)> set;
};

// Everything evaluate() gives a chunked run must give too: fields, statistics, fits,
// warnings and the PLY file, for any block size.
TEST_F(ChunkedTest, SameResultsAndFileAsTheWholeCloud) {
  const geom::Mesh mesh = surface3();
  write_cloud_ply(path("cmp.ply"), noisy_samples(mesh, 3000, 2));
  const std::vector<Case> cases = {
      {"c2m and c2c", [](EvaluationOptions&) {}},
      {"xy_z split, fits",
       [](EvaluationOptions& o) {
         o.c2c_split = C2CSplit::XY_Z;
         o.fit_distributions = true;
       }},
      {"unsigned, cloudcompare clamp",
       [](EvaluationOptions& o) {
         o.c2m_unsigned_only = true;
         o.max_distance = 0.4;
         o.max_distance_mode = MaxDistanceMode::Clamp;
       }},
      {"max distance apart, local model",
       [](EvaluationOptions& o) {
         o.max_distance = 0.5;
         o.c2c_model.model = LocalModel::LeastSquares;
       }},
  };
  for (const Case& c : cases) {
    EvaluationOptions options;
    options.hausdorff = false;
    options.thesis_octree = false;
    options.reference_sampling.count = 5000;
    c.set(options);
    const EvaluationResult whole =
        evaluate(Geometry(mesh), Geometry(read_cloud(path("cmp.ply"))), options);
    write_distances_ply(path("whole.ply"), whole);
    for (const std::size_t block : {1000, 1024, 2999, 100000}) {
      const ChunkedInput input{path("cmp.ply"), 1.0, block, path("chunked.ply")};
      const EvaluationResult chunked = evaluate_in_chunks(Geometry(mesh), input, options);
      SCOPED_TRACE(std::string(c.name) + ", block " + std::to_string(block));
      EXPECT_EQ(chunked.compared_count, 3000u);
      EXPECT_TRUE(chunked.compared_points.empty());
      EXPECT_EQ(chunked.reference_points, whole.reference_points);
      EXPECT_EQ(chunked.field.c2m, whole.field.c2m);
      EXPECT_EQ(chunked.field.c2m_signed, whole.field.c2m_signed);
      EXPECT_EQ(chunked.field.c2m_valid, whole.field.c2m_valid);
      EXPECT_EQ(chunked.field.c2c, whole.field.c2c);
      EXPECT_EQ(chunked.field.c2c_delta, whole.field.c2c_delta);
      ASSERT_EQ(chunked.statistics.size(), whole.statistics.size());
      for (std::size_t i = 0; i < whole.statistics.size(); ++i) {
        const DistanceStats& a = chunked.statistics[i].second;
        const DistanceStats& b = whole.statistics[i].second;
        EXPECT_EQ(chunked.statistics[i].first, whole.statistics[i].first);
        EXPECT_EQ(a.count, b.count);
        EXPECT_EQ(a.mean, b.mean);
        EXPECT_EQ(a.std, b.std);
        EXPECT_EQ(a.rms, b.rms);
        EXPECT_EQ(a.max, b.max);
        EXPECT_EQ(a.p95, b.p95);
      }
      EXPECT_EQ(chunked.fits.size(), whole.fits.size());
      EXPECT_EQ(chunked.warnings, whole.warnings);
      EXPECT_TRUE(file_bytes(path("chunked.ply")) == file_bytes(path("whole.ply")));
    }
  }
}

TEST_F(ChunkedTest, RefusesWhatNeedsTheWholeCloudAndLeavesNoFile) {
  const geom::Mesh mesh = surface3();
  write_cloud_ply(path("cmp.ply"), noisy_samples(mesh, 100, 3));
  const ChunkedInput input{path("cmp.ply"), 1.0, 10, path("out.ply")};
  EvaluationOptions options;  // Hausdorff and the octree metrics are on by default
  EXPECT_NE(reason_of([&] {
              evaluate_in_chunks(Geometry(mesh), input, options);
            }).find("computes c2m and c2c only"),
            std::string::npos);
  options.hausdorff = options.thesis_octree = false;
  options.align = AlignMethod::Icp;
  EXPECT_EQ(reason_of([&] { evaluate_in_chunks(Geometry(mesh), input, options); }),
            "needs --align none: an alignment needs the whole cloud at once");
  options.align = AlignMethod::None;
  EXPECT_EQ(
      reason_of([&] {
        evaluate_in_chunks(Geometry(mesh), {path("cmp.ply"), 1.0, 0, path("out.ply")}, options);
      }),
      "must be at least 1 point");
  geom::Mesh empty;
  EXPECT_NE(reason_of([&] { evaluate_in_chunks(Geometry(empty), input, options); }),
            "(no InputError)");
  EXPECT_FALSE(fs::exists(path("out.ply")));
}

}  // namespace
}  // namespace tactile::eval
