#pragma once
// The interface of a workflow step kind, the extension point for new steps:
// a kind checks its settings when the workflow is parsed (so `solspace check`
// catches mistakes before any evaluation), and runs with a StepContext. A new
// kind is a function returning its StepKind, listed in step_registry().
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "solspace/core/json.hpp"
#include "solspace/core/toml_reader.hpp"
#include "solspace/models/evaluator.hpp"
#include "solspace/report/report.hpp"
#include "solspace/workflow/workflow.hpp"

namespace solspace::workflow {

// A finished step, as later steps see it.
struct FinishedStep {
  std::string name;
  std::string kind;
  std::filesystem::path dir;
  Json summary;
};

struct StepContext {
  const LoadedProblem& loaded;
  const Problem& problem;
  Evaluator& evaluator;
  const StepSpec& spec;
  TomlReader settings;
  std::filesystem::path dir;     // this step's own folder
  std::filesystem::path outdir;
  std::uint64_t seed;            // derived from the workflow seed and the step name
  const std::vector<FinishedStep>& earlier;
  std::function<void(const std::string&)> log;
  const std::vector<report::VariablePair>& report_pairs;  // the report's projection pairs

  // The latest finished step of `kind`; throws RuntimeError when there is none.
  const FinishedStep& latest(const std::string& kind) const;
  const FinishedStep* find_latest(const std::string& kind) const;
  std::string path(const std::string& file) const { return (dir / file).string(); }
};

struct StepResult {
  Json summary = Json::object();    // recorded in run.json and shown in the report
  std::vector<std::string> files;   // written into the step folder, relative names
  // Evaluations of models other than the system model (components, a
  // surrogate), counted with the step's own.
  std::size_t other_evaluations = 0;
};

struct StepKind {
  std::string kind;
  std::string description;
  std::vector<std::string> keys;  // allowed settings besides `kind` and `name`
  // Checks settings at parse time; `earlier` are the kinds of the steps before it.
  std::function<void(const TomlReader& settings, const LoadedProblem& loaded, const std::vector<std::string>& earlier)> check;
  std::function<StepResult(StepContext&)> run;
  // When set and true for the step's settings, the report's projection pairs
  // are among its inputs: --resume reruns it when they change.
  std::function<bool(const TomlReader& settings, const Problem& problem)> reads_report_pairs = nullptr;
};

const std::vector<StepKind>& step_registry();
const StepKind* find_step_kind(const std::string& kind);

// Shared helpers for steps.
// Names of designs from `key` (a string list), each checked against the problem;
// `extra` lists allowed special names (e.g. "box-centre").
std::vector<std::string> design_names(const TomlReader& settings, std::string_view key, const Problem& problem,
                                      const std::vector<std::string>& extra = {});
// The design of a name: a named design, or "box-centre" (the latest box's centre).
std::vector<double> resolve_design(const StepContext& ctx, const std::string& name);
// Checks that a QoI list names existing QoIs.
std::vector<std::size_t> qoi_indices(const TomlReader& settings, std::string_view key, const Problem& problem);
// The fresh-sample size of the verification inside the space2d and
// compensation steps (`verify_samples`), one default for both.
inline constexpr std::size_t kStepVerifySamples = 1000;
void require_earlier(const TomlReader& settings, const std::vector<std::string>& earlier, const std::string& kind,
                     const std::string& why);

// Step kinds defined in their own files.
StepKind evaluate_step();
StepKind sample_step();
StepKind box_step();
StepKind verify_step();
StepKind verify_boxes_step();
StepKind space2d_step();
StepKind sweep_step();
StepKind spread_step();
StepKind validate_step();
StepKind cascade_step();
StepKind component_optimize_step();
StepKind component_doe_step();
StepKind assemble_step();
StepKind surrogate_step();
StepKind compensation_step();

}  // namespace solspace::workflow
