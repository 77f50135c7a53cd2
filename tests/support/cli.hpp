#pragma once
// Running the solspace binary from tests, capturing its exit code and output.
#include <cstddef>
#include <functional>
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
// Runs any program of the build (an example) the same way.
CliResult run_program(const std::string& program, const std::vector<std::string>& args);

// The evaluations `solspace store info STORE` counts for the store's only
// model; -1 when it cannot tell.
long long stored_evaluations(const std::string& store);

// Waits until `count()` has not changed for a second (at most `limit`
// seconds) and returns its last value: for the simulators that a kill
// leaves running to finish their designs.
std::size_t wait_until_steady(const std::function<std::size_t()>& count, int limit = 20);

// solspace running in the background, for tests that signal or race it.
class CliProcess {
 public:
  explicit CliProcess(const std::vector<std::string>& args);
  // Any program (mpirun) the same way.
  CliProcess(const std::string& program, const std::vector<std::string>& args);
  ~CliProcess();  // kills it if it still runs
  CliProcess(const CliProcess&) = delete;
  CliProcess& operator=(const CliProcess&) = delete;
  int pid() const { return pid_; }
  void signal(int sig) const;
  // Waits at most `seconds`; the exit code (128 + N when killed by signal N), or -1 on timeout.
  int wait(double seconds);
  std::string out() const;
  std::string err() const;

 private:
  int pid_ = -1;
  int exit_code_ = -1;
  std::string dir_;
};

}  // namespace solspace::test
