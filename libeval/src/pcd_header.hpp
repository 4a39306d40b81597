#pragma once
// Strict validation of a PCD file (PCL's format) before our decoder (pcd_io.cpp) reads
// it. PCL's own reader is lax where it matters for metrology: it skips a malformed ASCII
// line but still counts it as a point (leaving zeros), turns an unparsable number into 0,
// and allocates POINTS x point size bytes before looking at the file's length. This check
// turns all of that into one-line errors, so the decoder only ever sees well-formed input.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace tactile::eval::detail {

struct PcdField {
  std::string name;
  std::size_t size = 4;  // bytes of one value: 1, 2, 4 or 8
  char type = 'F';       // 'I' signed, 'U' unsigned, 'F' floating point
  std::size_t count = 1;
};

enum class PcdData { kAscii, kBinary, kBinaryCompressed };

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint64_t width = 0;
  std::uint64_t height = 0;
  std::uint64_t points = 0;
  PcdData data = PcdData::kAscii;
  std::size_t data_offset = 0;  // first byte after the DATA line
  std::size_t point_size() const;
  std::size_t values_per_point() const;
};

// Parses and checks the header: keywords in PCL's order (FIELDS, SIZE, TYPE before COUNT,
// POINTS, DATA last), sizes 1/2/4/8, types I/U/F (F of size 4 or 8), counts >= 1, WIDTH x
// HEIGHT = POINTS, fields x, y and z present. Throws InputError(name, reason).
PcdHeader parse_pcd_header(std::string_view bytes, const std::string& name);

// Checks that the body holds exactly header.points points: ASCII lines with the right
// number of numeric values, binary data long enough, a binary_compressed block whose sizes
// are consistent. Throws InputError(name, reason) ("expected N points, file ends after K",
// "line L has M values, expected N", ...).
void check_pcd_body(std::string_view bytes, const PcdHeader& header, const std::string& name);

}  // namespace tactile::eval::detail
