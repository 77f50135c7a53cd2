// The Beta purity bound against closed forms and against Boost.Math's
// independent implementation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <boost/math/special_functions/beta.hpp>

#include "solspace/box/purity.hpp"

using namespace solspace;

TEST(Purity, IncompleteBetaMatchesClosedForms) {
  for (double x : {1e-6, 0.01, 0.3, 0.5, 0.77, 0.99, 0.999999}) {
    for (double a : {0.5, 1.0, 2.0, 7.0, 101.0, 3000.0}) {
      // I_x(a, 1) = x^a and I_x(1, b) = 1 - (1 - x)^b.
      EXPECT_NEAR(regularized_incomplete_beta(a, 1.0, x), std::pow(x, a), 1e-13 + 1e-12 * std::pow(x, a)) << a << " " << x;
      EXPECT_NEAR(regularized_incomplete_beta(1.0, a, x), 1.0 - std::pow(1.0 - x, a), 1e-12) << a << " " << x;
      // Symmetry: I_x(a, b) = 1 - I_{1-x}(b, a).
      EXPECT_NEAR(regularized_incomplete_beta(a, 3.5, x), 1.0 - regularized_incomplete_beta(3.5, a, 1.0 - x), 1e-12);
    }
  }
  // I_{1/2}(a, a) = 1/2; I_x(2, 2) = 3x^2 - 2x^3.
  // (For large a the prefactor's lgamma differences limit the accuracy to about 1e-15 a.)
  for (double a : {0.7, 3.0, 50.0, 2500.0}) EXPECT_NEAR(regularized_incomplete_beta(a, a, 0.5), 0.5, 1e-12 + 1e-15 * a);
  for (double x : {0.1, 0.4, 0.9}) EXPECT_NEAR(regularized_incomplete_beta(2.0, 2.0, x), 3 * x * x - 2 * x * x * x, 1e-14);
  EXPECT_EQ(regularized_incomplete_beta(3.0, 4.0, 0.0), 0.0);
  EXPECT_EQ(regularized_incomplete_beta(3.0, 4.0, 1.0), 1.0);
}

TEST(Purity, IncompleteBetaAgreesWithBoost) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    // The statement's arguments: a = m + 1, b = N - m + 1 up to N = 100 000.
    const double n = std::floor(std::pow(10.0, 5.0 * u(rng)));
    const double m = std::floor(u(rng) * (n + 1));
    const double a = m + 1, b = n - m + 1;
    const double x = u(rng);
    const double ours = regularized_incomplete_beta(a, b, x);
    const double theirs = boost::math::ibeta(a, b, x);
    EXPECT_NEAR(ours, theirs, 1e-10 + 1e-9 * theirs) << "a=" << a << " b=" << b << " x=" << x;
  }
}

TEST(Purity, InverseRoundTrips) {
  for (double a : {1.0, 12.0, 299.0, 99001.0})
    for (double b : {1.0, 2.0, 40.0, 1001.0})
      for (double p : {1e-9, 0.05, 0.5, 0.95}) {
        const double x = inverse_regularized_incomplete_beta(a, b, p);
        EXPECT_NEAR(regularized_incomplete_beta(a, b, x), p, 1e-10) << a << " " << b << " " << p;
        EXPECT_NEAR(x, boost::math::ibeta_inv(a, b, p), 1e-9) << a << " " << b << " " << p;
      }
}

TEST(Purity, AllGoodStatementHasTheClosedForm) {
  // m = N: the posterior is Beta(N + 1, 1), P(a >= t) = 1 - t^(N+1), and the
  // lower bound at C is (1 - C)^(1/(N+1)).
  const PurityStatement s = purity_statement(100, 100, 0.99, 0.95);
  EXPECT_NEAR(s.lower_bound, std::pow(0.05, 1.0 / 101.0), 1e-12);
  EXPECT_GT(s.lower_bound, 0.970);  // the example: 100 of 100 good gives a > 0.970 at 95 %
  EXPECT_LT(s.lower_bound, 0.971);
  EXPECT_NEAR(s.probability, 1.0 - std::pow(0.99, 101.0), 1e-12);
  EXPECT_FALSE(s.holds());  // 100 samples cannot show 99 % at 95 %
  EXPECT_EQ(s.good_fraction(), 1.0);
}

TEST(Purity, SamplesForStatementIsTheSmallestThatHolds) {
  // 0.99^299 = 0.0495 <= 0.05 < 0.99^298 = 0.0500.
  EXPECT_EQ(samples_for_statement(0.99, 0.95), 298U);
  for (double t : {0.9, 0.99, 0.999})
    for (double c : {0.5, 0.9, 0.95, 0.999}) {
      const std::size_t n = samples_for_statement(t, c);
      EXPECT_TRUE(purity_statement(n, n, t, c).holds()) << t << " " << c;
      EXPECT_FALSE(purity_statement(n - 1, n - 1, t, c).holds()) << t << " " << c;
    }
}

TEST(Purity, BadSamplesLowerTheStatement) {
  const PurityStatement all = purity_statement(1000, 1000, 0.99, 0.95);
  const PurityStatement some = purity_statement(995, 1000, 0.99, 0.95);
  EXPECT_LT(some.probability, all.probability);
  EXPECT_LT(some.lower_bound, all.lower_bound);
  // The posterior mean (m+1)/(N+2) lies above the 95 % lower bound.
  EXPECT_LT(some.lower_bound, 996.0 / 1002.0);
  // P(a >= 0.99) is the upper tail of Beta(996, 6).
  EXPECT_NEAR(some.probability, boost::math::ibetac(996.0, 6.0, 0.99), 1e-10);
  EXPECT_FALSE(some.holds());  // 0.934: 5 bad of 1000 are not quite enough at 95 %
  EXPECT_TRUE(purity_statement(997, 1000, 0.99, 0.95).holds());
  EXPECT_FALSE(purity_statement(980, 1000, 0.99, 0.95).holds());
}

TEST(Purity, SequentialTestsSpendTheErrorOverTheBoxes) {
  // sum_k 6/(pi^2 k^2) = 1: the levels' error shares add up to 1 - C.
  double spent = 0.0;
  for (std::size_t k = 1; k <= 100000; ++k) spent += 1.0 - required_probability(0.95, k);
  EXPECT_NEAR(spent, 0.05, 1e-6);
  EXPECT_GT(required_probability(0.95, 1), 0.95);
  EXPECT_GT(required_probability(0.95, 2), required_probability(0.95, 1));
  const PurityStatement first = purity_statement(298, 298, 0.99, 0.95, 1);
  EXPECT_FALSE(first.holds());  // 298 suffice for one box on its own, not for the first of a sequence
  EXPECT_TRUE(purity_statement(298, 298, 0.99, 0.95).holds());
  EXPECT_EQ(first.required, required_probability(0.95, 1));
}
