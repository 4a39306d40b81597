#include "runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "pipeline_config.hpp"
#include "report_html.hpp"
#include "stage.hpp"
#include "tactile/geom/atomic_file.hpp"
#include "tactile/geom/error.hpp"

namespace tactile::cli::pipeline {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr std::uint64_t kFnvOffset = 1469598103934665603ull;
constexpr std::uint64_t kFnvPrime = 1099511628211ull;

void fnv_add(std::uint64_t& h, const char* data, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= kFnvPrime;
  }
}

std::string hex(std::uint64_t h) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

std::string text_hash(const std::string& text) {
  std::uint64_t h = kFnvOffset;
  fnv_add(h, text.data(), text.size());
  return hex(h);
}

// The Ctrl-C handler: the first sets the flag (the pipeline stops after the running stage),
// the second ends the process at once (the running stage's .tmp folder is discarded on the
// next run).
int g_message_fd = 2;
void on_sigint(int) {
  if (interrupt_requested().exchange(true)) {
    std::signal(SIGINT, SIG_DFL);
    std::raise(SIGINT);
    return;
  }
  const char text[] = "\ninterrupt: stopping after the running stage (Ctrl-C again to abort)\n";
  [[maybe_unused]] const ssize_t n = write(g_message_fd, text, sizeof text - 1);
}

std::string now_text() {
  const std::time_t now = std::time(nullptr);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return buffer;
}

// "name version" of the Debian packages behind the toolkit's libraries, when dpkg is here.
json library_versions() {
  const char* command =
      "dpkg-query -W -f='${Package} ${Version}\\n' libeigen3-dev libembree-dev libtbb-dev "
      "libpcl-dev libpng-dev libagg-dev libtiff-dev libceres-dev libtorch-dev libyaml-cpp-dev "
      "nlohmann-json3-dev libcli11-dev libocct-foundation-dev librosbag-storage-dev "
      "libfreenect-dev 2>/dev/null";
  json out = json::object();
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command, "r"), pclose);
  if (!pipe) return out;
  std::array<char, 512> line{};
  while (std::fgets(line.data(), line.size(), pipe.get()) != nullptr) {
    std::string text(line.data());
    if (!text.empty() && text.back() == '\n') text.pop_back();
    const auto space = text.find(' ');
    if (space != std::string::npos && space + 1 < text.size()) {
      out[text.substr(0, space)] = text.substr(space + 1);
    }
  }
  return out;
}

json read_json_or_null(const fs::path& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  try {
    return json::parse(in);
  } catch (const json::exception&) {
    return nullptr;  // a damaged stage.json: the stage runs again
  }
}

json outputs_json(const StageOutputs& o) {
  json j = {{"tables", json::array()},
            {"figures", json::array()},
            {"meshes", json::array()},
            {"summary", o.summary}};
  for (const auto& t : o.tables) {
    j["tables"].push_back({{"title", t.title}, {"markdown", t.markdown}, {"json", t.json}});
  }
  for (const auto& f : o.figures)
    j["figures"].push_back({{"file", f.file}, {"caption", f.caption}});
  for (const auto& m : o.meshes) {
    j["meshes"].push_back(
        {{"name", m.name}, {"reconstruction", m.reconstruction}, {"truth", m.truth}});
  }
  return j;
}

// Copies a stage's tables to RUN/tables/BASE.{md,json} and figures to RUN/figures/.
void collect_outputs(const fs::path& run, const fs::path& stage_dir, const json& outputs) {
  fs::create_directories(run / "tables");
  fs::create_directories(run / "figures");
  for (const json& t : outputs.at("tables")) {
    const std::string base = fs::path(t.at("markdown").get<std::string>()).stem().string();
    fs::copy_file(stage_dir / t.at("markdown").get<std::string>(), run / "tables" / (base + ".md"),
                  fs::copy_options::overwrite_existing);
    fs::copy_file(stage_dir / t.at("json").get<std::string>(), run / "tables" / (base + ".json"),
                  fs::copy_options::overwrite_existing);
  }
  for (const json& f : outputs.at("figures")) {
    const std::string file = f.at("file").get<std::string>();
    fs::copy_file(stage_dir / file, run / "figures" / fs::path(file).filename(),
                  fs::copy_options::overwrite_existing);
  }
}

}  // namespace

std::string folder_content_hash(const std::string& folder) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    if (name == "stage.json" || name == "log.txt") continue;
    files.push_back(fs::relative(entry.path(), folder));
  }
  std::sort(files.begin(), files.end());
  std::uint64_t h = kFnvOffset;
  std::vector<char> buffer(1 << 16);
  for (const fs::path& rel : files) {
    const std::string name = rel.generic_string();
    fnv_add(h, name.c_str(), name.size() + 1);
    std::ifstream in(fs::path(folder) / rel, std::ios::binary);
    while (in) {
      in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      fnv_add(h, buffer.data(), static_cast<std::size_t>(in.gcount()));
    }
  }
  return hex(h);
}

