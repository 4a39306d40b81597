#include "tactile/geom/stl_io.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cctype>
#include <cfloat>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <ostream>
#include <string_view>
#include <system_error>
#include <unordered_map>

#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/file_view.hpp"
#include "vertex_index.hpp"

namespace tactile::geom {
namespace {

// Binary STL layout: 80-byte header, uint32 triangle count, then per triangle 12 floats
// (normal, three vertices) and a uint16 attribute word, all little-endian.
constexpr std::size_t kHeaderBytes = 80;
constexpr std::size_t kPrefixBytes = kHeaderBytes + 4;
constexpr std::size_t kTriangleBytes = 50;

// ---------------------------------------------------------------------------------------
// Vertex merging

// Turns a triangle soup into an indexed mesh, merging exactly equal positions.
class IndexedMeshBuilder {
 public:
  explicit IndexedMeshBuilder(std::size_t triangle_hint) {
    mesh_.triangles.reserve(triangle_hint);
    mesh_.vertices.reserve(triangle_hint / 2 + 3);  // closed meshes: V ~ T / 2
    index_.reserve(triangle_hint / 2 + 3);
  }

  void add_triangle(const std::array<float, 9>& xyz) {
    Eigen::Vector3i tri;
    for (int k = 0; k < 3; ++k) tri[k] = vertex_index(&xyz[3 * k]);
    mesh_.triangles.push_back(tri);
  }

  Mesh take() { return std::move(mesh_); }

 private:
  // Floats convert to doubles exactly, so merging the doubles merges equal floats.
  int vertex_index(const float* p) {
    return index_.index_of(Eigen::Vector3d(p[0], p[1], p[2]), mesh_.vertices);
  }

  Mesh mesh_;
  detail::VertexIndex index_;
};

bool all_finite(const std::array<float, 9>& xyz) {
  for (float c : xyz) {
    if (!std::isfinite(c)) return false;
  }
  return true;
}

std::string non_finite_reason(std::size_t triangle_number) {
  return "triangle " + std::to_string(triangle_number) + " has a non-finite coordinate";
}

// ---------------------------------------------------------------------------------------
// Binary reading

std::uint32_t load_u32_le(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | std::uint32_t{b[2]} << 16 |
         std::uint32_t{b[3]} << 24;
}

float load_f32_le(const char* p) {
  const std::uint32_t bits = load_u32_le(p);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

std::uint64_t binary_size_for(std::uint64_t triangles) {
  return kPrefixBytes + kTriangleBytes * triangles;
}

// The binary size rule: the file holds exactly the triangles its header declares, plus at
// most kTriangleBytes - 1 bytes of trailing padding (some exporters append a newline or
// zero bytes). A trailing part of 50 bytes or more would be a whole undeclared triangle.
bool matches_binary_size(std::string_view bytes) {
  if (bytes.size() < kPrefixBytes) return false;
  const std::uint64_t needed = binary_size_for(load_u32_le(bytes.data() + kHeaderBytes));
  return bytes.size() >= needed && bytes.size() - needed < kTriangleBytes;
}

std::string binary_size_disagreement(std::string_view bytes) {
  const std::uint64_t count = load_u32_le(bytes.data() + kHeaderBytes);
  const std::uint64_t needed = binary_size_for(count);
  const std::string detail = "header says " + std::to_string(count) + " triangles (needs " +
                             std::to_string(needed) + " bytes), file has " +
                             std::to_string(bytes.size()) + " bytes";
  if (bytes.size() < needed) return "truncated binary STL: " + detail;
  return "binary STL longer than its triangle count: " + detail;
}

Mesh parse_binary(std::string_view bytes, const std::string& where) {
  const std::uint32_t count = load_u32_le(bytes.data() + kHeaderBytes);
  if (count == 0) throw InputError(where, "binary STL has no triangles");
  // Mesh indices are int: a closed mesh needs fewer vertices, but a soup needs 3 per facet.
  if (count > INT_MAX / 3) throw InputError(where, "binary STL has too many triangles");
  IndexedMeshBuilder builder(count);
  const char* record = bytes.data() + kPrefixBytes;
  for (std::uint32_t t = 0; t < count; ++t, record += kTriangleBytes) {
    std::array<float, 9> xyz;
    for (int k = 0; k < 9; ++k) xyz[k] = load_f32_le(record + 12 + 4 * k);  // skip normal
    if (!all_finite(xyz)) throw InputError(where, non_finite_reason(t + 1));
    builder.add_triangle(xyz);
  }
  return builder.take();
}

// ---------------------------------------------------------------------------------------
// ASCII reading

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

// Text has no control bytes other than white space; binary float data almost always does
// (at the least the zero high byte of a triangle count below 2^24).
bool looks_like_text(std::string_view bytes) {
  for (char c : bytes) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && !is_space(c)) || u == 0x7f) return false;
  }
  return true;
}

