#include "tactile/eval/point_pair_alignment.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tactile/geom/error.hpp"
#include "umeyama.hpp"

namespace tactile::eval {
namespace {

constexpr char kWhere[] = "point pairs";
// A point set whose second principal extent is below this fraction of its first is
// treated as collinear: the rotation about the line would be fixed by rounding noise.
constexpr double kCollinearRatio = 1e-6;

Eigen::Vector3d mean_of(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

void check_not_degenerate(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& mean,
                          const char* which) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) scatter += (p - mean) * (p - mean).transpose();
  // Singular values of the centred points = sqrt of the scatter's eigenvalues.
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(scatter).singularValues();
  const double first = std::sqrt(sv[0]), second = std::sqrt(std::max(sv[1], 0.0));
  const double extent = std::max(1.0, mean.cwiseAbs().maxCoeff());
  if (!(first > 1e-12 * extent)) {
    throw InputError(kWhere, std::string("degenerate: the ") + which +
                                 " points all coincide, so no rotation can be found");
  }
  if (second <= kCollinearRatio * first) {
    throw InputError(kWhere, std::string("degenerate: the ") + which +
                                 " points are collinear, so the rotation about their line "
                                 "is undetermined (pick a point off the line)");
  }
}

void check_finite(const std::vector<Eigen::Vector3d>& points, const char* which) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw InputError(kWhere, std::string(which) + " point " + std::to_string(i + 1) +
                                   " has a NaN or infinite coordinate");
    }
  }
}

// Fields of one line: separated by commas or semicolons when the line has any (each field
// trimmed; an empty field between two separators is kept, so it is reported), else by
// runs of whitespace.
std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  if (line.find_first_of(",;") == std::string::npos) {
    std::istringstream words(line);
    std::string w;
    while (words >> w) fields.push_back(w);
    return fields;
  }
  std::size_t start = 0;
  while (true) {
    const std::size_t stop = line.find_first_of(",;", start);
    std::string f =
        line.substr(start, stop == std::string::npos ? std::string::npos : stop - start);
    const std::size_t first = f.find_first_not_of(" \t\r");
    const std::size_t last = f.find_last_not_of(" \t\r");
    fields.push_back(first == std::string::npos ? std::string()
                                                : f.substr(first, last - first + 1));
    if (stop == std::string::npos) break;
    start = stop + 1;
  }
  if (fields.size() > 1 && fields.back().empty()) fields.pop_back();  // a trailing comma
  return fields;
}

bool parse_number(const std::string& field, double* value) {
  if (field.empty()) return false;
  char* end = nullptr;
  *value = std::strtod(field.c_str(), &end);
  return end == field.c_str() + field.size() && std::isfinite(*value);
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

}  // namespace

AlignmentResult align_point_pairs(const std::vector<Eigen::Vector3d>& compared,
                                  const std::vector<Eigen::Vector3d>& reference, bool with_scale) {
  if (compared.size() != reference.size()) {
    throw InputError(kWhere, "the compared and reference lists differ in size (" +
                                 std::to_string(compared.size()) + " vs " +
                                 std::to_string(reference.size()) + ")");
  }
  if (compared.size() < 3) {
    throw InputError(kWhere,
                     "at least 3 point pairs are needed, got " + std::to_string(compared.size()));
  }
  check_finite(compared, "compared");
  check_finite(reference, "reference");

  detail::PairMoments moments;
  moments.mean_src = mean_of(compared);
  moments.mean_dst = mean_of(reference);
  check_not_degenerate(compared, moments.mean_src, "compared");
  check_not_degenerate(reference, moments.mean_dst, "reference");
  const double n = static_cast<double>(compared.size());
  for (std::size_t i = 0; i < compared.size(); ++i) {
    const Eigen::Vector3d src = compared[i] - moments.mean_src;
    const Eigen::Vector3d dst = reference[i] - moments.mean_dst;
    moments.covariance += dst * src.transpose() / n;
    moments.variance_src += src.squaredNorm() / n;
  }
  const SimilarityParts parts = detail::umeyama(moments, with_scale);

  AlignmentResult result;
  result.matrix = make_transform(parts.rotation, parts.translation, parts.scale);
  result.scale = parts.scale;
  result.method = with_scale ? "point pairs (similarity)" : "point pairs (rigid)";
  result.converged = true;
  result.residuals_mm.resize(compared.size());
  double sum2 = 0.0;
  for (std::size_t i = 0; i < compared.size(); ++i) {
    const Eigen::Vector3d mapped = parts.scale * (parts.rotation * compared[i]) + parts.translation;
    result.residuals_mm[i] = (mapped - reference[i]).norm();
    sum2 += result.residuals_mm[i] * result.residuals_mm[i];
  }
  result.rms_mm = std::sqrt(sum2 / n);
  return result;
}

std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> read_point_pairs(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the point-pairs file");
  static const std::array<const char*, 6> kNames{"cx", "cy", "cz", "rx", "ry", "rz"};
  std::array<std::size_t, 6> column{0, 1, 2, 3, 4, 5};
  std::size_t expected_fields = 6;
  bool first_content_line = true;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pairs;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::vector<std::string> fields = split_fields(line);
    if (fields.empty() || (fields.size() == 1 && fields[0].empty())) continue;  // blank
    const std::string where_line = "line " + std::to_string(line_no) + ": ";
    double value = 0.0;
    if (first_content_line && !parse_number(fields[0], &value)) {
      // A header: find each of the six names.
      first_content_line = false;
      for (std::size_t k = 0; k < kNames.size(); ++k) {
        auto it = std::find_if(fields.begin(), fields.end(),
                               [&](const std::string& f) { return lower(f) == kNames[k]; });
        if (it == fields.end()) {
          throw InputError(path, where_line + "the header lacks column '" + kNames[k] +
                                     "' (expected cx,cy,cz,rx,ry,rz)");
        }
        column[k] = static_cast<std::size_t>(it - fields.begin());
      }
      expected_fields = fields.size();
      continue;
    }
    first_content_line = false;
    if (fields.size() != expected_fields) {
      throw InputError(path, where_line + "expected " + std::to_string(expected_fields) +
                                 " fields, found " + std::to_string(fields.size()));
    }
    double v[6];
    for (std::size_t k = 0; k < 6; ++k) {
      if (!parse_number(fields[column[k]], &v[k])) {
        throw InputError(path, where_line + "field " + std::to_string(column[k] + 1) + " ('" +
                                   fields[column[k]] + "') is not a finite number");
      }
    }
    pairs.emplace_back(Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5]));
  }
  if (in.bad()) throw InputError(path, "read error");
  if (pairs.size() < 3) {
    throw InputError(path,
                     "at least 3 point pairs are needed, found " + std::to_string(pairs.size()));
  }
  return pairs;
}

}  // namespace tactile::eval
