// Speed of the Wh weighting on records of the size a rammer simulation
// produces (5,000 to 40,000 samples). Reported per sample in the counters.
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>

#include "solspace/vibration/hav.hpp"
#include "solspace/vibration/wh.hpp"

namespace {

using namespace solspace::vibration;

std::vector<double> record(std::size_t n, double fs) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / fs;
    x[i] = 5.0 * std::sin(2 * M_PI * 45.0 * t) + 1.5 * std::sin(2 * M_PI * 310.0 * t) + 0.2;
  }
  return x;
}

// weight_wh(signal, fs): the contract call, filter design cached per thread.
void BM_WeightWh(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const double fs = 20000.0;
  const auto x = record(n, fs);
  for (auto _ : state) {
    auto y = weight_wh(x, fs);
    benchmark::DoNotOptimize(y.data());
  }
  state.counters["time_per_sample"] = benchmark::Counter(static_cast<double>(n),
                                                       benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_WeightWh)->Arg(5000)->Arg(40000);

// In place into a caller's buffer, with a filter designed once.
void BM_WhFilterApplyInPlace(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const double fs = 20000.0;
  const WhFilter filter(fs);
  const auto x = record(n, fs);
  std::vector<double> y(n);
  for (auto _ : state) {
    filter.apply(x, y);
    benchmark::DoNotOptimize(y.data());
  }
  state.counters["time_per_sample"] = benchmark::Counter(static_cast<double>(n),
                                                       benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_WhFilterApplyInPlace)->Arg(5000)->Arg(40000);

// a_hv of two axes with a prepared analyser (no allocation of weighted signals).
void BM_HavTwoAxes(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const double fs = 20000.0;
  const HavAnalyzer analyzer(fs);
  const auto x = record(n, fs), z = record(n, fs);
  const std::vector<AxisSignal> axes = {{Axis::x, x}, {Axis::z, z}};
  for (auto _ : state) benchmark::DoNotOptimize(analyzer.analyse(axes).a_hv);
  state.counters["time_per_sample"] = benchmark::Counter(static_cast<double>(2 * n),
                                                       benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_HavTwoAxes)->Arg(5000)->Arg(40000);

// Designing the filter, and finding its accurate band (done once per rate).
void BM_WhFilterDesign(benchmark::State& state) {
  double fs = 20000.0;
  for (auto _ : state) {
    WhFilter filter(fs);
    benchmark::DoNotOptimize(filter.sections().data());
    fs = fs == 20000.0 ? 20000.5 : 20000.0;
  }
}
BENCHMARK(BM_WhFilterDesign);

void BM_WhAccurateBand(benchmark::State& state) {
  const WhFilter filter(20000.0);
  for (auto _ : state) benchmark::DoNotOptimize(wh_accurate_band(filter).high_hz);
}
BENCHMARK(BM_WhAccurateBand);

}  // namespace

BENCHMARK_MAIN();
