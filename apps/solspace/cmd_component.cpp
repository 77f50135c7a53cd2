// Component design: solspace cascade, solspace optimize, solspace doe.
#include <filesystem>

#include <fmt/format.h>

#include "command.hpp"
#include "common.hpp"
#include "solspace/component/cascade.hpp"
#include "solspace/core/toml_reader.hpp"
#include "solspace/component/doe.hpp"
#include "solspace/component/optimize.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/files.hpp"
#include "solspace/core/samples.hpp"

namespace solspace::cli {
namespace {
namespace fs = std::filesystem;

// The component problem, with the requirements cascaded from a system box
// when one is named (on the command line or in [cascade] box).
Problem component_problem(const LoadedProblem& lp, const std::string& box_option, bool quiet) {
  const auto spec = component::read_cascade_spec(lp.problem);
  const auto box = component::resolve_box_path(lp.problem, spec, box_option);
  if (!box) return lp.problem;
  if (box_option.empty() && !fs::exists(*box)) {
    if (!quiet)
      fmt::print(stderr, "note: the [cascade] box {} does not exist (yet); using the requirements of the file\n", *box);
    return lp.problem;
  }
  const auto result = component::cascade(component::read_system_box(*box), lp.problem, spec);
  if (!quiet) fmt::print("{}\n", result.table());
  return component::with_requirements(lp.problem, result);
}

struct CascadeOptions {
  std::string box;
  std::string problem;
  std::string output;
};

int run_cascade(const CascadeOptions& o) {
  const LoadedProblem lp = load(o.problem);
  const auto spec = component::read_cascade_spec(lp.problem);
  const auto result = component::cascade(component::read_system_box(o.box), lp.problem, spec);
  fmt::print("{}", result.table());
  if (!o.output.empty()) {
    write_json_file(o.output, result.to_json());
    const fs::path csv = fs::path(o.output).replace_extension(".csv");
    write_file_atomically(csv, result.to_csv());
    fmt::print("written: {} and {}\n", o.output, csv.string());
  }
  return 0;
}

SOLSPACE_COMMAND({"cascade", "Turn a system box into a component's requirements ([cascade] mapping)", 60, [](CLI::App& sub) {
  auto o = std::make_shared<CascadeOptions>();
  sub.add_option("SYSTEM_BOX", o->box, "box file of the system (from `solspace box` or a run)")->required();
  sub.add_option("COMPONENT", o->problem, "component problem file with a [cascade] section")->required();
  sub.add_option("-o,--output", o->output, "requirements JSON to write (a CSV is written beside it)");
  sub.footer("Example: solspace cascade out/rammer/03-box/box.json examples/rammer/rubber-mount.toml -o mount-req.json");
  return [o] { return run_cascade(*o); };
}});

struct OptimizeCli {
  std::string problem;
  std::string objective = "centre";
  std::string algorithm = "cobyla";
  std::string start;
  std::string box;
  std::size_t max_evaluations = 300;
  unsigned threads = 0;
  std::string output;
};

int run_optimize(const OptimizeCli& o) {
  const LoadedProblem lp = load(o.problem);
  const Problem p = component_problem(lp, o.box, false);
  component::OptimizeOptions opt;
  const auto objective = component::objective_from_string(o.objective);
  if (!objective) throw InputError(fmt::format("--objective: '{}' is not centre or margin", o.objective));
  opt.objective = *objective;
  const auto algorithm = component::algorithm_from_string(o.algorithm);
  if (!algorithm) {
    const std::string list = join_names(component::algorithm_names());
    throw InputError(fmt::format("--algorithm: unknown algorithm '{}'; choose one of: {}", o.algorithm, list));
  }
  opt.algorithm = *algorithm;
  opt.max_evaluations = o.max_evaluations;
  if (!o.start.empty()) opt.start = select_design(p, o.start, {});
  std::string why;
  if (!opt.IsValid(&why)) throw InputError("optimize: " + why);
  EvaluatorOptions eo;
  eo.threads = o.threads;
  use_cluster(eo, lp.problem);
  Evaluator ev(lp.model, eo);
  const auto result = component::optimize_design(p, ev, opt);
  fmt::print("{}", result.BriefReport(p));
  if (!o.output.empty()) {
    write_json_file(o.output, result.to_json(p, opt));
    fmt::print("written: {}\n", o.output);
  }
  return 0;
}

SOLSPACE_COMMAND({"optimize", "Find a design whose QoIs meet their requirements (NLopt), e.g. a component design", 61, [](CLI::App& sub) {
  auto o = std::make_shared<OptimizeCli>();
  sub.add_option("PROBLEM", o->problem, "problem file (TOML)")->required();
  sub.add_option("--objective", o->objective, "centre: closest to the middle of every required range; margin: largest worst margin")
      ->default_str("centre");
  std::string algs;
  for (const auto& a : component::algorithm_names()) algs += (algs.empty() ? "" : "|") + a;
  sub.add_option("--algorithm", o->algorithm, "NLopt local algorithm: " + algs)->default_str("cobyla");
  sub.add_option("--start", o->start, "named design to start from (default: reference)");
  sub.add_option("--box", o->box, "system box file: cascade its ranges into requirements first");
  add_count_option(sub, "--max-evaluations", o->max_evaluations, "evaluation budget", 2)->default_str("300");
  add_threads_option(sub, o->threads);
  sub.add_option("-o,--output", o->output, "result JSON (design, QoIs, requirements, convergence history)");
  sub.footer("Example: solspace optimize examples/rammer/rubber-mount.toml --objective centre --algorithm cobyla -o mount.json");
  return [o] { return run_optimize(*o); };
}});

struct DoeCli {
  std::string problem;
  std::size_t n = 200;
  std::string method = "lhs";
  std::uint64_t seed = 1;
  std::string box;
  unsigned threads = 0;
  std::string output;
};

int run_doe_cli(const DoeCli& o) {
  const LoadedProblem lp = load(o.problem);
  const Problem p = component_problem(lp, o.box, false);
  component::DoeOptions d;
  d.samples = o.n;
  const auto m = sampling_method_from_string(o.method);
  if (!m) throw InputError(fmt::format("--method: unknown sampling method '{}'", o.method));
  d.method = *m;
  d.seed = o.seed;
  std::string why;
  if (!d.IsValid(&why)) throw InputError("doe: " + why);
  EvaluatorOptions eo;
  eo.threads = o.threads;
  eo.progress = progress_printer("doe");
  use_cluster(eo, lp.problem);
  Evaluator ev(lp.model, eo);
  const auto r = component::run_doe(p, ev, d);
  end_progress();
  fmt::print("{}", r.admissible_table(p));
  if (!o.output.empty()) {
    write_file_atomically(o.output, samples_csv(p, r.designs, r.results, r.classes));
    const fs::path json = fs::path(o.output).replace_extension(".json");
    write_json_file(json.string(), r.to_json(p, d));
    fmt::print("written: {} (every sample) and {} (the admissible designs)\n", o.output, json.string());
  }
  return 0;
}

SOLSPACE_COMMAND({"doe", "Design of experiments: sample, evaluate, list the designs that meet the requirements", 62, [](CLI::App& sub) {
  auto o = std::make_shared<DoeCli>();
  sub.add_option("PROBLEM", o->problem, "problem file (TOML)")->required();
  add_count_option(sub, "-n", o->n, "number of samples", 1)->default_str("200");
  sub.add_option("--method", o->method, "sampling method")->default_str("lhs");
  sub.add_option("--seed", o->seed, "random seed")->default_str("1");
  sub.add_option("--box", o->box, "system box file: cascade its ranges into requirements first");
  add_threads_option(sub, o->threads);
  sub.add_option("-o,--output", o->output, "samples CSV; the admissible designs go to the .json beside it");
  sub.footer("Example: solspace doe examples/rammer/rubber-mount.toml -n 300 --box out/rammer/03-box/box.json -o doe.csv");
  return [o] { return run_doe_cli(*o); };
}});

}  // namespace
}  // namespace solspace::cli