bool equals_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto x = static_cast<unsigned char>(a[i]);
    const auto y = static_cast<unsigned char>(b[i]);
    if (std::tolower(x) != std::tolower(y)) return false;
  }
  return true;
}

bool starts_with_solid_keyword(std::string_view bytes) {
  std::size_t i = 0;
  while (i < bytes.size() && is_space(bytes[i])) ++i;
  const std::string_view rest(bytes.data() + i, bytes.size() - i);
  return rest.size() >= 5 && equals_ignoring_case(rest.substr(0, 5), "solid") &&
         (rest.size() == 5 || is_space(rest[5]));
}

// Parses a number the way a float would hold it. std::from_chars reports underflow
// (1e-50) as out of range like overflow; underflow is read as the nearest float (0 or a
// subnormal), overflow is an error.
bool parse_float(std::string_view token, float& out) {
  if (!token.empty() && token[0] == '+') token.remove_prefix(1);  // from_chars rejects '+'
  const char* end = token.data() + token.size();
  auto result = std::from_chars(token.data(), end, out);
  if (result.ec == std::errc() && result.ptr == end) return true;
  if (result.ec != std::errc::result_out_of_range) return false;
  long double wide = 0;
  result = std::from_chars(token.data(), end, wide);
  if (result.ec != std::errc() || result.ptr != end || std::fabs(wide) > FLT_MAX) return false;
  out = static_cast<float>(wide);
  return true;
}

class AsciiStlParser {
 public:
  AsciiStlParser(std::string_view text, const std::string& where) : text_(text), where_(where) {}

  Mesh parse() {
    IndexedMeshBuilder builder(text_.size() / 256);  // ~250 bytes per ASCII facet
    expect_keyword("solid");
    skip_rest_of_line();  // the solid's name
    std::size_t facets = 0;
    for (;;) {
      const std::string_view word = next_token();
      if (equals_ignoring_case(word, "facet")) {
        builder.add_triangle(parse_facet_body(++facets));
      } else if (equals_ignoring_case(word, "endsolid")) {
        skip_rest_of_line();
        // Several solids may follow one another; their facets form one mesh.
        const std::string_view after = next_token();
        if (after.empty()) break;
        if (!equals_ignoring_case(after, "solid")) fail("expected 'solid' or end of file", after);
        skip_rest_of_line();
      } else {
        fail("expected 'facet' or 'endsolid'", word);
      }
    }
    if (facets == 0) throw InputError(where_, "ASCII STL has no triangles");
    if (facets > INT_MAX / 3) throw InputError(where_, "ASCII STL has too many triangles");
    return builder.take();
  }

 private:
  std::array<float, 9> parse_facet_body(std::size_t facet_number) {
    expect_keyword("normal");
    // The stored normal is ignored, but must be three numbers (nan is tolerated: some
    // exporters write it for degenerate facets).
    for (int k = 0; k < 3; ++k) next_number();
    expect_keyword("outer");
    expect_keyword("loop");
    std::array<float, 9> xyz;
    std::size_t first_line = 0;
    for (int v = 0; v < 3; ++v) {
      expect_keyword("vertex");
      if (v == 0) first_line = token_line_;
      for (int k = 0; k < 3; ++k) xyz[3 * v + k] = next_number();
    }
    if (!all_finite(xyz)) {
      throw InputError(
          where_, "line " + std::to_string(first_line) + ": " + non_finite_reason(facet_number));
    }
    expect_keyword("endloop");
    expect_keyword("endfacet");
    return xyz;
  }

