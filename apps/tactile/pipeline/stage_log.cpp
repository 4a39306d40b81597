#include "stage_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>

#include "tactile/geom/error.hpp"

namespace tactile::cli::pipeline {

OutputToLog::OutputToLog(const std::string& path) {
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

OutputToLog::~OutputToLog() {
  std::fflush(stdout);
  std::fflush(stderr);
  dup2(saved_out_, 1);
  dup2(saved_err_, 2);
  close(saved_out_);
  close(saved_err_);
}

}  // namespace tactile::cli::pipeline
