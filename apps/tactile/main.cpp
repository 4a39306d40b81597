// tactile: one command, one subcommand per workflow (see doc/cli.md).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "allocator.hpp"
#include "commands.hpp"
#include "tactile/geom/error.hpp"

namespace {

#ifndef TACTILE_ML
// `tactile rl ...` continues as `tactile-ml rl ...` from the same folder. A build without
// the ML part (TACTILE_WITH_ML=OFF) has no tactile-ml: say so, as for any part that is off.
int run_as_ml(char** argv) {
#ifndef TACTILE_ML_EXECUTABLE
  std::fprintf(stderr,
               "tactile: '%s' needs LibTorch, which is not in this build (configure with "
               "-DTACTILE_WITH_ML=ON)\n",
               argv[1]);
  return 2;
#else
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  std::string dir = n > 0 ? std::string(self, static_cast<std::size_t>(n)) : std::string(argv[0]);
  dir = dir.substr(0, dir.find_last_of('/') + 1);
  const std::string ml = dir + "tactile-ml";
  execv(ml.c_str(), argv);
  std::fprintf(stderr, "tactile: '%s' needs %s: %s\n", argv[1], ml.c_str(), std::strerror(errno));
  return 1;
#endif
}
#endif

}  // namespace

int main(int argc, char** argv) {
  const char* allocator = tactile::cli::configure_allocator(argc, argv);
#ifndef TACTILE_ML
  if (argc > 1) {
    for (const auto& command : tactile::cli::ml_commands()) {
      if (command.first == argv[1]) return run_as_ml(argv);
    }
    if (argc > 2 && std::string(argv[1]) == "experiment" &&
        (std::string(argv[2]) == "section-5.5" || std::string(argv[2]) == "table-5.4"))
      return run_as_ml(argv);
  }
#endif
  CLI::App app{"tactile: blind tactile perception toolkit (reconstruction, metrology)"};
  app.set_version_flag(
      "--version", std::string("tactile ") + TACTILE_VERSION + " (allocator: " + allocator + ")");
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
