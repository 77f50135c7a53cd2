// Rebalancing a certified box with the linear model of its critical points,
// on the crash problem's constraints, whose optimum is known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "solspace/box/rebalance.hpp"

using namespace solspace;

namespace {

// Front crash in kN: E_rem <= 0 is F1 + F2 >= 811.2 (margin (0.3 (F1 + F2) -
// 243.36) / 243.36), order F1 <= F2 (margin (F2 - F1) / 100), and a_max is
// F2 <= 627.84 (margin (627.84 - F2) / 627.84).
CriticalPoint point(std::vector<double> x, std::vector<FaceSide> sides, double margin, std::vector<double> slope) {
  return CriticalPoint{std::move(x), std::move(sides), margin, std::move(slope)};
}

std::vector<CriticalPoint> crash_points(const Box& b) {
  const double f1l = b.lower(0), f1u = b.upper(0), f2l = b.lower(1), f2u = b.upper(1);
  return {
      point({f1l, f2l}, {FaceSide::lower, FaceSide::lower}, (0.3 * (f1l + f2l) - 243.36) / 243.36, {0.3 / 243.36, 0.3 / 243.36}),
      point({f1u, f2l}, {FaceSide::upper, FaceSide::lower}, (f2l - f1u) / 100.0, {-0.01, 0.01}),
      point({f1l, f2u}, {FaceSide::lower, FaceSide::upper}, (627.84 - f2u) / 627.84, {0.0, -1.0 / 627.84}),
  };
}

}  // namespace

TEST(Rebalance, ReachesTheAnalyticOptimumOfLinearConstraints) {
  // A tight but unbalanced certified box: s = F1u = F2l = 491 instead of 516.72.
  const Box space({100, 100}, {1000, 1000});
  const Box box({811.2 - 491.0, 491.0}, {491.0, 627.84});
  for (const auto& p : crash_points(box)) EXPECT_NEAR(linearised_margin(p, box), 0.0, 1e-12);
  const auto r = rebalance_box(box, space, crash_points(box), TrimSettings{}, 0.45);
  ASSERT_TRUE(r.has_value());
  // Maximise (2 s - 811.2)(627.84 - s): s = (2 * 627.84 + 811.2) / 4 = 516.72.
  EXPECT_NEAR(r->lower(0), 294.48, 1e-4);
  EXPECT_NEAR(r->upper(0), 516.72, 1e-4);
  EXPECT_NEAR(r->lower(1), 516.72, 1e-4);
  EXPECT_NEAR(r->upper(1), 627.84, 1e-4);
  for (const auto& p : crash_points(box)) EXPECT_GE(linearised_margin(p, *r), -1e-9);
  // At the optimum no further gain is predicted.
  EXPECT_FALSE(rebalance_box(*r, space, crash_points(*r), TrimSettings{}, 0.45).has_value());
}

TEST(Rebalance, StaysInsideTheTrustRegionAndTheDesignSpace) {
  const Box space({100, 100}, {1000, 627.84});
  const Box box({811.2 - 491.0, 491.0}, {491.0, 627.84});
  const auto r = rebalance_box(box, space, crash_points(box), TrimSettings{}, 0.05);
  ASSERT_TRUE(r.has_value());
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LE(std::fabs(r->lower(i) - box.lower(i)), 0.05 * box.width(i) + 1e-9);
    EXPECT_LE(std::fabs(r->upper(i) - box.upper(i)), 0.05 * box.width(i) + 1e-9);
  }
  EXPECT_TRUE(r->is_inside(space));
  EXPECT_GT(r->volume(), box.volume());
}

TEST(Rebalance, FrozenVariablesAndMinimumWidthsHold) {
  const Box space({100, 100}, {1000, 1000});
  const Box box({811.2 - 491.0, 491.0}, {491.0, 627.84});
  TrimSettings s;
  s.frozen = {false, true};
  const auto r = rebalance_box(box, space, crash_points(box), s, 0.45);
  // With F2 frozen at [491, 627.84], F1 is bounded by 811.2 - 491 and 491: nothing to gain.
  EXPECT_FALSE(r.has_value());
  TrimSettings m;
  m.min_widths = {0.0, 130.0};  // F2 may not shrink below 130 kN (it is 136.84)
  const auto q = rebalance_box(box, space, crash_points(box), m, 0.45);
  ASSERT_TRUE(q.has_value());
  EXPECT_GE(q->width(1), 130.0 - 1e-6);
}
