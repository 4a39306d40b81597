#include "seed_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

#include "report_util.hpp"
#include "tactile/eval/eval_shard.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"
#include "tactile/geom/json_integer.hpp"

namespace tactile::cli {
namespace {

// Options that say where outputs go, which part of the study runs or how fast: they do not
// change a run's numbers, so shards may differ in them.
bool is_placement_option(const std::string& key) {
  for (const char* name : {"seeds", "shard", "part", "output", "threads", "json", "quiet"}) {
    if (key == name) return true;
  }
  return false;
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

double number_from_json(const nlohmann::json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

nlohmann::json run_json(const SeedRun& r) {
  nlohmann::json values = nlohmann::json::array();
  for (const auto& [name, value] : r.values)
    values.push_back({{"name", name}, {"value", number_or_null(value)}});
  return {{"index", r.index}, {"seed", r.seed}, {"folder", r.folder}, {"values", values}};
}

SeedRun run_from_json(const nlohmann::json& j, const std::string& where) {
  SeedRun r;
  r.index = json_integer_at<std::size_t>(j, "index", where);
  r.seed = json_integer_at<std::uint64_t>(j, "seed", where);
  r.folder = j.at("folder").get<std::string>();
  for (const nlohmann::json& v : j.at("values"))
    r.values.emplace_back(v.at("name").get<std::string>(), number_from_json(v.at("value")));
  return r;
}

// "%.6g", or "n/a" for a value a run did not produce.
std::string cell(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

struct ValueSummary {
  std::size_t n = 0;  // runs with a finite value
  double mean = std::numeric_limits<double>::quiet_NaN();
  double std = std::numeric_limits<double>::quiet_NaN();  // sample (n - 1); n/a for n < 2
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
};

ValueSummary summarise(const std::vector<double>& values) {
  ValueSummary s;
  double sum = 0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    ++s.n;
    sum += v;
    s.min = s.n == 1 ? v : std::min(s.min, v);
    s.max = s.n == 1 ? v : std::max(s.max, v);
  }
  if (s.n == 0) return s;
  s.mean = sum / static_cast<double>(s.n);
  if (s.n < 2) return s;
  double squares = 0;
  for (double v : values) {
    if (std::isfinite(v)) squares += (v - s.mean) * (v - s.mean);
  }
  s.std = std::sqrt(squares / static_cast<double>(s.n - 1));
  return s;
}

// The value names of all runs, in the order they first appear; runs[i]'s value of each
// (NaN where the run has none: e.g. a surface whose reconstruction failed for that seed).
struct ValueTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> by_name;  // [name][run]
};

ValueTable value_table(const std::vector<SeedRun>& runs) {
  ValueTable t;
  std::map<std::string, std::size_t> column;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    for (const auto& [name, value] : runs[r].values) {
      auto [it, added] = column.emplace(name, t.names.size());
      if (added) {
        t.names.push_back(name);
        t.by_name.emplace_back(runs.size(), std::numeric_limits<double>::quiet_NaN());
      }
      t.by_name[it->second][r] = value;
    }
  }
  return t;
}

MergedStudy merged_study(const nlohmann::json& study, const std::vector<SeedRun>& runs) {
  const ValueTable table = value_table(runs);
  MergedStudy m;
  m.json = {
      {"study", study}, {"runs", nlohmann::json::array()}, {"summary", nlohmann::json::array()}};
  for (const SeedRun& r : runs) m.json["runs"].push_back(run_json(r));
  std::ostringstream md;
  md << "# Seed study: " << study.at("command").get<std::string>() << ", " << runs.size()
     << " seeds (" << runs.front().seed << " to " << runs.back().seed << ")\n\n"
     << "Mean, sample standard deviation, minimum and maximum over the seeds; n: the seeds "
        "that gave the value.\n\n| value | n | mean | std | min | max |";
  for (const SeedRun& r : runs) md << " seed " << r.seed << " |";
  md << "\n|---|---|---|---|---|---|";
  for (std::size_t r = 0; r < runs.size(); ++r) md << "---|";
  md << "\n";
  for (std::size_t k = 0; k < table.names.size(); ++k) {
    const ValueSummary s = summarise(table.by_name[k]);
    m.json["summary"].push_back({{"name", table.names[k]},
                                 {"n", s.n},
                                 {"mean", number_or_null(s.mean)},
                                 {"std", number_or_null(s.std)},
                                 {"min", number_or_null(s.min)},
                                 {"max", number_or_null(s.max)}});
    md << "| " << table.names[k] << " | " << s.n << " | " << cell(s.mean) << " | " << cell(s.std)
       << " | " << cell(s.min) << " | " << cell(s.max) << " |";
    for (double v : table.by_name[k]) md << " " << cell(v) << " |";
    md << "\n";
  }
  m.markdown = md.str();
  return m;
}

// Joins parts (their JSON and the file each came from, for messages).
MergedStudy merge_parts(const std::vector<nlohmann::json>& parts,
                        const std::vector<std::string>& names) {
  std::vector<eval::Shard> shards;
  std::vector<std::size_t> indices;
  std::vector<SeedRun> runs;
  const nlohmann::json* study = nullptr;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const nlohmann::json& part = parts[k];
    const std::string& where = names[k];
    try {
      if (study == nullptr) {
        study = &part.at("study");
      } else if (part.at("study") != *study) {
        throw InputError(where, "a part of another study than " + names.front() +
                                    " (other command, options or seeds)");
      }
      shards.push_back(shard_from_json(part.at("shard"), where));
      for (const nlohmann::json& r : part.at("runs")) {
        runs.push_back(run_from_json(r, where));
        indices.push_back(runs.back().index);
      }
    } catch (const nlohmann::json::exception& e) {
      throw InputError(where, std::string("not a part of a seed study: ") + e.what());
    }
  }
  const std::size_t seeds = json_integer_at<std::size_t>(*study, "seeds", names.front());
  eval::check_shard_set(shards, indices, seeds, names.front(), "seed index");
  if (runs.empty()) throw InputError(names.front(), "the study has no runs");
  std::sort(runs.begin(), runs.end(),
            [](const SeedRun& a, const SeedRun& b) { return a.index < b.index; });
  return merged_study(*study, runs);
}

void stage_merged(geom::StagedOutputs& outputs, const MergedStudy& m, const std::string& json,
                  const std::string& table) {
  if (!json.empty()) outputs.stage(json, [&](const std::string& tmp) { write_json(tmp, m.json); });
  if (!table.empty()) {
    outputs.stage(table, [&](const std::string& tmp) { write_text(tmp, m.markdown); });
  }
}

}  // namespace

