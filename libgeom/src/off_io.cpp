// OFF mesh reading (off_io.hpp).
#include "off_io.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "tactile/geom/error.hpp"

namespace tactile::geom::detail {
namespace {

// The file's lines with their comments cut and blank ones skipped, numbered from 1.
class OffLines {
 public:
  OffLines(std::string_view bytes, const std::string& where) : rest_(bytes), where_(where) {}

  // The next non-blank line's words; false at the end of the file.
  bool next(std::vector<std::string_view>& words) {
    while (!rest_.empty()) {
      const std::size_t end = rest_.find('\n');
      std::string_view line = rest_.substr(0, end);
      rest_ = end == std::string_view::npos ? std::string_view() : rest_.substr(end + 1);
      ++number_;
      line = line.substr(0, line.find('#'));
      words.clear();
      for (std::size_t p = 0; p < line.size();) {
        while (p < line.size() && is_space(line[p])) ++p;
        std::size_t q = p;
        while (q < line.size() && !is_space(line[q])) ++q;
        if (q > p) words.push_back(line.substr(p, q - p));
        p = q;
      }
      if (!words.empty()) return true;
    }
    return false;
  }

  [[noreturn]] void fail(const std::string& why) const {
    throw InputError(where_, "line " + std::to_string(number_) + ": " + why);
  }

  template <class Number>
  Number number(std::string_view word, const char* what) const {
    Number value{};
    if (!word.empty() && word.front() == '+') word.remove_prefix(1);  // from_chars rejects '+'
    const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (error != std::errc() || end != word.data() + word.size()) {
      fail(std::string("'") + std::string(word) + "' is not " + what);
    }
    return value;
  }

 private:
  static bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
  }

  std::string_view rest_;
  const std::string& where_;
  int number_ = 0;
};

bool is_off_keyword(std::string_view w) {
  return w == "OFF" || w == "COFF" || w == "NOFF" || w == "CNOFF" || w == "STOFF" ||
         w == "STCOFF" || w == "STNOFF" || w == "STCNOFF";
}

}  // namespace

Mesh parse_off(std::string_view bytes, const std::string& where) {
  if (bytes.empty()) throw InputError(where, "empty file");
  OffLines lines(bytes, where);
  std::vector<std::string_view> w;
  if (!lines.next(w) || !is_off_keyword(w.front())) {
    lines.fail("no OFF keyword (OFF, COFF, NOFF, ...) at the start");
  }
  w.erase(w.begin());  // the counts may follow the keyword on its line
  if (w.empty() && !lines.next(w)) lines.fail("no vertex and face counts");
  if (w.size() < 2) lines.fail("expected the vertex, face and edge counts");
  const auto vertex_count = lines.number<std::int64_t>(w[0], "a vertex count");
  const auto face_count = lines.number<std::int64_t>(w[1], "a face count");
  if (vertex_count < 0 || face_count < 0) lines.fail("a negative count");
  if (vertex_count > static_cast<std::int64_t>(bytes.size()) ||
      face_count > static_cast<std::int64_t>(bytes.size())) {
    lines.fail("more vertices or faces than the file has lines");
  }
  Mesh mesh;
  mesh.vertices.reserve(static_cast<std::size_t>(vertex_count));
  for (std::int64_t i = 0; i < vertex_count; ++i) {
    if (!lines.next(w)) lines.fail("the file ends after " + std::to_string(i) + " of its vertices");
    if (w.size() < 3) lines.fail("a vertex needs x, y and z");
    const Eigen::Vector3d v(lines.number<double>(w[0], "a coordinate"),
                            lines.number<double>(w[1], "a coordinate"),
                            lines.number<double>(w[2], "a coordinate"));
    if (!v.allFinite()) lines.fail("has a non-finite vertex coordinate");
    mesh.vertices.push_back(v);
  }
  for (std::int64_t f = 0; f < face_count; ++f) {
    if (!lines.next(w)) lines.fail("the file ends after " + std::to_string(f) + " of its faces");
    const auto n = lines.number<std::int64_t>(w[0], "a face's vertex count");
    if (n < 3) lines.fail("a face needs at least 3 vertices");
    if (static_cast<std::int64_t>(w.size()) < n + 1) {
      lines.fail("the face lists fewer than its " + std::to_string(n) + " vertex indices");
    }
    std::vector<int> corners(static_cast<std::size_t>(n));
    for (std::int64_t k = 0; k < n; ++k) {
      const auto index = lines.number<std::int64_t>(w[static_cast<std::size_t>(k + 1)], "an index");
      if (index < 0 || index >= vertex_count) {
        lines.fail("vertex index " + std::to_string(index) + " is out of range (the file has " +
                   std::to_string(vertex_count) + " vertices)");
      }
      corners[static_cast<std::size_t>(k)] = static_cast<int>(index);
    }
    for (std::size_t k = 1; k + 1 < corners.size(); ++k) {
      mesh.triangles.emplace_back(corners[0], corners[k], corners[k + 1]);
    }
  }
  if (mesh.triangles.empty()) {
    throw InputError(where, vertex_count > 0 ? "has no faces (a point cloud?)" : "no triangles");
  }
  return mesh;
}

}  // namespace tactile::geom::detail
