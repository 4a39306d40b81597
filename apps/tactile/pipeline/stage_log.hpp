#pragma once
// A stage's log: the pipeline's stages call the toolkit's own functions in this process
// (the experiments' run_X(options), rl_train, ...), with what that code prints going to the
// stage's log.txt instead of the terminal, where the progress lines are.
#include <string>

namespace tactile::cli::pipeline {

// Points fds 1 and 2 at a file (appending) for its lifetime, then restores them.
class OutputToLog {
 public:
  explicit OutputToLog(const std::string& path);
  ~OutputToLog();
  OutputToLog(const OutputToLog&) = delete;
  OutputToLog& operator=(const OutputToLog&) = delete;

 private:
  int saved_out_ = -1;
  int saved_err_ = -1;
};

// work() with its output appended to LOG_PATH; returns what work() returns.
template <class Work>
auto with_output_to_log(const std::string& log_path, Work&& work) {
  const OutputToLog redirect(log_path);
  return work();
}

}  // namespace tactile::cli::pipeline
