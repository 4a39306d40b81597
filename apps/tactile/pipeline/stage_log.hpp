#pragma once
// Runs one of the toolkit's own subcommands inside this process, exactly as on the command
// line, with its stdout and stderr going to a log file: the pipeline's stages call the same
// code as `tactile experiment ...` or `tactile rl train ...` without copying it.
#include <functional>
#include <string>
#include <vector>

#include "commands.hpp"

namespace tactile::cli::pipeline {

// Adds the command with `add` to a fresh root, parses `args` (without a program name) and
// runs it with fds 1 and 2 appended to `log_path`. Returns the command's exit code;
// InputError and other exceptions propagate after the output is restored.
int run_subcommand(const std::function<Command(CLI::App&)>& add,
                   const std::vector<std::string>& args, const std::string& log_path);

}  // namespace tactile::cli::pipeline
