#include "solspace/box/purity.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace solspace {
namespace {

// The continued fraction of I_x(a, b) (without its prefactor), evaluated with
// the modified Lentz method. Converges quickly for x < (a + 1) / (a + b + 2).
double beta_continued_fraction(double a, double b, double x) {
  constexpr double tiny = 1e-300;
  constexpr double eps = 1e-16;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::fabs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 100000; ++m) {
    const double m2 = 2.0 * m;
    // even step: d_{2m} = m (b - m) x / ((a + 2m - 1)(a + 2m))
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    // odd step: d_{2m+1} = -(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1))
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < eps) return h;
  }
  return h;  // not reached for the arguments solspace uses (a, b <= a few million)
}

}  // namespace

double regularized_incomplete_beta(double a, double b, double x) {
  if (!(a > 0.0) || !(b > 0.0)) throw std::invalid_argument("regularized_incomplete_beta: a and b must be positive");
  if (!(x >= 0.0 && x <= 1.0)) throw std::invalid_argument("regularized_incomplete_beta: x must lie in [0, 1]");
  if (x == 0.0) return 0.0;
  if (x == 1.0) return 1.0;
  const double log_front = a * std::log(x) + b * std::log1p(-x) - (std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b));
  if (x < (a + 1.0) / (a + b + 2.0)) return std::exp(log_front) * beta_continued_fraction(a, b, x) / a;
  return 1.0 - std::exp(log_front) * beta_continued_fraction(b, a, 1.0 - x) / b;
}

double inverse_regularized_incomplete_beta(double a, double b, double p) {
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("inverse_regularized_incomplete_beta: p must lie in [0, 1]");
  if (p == 0.0) return 0.0;
  if (p == 1.0) return 1.0;
  double lo = 0.0, hi = 1.0;
  // I_x is increasing in x; bisect until the interval stops shrinking.
  for (int i = 0; i < 1100; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (regularized_incomplete_beta(a, b, mid) < p) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

double required_probability(double confidence, std::size_t k) {
  if (k == 0) throw std::invalid_argument("required_probability: boxes are counted from 1");
  const double kd = static_cast<double>(k);
  return 1.0 - (1.0 - confidence) * 6.0 / (M_PI * M_PI * kd * kd);
}

PurityStatement purity_statement(std::size_t good, std::size_t samples, double target, double confidence,
                                 std::size_t boxes_tested) {
  if (good > samples) throw std::invalid_argument("purity_statement: more good designs than samples");
  PurityStatement s;
  s.samples = samples;
  s.good = good;
  s.target = target;
  s.confidence = confidence;
  s.boxes_tested = boxes_tested;
  s.required = boxes_tested > 0 ? required_probability(confidence, boxes_tested) : confidence;
  const double a = static_cast<double>(good) + 1.0;
  const double b = static_cast<double>(samples - good) + 1.0;
  s.probability = 1.0 - regularized_incomplete_beta(a, b, target);
  s.lower_bound = inverse_regularized_incomplete_beta(a, b, 1.0 - confidence);
  return s;
}

std::size_t samples_for_statement(double target, double confidence) {
  if (!(target > 0.0 && target < 1.0) || !(confidence > 0.0 && confidence < 1.0))
    throw std::invalid_argument("samples_for_statement: target and confidence must lie in (0, 1)");
  // N good of N: P(a >= target) = 1 - target^(N+1).
  auto n = static_cast<std::size_t>(std::ceil(std::log(1.0 - confidence) / std::log(target) - 1.0));
  while (n > 0 && 1.0 - std::pow(target, static_cast<double>(n)) >= confidence) --n;       // guard rounding
  while (1.0 - std::pow(target, static_cast<double>(n + 1)) < confidence) ++n;
  return n;
}

}  // namespace solspace
