// `tactile experiment table-5.1|table-5.2|table-5.3 --seeds S [--shard K/N]`: the experiment
// once per seed, each run into RUN/seed_<s>/, summarised by the mean of every metric of
// every row of its table.json (seed_study.hpp).
#include <fstream>

#include "experiments.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::cli {
namespace {

// "surface1 c2m mean", ...: the row means of a table.json, in the table's order.
std::vector<std::pair<std::string, double>> row_means(const std::string& table_path) {
  std::ifstream in(table_path);
  if (!in) throw Error(table_path, "the run wrote no table");
  const nlohmann::json table = nlohmann::json::parse(in);
  std::vector<std::pair<std::string, double>> values;
  for (const nlohmann::json& row : table.at("rows")) {
    const std::string name = row.at("name").get<std::string>();
    for (const char* metric : {"c2m", "c2m_signed", "c2c", "c2c_x", "c2c_y", "c2c_z"}) {
      if (row.contains(metric) && row[metric].is_object() && row[metric].contains("mean"))
        values.emplace_back(name + " " + metric + " mean", row[metric]["mean"].get<double>());
    }
  }
  return values;
}

}  // namespace

int run_experiment_seed_study(
    const SeedStudyOptions& study, const nlohmann::json& identity,
    const ExperimentSettings& settings,
    const std::function<ExperimentFiles(const ExperimentSettings&)>& run) {
  return run_seed_study(study, identity, settings.seed, settings.output,
                        [&](std::size_t, std::uint64_t seed, const std::string& folder) {
                          ExperimentSettings s = settings;
                          s.seed = seed;
                          s.output = folder;
                          const ExperimentFiles files = run(s);
                          if (files.tables.empty()) throw Error(folder, "the run wrote no table");
                          SeedRun r;
                          r.values = row_means(folder + "/" + files.tables.front().json);
                          return r;
                        });
}

}  // namespace tactile::cli
