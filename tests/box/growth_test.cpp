// Growth of the box and the adaptation of the growth rate.
#include <gtest/gtest.h>

#include <cmath>

#include "solspace/box/growth.hpp"

using namespace solspace;

TEST(Growth, GrowsEachFaceByTheRateTimesTheSpaceWidthAndClips) {
  const Box space({0.0, -10.0, 5.0}, {1.0, 10.0, 6.0});
  const Box box({0.5, 9.0, 5.5}, {0.6, 9.5, 5.5});
  const Box g = grow_box(box, space, 0.1, {false, false, true});
  EXPECT_DOUBLE_EQ(g.lower(0), 0.4);
  EXPECT_DOUBLE_EQ(g.upper(0), 0.7);
  EXPECT_DOUBLE_EQ(g.lower(1), 7.0);
  EXPECT_DOUBLE_EQ(g.upper(1), 10.0);  // clipped to the design space
  EXPECT_DOUBLE_EQ(g.lower(2), 5.5);   // frozen
  EXPECT_DOUBLE_EQ(g.upper(2), 5.5);
}

TEST(Growth, RateRisesWhenTooManyGoodFallsWhenTooFewAndHoldsAtTheTarget) {
  const GrowthSettings s{1e-3, 0.5, 0.8};
  const double r = 0.05;
  EXPECT_GT(adapt_growth_rate(r, 100, 100, s), r);
  EXPECT_GT(adapt_growth_rate(r, 95, 100, s), r);
  EXPECT_LT(adapt_growth_rate(r, 50, 100, s), r);
  // The observed bad fraction (bad + 1/2)/(N + 1) equals the target's 0.2: no change.
  EXPECT_NEAR(adapt_growth_rate(r, 1000 - 199, 1000, GrowthSettings{1e-3, 0.5, 1.0 - 199.5 / 1001.0}), r, 1e-15);
  // One step changes the rate by a factor in [1/2, 2].
  EXPECT_DOUBLE_EQ(adapt_growth_rate(r, 100, 100, s), 2 * r);
  EXPECT_DOUBLE_EQ(adapt_growth_rate(r, 0, 100, s), 0.5 * r);
  // Bounds.
  EXPECT_DOUBLE_EQ(adapt_growth_rate(0.4, 100, 100, s), 0.5);
  EXPECT_DOUBLE_EQ(adapt_growth_rate(1.5e-3, 0, 100, s), 1e-3);
}

TEST(Growth, RateConvergesToTheTargetOnALinearModel) {
  // For small rates the bad fraction grows in proportion: bad = beta * rate.
  // The fixed point is rate* = (1 - target) / beta, from above and below.
  const double beta = 4.0;
  const GrowthSettings s{1e-4, 0.5, 0.8};
  for (double r0 : {0.001, 0.2}) {
    double r = r0;
    for (int k = 0; k < 60; ++k) {
      const std::size_t n = 100000;
      const auto bad = static_cast<std::size_t>(std::round(std::min(1.0, beta * r) * static_cast<double>(n)));
      r = adapt_growth_rate(r, n - bad, n, s);
    }
    EXPECT_NEAR(r, 0.2 / beta, 1e-3) << "from " << r0;
  }
}
