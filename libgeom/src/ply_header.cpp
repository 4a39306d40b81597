#include "tactile/geom/ply_header.hpp"

#include <charconv>
#include <set>
#include <sstream>

#include "tactile/geom/error.hpp"

namespace tactile::geom {
namespace {

// Both the PLY 1.0 names and the sized aliases (int8 ... float64) that newer writers use.
bool parse_ply_type(const std::string& word, PlyType* type) {
  static const std::pair<const char*, PlyType> kNames[] = {
      {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUInt8},
      {"uint8", PlyType::kUInt8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUInt16},  {"uint16", PlyType::kUInt16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},    {"uint", PlyType::kUInt32},     {"uint32", PlyType::kUInt32},
      {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const auto& [ply_name, ply_type] : kNames) {
    if (word == ply_name) {
      *type = ply_type;
      return true;
    }
  }
  return false;
}

std::vector<std::string> split_words(const std::string& line) {
  std::vector<std::string> words;
  std::istringstream in(line);
  for (std::string word; in >> word;) words.push_back(word);
  return words;
}

class HeaderParser {
 public:
  HeaderParser(std::string_view bytes, const std::string& name) : bytes_(bytes), name_(name) {}

  PlyHeader parse() {
    std::string line;
    if (!next_line(&line) || line != "ply") fail("not a PLY file (no 'ply' first line)");
    bool have_format = false;
    while (true) {
      if (!next_line(&line)) fail("no 'end_header' line");
      const std::vector<std::string> words = split_words(line);
      if (words.empty()) continue;
      const std::string& keyword = words[0];
      if (keyword == "end_header") break;
      if (keyword == "comment" || keyword == "obj_info") continue;
      if (keyword == "format") {
        parse_format(words);
        have_format = true;
      } else if (keyword == "element") {
        parse_element(words);
      } else if (keyword == "property") {
        parse_property(words);
      } else {
        fail("unknown line '" + printable_excerpt(line) + "'");
      }
    }
    if (!have_format) fail("no 'format' line");
    header_.body_offset = pos_;
    header_.body_line = line_ + 1;
    return header_;
  }

 private:
  // Lines end with '\n'; a trailing '\r' (files written on Windows) is dropped.
  bool next_line(std::string* line) {
    if (pos_ >= bytes_.size()) return false;
    const std::size_t end = bytes_.find('\n', pos_);
    if (end == std::string::npos) return false;  // a header line always ends with '\n'
    *line = bytes_.substr(pos_, end - pos_);
    if (!line->empty() && line->back() == '\r') line->pop_back();
    pos_ = end + 1;
    ++line_;
    return true;
  }

  void parse_format(const std::vector<std::string>& words) {
    if (words.size() != 3) fail("format line needs an encoding and a version");
    if (words[1] == "ascii") {
      header_.format = PlyFormat::kAscii;
    } else if (words[1] == "binary_little_endian") {
      header_.format = PlyFormat::kBinaryLittleEndian;
    } else if (words[1] == "binary_big_endian") {
      header_.format = PlyFormat::kBinaryBigEndian;
    } else {
      fail("unknown format '" + printable_excerpt(words[1]) + "'");
    }
    if (words[2] != "1.0") fail("unsupported version '" + printable_excerpt(words[2]) + "'");
  }

  void parse_element(const std::vector<std::string>& words) {
    if (words.size() != 3) fail("element line needs a name and a count");
    PlyElement element;
    element.name = words[1];
    const std::string& count = words[2];
    const auto [end, ec] =
        std::from_chars(count.data(), count.data() + count.size(), element.count);
    if (ec != std::errc() || end != count.data() + count.size()) {
      fail("bad count '" + printable_excerpt(count) + "' of element '" +
           printable_excerpt(element.name) + "'");
    }
    for (const PlyElement& other : header_.elements) {
      if (other.name == element.name)
        fail("element '" + printable_excerpt(element.name) + "' appears twice");
    }
    header_.elements.push_back(element);
  }

  void parse_property(const std::vector<std::string>& words) {
    if (header_.elements.empty()) fail("property before any element");
    PlyProperty property;
    if (words.size() == 5 && words[1] == "list") {
      property.is_list = true;
      if (!parse_ply_type(words[2], &property.count_type) || !ply_is_integer(property.count_type)) {
        fail("bad list count type '" + printable_excerpt(words[2]) + "'");
      }
      if (!parse_ply_type(words[3], &property.type)) {
        fail("unknown property type '" + printable_excerpt(words[3]) + "'");
      }
      property.name = words[4];
    } else if (words.size() == 3) {
      if (!parse_ply_type(words[1], &property.type)) {
        fail("unknown property type '" + printable_excerpt(words[1]) + "'");
      }
      property.name = words[2];
    } else {
      fail("bad property line");
    }
    PlyElement& element = header_.elements.back();
    for (const PlyProperty& other : element.properties) {
      if (other.name == property.name) {
        fail("property '" + printable_excerpt(property.name) + "' appears twice in element '" +
             printable_excerpt(element.name) + "'");
      }
    }
    element.properties.push_back(property);
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(name_, "bad header: " + what);
  }

  std::string_view bytes_;
  const std::string& name_;
  std::size_t pos_ = 0;
  std::size_t line_ = 0;  // lines read so far
  PlyHeader header_;
};

}  // namespace

std::size_t ply_type_size(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUInt8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUInt16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUInt32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 0;
}

bool ply_is_integer(PlyType type) { return type != PlyType::kFloat32 && type != PlyType::kFloat64; }

bool PlyElement::has_lists() const {
  for (const PlyProperty& p : properties) {
    if (p.is_list) return true;
  }
  return false;
}

std::size_t PlyElement::fixed_stride() const {
  std::size_t stride = 0;
  for (const PlyProperty& p : properties) stride += ply_type_size(p.type);
  return stride;
}

std::uint64_t PlyElement::min_binary_bytes() const {
  std::uint64_t bytes = 0;
  for (const PlyProperty& p : properties) bytes += ply_type_size(p.is_list ? p.count_type : p.type);
  return bytes;
}

const PlyProperty* PlyElement::find(const std::string& property_name) const {
  for (const PlyProperty& p : properties) {
    if (p.name == property_name) return &p;
  }
  return nullptr;
}

const PlyElement* PlyHeader::find(const std::string& element_name) const {
  for (const PlyElement& e : elements) {
    if (e.name == element_name) return &e;
  }
  return nullptr;
}

PlyHeader parse_ply_header(std::string_view bytes, const std::string& name) {
  return HeaderParser(bytes, name).parse();
}

std::string printable_excerpt(const std::string& text, std::size_t max_chars) {
  std::string out;
  for (const char c : text) {
    if (out.size() == max_chars) {
      out += "...";
      break;
    }
    out += (c >= 0x20 && c < 0x7f) ? c : '?';
  }
  return out;
}

}  // namespace tactile::geom
