#pragma once
// The `command` model: an external program (Adams, Abaqus, a script) behind
// a file protocol, documented in docs/models.md. For each batch, solspace
// writes the designs to input.csv (columns id and the variables), runs the
// command with the input and output paths, and reads back output.csv
// (columns id and the QoIs, optionally `error`), matching rows by id.
//
// Failures never stop a run: a non-zero exit or a timeout fails the batch,
// which is then re-run one design per process so that exactly the affected
// designs fail; a missing row, a row given twice, or a value that is NaN,
// infinite or not a number, fails only that design. One exception: when the
// first kSystematicFailures processes all fail with the same reason (a
// missing script, a broken interpreter), the evaluation stops with that
// reason (EvaluationAborted) instead of spending the whole budget failing.
// Ctrl-C or kill (Interrupted) kills the running processes' groups and
// removes their folders.
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "solspace/core/evaluation.hpp"
#include "solspace/core/matrix.hpp"
#include "solspace/models/model.hpp"
#include "solspace/models/registry.hpp"

namespace solspace {

struct CommandSpec {
  // Run through /bin/sh -c. {input}, {output} and {dir} are replaced by the
  // (shell-quoted) paths; SOLSPACE_INPUT, SOLSPACE_OUTPUT, SOLSPACE_DIR are set too.
  std::string command;
  std::filesystem::path working_directory;  // where the command runs
  std::vector<std::string> variables;
  std::vector<std::string> qois;
  std::chrono::milliseconds timeout{60000};  // per batch
  std::size_t batch_size = 1;
  bool keep_files = false;  // keep each batch's folder (for debugging)
  std::filesystem::path scratch;  // parent of the batch folders; default: the system temp dir

  bool IsValid(std::string* why = nullptr) const;
};

inline constexpr int kSystematicFailures = 8;

// Checks a command line as the shell will run it: its first word (after
// any VAR=value words) must be a shell builtin, a program on PATH, or an
// executable file (relative to `working_directory` when it has a '/'); for
// an interpreter (sh, bash, python3, perl, ...) the script it is given must
// exist. Returns "" or what is wrong.
std::string check_command_line(const std::string& command, const std::filesystem::path& working_directory);

class CommandModel {
 public:
  explicit CommandModel(CommandSpec spec);
  std::vector<std::string> input_names() const { return spec_->variables; }
  std::vector<std::string> output_names() const { return spec_->qois; }
  void evaluate(const Matrix& designs, EvaluationBatch& out) const;
  // Each call works in its own folder: concurrent calls are safe.
  ThreadSafety thread_safety() const { return ThreadSafety::constant; }
  std::string name() const { return "command"; }
  std::size_t preferred_batch_size() const { return spec_->batch_size; }
  // An external simulator: its evaluations are kept in the evaluation store.
  bool expensive() const { return true; }
  const CommandSpec& spec() const { return *spec_; }

 private:
  // Runs one process for rows [first, first+count); returns false when the
  // process itself failed (exit status or timeout), with the reason.
  bool run_batch(const Matrix& designs, Eigen::Index first, Eigen::Index count, EvaluationBatch& out,
                 std::string& reason) const;
  // Records how a process ended; throws EvaluationAborted when the first
  // kSystematicFailures all failed the same way.
  void watch(bool failed, const std::string& reason) const;
  struct FailureWatch;
  std::shared_ptr<const CommandSpec> spec_;
  std::shared_ptr<FailureWatch> watch_;  // shared by copies: it is about the simulator, not the copy
};

Model make_command_model(const ModelContext& context);

}  // namespace solspace
