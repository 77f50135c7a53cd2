// Wall time of one full rammer evaluation (static and dynamic load case) on
// one core, for the designs of examples/rammer/problem.toml.
//
//   build/bench/rammer_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>

#include "solspace/models/evaluator.hpp"
#include "solspace/problem/load.hpp"
#include "solspace/rammer/rammer_model.hpp"
#include "solspace/sampling/sampling.hpp"

namespace {

const solspace::LoadedProblem& problem() {
  static const solspace::LoadedProblem lp =
      solspace::load_problem(std::string(SOLSPACE_SOURCE_DIR) + "/examples/rammer/problem.toml");
  return lp;
}

const solspace::rammer::RammerModel& model() { return *problem().model.extract<solspace::rammer::RammerModel>(); }

void evaluate(benchmark::State& state, const char* design) {
  const auto* d = problem().problem.find_design(design);
  for (auto _ : state) {
    auto e = model().evaluate_design(d->values);
    if (!e.ok) state.SkipWithError(e.failure.c_str());
    benchmark::DoNotOptimize(e.outputs.data());
  }
}

// The full evaluation as `solspace evaluate` and `sample` run it.
void BM_RammerEvaluation(benchmark::State& state, const char* design) { evaluate(state, design); }
BENCHMARK_CAPTURE(BM_RammerEvaluation, reference, "reference")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RammerEvaluation, final, "final")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RammerEvaluation, layout3, "layout3")->Unit(benchmark::kMillisecond);

void BM_RammerStaticCase(benchmark::State& state) {
  const solspace::rammer::RammerParameters p = model().parameters();
  for (auto _ : state) benchmark::DoNotOptimize(solspace::rammer::solve_static_case(p).theta);
}
BENCHMARK(BM_RammerStaticCase)->Unit(benchmark::kMicrosecond);

// What `solspace sample examples/rammer/problem.toml -n 1000` does on 2 threads
// (Sobol designs in Table 2's box): designs per second in the counter.
void BM_RammerSample1000TwoThreads(benchmark::State& state) {
  const solspace::Problem& p = problem().problem;
  const solspace::Matrix x = solspace::sample_box(solspace::SamplingMethod::sobol, p.design_space(), 1000, 1);
  solspace::EvaluatorOptions o;
  o.threads = 2;
  solspace::Evaluator ev(problem().model, o);
  std::size_t failed = 0;
  for (auto _ : state) {
    const solspace::EvaluationBatch r = ev.evaluate(x);
    failed = r.failures();
  }
  state.counters["designs/s"] = benchmark::Counter(1000.0, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["failed"] = static_cast<double>(failed);
}
BENCHMARK(BM_RammerSample1000TwoThreads)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
