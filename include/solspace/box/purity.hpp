#pragma once
// The purity statement of a box. With m good designs among N drawn uniformly
// in the box, the good fraction a has the posterior Beta(m+1, N-m+1) under a
// uniform prior. The box meets the statement when P(a >= target) >= confidence;
// the lower bound is the value a_L with P(a >= a_L) = confidence.
#include <cstddef>

namespace solspace {

// The regularized incomplete beta function I_x(a, b) = P(X <= x) for
// X ~ Beta(a, b); a, b > 0, 0 <= x <= 1 (continued fraction, Lentz's method).
double regularized_incomplete_beta(double a, double b, double x);
// The x with I_x(a, b) = p, 0 <= p <= 1 (bisection to full double precision).
double inverse_regularized_incomplete_beta(double a, double b, double p);

struct PurityStatement {
  std::size_t samples = 0;   // N: uniform samples in the final box, not used to shape it
  std::size_t good = 0;      // m
  double target = 0.99;      // a_target
  double confidence = 0.95;  // C
  double probability = 0.0;  // P(a >= target)
  double lower_bound = 0.0;  // one-sided lower bound of a at the confidence
  // The level P(a >= target) must reach: the confidence, or more when this is
  // one of several boxes tested in turn (see required_probability()).
  double required = 0.95;
  std::size_t boxes_tested = 0;  // 0: a box on its own; k >= 1: the k-th box of a sequence

  bool holds() const { return samples > 0 && probability >= required; }
  double good_fraction() const { return samples ? static_cast<double>(good) / static_cast<double>(samples) : 0.0; }
};

// The statement for a box on its own (boxes_tested = 0: required =
// confidence) or for the k-th box an optimiser tests (required_probability()).
PurityStatement purity_statement(std::size_t good, std::size_t samples, double target, double confidence,
                                 std::size_t boxes_tested = 0);

// An optimiser tests boxes in turn (trimming after each failed test) and
// stops at the first that passes; testing every box at the confidence C
// would accept a box below target more often than 1 - C. Spending the error
// 1 - C over the sequence, the k-th box must reach
//   P(a >= target) >= 1 - (1 - C) * 6 / (pi^2 k^2),
// so that the chance of accepting any box whose good fraction is below the
// target stays below 1 - C overall (the sum over k of 6 / (pi^2 k^2) is 1).
// Every box tested counts, also one given up before its sample reached the
// all-good size of its level: its sequential test ran and failed on the way.
double required_probability(double confidence, std::size_t boxes_tested);

// The smallest N for which N good designs out of N meet the statement:
// target^(N+1) <= 1 - confidence.
std::size_t samples_for_statement(double target, double confidence);

}  // namespace solspace
