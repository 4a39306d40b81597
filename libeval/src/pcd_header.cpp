#include "pcd_header.hpp"

#include <algorithm>
#include <charconv>
#include <cstring>
#include <limits>
#include <string_view>

#include "ply_header.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval::detail {
namespace {

// PCL indexes points with a 32-bit int: files beyond that could not be read by PCL either.
constexpr std::uint64_t kMaxPoints = std::numeric_limits<std::int32_t>::max();
constexpr std::size_t kMaxFieldCount = 1u << 16;  // values of one field (FPFH has 33)
// LZF encodes at most 264 bytes in a 3-byte back reference; a block that claims a much
// higher ratio is corrupt (and would make the decoder allocate from an untrusted size).
constexpr std::uint64_t kMaxLzfRatio = 100;

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && is_space(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_space(line[i])) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

template <typename T>
bool parse_whole(std::string_view word, T* value) {
  if (!word.empty() && word[0] == '+') word.remove_prefix(1);
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), *value);
  return ec == std::errc() && end == word.data() + word.size();
}

std::string quoted(std::string_view word) {
  return "'" + printable_excerpt(std::string(word)) + "'";
}

// The header keywords in the order the PCD format (and PCL's parser) requires.
enum Keyword {
  kVersion,
  kFields,
  kSize,
  kType,
  kCount,
  kWidth,
  kHeight,
  kViewpoint,
  kPoints,
  kData
};
constexpr const char* kKeywords[] = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                     "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};

class PcdHeaderParser {
 public:
  PcdHeaderParser(std::string_view bytes, const std::string& name) : bytes_(bytes), name_(name) {}

  PcdHeader parse() {
    std::size_t pos = 0;
    int last = -1;
    while (pos < bytes_.size()) {
      const std::size_t end = bytes_.find('\n', pos);
      if (end == std::string::npos) fail("no newline after the last header line");
      const std::vector<std::string_view> words =
          split_words(std::string_view(bytes_.data() + pos, end - pos));
      pos = end + 1;
      if (words.empty() || words[0][0] == '#') continue;
      const int keyword = find_keyword(words[0]);
      if (keyword <= last) fail(std::string(kKeywords[keyword]) + " is repeated or out of order");
      last = keyword;
      handle(static_cast<Keyword>(keyword), words);
      if (keyword == kData) {
        header_.data_offset = pos;
        finish();
        return header_;
      }
    }
    fail("no DATA line");
  }

 private:
  int find_keyword(std::string_view word) const {
    for (int k = kVersion; k <= kData; ++k) {
      if (word == kKeywords[k]) return k;
    }
    fail("unknown line starting with " + quoted(word));
  }

  void handle(Keyword keyword, const std::vector<std::string_view>& words) {
    const std::size_t n = words.size() - 1;
    if (keyword != kFields && keyword != kVersion && keyword != kData && header_.fields.empty()) {
      fail(std::string(kKeywords[keyword]) + " before FIELDS");
    }
    switch (keyword) {
      case kVersion:
        return;
      case kFields:
        if (n == 0) fail("FIELDS names no field");
        for (std::size_t i = 1; i <= n; ++i) header_.fields.push_back({std::string(words[i])});
        return;
      case kSize:
        expect_per_field("SIZE", n);
        for (std::size_t i = 0; i < n; ++i) {
          std::size_t& size = header_.fields[i].size;
          if (!parse_whole(words[i + 1], &size) ||
              (size != 1 && size != 2 && size != 4 && size != 8)) {
            fail("bad SIZE " + quoted(words[i + 1]) + " (1, 2, 4 or 8)");
          }
        }
        have_size_ = true;
        return;
      case kType:
        expect_per_field("TYPE", n);
        if (!have_size_) fail("TYPE before SIZE");
        for (std::size_t i = 0; i < n; ++i) {
          PcdField& f = header_.fields[i];
          const std::string_view t = words[i + 1];
          if (t.size() != 1 || (t[0] != 'I' && t[0] != 'U' && t[0] != 'F')) {
            fail("bad TYPE " + quoted(t) + " (I, U or F)");
          }
          f.type = t[0];
          if (f.type == 'F' && f.size != 4 && f.size != 8)
            fail("field " + quoted(f.name) + " is F of size " + std::to_string(f.size));
        }
        have_type_ = true;
        return;
      case kCount:
        expect_per_field("COUNT", n);
        if (!have_type_) fail("COUNT before TYPE");
        for (std::size_t i = 0; i < n; ++i) {
          std::size_t& count = header_.fields[i].count;
          if (!parse_whole(words[i + 1], &count) || count < 1 || count > kMaxFieldCount) {
            fail("bad COUNT " + quoted(words[i + 1]));
          }
        }
        return;
      case kWidth:
        header_.width = parse_dimension("WIDTH", words);
        have_width_ = true;
        return;
      case kHeight:
        header_.height = parse_dimension("HEIGHT", words);
        have_height_ = true;
        return;
      case kViewpoint: {
        double value;
        if (n != 7 || !std::all_of(words.begin() + 1, words.end(),
                                   [&](std::string_view w) { return parse_whole(w, &value); })) {
          fail("VIEWPOINT needs 7 numbers (tx ty tz qw qx qy qz)");
        }
        return;
      }
      case kPoints:
        header_.points = parse_dimension("POINTS", words);
        have_points_ = true;
        return;
      case kData:
        if (n != 1) fail("DATA needs one of ascii, binary, binary_compressed");
        if (words[1] == "ascii") {
          header_.data = PcdData::kAscii;
        } else if (words[1] == "binary") {
          header_.data = PcdData::kBinary;
        } else if (words[1] == "binary_compressed") {
          header_.data = PcdData::kBinaryCompressed;
        } else {
          fail("unknown DATA " + quoted(words[1]));
        }
        return;
    }
  }

