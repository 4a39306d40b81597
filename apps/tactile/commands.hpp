#pragma once
// Each cmd_*.cpp adds one subcommand: add_X_command(app) declares its options (kept alive
// by the returned callback) and returns what to run when the subcommand is chosen.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace tactile::cli {

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

Command add_make_surface_command(CLI::App& parent);
Command add_reconstruct_command(CLI::App& parent);
Command add_eval_command(CLI::App& parent);
Command add_contacts_command(CLI::App& parent);
Command add_kinect_command(CLI::App& parent);
Command add_orient_command(CLI::App& parent);
Command add_rl_command(CLI::App& parent);
Command add_texture_command(CLI::App& parent);
// `experiment section-5.5` (tactile-ml only), added to the `experiment` command.
Command add_section55_command(CLI::App& experiment);
// `experiment table-5.4` (tactile-ml only), added to the `experiment` command.
Command add_table54_command(CLI::App& experiment);
Command add_trajectory_command(CLI::App& parent);
Command add_probe_command(CLI::App& parent);
Command add_ros_command(CLI::App& parent);  // TACTILE_ROS: cmd_ros.cpp
Command add_experiment_command(CLI::App& parent);
Command add_pipeline_command(CLI::App& parent);

void register_commands(CLI::App& app);

// The commands that need LibTorch: name -> one-line help. They are built into tactile-ml
// only; `tactile NAME ...` re-executes as the tactile-ml beside it.
const std::vector<std::pair<std::string, std::string>>& ml_commands();
int run_selected(const CLI::App& app);

}  // namespace tactile::cli
