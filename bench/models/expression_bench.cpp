// Throughput of the expression model on crash2d, in designs per second,
// through the Evaluator (the path every algorithm takes) on 1 and 2 threads,
// and of the bare model on the calling thread.
#include <benchmark/benchmark.h>

#include "solspace/models/evaluator.hpp"
#include "solspace/problem/load.hpp"
#include "solspace/sampling/sampling.hpp"

namespace {

const solspace::LoadedProblem& crash() {
  static const auto lp = solspace::load_problem(std::string(SOLSPACE_SOURCE_DIR) + "/examples/crash2d/problem.toml");
  return lp;
}

void BM_ExpressionEvaluator(benchmark::State& state) {
  const auto& lp = crash();
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto x = solspace::sample_box(solspace::SamplingMethod::monte_carlo, lp.problem.design_space(), n, 1);
  solspace::EvaluatorOptions o;
  o.threads = static_cast<unsigned>(state.range(1));
  solspace::Evaluator ev(lp.model, o);
  for (auto _ : state) {
    auto r = ev.evaluate(x);
    benchmark::DoNotOptimize(r.values.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(n));
  state.counters["threads"] = static_cast<double>(o.threads);
}
BENCHMARK(BM_ExpressionEvaluator)->Args({100000, 1})->Args({100000, 2})->Args({1000000, 1})->Args({1000000, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ExpressionModelBare(benchmark::State& state) {
  const auto& lp = crash();
  const auto n = static_cast<std::size_t>(state.range(0));
  const auto x = solspace::sample_box(solspace::SamplingMethod::monte_carlo, lp.problem.design_space(), n, 1);
  solspace::EvaluationBatch out;
  out.resize(n, lp.model.outputs());
  for (auto _ : state) {
    lp.model.evaluate(x, out);
    benchmark::DoNotOptimize(out.values.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(n));
}
BENCHMARK(BM_ExpressionModelBare)->Arg(4096)->Arg(100000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