  // Next white-space separated word; empty at end of text. Records its line.
  std::string_view next_token() {
    while (pos_ < text_.size() && is_space(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
    token_line_ = line_;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    return std::string_view(text_.data() + start, pos_ - start);
  }

  void skip_rest_of_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }

  void expect_keyword(std::string_view keyword) {
    const std::string_view word = next_token();
    if (!equals_ignoring_case(word, keyword)) fail("expected '" + std::string(keyword) + "'", word);
  }

  float next_number() {
    const std::string_view word = next_token();
    float value = 0;
    if (word.empty() || !parse_float(word, value)) fail("expected a number (float range)", word);
    return value;
  }

  [[noreturn]] void fail(const std::string& expected, std::string_view found) const {
    std::string shown =
        found.empty() ? "end of file"
                      : "'" + std::string(found.substr(0, 32)) + (found.size() > 32 ? "...'" : "'");
    throw InputError(where_,
                     "line " + std::to_string(token_line_) + ": " + expected + ", found " + shown);
  }

  std::string_view text_;
  const std::string& where_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
  std::size_t token_line_ = 1;
};

// ---------------------------------------------------------------------------------------
// Writing

// The float triangles write_stl stores, after the checks of the header comment.
struct FloatTriangle {
  std::array<float, 3> normal;
  std::array<float, 9> xyz;
};

float to_stl_float(double value, std::size_t vertex, const std::string& where) {
  if (!std::isfinite(value)) {
    throw InputError(where,
                     "vertex index " + std::to_string(vertex) + " has a non-finite coordinate");
  }
  // Converting a double beyond the float range is undefined behaviour, not infinity.
  if (std::fabs(value) > FLT_MAX) {
    throw InputError(where, "vertex index " + std::to_string(vertex) +
                                " has a coordinate outside the float range of STL");
  }
  return static_cast<float>(value);
}

FloatTriangle float_triangle(const Mesh& mesh, std::size_t t, const std::string& where) {
  FloatTriangle out;
  Eigen::Vector3d corner[3];
  for (int k = 0; k < 3; ++k) {
    const int index = mesh.triangles[t][k];
    if (index < 0 || static_cast<std::size_t>(index) >= mesh.vertices.size()) {
      throw InputError(where, "triangle index " + std::to_string(t) + " refers to vertex index " +
                                  std::to_string(index) + ", but the mesh has " +
                                  std::to_string(mesh.vertices.size()) + " vertices");
    }
    for (int c = 0; c < 3; ++c) {
      out.xyz[3 * k + c] = to_stl_float(mesh.vertices[index][c], index, where);
      corner[k][c] = out.xyz[3 * k + c];
    }
  }
  // The normal of the stored (float) triangle, so that a reader recomputing it agrees.
  const Eigen::Vector3d n = (corner[1] - corner[0]).cross(corner[2] - corner[0]);
  const double length = n.norm();
  for (int c = 0; c < 3; ++c) {
    out.normal[c] =
        length > 0.0 && std::isfinite(length) ? static_cast<float>(n[c] / length) : 0.0f;
    if (out.normal[c] == 0.0f) out.normal[c] = 0.0f;  // no "-0" in ASCII output
  }
  return out;
}

void check_writable(const Mesh& mesh, const std::string& where) {
  if (mesh.triangles.empty()) throw InputError(where, "mesh has no triangles");
  if (mesh.triangles.size() > UINT32_MAX) {
    throw InputError(where, "mesh has more triangles than binary STL can count (2^32 - 1)");
  }
}

std::string binary_bytes(const Mesh& mesh, const std::string& header, const std::string& where) {
  // Sized once and filled in place: appending 4 bytes at a time cost more than the
  // geometry (13 appends per triangle).
  std::string out(binary_size_for(mesh.triangles.size()), '\0');
  header.copy(out.data(), std::min(header.size(), kHeaderBytes));
  char* cursor = out.data() + kHeaderBytes;
  const auto put_u32 = [&cursor](std::uint32_t v) {
    for (int b = 0; b < 4; ++b) *cursor++ = static_cast<char>((v >> (8 * b)) & 0xff);
  };
  const auto put_f32 = [&put_u32](float f) {
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    put_u32(bits);
  };
  put_u32(static_cast<std::uint32_t>(mesh.triangles.size()));
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const FloatTriangle tri = float_triangle(mesh, t, where);
    for (float c : tri.normal) put_f32(c);
    for (float c : tri.xyz) put_f32(c);
    cursor += 2;  // attribute byte count: 0
  }
  return out;
}

