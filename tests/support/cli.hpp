#pragma once
// Running the solspace binary from tests, capturing its exit code and output.
#include <string>
#include <vector>

namespace solspace::test {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Runs build/bin/solspace with `args` (each shell-quoted) from the project root.
CliResult run_cli(const std::vector<std::string>& args);
std::string solspace_binary();

}  // namespace solspace::test
