#pragma once
// Seed studies: one run repeated for the seeds SEED, SEED + 1, ..., SEED + S - 1
// (`--seeds S`), summarised per value as mean ± std over the seeds. `--shard K/N` runs
// every N-th seed only (seed indices K-1, K-1+N, ...: eval::shard_pairs, as
// `tactile eval --shard` takes every N-th pair) and writes a part; `tactile rl merge` or
// `tactile experiment merge` joins the N parts into the files a serial run writes, byte for
// byte. Used by `tactile rl train` and `tactile experiment table-5.1|table-5.2|table-5.3`.
// Formats: doc/batch.md.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"

namespace tactile::cli {

// One run of a study and the numbers it is summarised by, in a fixed order.
struct SeedRun {
  std::size_t index = 0;  // 0-based position in the study: its seed is first seed + index
  std::uint64_t seed = 0;
  std::string folder;  // the run's own outputs, relative to the study's folder
  std::vector<std::pair<std::string, double>> values;
};

// `--seeds`, `--shard`, `--part` of a command that runs seed studies.
struct SeedStudyOptions {
  std::size_t seeds = 1;
  std::string shard;  // "K/N"; empty: all seeds
  std::string part;   // where the part JSON goes (default: OUTPUT/seeds_part_K_of_N.json)

  // A study was asked for: more than one seed, or a shard.
  bool active() const { return seeds > 1 || !shard.empty(); }
};
void add_seed_study_options(CLI::App& app, SeedStudyOptions& options);

// What a study is: the command and every option that changes its results, as CLI11 writes
// them (the options of `app` that were given or have defaults), without the ones that only
// say where outputs go or which shard runs. Parts of one study carry the same identity; the
// merge refuses a mix.
nlohmann::json study_identity(const CLI::App& app, const std::string& command);

// Runs run_one(index, seed) for the seeds of the shard (first_seed + index, with its
// folder "seed_<seed>" under `output`), then writes the part JSON; a study that is not
// sharded (or has a single shard) also writes OUTPUT/seeds.json and OUTPUT/seeds.md, the
// files `merge` writes. Prints the summary when it has all seeds. Returns 0.
int run_seed_study(const SeedStudyOptions& options, const nlohmann::json& identity,
                   std::uint64_t first_seed, const std::string& output,
                   const std::function<SeedRun(std::size_t index, std::uint64_t seed,
                                               const std::string& folder)>& run_one);

// The merged study of parts read from files (any order): {"study", "runs", "summary"}
// and its Markdown. Throws InputError naming the first part at fault: unreadable, not a
// part, of another study, a shard missing or given twice, a seed missing or twice.
struct MergedStudy {
  nlohmann::json json;
  std::string markdown;
};
MergedStudy merge_seed_parts(const std::vector<std::string>& part_files);

// `merge PART... --json ALL.json --table ALL.md` under `parent` (rl, experiment).
Command add_seed_merge_command(CLI::App& parent);

}  // namespace tactile::cli
