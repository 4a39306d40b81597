// tactile experiment NAME: the thesis' experiments as commands (doc/simulators.md,
// doc/results.md). Each experiment lives in its own experiment_*.cpp and registers here.
#include <memory>

#include "commands.hpp"
#include "experiments.hpp"

namespace tactile::cli {

Command add_experiment_command(CLI::App& parent) {
  CLI::App* app = parent.add_subcommand(
      "experiment",
      "Reproduce the thesis' experiments in simulation "
      "(table-5.1, table-5.2, table-5.3, sensitivity, active; merge joins the parts of a "
      "sharded seed study)");
  app->require_subcommand(1);
  auto experiments = std::make_shared<std::vector<Command>>();
  experiments->push_back(add_table51_experiment(*app));
  experiments->push_back(add_sensitivity_experiment(*app));
  experiments->push_back(add_table52_experiment(*app));
  experiments->push_back(add_table53_experiment(*app));
  experiments->push_back(add_active_experiment(*app));
  experiments->push_back(add_seed_merge_command(*app));
  return {app, [experiments] {
            for (const Command& c : *experiments) {
              if (c.app->parsed()) return c.run();
            }
            return 2;
          }};
}

}  // namespace tactile::cli
