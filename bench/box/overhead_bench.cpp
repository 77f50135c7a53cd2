// The box optimiser's own work per exploration iteration, without the model:
// growing the box, sampling it, bookkeeping (archive, the remembered bad
// designs inside the grown box) and trimming. The model's cost comes on top;
// for the rammer (about 10 ms per design) it dominates by orders of magnitude.
//
//   build/bench/box_overhead_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>

#include "solspace/box/archive.hpp"
#include "solspace/box/growth.hpp"
#include "solspace/box/trim.hpp"
#include "solspace/core/classification.hpp"
#include "solspace/sampling/sampling.hpp"

using namespace solspace;

namespace {

// Classifies designs against the ball |x| <= r without a model (cheap), so
// that only the optimiser's own work is timed.
void classify_ball(const Matrix& x, double r, EvaluationBatch& res, ClassifiedBatch& c) {
  const auto n = static_cast<std::size_t>(x.rows());
  res.resize(n, 1);
  c.margins.resize(x.rows(), 1);
  c.classes.resize(n);
  c.worst_margin.resize(n);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const double m = (r - x.row(i).norm()) / r;
    res.values(i, 0) = x.row(i).norm();
    c.margins(i, 0) = m;
    c.worst_margin[static_cast<std::size_t>(i)] = m;
    c.classes[static_cast<std::size_t>(i)] = m >= 0 ? DesignClass::good : DesignClass::bad;
  }
}

// The state of a run in full exploration: a box whose uniform samples are
// about 80 % good (the target good fraction), half-width h from the normal
// approximation of |x|^2 (mean d h^2 / 3, deviation h^2 sqrt(4 d / 45)),
// and ten iterations' worth of earlier designs in the archive.
double half_width(std::size_t d) {
  const double dd = static_cast<double>(d);
  return std::min(0.95, std::sqrt((dd / 4.0) / (dd / 3.0 + 0.84 * std::sqrt(4.0 * dd / 45.0))));
}

struct State {
  std::size_t d, n;
  double r;
  Box space, box;
  DesignArchive archive;
  State(std::size_t d_, std::size_t n_)
      : d(d_), n(n_), r(std::sqrt(static_cast<double>(d_)) * 0.5),
        space(std::vector<double>(d_, -1.0), std::vector<double>(d_, 1.0)),
        box(std::vector<double>(d_, -half_width(d_)), std::vector<double>(d_, half_width(d_))), archive(d_, 1) {
    for (std::uint64_t k = 0; k < 10; ++k) {
      const Matrix x = sample_box(SamplingMethod::sobol, grow_box(box, space, 0.02), n, 100 + k);
      EvaluationBatch res;
      ClassifiedBatch c;
      classify_ball(x, r, res, c);
      archive.add(x, res, c);
    }
  }
};

// One batch of designs classified against the ball, split into good and bad.
struct Classified {
  DesignArchive archive;
  std::vector<std::size_t> good, bad;
  Classified(const Matrix& x, double r, std::size_t d) : archive(d, 1) {
    EvaluationBatch res;
    ClassifiedBatch c;
    classify_ball(x, r, res, c);
    archive.add(x, res, c);
    for (std::size_t i = 0; i < archive.size(); ++i) (archive.good(i) ? good : bad).push_back(i);
  }
};

void ExploreIteration(benchmark::State& st) {
  const auto d = static_cast<std::size_t>(st.range(0));
  const auto n = static_cast<std::size_t>(st.range(1));
  State s(d, n);
  TrimSettings trim;
  std::uint64_t seed = 1;
  double bad_total = 0;
  for (auto _ : st) {
    const Box grown = grow_box(s.box, s.space, 0.02);
    const Matrix x = sample_box(SamplingMethod::sobol, grown, n, seed++);
    const Classified current(x, s.r, d);
    const auto& good = current.good;
    Matrix bad_x = current.archive.designs(current.bad);
    // The remembered bad designs inside the grown box join the current ones.
    std::vector<std::size_t> old_bad;
    for (auto i : s.archive.inside(grown))
      if (!s.archive.good(i)) old_bad.push_back(i);
    Matrix all_bad(bad_x.rows() + static_cast<Eigen::Index>(old_bad.size()), static_cast<Eigen::Index>(d));
    all_bad << bad_x, s.archive.designs(old_bad);
    const TrimResult t = trim_box(grown, current.archive.designs(good), all_bad, trim);
    benchmark::DoNotOptimize(t.box);
    benchmark::DoNotOptimize(adapt_growth_rate(0.02, good.size(), n, GrowthSettings{}));
    bad_total += static_cast<double>(all_bad.rows());
  }
  st.counters["bad_per_trim"] = bad_total / static_cast<double>(st.iterations());
}

void TrimOnly(benchmark::State& st) {
  const auto d = static_cast<std::size_t>(st.range(0));
  const auto n = static_cast<std::size_t>(st.range(1));
  const auto method = static_cast<TrimMethod>(st.range(2));
  State s(d, n);
  const Box grown = grow_box(s.box, s.space, 0.02);
  const Matrix x = sample_box(SamplingMethod::sobol, grown, n, 7);
  const Classified current(x, s.r, d);
  const auto &good = current.good, &bad = current.bad;
  const Matrix g = current.archive.designs(good), b = current.archive.designs(bad);
  TrimSettings trim;
  trim.method = method;
  for (auto _ : st) benchmark::DoNotOptimize(trim_box(grown, g, b, trim).box);
  st.counters["good"] = static_cast<double>(good.size());
  st.counters["bad"] = static_cast<double>(bad.size());
  st.SetLabel(std::string(to_string(method)));
}

void Args(benchmark::internal::Benchmark* b) {
  for (int d : {2, 10, 30})
    for (int n : {100, 300, 1000}) b->Args({d, n});
}
void TrimArgs(benchmark::internal::Benchmark* b) {
  for (int m : {static_cast<int>(TrimMethod::best), static_cast<int>(TrimMethod::classic)})
    for (int d : {2, 10, 30})
      for (int n : {100, 1000}) b->Args({d, n, m});
}

}  // namespace

BENCHMARK(ExploreIteration)->Apply(Args)->ArgNames({"d", "N"})->Unit(benchmark::kMicrosecond);
BENCHMARK(TrimOnly)->Apply(TrimArgs)->ArgNames({"d", "N", "method"})->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
