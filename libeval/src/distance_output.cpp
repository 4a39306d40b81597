// The per-point result of an evaluation as a cloud (distances_as_cloud) or straight as a
// PLY file (write_distances_ply). Both take their scalar fields from one list of columns
// over the result's own arrays, so the file write_distances_ply writes is
// write_cloud_ply(distances_as_cloud(result))'s, without that function's copy of every
// point and field (10M points: 400 MB).
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "cloud_io_common.hpp"
#include "evaluation_steps.hpp"
#include "tactile/eval/evaluation.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::eval {
namespace detail {

std::vector<std::pair<std::string, PlyColumn>> distance_columns(const DistanceField& f,
                                                                bool horizontal_split,
                                                                std::vector<double>* horizontal) {
  std::vector<std::pair<std::string, PlyColumn>> fields;
  const auto add = [&](const std::string& name, const double* values, std::size_t stride,
                       const std::vector<std::uint8_t>& valid) {
    fields.push_back({name, {"scalar_" + name, values, stride, valid.data()}});
  };
  if (!f.c2m.empty()) {
    if (!f.c2m_signed.empty()) add("c2m_signed", f.c2m_signed.data(), 1, f.c2m_valid);
    add("c2m", f.c2m.data(), 1, f.c2m_valid);
  }
  if (!f.c2c.empty()) {
    add("c2c", f.c2c.data(), 1, f.c2c_valid);
    if (horizontal_split) {
      *horizontal = c2c_horizontal(f);
      add(to_string(Metric::C2CXY), horizontal->data(), 1, f.c2c_valid);
      add(to_string(Metric::C2CZ), coordinates(f.c2c_delta, 2), 3, f.c2c_valid);
    } else {
      const Metric metrics[] = {Metric::C2CX, Metric::C2CY, Metric::C2CZ};
      for (int k = 0; k < 3; ++k)
        add(to_string(metrics[k]), coordinates(f.c2c_delta, k), 3, f.c2c_valid);
    }
  }
  std::sort(fields.begin(), fields.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  return fields;
}

}  // namespace detail

namespace {

// The columns of the result's metrics (c2c split as its statistics were).
std::vector<std::pair<std::string, detail::PlyColumn>> distance_fields(
    const EvaluationResult& result, std::vector<double>* horizontal) {
  return detail::distance_columns(result.field, result.has(Metric::C2CXY), horizontal);
}

}  // namespace

geom::PointCloud distances_as_cloud(const EvaluationResult& result) {
  geom::PointCloud cloud;
  cloud.points = result.compared_points;
  std::vector<double> horizontal;
  for (const auto& [name, column] : distance_fields(result, &horizontal)) {
    std::vector<double>& values = cloud.scalars[name];
    values.resize(cloud.points.size());
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = column.at(i);
  }
  return cloud;
}

void write_distances_ply(const std::string& path, const EvaluationResult& result, bool binary) {
  const std::vector<Eigen::Vector3d>& points = result.compared_points;
  if (points.empty()) throw InputError(path, "no points to write");
  std::vector<detail::PlyColumn> columns = detail::coordinate_columns(points, {"x", "y", "z"});
  std::vector<double> horizontal;
  for (auto& [name, column] : distance_fields(result, &horizontal))
    columns.push_back(std::move(column));
  geom::write_file_atomically(path, [&](std::ostream& out) {
    detail::write_ply_columns(out, points.size(), columns, binary);
  });
}

}  // namespace tactile::eval