void add_seed_study_options(CLI::App& app, SeedStudyOptions& o) {
  app.add_option("--seeds", o.seeds,
                 "a seed study: run --seed, --seed + 1, ... (this many), each into "
                 "OUTPUT/seed_<s>/, and summarise them in OUTPUT/seeds.{json,md}")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1000000}))
      ->capture_default_str();
  app.add_option("--shard", o.shard,
                 "K/N: run every N-th seed of the study only (the seed indices K-1, K-1+N, "
                 "...) and write a part for `merge`");
  app.add_option("--part", o.part, "where the shard's part goes [OUTPUT/seeds_part_K_of_N.json]");
}

nlohmann::json study_identity(const CLI::App& app, const std::string& command) {
  std::istringstream config(app.config_to_str(true, false));
  nlohmann::json options = nlohmann::json::array();
  for (std::string line; std::getline(config, line);) {
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    std::string key = line.substr(0, eq);
    key.erase(key.find_last_not_of(' ') + 1);
    if (!is_placement_option(key)) options.push_back(line);
  }
  return {{"command", command}, {"options", options}};
}

int run_seed_study(
    const SeedStudyOptions& o, const nlohmann::json& identity, std::uint64_t first_seed,
    const std::string& output,
    const std::function<SeedRun(std::size_t, std::uint64_t, const std::string&)>& run_one) {
  if (output.empty()) throw InputError("--seeds", "a seed study needs an output folder -o DIR");
  const eval::Shard shard = o.shard.empty() ? eval::Shard{} : eval::parse_shard(o.shard);
  const std::vector<std::size_t> indices = eval::shard_pairs(o.seeds, shard);
  nlohmann::json study = identity;
  study["first_seed"] = first_seed;
  study["seeds"] = o.seeds;
  std::filesystem::create_directories(output);
  nlohmann::json part = {
      {"study", study}, {"shard", shard_json(shard)}, {"runs", nlohmann::json::array()}};
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const std::uint64_t seed = first_seed + indices[k];
    const std::string folder = "seed_" + std::to_string(seed);
    std::fprintf(stderr, "seed study: seed %llu (%zu of %zu in shard %zu/%zu)\n",
                 static_cast<unsigned long long>(seed), k + 1, indices.size(), shard.index,
                 shard.count);
    SeedRun run = run_one(indices[k], seed, output + "/" + folder);
    run.index = indices[k];
    run.seed = seed;
    run.folder = folder;
    part["runs"].push_back(run_json(run));
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fprintf(
        stderr, "seed study: %zu of %zu done, %.0f s, ETA %.0f s\n", k + 1, indices.size(), elapsed,
        elapsed / static_cast<double>(k + 1) * static_cast<double>(indices.size() - k - 1));
  }
  const std::string part_path = !o.part.empty()
                                    ? o.part
                                    : output + "/seeds_part_" + std::to_string(shard.index) +
                                          "_of_" + std::to_string(shard.count) + ".json";
  geom::StagedOutputs outputs;
  outputs.stage(part_path, [&](const std::string& tmp) { write_json(tmp, part); });
  if (shard.count == 1) {
    const MergedStudy merged = merge_parts({part}, {part_path});
    stage_merged(outputs, merged, output + "/seeds.json", output + "/seeds.md");
    outputs.commit();
    std::fputs(merged.markdown.c_str(), stdout);
    return 0;
  }
  outputs.commit();
  std::printf("part %zu/%zu written to %s (%zu seeds); join all %zu parts with `merge`\n",
              shard.index, shard.count, part_path.c_str(), indices.size(), shard.count);
  return 0;
}

