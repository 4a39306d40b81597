#include "experiment_outputs.hpp"

#include <cstdio>
#include <filesystem>

#include "eval_report.hpp"
#include "experiments.hpp"
#include "report_util.hpp"

namespace tactile::cli {

ExperimentOutputs::ExperimentOutputs(const std::string& run_dir) : dir_(run_dir) {
  std::filesystem::create_directories(dir_);
}

std::string ExperimentOutputs::path(const std::string& name) const {
  return (std::filesystem::path(dir_) / name).string();
}

void ExperimentOutputs::table(const std::string& title, const std::string& json_name,
                              const nlohmann::json& json, const std::string& md_name,
                              const std::string& markdown) {
  staged_.stage(path(json_name), [&](const std::string& tmp) { write_json(tmp, json); });
  staged_.stage(path(md_name), [&](const std::string& tmp) { write_text(tmp, markdown); });
  files_.tables.push_back({title, md_name, json_name});
  if (files_.text.empty()) files_.text = markdown;
}

void ExperimentOutputs::figure(const std::string& file, const std::string& caption,
                               const Writer& write) {
  staged_.stage(path(file), write);
  files_.figures.push_back({file, caption});
}

void ExperimentOutputs::mesh_pair(const std::string& name, const std::string& reconstruction,
                                  const std::string& truth) {
  files_.meshes.push_back({name, reconstruction, truth});
}

void ExperimentOutputs::file(const std::string& name, const Writer& write) {
  std::filesystem::create_directories(std::filesystem::path(path(name)).parent_path());
  staged_.stage(path(name), write);
}

ExperimentFiles ExperimentOutputs::commit() {
  staged_.commit();
  log_stage("done");
  return files_;
}

int print_experiment_result(const ExperimentFiles& files) {
  std::fputs(files.text.c_str(), stdout);
  return 0;
}

}  // namespace tactile::cli