// %.9g in the C locale, whatever the process locale: 9 significant digits identify a float.
void append_float_text(std::string& out, float f) {
  char buffer[32];
  const auto result =
      std::to_chars(buffer, buffer + sizeof buffer, f, std::chars_format::general, 9);
  out.append(buffer, result.ptr);
}

void append_float_triple(std::string& out, const char* prefix, const float* c) {
  out += prefix;
  for (int k = 0; k < 3; ++k) {
    out += ' ';
    append_float_text(out, c[k]);
  }
  out += '\n';
}

std::string ascii_bytes(const Mesh& mesh, const std::string& header, const std::string& where) {
  std::string name = header;
  for (char& c : name) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  const std::string name_suffix = name.empty() ? "" : " " + name;
  std::string out = "solid" + name_suffix + "\n";
  out.reserve(mesh.triangles.size() * 200);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const FloatTriangle tri = float_triangle(mesh, t, where);
    append_float_triple(out, "  facet normal", tri.normal.data());
    out += "    outer loop\n";
    for (int k = 0; k < 3; ++k) append_float_triple(out, "      vertex", &tri.xyz[3 * k]);
    out += "    endloop\n  endfacet\n";
  }
  out += "endsolid" + name_suffix + "\n";
  return out;
}

std::string stl_bytes_for(const Mesh& mesh, StlFormat format, const std::string& header,
                          const std::string& where) {
  check_writable(mesh, where);
  return format == StlFormat::Binary ? binary_bytes(mesh, header, where)
                                     : ascii_bytes(mesh, header, where);
}

}  // namespace

Mesh parse_stl(std::string_view bytes, const std::string& name_for_errors) {
  if (bytes.empty()) throw InputError(name_for_errors, "empty file");
  // Binary first: a binary header may well begin with "solid", but an ASCII file cannot
  // satisfy the size rule (its bytes 80..83 are text, i.e. a count of at least 0x09000000
  // triangles, a file of more than 7 GB).
  if (matches_binary_size(bytes)) return parse_binary(bytes, name_for_errors);
  if (starts_with_solid_keyword(bytes) && looks_like_text(bytes)) {
    return AsciiStlParser(bytes, name_for_errors).parse();
  }
  if (bytes.size() < kPrefixBytes) {
    throw InputError(name_for_errors, "not an STL file: too short for binary STL (" +
                                          std::to_string(bytes.size()) +
                                          " bytes, needs at least 84) and not ASCII STL "
                                          "(text starting with 'solid')");
  }
  throw InputError(name_for_errors, binary_size_disagreement(bytes));
}

Mesh read_stl(const std::string& path) { return parse_stl(FileView(path).bytes(), path); }

std::string stl_to_bytes(const Mesh& mesh, StlFormat format, const std::string& header) {
  return stl_bytes_for(mesh, format, header, "STL");
}

void write_stl(const std::string& path, const Mesh& mesh, StlFormat format,
               const std::string& header) {
  // Build (and check) everything before the temporary file exists.
  const std::string bytes = stl_bytes_for(mesh, format, header, path);
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
}

std::size_t count_degenerate_triangles(const Mesh& mesh) {
  std::size_t count = 0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++count;
      continue;
    }
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d n = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);
    if ((n.array() == 0.0).all()) ++count;
  }
  return count;
}

}  // namespace tactile::geom