  void expect_per_field(const char* keyword, std::size_t n) const {
    if (n != header_.fields.size()) {
      fail(std::string(keyword) + " has " + std::to_string(n) + " entries for " +
           std::to_string(header_.fields.size()) + " fields");
    }
  }

  std::uint64_t parse_dimension(const char* keyword,
                                const std::vector<std::string_view>& words) const {
    std::uint64_t value = 0;
    if (words.size() != 2 || !parse_whole(words[1], &value) || value > kMaxPoints) {
      fail(std::string("bad ") + keyword + " line");
    }
    return value;
  }

  void finish() {
    if (!have_type_) fail("no SIZE and TYPE lines");
    if (!have_points_) fail("no POINTS line");
    if (!have_width_ && !have_height_) header_.width = header_.points;
    if (!have_height_) header_.height = 1;
    if (have_height_ && !have_width_) fail("HEIGHT without WIDTH");
    if (header_.width * header_.height != header_.points) {
      fail("WIDTH x HEIGHT = " + std::to_string(header_.width) + " x " +
           std::to_string(header_.height) + " is not POINTS = " + std::to_string(header_.points));
    }
    for (const char* axis : {"x", "y", "z"}) {
      const bool found = std::any_of(header_.fields.begin(), header_.fields.end(),
                                     [&](const PcdField& f) { return f.name == axis; });
      if (!found) throw InputError(name_, "no x, y, z fields");
    }
    for (std::size_t i = 0; i < header_.fields.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (header_.fields[i].name == header_.fields[j].name && header_.fields[i].name != "_") {
          fail("field " + quoted(header_.fields[i].name) + " appears twice");
        }
      }
    }
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(name_, "bad header: " + what);
  }

  std::string_view bytes_;
  const std::string& name_;
  PcdHeader header_;
  bool have_size_ = false;
  bool have_type_ = false;
  bool have_width_ = false;
  bool have_height_ = false;
  bool have_points_ = false;
};

std::uint32_t read_le_u32(std::string_view bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
  return v;
}

std::string ends_after(const PcdHeader& h, std::uint64_t complete) {
  return "expected " + std::to_string(h.points) + " points, file ends after " +
         std::to_string(complete);
}

void check_ascii_body(std::string_view bytes, const PcdHeader& h, const std::string& name) {
  const std::size_t expected = h.values_per_point();
  std::size_t line_number =
      1 + static_cast<std::size_t>(std::count(
              bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(h.data_offset), '\n'));
  std::uint64_t points = 0;
  for (std::size_t pos = h.data_offset; pos < bytes.size(); ++line_number) {
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = bytes.size();
    const std::string_view line(bytes.data() + pos, end - pos);
    pos = end + 1;
    if (line.empty()) continue;  // PCL skips empty lines, but not blank ones
    const std::vector<std::string_view> words = split_words(line);
    if (points == h.points) {
      if (words.empty()) continue;  // trailing blank lines are harmless
      throw InputError(name, "line " + std::to_string(line_number) + ": more points than the " +
                                 std::to_string(h.points) + " the header gives");
    }
    if (words.size() != expected) {
      throw InputError(name, "line " + std::to_string(line_number) + " has " +
                                 std::to_string(words.size()) + " values, expected " +
                                 std::to_string(expected));
    }
    double value;
    for (const std::string_view w : words) {
      if (!parse_whole(w, &value)) {
        throw InputError(name, "line " + std::to_string(line_number) + ": bad number " + quoted(w));
      }
    }
    ++points;
  }
  if (points != h.points) throw InputError(name, ends_after(h, points));
}

}  // namespace

std::size_t PcdHeader::point_size() const {
  std::size_t size = 0;
  for (const PcdField& f : fields) size += f.size * f.count;
  return size;
}

std::size_t PcdHeader::values_per_point() const {
  std::size_t n = 0;
  for (const PcdField& f : fields) n += f.count;
  return n;
}

PcdHeader parse_pcd_header(std::string_view bytes, const std::string& name) {
  return PcdHeaderParser(bytes, name).parse();
}

void check_pcd_body(std::string_view bytes, const PcdHeader& h, const std::string& name) {
  const std::uint64_t available = bytes.size() - h.data_offset;
  const std::uint64_t point_size = h.point_size();
  switch (h.data) {
    case PcdData::kAscii:
      check_ascii_body(bytes, h, name);
      return;
    case PcdData::kBinary:
      if (h.points > available / point_size)
        throw InputError(name, ends_after(h, available / point_size));
      return;
    case PcdData::kBinaryCompressed: {
      if (h.points == 0) return;
      if (available < 8) throw InputError(name, "file ends before the compressed block");
      const std::uint64_t compressed = read_le_u32(bytes, h.data_offset);
      const std::uint64_t uncompressed = read_le_u32(bytes, h.data_offset + 4);
      if (compressed > available - 8) {
        throw InputError(name, "compressed block of " + std::to_string(compressed) +
                                   " bytes, file ends after " + std::to_string(available - 8));
      }
      if (h.points > std::numeric_limits<std::uint32_t>::max() / point_size ||
          uncompressed != h.points * point_size) {
        throw InputError(name, "compressed block holds " + std::to_string(uncompressed) +
                                   " bytes, " + std::to_string(h.points) + " points need " +
                                   std::to_string(h.points * point_size));
      }
      if (uncompressed > kMaxLzfRatio * compressed + 64) {
        throw InputError(name, "corrupt compressed block (" + std::to_string(compressed) +
                                   " bytes cannot hold " + std::to_string(uncompressed) + ")");
      }
      return;
    }
  }
}

}  // namespace tactile::eval::detail