int run_pipeline(const json& config, const RunOptions& options, Progress& progress) {
  const fs::path run(options.folder);
  const fs::path stages_dir = run / "stages";
  fs::create_directories(stages_dir);
  const std::string yaml = config_to_yaml(config);
  geom::write_file_atomically((run / "config.yaml").string(),
                              [&](std::ostream& out) { out << yaml; });

  g_message_fd = progress.fd();
  interrupt_requested() = false;
  std::signal(SIGINT, on_sigint);

  const auto& stages = pipeline_stages();
  const auto run_start = std::chrono::steady_clock::now();
  json stage_log = json::array();
  std::map<std::string, std::string> output_hashes;
  std::map<std::string, std::string> folders;
  json all_outputs = json::array();
  bool interrupted = false;
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const Stage& stage = stages[i];
    if (interrupt_requested()) {
      interrupted = true;
      break;
    }
    json key_input = {{"stage", stage.name},
                      {"version", stage.version},
                      {"config", config_subset(config, stage.config_keys)},
                      {"toolkit", TACTILE_VERSION},
                      {"upstream", json::object()}};
    for (const std::string& up : stage.upstream) key_input["upstream"][up] = output_hashes.at(up);
    const std::string key = text_hash(key_input.dump());
    const fs::path dir = stages_dir / stage.name;
    progress.begin_stage(static_cast<int>(i + 1), static_cast<int>(stages.size()), stage.name);

    const json previous = read_json_or_null(dir / "stage.json");
    const auto stage_start = std::chrono::steady_clock::now();
    json record;
    if (previous.is_object() && previous.value("key", "") == key &&
        previous.value("output_hash", "") == folder_content_hash(dir.string())) {
      record = previous;
      progress.end_stage("reused (key " + key + ")");
      stage_log.push_back({{"name", stage.name}, {"status", "reused"}, {"seconds", 0.0}});
    } else {
      const fs::path tmp = stages_dir / ("." + stage.name + ".tmp");
      fs::remove_all(tmp);
      fs::create_directories(tmp);
      StageContext context{config, tmp.string(), folders, progress,
                           config.at("run.threads").get<int>()};
      const StageOutputs outputs = stage.run(context);
      if (!outputs.complete) {  // stopped early after Ctrl-C: its folder is not a result
        fs::remove_all(tmp);
        interrupted = true;
        progress.end_stage("interrupted");
        break;
      }
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_start).count();
      record = {{"stage", stage.name},
                {"title", stage.title},
                {"version", stage.version},
                {"key", key},
                {"key_input", key_input},
                {"output_hash", folder_content_hash(tmp.string())},
                {"seconds", seconds},
                {"finished", now_text()},
                {"outputs", outputs_json(outputs)}};
      geom::write_file_atomically((tmp / "stage.json").string(),
                                  [&](std::ostream& out) { out << record.dump(2) << "\n"; });
      fs::remove_all(dir);
      fs::rename(tmp, dir);
      char text[64];
      std::snprintf(text, sizeof text, "done in %.1f s", seconds);
      progress.end_stage(text);
      stage_log.push_back({{"name", stage.name}, {"status", "ran"}, {"seconds", seconds}});
    }
    output_hashes[stage.name] = record.at("output_hash").get<std::string>();
    folders[stage.name] = dir.string();
    collect_outputs(run, dir, record.at("outputs"));
    all_outputs.push_back(record);
  }
  std::signal(SIGINT, SIG_DFL);

  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
  json info = {{"toolkit", {{"name", "tactile"}, {"version", TACTILE_VERSION}}},
               {"seed", config.at("seed")},
               {"quick", options.quick},
               {"config_file", options.config_source},
               {"compiler", __VERSION__},
               {"libraries", library_versions()},
               {"finished", now_text()},
               {"seconds", total},
               {"interrupted", interrupted},
               {"stages", stage_log}};
  geom::write_file_atomically((run / "run.json").string(),
                              [&](std::ostream& out) { out << info.dump(2) << "\n"; });
  write_report_html((run / "report.html").string(), run.string(), yaml, info, all_outputs);
  if (interrupted) {
    progress.message("interrupted: the finished stages are kept; the same command continues");
    return 130;
  }
  char text[160];
  std::snprintf(text, sizeof text, "pipeline finished in %.1f s; open %s", total,
                (run / "report.html").c_str());
  progress.message(text);
  return 0;
}

}  // namespace tactile::cli::pipeline
