// XYZ/ASC/TXT/PTS text clouds: one point per line, columns x y z [more...], an optional
// header line of column names (CloudCompare writes "//X Y Z name..."), an optional point
// count line (PTS). Written back with %.17g so that reading returns the same doubles.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>

#include "cloud_io_common.hpp"
#include "ply_header.hpp"
#include "tactile/eval/cloud_io.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace {

using detail::printable_excerpt;

bool is_separator(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == ',' || c == ';' || c == '\v' || c == '\f';
}

void split_fields(std::string_view line, std::vector<std::string_view>* fields) {
  fields->clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_separator(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !is_separator(line[i])) ++i;
    if (i > start) fields->push_back(line.substr(start, i - start));
  }
}

bool parse_number(std::string_view field, double* value) {
  if (!field.empty() && field[0] == '+') field.remove_prefix(1);
  const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), *value);
  return ec == std::errc() && end == field.data() + field.size();
}

bool all_numeric(const std::vector<std::string_view>& fields) {
  double value;
  return std::all_of(fields.begin(), fields.end(),
                     [&](std::string_view f) { return parse_number(f, &value); });
}

bool is_point_count(const std::vector<std::string_view>& fields, std::size_t* count) {
  if (fields.size() != 1) return false;
  const std::string_view f = fields[0];
  const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), *count);
  return ec == std::errc() && end == f.data() + f.size();
}

bool equals_ignoring_case(std::string_view a, const char* b) {
  const std::string_view bv(b);
  return a.size() == bv.size() && std::equal(a.begin(), a.end(), bv.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == y;
         });
}

// Strips the comment marker CloudCompare ("//") and others ("#") put before a header.
std::string_view strip_comment_marker(std::string_view line, bool* had_marker) {
  std::size_t i = 0;
  while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
  line.remove_prefix(i);
  *had_marker = true;
  if (line.substr(0, 2) == "//") return line.substr(2);
  if (line.substr(0, 1) == "#") return line.substr(1);
  *had_marker = false;
  return line;
}

class XyzParser {
 public:
  XyzParser(std::string_view text, const std::string& name) : text_(text), name_(name) {}

  geom::PointCloud parse() {
    std::vector<std::string_view> fields;
    std::size_t pos = 0;
    for (std::size_t line_number = 1; pos < text_.size(); ++line_number) {
      std::size_t end = text_.find('\n', pos);
      if (end == std::string::npos) end = text_.size();
      bool commented = false;
      const std::string_view line =
          strip_comment_marker(std::string_view(text_.data() + pos, end - pos), &commented);
      pos = end + 1;
      split_fields(line, &fields);
      if (fields.empty()) continue;
      handle_line(line_number, fields, commented);
    }
    if (declared_count_ && *declared_count_ != cloud_.size()) {
      fail("the count line says " + std::to_string(*declared_count_) + " points, the file has " +
           std::to_string(cloud_.size()));
    }
    return std::move(cloud_);
  }

 private:
  void handle_line(std::size_t line_number, const std::vector<std::string_view>& fields,
                   bool commented) {
    const bool before_data = columns_ == 0;
    std::size_t count = 0;
    if (before_data && !header_ && !declared_count_ && !commented &&
        is_point_count(fields, &count)) {
      declared_count_ = count;
      return;
    }
    if (before_data && !header_ && !all_numeric(fields)) {
      set_header(line_number, fields);
      return;
    }
    if (commented) return;  // a comment line
    if (before_data) set_columns(line_number, fields.size());
    add_point(line_number, fields);
  }

  void set_header(std::size_t line_number, const std::vector<std::string_view>& fields) {
    header_.emplace();
    std::set<std::string_view> seen;
    for (const std::string_view f : fields) {
      if (!seen.insert(f).second) {
        fail("line " + std::to_string(line_number) + ": column name '" +
             printable_excerpt(std::string(f)) + "' appears twice");
      }
      header_->emplace_back(f);
    }
    if (header_->size() < 3) {
      fail("line " + std::to_string(line_number) + ": the header names " +
           std::to_string(header_->size()) + " columns, at least 3 (x y z) are needed");
    }
  }

