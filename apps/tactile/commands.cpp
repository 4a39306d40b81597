#include "commands.hpp"

#include <vector>

#include "tactile/geom/error.hpp"

namespace tactile::cli {
namespace {
std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}
}  // namespace

void register_commands(CLI::App& app) {
  registry() = {
      add_make_surface_command(app), add_reconstruct_command(app), add_eval_command(app),
      add_contacts_command(app),     add_kinect_command(app),      add_orient_command(app),
      add_probe_command(app),        add_experiment_command(app),
  };
#ifdef TACTILE_ROS
  registry().push_back(add_ros_command(app));
#else
  CLI::App* ros = app.add_subcommand("ros", "Live sessions over ROS 1 (not in this build)");
  ros->allow_extras();
  registry().push_back({ros, []() -> int {
                          throw InputError("ros",
                                           "needs roscpp, which is not in this build "
                                           "(configure with -DTACTILE_WITH_ROS=ON)");
                        }});
#endif
#ifdef TACTILE_ML
  registry().push_back(add_rl_command(app));
  registry().push_back(add_texture_command(app));
  registry().push_back(add_pipeline_command(app));
  // Checked before `experiment` itself, whose runner knows only its own subcommands.
  registry().insert(registry().begin(), add_section55_command(*app.get_subcommand("experiment")));
  registry().push_back(add_trajectory_command(app));
  registry().insert(registry().begin(), add_table54_command(*app.get_subcommand("experiment")));
#else
  // Listed in `tactile --help`; main() hands them to tactile-ml before parsing.
  for (const auto& [name, help] : ml_commands()) {
    app.add_subcommand(name, help)->allow_extras()->prefix_command();
  }
  // Listed only: main() hands `experiment section-5.5` to tactile-ml as well.
  app.get_subcommand("experiment")
      ->add_subcommand("section-5.5", "Texture recognition 2 x 2 comparison (tactile-ml)")
      ->allow_extras()
      ->prefix_command();
  app.get_subcommand("experiment")
      ->add_subcommand("table-5.4",
                       "Reconstruction with alignment and pressure adjustment (tactile-ml)")
      ->allow_extras()
      ->prefix_command();
#endif
}

const std::vector<std::pair<std::string, std::string>>& ml_commands() {
  static const std::vector<std::pair<std::string, std::string>> commands = {
      {"rl", "Pressure control with PPO: train and evaluate policies (LibTorch)"},
      {"texture", "Texture data sets and the LSTM classifier: import, train, eval, classify"},
      {"pipeline", "Every stage into one run folder with a self-contained report.html"},
      {"trajectory", "Exploratory trajectories: plan on a reconstruction, adjust the pressure"},
  };
  return commands;
}

int run_selected(const CLI::App& app) {
  for (const Command& command : registry()) {
    if (command.app->parsed()) return command.run();
  }
  return 2;
}

}  // namespace tactile::cli
