// The quality of the boxes on the analytic benchmarks and the crash problem,
// per problem, mode and algorithm variant, over five seeds: edge ratio
// (volume / optimal volume)^(1/d), verified purity (100 000 fresh Monte Carlo
// samples), evaluations and wall time per box (one thread); the frugal mode
// counts true evaluations. The variants
// switch single improvements off, to measure what each buys.
//
//   build/bench/box_quality_bench --benchmark_counters_tabular=true
//   build/bench/box_quality_bench --benchmark_filter='/default' ...
#include <benchmark/benchmark.h>

#include <chrono>
#include <functional>
#include <string>

#include "analytic.hpp"
#include "solspace/box/optimizer.hpp"
#include "solspace/box/verify.hpp"
#include "solspace/frugal/frugal_box.hpp"
#include "solspace/problem/load.hpp"

using namespace solspace;

namespace {

struct Variant {
  const char* name;
  std::function<void(BoxOptions&)> apply;
};

const Variant kVariants[] = {
    {"default", [](BoxOptions&) {}},
    {"classic-trim", [](BoxOptions& o) { o.trim = TrimMethod::classic; }},
    {"no-memory", [](BoxOptions& o) { o.remember_bad_samples = false; }},
    {"no-rollback", [](BoxOptions& o) { o.overshoot_fraction = 0.0; }},
    {"no-slope-trim", [](BoxOptions& o) { o.slope_trim = false; }},
    {"no-quick-search", [](BoxOptions& o) { o.quick_searches = false; }},
    {"no-refine", [](BoxOptions& o) { o.refine = false; }},
};

// log of the optimal volume; edge ratio from it.
double log_optimal_volume(const std::string& problem, std::size_t d) {
  if (problem == "crash2d") return std::log(test::crash_optimal_area());
  if (problem.rfind("linear", 0) == 0) return test::linear_log_optimal_volume(d);
  return 0.0;  // the ball's optimal cube has volume 1
}

void Quality(benchmark::State& st, std::string problem, BoxMode mode, const Variant* variant) {
  const LoadedProblem lp = load_problem(test::example(problem));
  const std::size_t d = lp.problem.dims();
  const double log_opt = log_optimal_volume(problem, d);
  double ratio_sum = 0, ratio_min = 1e300, purity_min = 1, evals_sum = 0, evals_max = 0, certified = 0, converged = 0,
         seconds = 0;
  const int seeds = 5;
  for (auto _ : st) {
    for (int seed = 1; seed <= seeds; ++seed) {
      EvaluatorOptions eo;
      eo.threads = 1;
      Evaluator ev(lp.model, eo);
      BoxOptions o;
      o.mode = mode;
      o.seed = static_cast<std::uint64_t>(seed);
      variant->apply(o);
      const auto t0 = std::chrono::steady_clock::now();
      const BoxResult r = compute_box(lp.problem, ev, o);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      VerifyOptions v;
      v.samples = 100000;
      v.method = SamplingMethod::monte_carlo;
      v.seed = 1000 + static_cast<std::uint64_t>(seed);
      v.worst_case_search = false;
      Evaluator check(lp.model, eo);
      const double purity = verify_box(lp.problem, check, r.box, v).good_fraction();
      const double ratio = std::exp((r.box.log_volume() - log_opt) / static_cast<double>(d));
      ratio_sum += ratio;
      ratio_min = std::min(ratio_min, ratio);
      purity_min = std::min(purity_min, purity);
      evals_sum += static_cast<double>(r.evaluations);
      evals_max = std::max(evals_max, static_cast<double>(r.evaluations));
      certified += r.certified ? 1 : 0;
      converged += r.converged ? 1 : 0;
    }
  }
  st.counters["edge_ratio"] = ratio_sum / seeds;
  st.counters["edge_min"] = ratio_min;
  st.counters["purity_min"] = purity_min;
  st.counters["evals"] = evals_sum / seeds;
  st.counters["evals_max"] = evals_max;
  st.counters["certified"] = certified;
  st.counters["converged"] = converged;
  st.counters["s_per_box"] = seconds / seeds;
}

const bool registered = [] {
  for (const char* p : {"crash2d", "linear-2d", "ball-2d", "linear-10d", "ball-10d", "linear-30d", "ball-30d"})
    for (BoxMode mode : {BoxMode::certified, BoxMode::probabilistic, BoxMode::frugal})
      for (const Variant& v : kVariants) {
        const std::string name = std::string(v.name);
        if (mode == BoxMode::frugal && name != "default") continue;
        if (mode == BoxMode::probabilistic && (name == "no-slope-trim" || name == "no-refine" || name == "no-quick-search")) continue;
        benchmark::RegisterBenchmark((std::string(p) + "/" + std::string(to_string(mode)) + "/" + name).c_str(), Quality,
                                     std::string(p), mode, &v)
            ->Iterations(1)
            ->Unit(benchmark::kSecond);
      }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
