// solspace sample PROBLEM.toml -n N [--method ...] [--seed S] [--box BOX.json] [--threads T] -o SAMPLES.csv
#include <chrono>

#include <fmt/format.h>

#include "command.hpp"
#include "common.hpp"
#include "solspace/core/box_file.hpp"
#include "solspace/core/toml_reader.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/files.hpp"
#include "solspace/core/samples.hpp"
#include "solspace/sampling/sampling.hpp"

namespace solspace::cli {
namespace {

struct SampleOptions {
  std::string problem;
  std::size_t n = 0;
  std::string method = "sobol";
  std::uint64_t seed = 1;
  std::string box;
  unsigned threads = 0;
  std::string output;
  std::string store;
};

int run_sample(const SampleOptions& o) {
  const LoadedProblem lp = load(o.problem);
  const Problem& p = lp.problem;
  const auto method = sampling_method_from_string(o.method);
  if (!method) {
    const std::string list = join_names(sampling_method_names());
    throw InputError(fmt::format("--method: unknown sampling method '{}'; choose one of: {}", o.method, list));
  }
  const Box space = o.box.empty() ? p.design_space() : read_box_file(p, o.box);

  const auto t0 = std::chrono::steady_clock::now();
  const Matrix x = sample_box(*method, space, o.n, o.seed);
  Evaluator ev(lp.model, command_evaluator_options(lp, o.threads, o.store, progress_printer("sample")));
  const auto t_eval = std::chrono::steady_clock::now();
  const EvaluationBatch r = ev.evaluate(x);
  const double eval_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_eval).count();
  end_progress();
  const ClassifiedBatch c = classify(p, r);
  write_file_atomically(o.output, samples_csv(p, x, r, c));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::string on = ev.remote() ? fmt::format("{} evaluating MPI ranks", ranks() - 1)
                                     : fmt::format("{} thread{}", ev.threads(), ev.threads() == 1 ? "" : "s");
  fmt::print("{} designs ({}, seed {}{}): {} good, {} bad, {} failed; {:.4g} evaluations/s on {}; wall time {:.3g} s -> {}{}\n",
             o.n, to_string(*method), o.seed, o.box.empty() ? "" : ", in " + o.box, c.count(DesignClass::good),
             c.count(DesignClass::bad), c.count(DesignClass::failed), static_cast<double>(o.n) / std::max(eval_s, 1e-9), on,
             wall, o.output, store_note(ev));
  return 0;
}

SOLSPACE_COMMAND({"sample", "Sample the design space (or a box), evaluate and classify every design", 30, [](CLI::App& sub) {
  auto o = std::make_shared<SampleOptions>();
  sub.add_option("PROBLEM", o->problem, "problem file (TOML)")->required();
  add_count_option(sub, "-n", o->n, "number of designs", 1)->required();
  std::string methods;
  for (const auto& m : sampling_method_names()) methods += (methods.empty() ? "" : "|") + m;
  sub.add_option("--method", o->method, "sampling method: " + methods)->default_str("sobol");
  sub.add_option("--seed", o->seed, "random seed")->default_str("1");
  sub.add_option("--box", o->box, "sample inside this box (a box JSON file) instead of the design space");
  add_threads_option(sub, o->threads);
  add_store_option(sub, o->store);
  sub.add_option("-o,--output", o->output, "samples CSV to write")->required();
  sub.footer("Example: solspace sample examples/crash2d/problem.toml -n 1000 --method lhs --seed 7 -o samples.csv\n"
             "The CSV has the columns id, each variable, each QoI, good, violated, status, error.");
  return [o] { return run_sample(*o); };
}});

}  // namespace
}  // namespace solspace::cli