  void set_columns(std::size_t line_number, std::size_t n) {
    if (header_ && n != header_->size()) {
      fail("line " + std::to_string(line_number) + " has " + std::to_string(n) +
           " fields, the header names " + std::to_string(header_->size()));
    }
    if (n < 3) {
      fail("line " + std::to_string(line_number) + " has " + std::to_string(n) +
           " fields, expected at least 3 (x y z)");
    }
    columns_ = n;
    has_normals_ = header_ && n >= 6 && equals_ignoring_case((*header_)[3], "nx") &&
                   equals_ignoring_case((*header_)[4], "ny") &&
                   equals_ignoring_case((*header_)[5], "nz");
    for (std::size_t c = has_normals_ ? 6 : 3; c < n; ++c) {
      const std::string column = header_ ? (*header_)[c] : "col" + std::to_string(c + 1);
      scalar_columns_.push_back(&cloud_.scalars[column]);
    }
  }

  void add_point(std::size_t line_number, const std::vector<std::string_view>& fields) {
    if (fields.size() != columns_) {
      fail("line " + std::to_string(line_number) + " has " + std::to_string(fields.size()) +
           " fields, expected " + std::to_string(columns_));
    }
    values_.resize(columns_);
    for (std::size_t c = 0; c < columns_; ++c) {
      if (!parse_number(fields[c], &values_[c])) {
        fail("line " + std::to_string(line_number) + ": bad number '" +
             printable_excerpt(std::string(fields[c])) + "'");
      }
    }
    cloud_.points.emplace_back(values_[0], values_[1], values_[2]);
    std::size_t c = 3;
    if (has_normals_) {
      cloud_.normals.emplace_back(values_[3], values_[4], values_[5]);
      c = 6;
    }
    for (std::vector<double>* column : scalar_columns_) column->push_back(values_[c++]);
  }

  [[noreturn]] void fail(const std::string& reason) const { throw InputError(name_, reason); }

  std::string_view text_;
  const std::string& name_;
  geom::PointCloud cloud_;
  std::optional<std::vector<std::string>> header_;
  std::optional<std::size_t> declared_count_;
  std::size_t columns_ = 0;  // 0 until the first data line
  bool has_normals_ = false;
  std::vector<std::vector<double>*> scalar_columns_;
  std::vector<double> values_;
};

void append_number(std::string* out, double value) {
  char buffer[32];
  const int n = std::snprintf(buffer, sizeof buffer, "%.17g", value);
  out->append(buffer, static_cast<std::size_t>(n));
}

}  // namespace

geom::PointCloud parse_xyz_cloud(std::string_view text, const std::string& name) {
  return XyzParser(text, name).parse();
}

void write_cloud_xyz(const std::string& path, const geom::PointCloud& cloud) {
  detail::check_cloud_for_writing(cloud, path);
  std::string header = "x y z";
  if (cloud.has_normals()) header += " nx ny nz";
  for (const auto& [field, values] : cloud.scalars) header += " " + field;
  geom::write_file_atomically(path, [&](std::ostream& out) {
    out << header << '\n';
    std::string line;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      line.clear();
      const auto add = [&](double v) {
        if (!line.empty()) line += ' ';
        append_number(&line, v);
      };
      for (int k = 0; k < 3; ++k) add(cloud.points[i][k]);
      if (cloud.has_normals()) {
        for (int k = 0; k < 3; ++k) add(cloud.normals[i][k]);
      }
      for (const auto& [field, values] : cloud.scalars) add(values[i]);
      line += '\n';
      out.write(line.data(), static_cast<std::streamsize>(line.size()));
    }
  });
}

}  // namespace tactile::eval
