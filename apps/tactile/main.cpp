// tactile: one command, one subcommand per workflow (see doc/cli.md).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "tactile/geom/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"tactile: blind tactile perception toolkit (reconstruction, metrology)"};
  app.set_version_flag("--version", std::string("tactile ") + TACTILE_VERSION);
  app.require_subcommand(1);
  tactile::cli::register_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return tactile::cli::run_selected(app);
  } catch (const tactile::InputError& e) {
    std::fprintf(stderr, "tactile: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tactile: internal error: %s\n", e.what());
    return 1;
  }
}
