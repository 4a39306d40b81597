#include "tactile/geom/stl_binary_writer_tmp.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

std::uint32_t u32_at(const std::string& bytes, std::size_t offset) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(bytes[offset + k]);
  return v;
}

float float_at(const std::string& bytes, std::size_t offset) {
  const std::uint32_t bits = u32_at(bytes, offset);
  float f = 0;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

TEST(StlBinaryWriterTmp, LayoutIsHeaderCountThenFiftyBytesPerTriangle) {
  Mesh m;
  m.vertices = {{0, 0, 0}, {2, 0, 0}, {0, 0.1, 0}, {5, 5, 5}};
  m.triangles = {{0, 1, 2}, {3, 3, 3}};
  const std::string bytes = binary_stl_bytes_for_now(m, "tactile make-surface 1");
  ASSERT_EQ(bytes.size(), 84u + 2u * 50u);
  EXPECT_EQ(bytes.substr(0, 22), "tactile make-surface 1");
  EXPECT_EQ(bytes.substr(22, 58), std::string(58, '\0'));
  EXPECT_EQ(u32_at(bytes, 80), 2u);
  // Triangle 0: normal +z, then the vertices as floats (0.1 rounded to float).
  EXPECT_EQ(float_at(bytes, 84), 0.0f);
  EXPECT_EQ(float_at(bytes, 92), 1.0f);
  EXPECT_EQ(float_at(bytes, 96 + 12), 2.0f);
  EXPECT_EQ(float_at(bytes, 96 + 28), 0.1f);
  EXPECT_EQ(bytes.substr(132, 2), std::string(2, '\0'));
  // Degenerate triangle 1: zero normal.
  EXPECT_EQ(float_at(bytes, 134), 0.0f);
  EXPECT_EQ(float_at(bytes, 142), 0.0f);
  EXPECT_EQ(float_at(bytes, 146), 5.0f);
}

TEST(StlBinaryWriterTmp, LongHeaderIsTruncatedToEightyBytes) {
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}};
  const std::string bytes = binary_stl_bytes_for_now(m, std::string(100, 'h'));
  EXPECT_EQ(bytes.substr(0, 80), std::string(80, 'h'));
  EXPECT_EQ(u32_at(bytes, 80), 1u);
}

TEST(StlBinaryWriterTmp, RejectsBadIndicesAndNonFiniteCoordinates) {
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 3}};
  EXPECT_THROW(binary_stl_bytes_for_now(m, ""), InputError);
  m.triangles = {{0, 1, 2}};
  m.vertices[1].x() = 1e300;
  EXPECT_THROW(binary_stl_bytes_for_now(m, ""), InputError);
}

}  // namespace
}  // namespace tactile::geom
