#include "in_process.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "tactile/geom/error.hpp"

namespace tactile::cli::pipeline {
namespace {

// Points fds 1 and 2 at a file for its lifetime; restores them afterwards.
class RedirectedOutput {
 public:
  explicit RedirectedOutput(const std::string& path) {
    std::fflush(stdout);
    std::fflush(stderr);
    const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd < 0) throw Error(path, "cannot open the stage log");
    saved_out_ = dup(1);
    saved_err_ = dup(2);
    dup2(fd, 1);
    dup2(fd, 2);
    close(fd);
  }
  ~RedirectedOutput() {
    std::fflush(stdout);
    std::fflush(stderr);
    dup2(saved_out_, 1);
    dup2(saved_err_, 2);
    close(saved_out_);
    close(saved_err_);
  }
  RedirectedOutput(const RedirectedOutput&) = delete;
  RedirectedOutput& operator=(const RedirectedOutput&) = delete;

 private:
  int saved_out_ = -1;
  int saved_err_ = -1;
};

}  // namespace

int run_subcommand(const std::function<Command(CLI::App&)>& add,
                   const std::vector<std::string>& args, const std::string& log_path) {
  CLI::App root{"tactile"};
  root.require_subcommand(1);
  const Command command = add(root);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 parses from the back
  try {
    root.parse(reversed);
  } catch (const CLI::ParseError& e) {
    std::string line = args.empty() ? "" : args.front();
    throw Error("pipeline", "the stage's arguments were refused (" + line + "): " + e.what());
  }
  const RedirectedOutput redirect(log_path);
  return command.run();
}

}  // namespace tactile::cli::pipeline
