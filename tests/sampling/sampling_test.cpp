#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "solspace/sampling/sampling.hpp"

using namespace solspace;

namespace {
const SamplingMethod kAll[] = {SamplingMethod::monte_carlo, SamplingMethod::latin_hypercube, SamplingMethod::sobol,
                               SamplingMethod::sobol_shift, SamplingMethod::sobol_plain};
}

TEST(Sampling, NamesRoundTrip) {
  for (auto m : kAll) EXPECT_EQ(sampling_method_from_string(to_string(m)).value(), m);
  EXPECT_FALSE(sampling_method_from_string("halton").has_value());
}

TEST(Sampling, SameSeedSamePointsOtherSeedOtherPoints) {
  for (auto m : kAll) {
    const Matrix a = sample_unit(m, 3, 64, 11);
    const Matrix b = sample_unit(m, 3, 64, 11);
    EXPECT_EQ(a, b) << to_string(m);
    if (m != SamplingMethod::sobol_plain) {
      const Matrix c = sample_unit(m, 3, 64, 12);
      EXPECT_NE(a, c) << to_string(m);
    }
  }
}

TEST(Sampling, PointsStayInsideTheBox) {
  const Box box({-1.0, 100.0, 1e5}, {1.0, 100.5, 1e6});
  for (auto m : kAll) {
    const Matrix x = sample_box(m, box, 500, 5);
    for (Eigen::Index i = 0; i < x.rows(); ++i) EXPECT_TRUE(box.contains(row_span(x, i))) << to_string(m);
  }
}

TEST(Sampling, LatinHypercubeHasExactlyOnePointPerStratum) {
  const std::size_t n = 1000;
  const Box box({1e5, 1e5, -3.0, 0.0, 7.0}, {1e6, 1e6, 3.0, 1e-3, 7.5});
  const Matrix x = sample_box(SamplingMethod::latin_hypercube, box, n, 42);
  for (std::size_t j = 0; j < box.dims(); ++j) {
    std::vector<int> count(n, 0);
    for (Eigen::Index i = 0; i < x.rows(); ++i) {
      const double u = (x(i, static_cast<Eigen::Index>(j)) - box.lower(j)) / box.width(j);
      const auto k = static_cast<std::size_t>(std::floor(u * static_cast<double>(n)));
      ASSERT_LT(k, n);
      ++count[k];
    }
    for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(count[k], 1) << "variable " << j << " stratum " << k;
  }
}

TEST(Sampling, PlainSobolMatchesTheKnownSequence) {
  // The first points of the Sobol' sequence in two dimensions (Joe & Kuo), after 0.
  const Matrix x = sample_unit(SamplingMethod::sobol_plain, 2, 4, 0);
  const double expected[4][2] = {{0.5, 0.5}, {0.75, 0.25}, {0.25, 0.75}, {0.375, 0.375}};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j) EXPECT_DOUBLE_EQ(x(i, j), expected[i][j]);
}

TEST(Sampling, ScrambledSobolKeepsTheNetProperty) {
  // 2^m points of a (scrambled) Sobol' net put exactly one point in each of
  // the 2^m equal intervals of every one-dimensional projection.
  const std::size_t n = 256;
  for (auto m : {SamplingMethod::sobol, SamplingMethod::sobol_shift}) {
    const Matrix x = sample_unit(m, 6, n, 99);
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      std::set<long> cells;
      for (Eigen::Index i = 0; i < x.rows(); ++i) cells.insert(static_cast<long>(std::floor(x(i, j) * n)));
      EXPECT_EQ(cells.size(), n) << to_string(m) << " dim " << j;
    }
  }
}

TEST(Sampling, SobolDiscrepancyIsLowerThanMonteCarloAt1024) {
  for (std::size_t d : {2U, 5U}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const double sobol = l2_star_discrepancy(sample_unit(SamplingMethod::sobol, d, 1024, seed));
      const double mc = l2_star_discrepancy(sample_unit(SamplingMethod::monte_carlo, d, 1024, seed));
      EXPECT_LT(sobol, mc) << "d=" << d << " seed=" << seed;
    }
  }
}

TEST(Sampling, DiscrepancyMatchesTheClosedFormForOnePoint) {
  // One point at u in 1-D: D^2 = 1/3 - (1 - u^2) + (1 - u).
  Matrix x(1, 1);
  x(0, 0) = 0.3;
  EXPECT_NEAR(l2_star_discrepancy(x), std::sqrt(1.0 / 3.0 - (1 - 0.09) + 0.7), 1e-12);
}

TEST(Sampling, MonteCarloMeanConverges) {
  const Matrix x = sample_unit(SamplingMethod::monte_carlo, 1, 100000, 3);
  EXPECT_NEAR(x.mean(), 0.5, 0.005);
}