MergedStudy merge_seed_parts(const std::vector<std::string>& files) {
  if (files.empty()) throw InputError("merge", "no parts given");
  std::vector<nlohmann::json> parts;
  for (const std::string& file : files) {
    std::ifstream in(file);
    if (!in) throw InputError(file, "cannot open the part");
    try {
      parts.push_back(nlohmann::json::parse(in));
    } catch (const nlohmann::json::exception&) {
      throw InputError(file, "not valid JSON");
    }
  }
  return merge_parts(parts, files);
}

Command add_seed_merge_command(CLI::App& parent) {
  struct Options {
    std::vector<std::string> parts;
    std::string json, table;
  };
  auto o = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "merge", "Join the parts of a seed study run with --seeds S --shard K/N (all N parts)");
  app->add_option("parts", o->parts, "the part JSON files, any order")->required();
  app->add_option("--json", o->json, "write the merged study (as the serial run's seeds.json)");
  app->add_option("--table", o->table, "write the summary (as the serial run's seeds.md)");
  return {app, [o] {
            const MergedStudy merged = merge_seed_parts(o->parts);
            geom::StagedOutputs outputs;
            stage_merged(outputs, merged, o->json, o->table);
            outputs.commit();
            std::fputs(merged.markdown.c_str(), stdout);
            return 0;
          }};
}

}  // namespace tactile::cli
