#include "report_util.hpp"

#include <cmath>
#include <cstdio>

#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/json_integer.hpp"

namespace tactile::cli {
nlohmann::json summarize_values(const std::vector<double>& values) {
  return stats_json(eval::compute_stats(values));
}

nlohmann::json stats_json(const eval::DistanceStats& s) {
  return {{"count", s.count}, {"invalid", s.invalid}, {"mean", s.mean}, {"std", s.std},
          {"rms", s.rms},     {"min", s.min},         {"max", s.max},   {"p50", s.p50},
          {"p95", s.p95},     {"p99", s.p99}};
}

nlohmann::json mesh_summary(const geom::Mesh& mesh) {
  const geom::BoundingBox box = geom::bounding_box(mesh);
  const geom::EdgeReport edges = geom::edge_report(mesh);
  nlohmann::json out = {
      {"vertices", mesh.vertex_count()},
      {"triangles", mesh.triangle_count()},
      {"area_mm2", geom::surface_area(mesh)},
      {"bbox_min", {box.min.x(), box.min.y(), box.min.z()}},
      {"bbox_max", {box.max.x(), box.max.y(), box.max.z()}},
      {"boundary_edges", edges.boundary_edges},
      {"non_manifold_edges", edges.non_manifold_edges},
      {"watertight", edges.watertight()},
  };
  if (edges.watertight()) out["volume_mm3"] = geom::signed_volume(mesh);
  return out;
}

nlohmann::json vector_json(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i)
    a.push_back(std::isfinite(v(i)) ? nlohmann::json(v(i)) : nlohmann::json());
  return a;
}

void write_json(const std::string& path, const nlohmann::json& value) {
  write_text(path, value.dump(2) + "\n");
}

void write_text(const std::string& path, const std::string& text) {
  geom::write_file_atomically(path, [&](std::ostream& out) { out << text; });
}

nlohmann::json shard_json(const eval::Shard& shard) {
  return {{"index", shard.index}, {"count", shard.count}};
}

eval::Shard shard_from_json(const nlohmann::json& j, const std::string& where) {
  const eval::Shard shard{json_integer_at<std::size_t>(j, "index", where),
                          json_integer_at<std::size_t>(j, "count", where)};
  if (shard.index < 1 || shard.index > shard.count)
    throw InputError(where, "shard index out of range");
  return shard;
}

void print_reconstruct_summary(const nlohmann::json& s) {
  std::printf("reconstructed %d x %d contacts -> %zu %s patches (degree %d)\n",
              s["grid"]["rows"].get<int>(), s["grid"]["cols"].get<int>(),
              s["patches"].get<std::size_t>(), s["method"].get<std::string>().c_str(),
              s["patch_degree"].get<int>());
  const auto& mesh = s["mesh"];
  std::printf("mesh: %zu vertices, %zu triangles, %.1f mm^2%s\n",
              mesh["vertices"].get<std::size_t>(), mesh["triangles"].get<std::size_t>(),
              mesh["area_mm2"].get<double>(), mesh["watertight"].get<bool>() ? ", watertight" : "");
  if (s.contains("deviation")) {
    const auto& d = s["deviation"];
    std::printf("distance to reference: mean %.4f mm, rms %.4f mm, max %.4f mm (%zu vertices)\n",
                d["mean"].get<double>(), d["rms"].get<double>(), d["max"].get<double>(),
                d["count"].get<std::size_t>());
  }
  for (const auto& [kind, path] : s["outputs"].items()) {
    std::printf("wrote %s: %s\n", kind.c_str(), path.get<std::string>().c_str());
  }
}

}  // namespace tactile::cli
