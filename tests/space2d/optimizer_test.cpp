// The 2-D solution-space optimiser against closed forms, certified:
// - ball |x| <= R in 3-D, (x1, x2) a polygon and x3 an interval: the best disc
//   x interval has pi/2 times the best box's volume; 16 vertices reach at most
//   0.974 of the disc, and the run must reach 95 % of pi/2 x the box;
// - crash2d with (F1, F2) a polygon: the good region is a triangle of twice
//   the best box's area; the run must reach 95 % of it.
// - the L-shape (unit square without (0.5, 1] x (0.5, 1]): the best box and
//   the best convex polygon have area 0.5, the L 0.75; the non-convex option
//   must reach 95 % of the L, the convex default cannot pass 0.5.
// Each result is verified independently (fresh sample, worst-case search).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solspace/box/optimizer.hpp"
#include "solspace/problem/load.hpp"
#include "solspace/space2d/optimizer.hpp"
#include "solspace/space2d/verify.hpp"

using namespace solspace;

namespace {

std::string example(const std::string& name) { return std::string(SOLSPACE_SOURCE_DIR) + "/examples/" + name + "/problem.toml"; }

// The 2-D phase's budget (the default, 3000 + 1000 d, is too little for the
// refinement to reach 95 % on the ball; docs/solution-spaces-2d.md).
constexpr std::size_t kBudget = 20000;

Space2dResult run_space(const LoadedProblem& lp, std::uint64_t seed, bool convex = true, std::size_t budget = kBudget) {
  Evaluator ev(lp.model);
  BoxOptions bo;
  bo.seed = seed;
  const BoxResult box = optimize_box(lp.problem, ev, bo);
  EXPECT_TRUE(box.certified) << box.message;
  Space2dOptions o;
  o.box = bo;
  o.box.max_evaluations = budget;
  const SpaceGroupSettings groups = read_space_groups(lp.problem);
  o.max_vertices = groups.max_vertices;
  o.convex = convex;
  return optimize_space2d(lp.problem, ev, groups, o, box.box);
}

void expect_verified(const LoadedProblem& lp, const ProductSpace& s) {
  Evaluator ev(lp.model);
  VerifyOptions v;
  v.samples = 20000;
  v.seed = 99;
  const Verification r = verify_space(lp.problem, ev, s, v);
  EXPECT_EQ(r.bad, 0u);
  EXPECT_FALSE(r.violates) << "worst margin " << r.worst_case.worst_margin;
}

TEST(Space2dOptimizer, BallDiscTimesIntervalReaches95PercentOfPiOverTwo) {
  const LoadedProblem lp = load_problem(example("ball-3d-disc"));
  const double R = 0.9, design_volume = 8.0;
  const double best_box = 8 * R * R * R / (3 * std::sqrt(3.0)) / design_volume;
  const Space2dResult r = run_space(lp, 1);
  ASSERT_TRUE(r.certified) << r.message;
  EXPECT_TRUE(r.purity.holds());
  EXPECT_GE(r.volume_fraction, 0.95 * std::numbers::pi / 2 * best_box)
      << "ratio to the best box " << r.volume_fraction / best_box;
  EXPECT_LE(r.volume_fraction, std::numbers::pi / 2 * best_box * (1 + 1e-9));  // no space beats the closed form
  ASSERT_EQ(r.space.groups.size(), 1u);
  EXPECT_LE(r.space.groups[0].polygon.size(), 16u);
  expect_verified(lp, r.space);
}

TEST(Space2dOptimizer, Crash2dTriangleReaches95Percent) {
  const LoadedProblem lp = load_problem(example("crash2d"));
  // F1 + F2 >= 811.2 kN, F2 <= 627.84 kN, F1 <= F2: vertices (405.6, 405.6),
  // (627.84, 627.84), (183.36, 627.84) kN.
  const double triangle = 0.5 * (627.84e3 - 183.36e3) * (627.84e3 - 405.6e3);
  const double best_box = (516.72e3 - 294.48e3) * (627.84e3 - 516.72e3);
  ASSERT_NEAR(triangle / best_box, 2.0, 1e-9);
  const Space2dResult r = run_space(lp, 1);
  ASSERT_TRUE(r.certified) << r.message;
  const double area = polygon_area(r.space.groups[0].polygon);
  EXPECT_GE(area, 0.95 * triangle) << "share of the triangle " << area / triangle;
  EXPECT_LE(area, triangle * (1 + 1e-6));
  expect_verified(lp, r.space);
}

// The same space from 1 and 2 worker threads, from `start` with a budget of 3000.
void expect_same_space_any_thread_count(const std::string& name, const Box& start, bool convex) {
  const LoadedProblem lp = load_problem(example(name));
  auto run = [&](unsigned threads) {
    EvaluatorOptions eo;
    eo.threads = threads;
    Evaluator ev(lp.model, eo);
    Space2dOptions o;
    o.box.max_evaluations = 3000;
    o.convex = convex;
    return optimize_space2d(lp.problem, ev, read_space_groups(lp.problem), o, start);
  };
  const Space2dResult a = run(1), b = run(2);
  ASSERT_EQ(a.space.groups[0].polygon.size(), b.space.groups[0].polygon.size());
  for (std::size_t k = 0; k < a.space.groups[0].polygon.size(); ++k) {
    EXPECT_EQ(a.space.groups[0].polygon[k].x, b.space.groups[0].polygon[k].x);
    EXPECT_EQ(a.space.groups[0].polygon[k].y, b.space.groups[0].polygon[k].y);
  }
}

TEST(Space2dOptimizer, SameSeedSameSpaceAnyThreadCount) {
  expect_same_space_any_thread_count("crash2d", Box({3.5e5, 5.4e5}, {4.5e5, 6.0e5}), true);
  expect_same_space_any_thread_count("l-shape-2d", Box({0.1, 0.1}, {0.9, 0.45}), false);
}

// Refinement only (for expensive models): from the certified box straight to
// certification and refinement; on the ball it still reaches 95 % of pi/2.
TEST(Space2dOptimizer, RefineOnlyFromTheBoxReaches95PercentOnTheBall) {
  const LoadedProblem lp = load_problem(example("ball-3d-disc"));
  const double R = 0.9;
  const double best_box = 8 * R * R * R / (3 * std::sqrt(3.0)) / 8.0;
  Evaluator ev(lp.model);
  const BoxResult box = optimize_box(lp.problem, ev, BoxOptions{});
  Space2dOptions o;
  o.box.max_evaluations = 6000;
  o.explore = false;
  const Space2dResult r = optimize_space2d(lp.problem, ev, read_space_groups(lp.problem), o, box.box);
  ASSERT_TRUE(r.certified) << r.message;
  EXPECT_GE(r.volume_fraction, 0.95 * std::numbers::pi / 2 * best_box) << "ratio " << r.volume_fraction / best_box;
  expect_verified(lp, r.space);
}

// The L-shape: x1 <= 0.5 or x2 <= 0.5 in the unit square, area 0.75. A convex
// set in it is separated from the open quadrant (0.5, 1]^2 by a line whose
// far side holds the quadrant's corner, the square's centre, so the set has at
// most half the square: the best convex polygon, like the best box, has area
// 0.5 (examples/l-shape-2d/problem.toml, docs/solution-spaces-2d.md).
constexpr double kLArea = 0.75, kBestConvexL = 0.5;
// The default budget, 3000 + 1000 d = 5000, suffices for seeds 1-3 (97.9-99.9 %).
constexpr std::size_t kLBudget = 0;

TEST(Space2dOptimizer, LShapeNonConvexReaches95PercentOfTheL) {
  const LoadedProblem lp = load_problem(example("l-shape-2d"));
  const Space2dResult r = run_space(lp, 1, false, kLBudget);
  ASSERT_TRUE(r.certified) << r.message;
  EXPECT_TRUE(r.purity.holds());
  ASSERT_EQ(r.space.groups.size(), 1u);
  const Polygon& p = r.space.groups[0].polygon;
  EXPECT_TRUE(is_simple(p));
  EXPECT_LE(p.size(), 16u);
  EXPECT_GE(polygon_area(p), 0.95 * kLArea) << "share of the L " << polygon_area(p) / kLArea;
  EXPECT_LE(polygon_area(p), kLArea * (1 + 1e-9));
  EXPECT_GT(polygon_area(p), kBestConvexL);  // only a non-convex polygon gets here
  expect_verified(lp, r.space);
}

TEST(Space2dOptimizer, LShapeConvexDefaultStaysAtTheBestConvexArea) {
  const LoadedProblem lp = load_problem(example("l-shape-2d"));
  const Space2dResult r = run_space(lp, 1, true, kLBudget);
  ASSERT_EQ(r.space.groups.size(), 1u);
  EXPECT_TRUE(is_convex(r.space.groups[0].polygon));
  EXPECT_LE(polygon_area(r.space.groups[0].polygon), kBestConvexL * (1 + 1e-9));
}

}  // namespace
