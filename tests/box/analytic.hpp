#pragma once
// The analytic truth of the box problems in examples/: the crash problem and
// the linear and ball benchmarks, whose largest fully good boxes are derived
// in their problem files.
#include <cmath>
#include <string>
#include <vector>

#include "solspace/box/verify.hpp"
#include "solspace/core/box.hpp"
#include "solspace/core/problem.hpp"
#include "solspace/models/evaluator.hpp"

namespace solspace::test {

inline EvaluatorOptions threads(unsigned n) {
  EvaluatorOptions o;
  o.threads = n;
  return o;
}

// The good fraction of a fresh Monte Carlo sample of `box` on the model (no search).
inline double sampled_purity(const Problem& problem, const Model& model, const Box& box, std::size_t n, std::uint64_t seed) {
  Evaluator ev(model, threads(1));
  VerifyOptions v;
  v.samples = n;
  v.method = SamplingMethod::monte_carlo;
  v.seed = seed;
  v.worst_case_search = false;
  return verify_box(problem, ev, box, v).good_fraction();
}

inline std::string example(const std::string& name) {
  return std::string(SOLSPACE_SOURCE_DIR) + "/examples/" + name + "/problem.toml";
}

// Crash (in N): E_rem = 1/2 m v0^2 - 0.3 (F1 + F2) <= 0, F2 / m <= 32 g, F1 <= F2.
inline bool crash_good(double f1, double f2) {
  return 0.5 * 2000 * 15.6 * 15.6 - 0.3 * (f1 + f2) <= 0 && f2 / 2000 <= 32 * 9.81 && f1 - f2 <= 0;
}
// The analytic optimum: F1 in [294.48, 516.72] kN, F2 in [516.72, 627.84] kN.
inline double crash_optimal_area() { return (516.72e3 - 294.48e3) * (627.84e3 - 516.72e3); }

// linear-<d>d: sum_i a_i x_i <= 0.75 d, a_i = 1 + (i-1)/(d-1), on [0,1]^d;
// optimum [0, 0.75 / a_i]. The worst corner is the upper one.
inline double linear_a(std::size_t i, std::size_t d) { return 1.0 + static_cast<double>(i) / static_cast<double>(d - 1); }
inline double linear_worst_margin(const Box& b) {
  const std::size_t d = b.dims();
  double s = 0;
  for (std::size_t i = 0; i < d; ++i) s += linear_a(i, d) * b.upper(i);
  const double c = 0.75 * static_cast<double>(d);
  return (c - s) / c;
}
inline double linear_log_optimal_volume(std::size_t d) {
  double v = 0;
  for (std::size_t i = 0; i < d; ++i) v += std::log(0.75 / linear_a(i, d));
  return v;
}

// ball-<d>d: |x - c| <= 0.5 sqrt(d), c_i = +0.2 (odd i, 1-based) or -0.2, in
// [-1,1]^d; optimum c +- 0.5 (volume 1). The worst corner is the farthest from c.
inline double ball_c(std::size_t i) { return i % 2 == 0 ? 0.2 : -0.2; }
inline double ball_worst_margin(const Box& b) {
  const double r = 0.5 * std::sqrt(static_cast<double>(b.dims()));
  double far2 = 0;
  for (std::size_t i = 0; i < b.dims(); ++i) {
    const double f = std::max(std::fabs(b.lower(i) - ball_c(i)), std::fabs(b.upper(i) - ball_c(i)));
    far2 += f * f;
  }
  return (r - std::sqrt(far2)) / r;
}

// (volume / optimal volume)^(1/d).
inline double edge_ratio(const Box& b, double log_optimal_volume) {
  return std::exp((b.log_volume() - log_optimal_volume) / static_cast<double>(b.dims()));
}

}  // namespace solspace::test
