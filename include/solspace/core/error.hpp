#pragma once
// Error types shared by every module. The CLI maps them to exit codes:
// InputError -> 2 (the user's file, option or data is wrong), anything else -> 1.
#include <stdexcept>
#include <string>

namespace solspace {

// Bad input: a problem file, a CSV, a box file or an option. The message names
// the file, line or field and says what was expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A failure while running: a solver that did not converge, an I/O error.
class RuntimeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace solspace
