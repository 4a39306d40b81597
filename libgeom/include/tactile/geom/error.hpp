#pragma once
// The one exception type of the toolkit. Libraries throw it (or a subclass) with the file
// (or object) concerned and the reason; the CLI prints `tactile: FILE: REASON` and exits
// with code 2 for bad input (InputError) or 1 for anything else.
#include <stdexcept>
#include <string>

namespace tactile {

class Error : public std::runtime_error {
 public:
  Error(std::string where, std::string reason)
      : std::runtime_error(where.empty() ? reason : where + ": " + reason),
        where_(std::move(where)),
        reason_(std::move(reason)) {}
  const std::string& where() const noexcept { return where_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string where_;
  std::string reason_;
};

// Bad input from the user: malformed files, NaNs, degenerate geometry, wrong options.
class InputError : public Error {
 public:
  using Error::Error;
};

}  // namespace tactile
