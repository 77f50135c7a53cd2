// Training and prediction times of the surrogates on a smooth 9-input test
// function (9 inputs like the rammer's design variables), one QoI.
//   build/bench/surrogate_bench --benchmark_filter=Gp
#include <cmath>
#include <random>

#include <benchmark/benchmark.h>

#include "solspace/surrogate/gp.hpp"
#include "solspace/surrogate/mlp.hpp"

namespace {

using namespace solspace;

double test_function(const double* x) {
  return 3 * std::sin(2.5 * x[0]) + 2 * x[1] * x[1] + 1.5 * x[2] * x[3] + std::exp(0.8 * x[4]) + 0.7 * std::cos(3 * x[5] * x[6]) +
         x[7] + 0.1 * x[8] + 1.0 / (0.3 + x[0] * x[1]);
}

struct Data {
  Eigen::MatrixXd X;
  Eigen::VectorXd y;  // z-scored
};

Data make_data(Eigen::Index n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Data d{Eigen::MatrixXd(n, 9), Eigen::VectorXd(n)};
  for (Eigen::Index i = 0; i < n; ++i) {
    double x[9];
    for (int k = 0; k < 9; ++k) x[k] = d.X(i, k) = u(rng);
    d.y[i] = test_function(x);
  }
  const double mean = d.y.mean();
  const double sd = std::sqrt((d.y.array() - mean).square().sum() / static_cast<double>(n - 1));
  d.y = (d.y.array() - mean) / sd;
  return d;
}

// Test RMSE on 2000 fresh points, in units of the output's standard deviation.
template <typename Predict>
double test_rmse(Predict&& predict) {
  const Data t = make_data(2000, 99);
  Eigen::VectorXd p = predict(t.X);
  return std::sqrt((p - t.y).squaredNorm() / static_cast<double>(t.y.size()));
}

void BM_GpFit(benchmark::State& state) {
  const Data d = make_data(state.range(0), 1);
  GpOptions o;
  o.fit_points = static_cast<std::size_t>(state.range(1));
  GpFit fit;
  for (auto _ : state) fit = fit_gp(d.X, d.y, o);
  state.counters["evaluations"] = fit.summary.evaluations;
  state.counters["rmse_sd"] = test_rmse([&](const Eigen::MatrixXd& X) {
    Eigen::VectorXd m;
    fit.gp.predict(X, m);
    return m;
  });
}
// n training points, hyperparameters on at most fit_points (0: all).
BENCHMARK(BM_GpFit)->Args({500, 500})->Args({1000, 500})->Args({1000, 0})->Args({2000, 500})->Args({5000, 500})
    ->Unit(benchmark::kSecond)->Iterations(1);

void BM_GpPredict(benchmark::State& state) {
  const Data d = make_data(state.range(0), 1);
  GpHyperparameters h{std::vector<double>(9, 0.5), 1e-6};
  const auto gp = GaussianProcess::condition(GpKernel::matern52, GpMean::constant, d.X, d.y, h);
  const Data t = make_data(1000, 2);
  const bool with_sd = state.range(1) != 0;
  Eigen::VectorXd m, s;
  gp.predict(t.X.topRows(1), m, with_sd ? &s : nullptr);  // the factor is built outside the timing
  for (auto _ : state) gp.predict(t.X, m, with_sd ? &s : nullptr);
  state.SetItemsProcessed(state.iterations() * t.X.rows());
}
// n training points, 0: mean only, 1: mean and sd; items are predicted designs.
BENCHMARK(BM_GpPredict)->Args({1000, 0})->Args({1000, 1})->Args({5000, 0})->Args({5000, 1})->Unit(benchmark::kMillisecond);

// One design per call, as a worst-case search asks: n training points, 0: mean only, 1: with sd.
void BM_GpPredictOne(benchmark::State& state) {
  const Data d = make_data(state.range(0), 1);
  GpHyperparameters h{std::vector<double>(9, 0.5), 1e-6};
  const auto gp = GaussianProcess::condition(GpKernel::matern52, GpMean::constant, d.X, d.y, h);
  const Data t = make_data(64, 2);
  const bool with_sd = state.range(1) != 0;
  Eigen::VectorXd m, s;
  Eigen::Index i = 0;
  for (auto _ : state) {
    gp.predict(t.X.row(i), m, with_sd ? &s : nullptr);
    i = (i + 1) % t.X.rows();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_GpPredictOne)->Args({1000, 0})->Args({1000, 1})->Unit(benchmark::kMicrosecond);

void BM_GpCondition(benchmark::State& state) {
  const Data d = make_data(state.range(0), 1);
  GpHyperparameters h{std::vector<double>(9, 0.5), 1e-6};
  for (auto _ : state) benchmark::DoNotOptimize(GaussianProcess::condition(GpKernel::matern52, GpMean::constant, d.X, d.y, h));
}
// One Cholesky factorisation of n points: the cost of loading a GP file and of its final fit.
BENCHMARK(BM_GpCondition)->Arg(1000)->Arg(2000)->Arg(5000)->Unit(benchmark::kSecond)->Iterations(1);

void BM_MlpTrain(benchmark::State& state) {
  const Data d = make_data(state.range(0), 1);
  MlpOptions o;
  o.solver = state.range(1) ? MlpSolver::adam : MlpSolver::lbfgs;
  if (o.solver == MlpSolver::adam) {
    o.learning_rate = 3e-3;
    o.patience = 100;
    o.max_iterations = 2000;
  }
  MlpFit fit;
  for (auto _ : state) fit = train_mlp(d.X, d.y, o);
  state.counters["evaluations"] = fit.summary.evaluations;
  state.counters["rmse_sd"] = test_rmse([&](const Eigen::MatrixXd& X) {
    Eigen::VectorXd p(X.rows());
    std::vector<double> x(9);
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      for (int k = 0; k < 9; ++k) x[static_cast<std::size_t>(k)] = X(i, k);
      p[i] = fit.network.predict(x);
    }
    return p;
  });
}
// n training points, 0: L-BFGS, 1: Adam; default 32-32 tanh network, 2 restarts.
BENCHMARK(BM_MlpTrain)->Args({1000, 0})->Args({1000, 1})->Args({5000, 0})->Unit(benchmark::kSecond)->Iterations(1);

void BM_MlpPredict(benchmark::State& state) {
  const Data d = make_data(200, 1);
  MlpOptions o;
  o.max_iterations = 50;
  o.restarts = 1;
  const auto net = train_mlp(d.X, d.y, o).network;
  const Data t = make_data(1000, 2);
  std::vector<double> x(9);
  for (auto _ : state) {
    double s = 0.0;
    for (Eigen::Index i = 0; i < t.X.rows(); ++i) {
      for (int k = 0; k < 9; ++k) x[static_cast<std::size_t>(k)] = t.X(i, k);
      s += net.predict(x);
    }
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations() * t.X.rows());
}
BENCHMARK(BM_MlpPredict)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
