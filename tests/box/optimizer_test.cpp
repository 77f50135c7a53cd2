// The box optimiser end to end, against analytic optima: the crash problem
// (whose reference design is bad), the linear and ball benchmarks in 2, 10
// and 30 dimensions, options, budget and determinism.
#include <gtest/gtest.h>

#include <cmath>

#include "analytic.hpp"
#include "solspace/box/archive.hpp"
#include "solspace/box/optimizer.hpp"
#include "solspace/box/start.hpp"
#include "solspace/box/verify.hpp"
#include "solspace/core/error.hpp"
#include "solspace/problem/load.hpp"

using namespace solspace;
using namespace solspace::test;

namespace {

struct BoxRun {
  LoadedProblem lp;
  BoxResult result;
};

// A small good ball around (0.8, 0.2, 0.7) in [0,1]^3, with the reference
// (0, 0, 0) far outside it.
LoadedProblem ball_in_unit_cube(const std::string& name, double radius) {
  std::string toml = "[problem]\nname = \"" + name + "\"\n[model]\ntype = \"expression\"\n";
  toml += R"toml([[variable]]
name = "x"
lower = 0
upper = 1
reference = 0
[[variable]]
name = "y"
lower = 0
upper = 1
reference = 0
[[variable]]
name = "z"
lower = 0
upper = 1
reference = 0
[[qoi]]
name = "dist"
expression = "sqrt((x - 0.8)^2 + (y - 0.2)^2 + (z - 0.7)^2)"
[[requirement]]
qoi = "dist"
)toml";
  toml += "max = " + std::to_string(radius) + "\nscale = " + std::to_string(radius) + "\n";
  return load_problem_from_string(toml, name + ".toml");
}

BoxRun run_box(const std::string& name, BoxOptions o, unsigned thread_count = 1) {
  BoxRun r{load_problem(example(name)), {}};
  Evaluator ev(r.lp.model, threads(thread_count));
  r.result = optimize_box(r.lp.problem, ev, o);
  EXPECT_EQ(r.result.evaluations, ev.evaluations());
  return r;
}

// The good fraction of a fresh Monte Carlo sample in the box (no search).
double verified_purity(const BoxRun& r, std::size_t n, std::uint64_t seed) {
  return sampled_purity(r.lp.problem, r.lp.model, r.result.box, n, seed);
}

BoxOptions with(BoxMode mode, std::uint64_t seed) {
  BoxOptions o;
  o.mode = mode;
  o.seed = seed;
  return o;
}

}  // namespace

TEST(BoxOptimizer, Crash2dCertifiedBoxIsEntirelyGoodWithNearlyTheOptimalArea) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const BoxRun r = run_box("crash2d", with(BoxMode::certified, seed));
    const Box& b = r.result.box;
    SCOPED_TRACE("seed " + std::to_string(seed));
    EXPECT_TRUE(r.result.certified);
    EXPECT_TRUE(r.result.converged) << r.result.message;
    EXPECT_LE(r.result.evaluations, 5000U);
    for (std::uint64_t c = 0; c < 4; ++c) {
      const auto x = b.corner(c);
      EXPECT_TRUE(crash_good(x[0], x[1])) << "corner " << x[0] << ", " << x[1];
    }
    EXPECT_GE(b.volume(), 0.95 * crash_optimal_area());
    // The reference design is bad (E_rem = +360 J): the start search found a good one.
    EXPECT_FALSE(r.result.start.reference_good);
    EXPECT_NE(r.result.start.method, "reference");
    EXPECT_EQ(r.result.start.reference_violations, "E_rem");
    EXPECT_TRUE(crash_good(r.result.start.design[0], r.result.start.design[1]));
    EXPECT_EQ(verified_purity(r, 20000, 100 + seed), 1.0);
    EXPECT_TRUE(r.result.purity.holds());
    EXPECT_FALSE(r.result.worst_case.violates);
    EXPECT_TRUE(r.result.worst_case.searched);
  }
}

TEST(BoxOptimizer, Crash2dProbabilisticBoxMeetsTheTargetPurity) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const BoxRun r = run_box("crash2d", with(BoxMode::probabilistic, seed));
    SCOPED_TRACE("seed " + std::to_string(seed));
    EXPECT_TRUE(r.result.converged) << r.result.message;
    EXPECT_FALSE(r.result.certified);
    EXPECT_LE(r.result.evaluations, 5000U);
    EXPECT_TRUE(r.result.purity.holds());
    EXPECT_FALSE(r.result.worst_case.searched);
    EXPECT_GE(verified_purity(r, 20000, 200 + seed), 0.99);
  }
}

TEST(BoxOptimizer, AnalyticBenchmarksCertifiedAreGoodAtTheWorstCornerAndNearlyOptimal) {
  struct Case {
    std::string name;
    std::size_t d;
    int seeds;
  };
  for (const Case& c : {Case{"linear", 2, 3}, Case{"ball", 2, 3}, Case{"linear", 10, 2}, Case{"ball", 10, 2},
                        Case{"linear", 30, 1}, Case{"ball", 30, 1}}) {
    for (int seed = 1; seed <= c.seeds; ++seed) {
      const std::string name = c.name + "-" + std::to_string(c.d) + "d";
      SCOPED_TRACE(name + " seed " + std::to_string(seed));
      const BoxRun r = run_box(name, with(BoxMode::certified, static_cast<std::uint64_t>(seed)));
      const Box& b = r.result.box;
      EXPECT_TRUE(r.result.certified) << r.result.message;
      const bool linear = c.name == "linear";
      EXPECT_GE(linear ? linear_worst_margin(b) : ball_worst_margin(b), 0.0);
      const double ratio = edge_ratio(b, linear ? linear_log_optimal_volume(c.d) : 0.0);
      EXPECT_GE(ratio, 0.9);
      EXPECT_LE(ratio, 1.0 + 1e-6);  // nothing beats the optimum
    }
  }
}

TEST(BoxOptimizer, AnalyticBenchmarksProbabilisticMeetTheTargetPurity) {
  struct Case {
    std::string name;
    int seeds;
  };
  for (const Case& c : {Case{"linear-2d", 3}, Case{"ball-2d", 3}, Case{"linear-10d", 1}, Case{"ball-10d", 1},
                        Case{"linear-30d", 1}, Case{"ball-30d", 1}}) {
    for (int seed = 1; seed <= c.seeds; ++seed) {
      SCOPED_TRACE(c.name + " seed " + std::to_string(seed));
      const BoxRun r = run_box(c.name, with(BoxMode::probabilistic, static_cast<std::uint64_t>(seed)));
      // What counts is the verified purity; a run that spent its budget
      // before its own statement held still reports an honest box.
      EXPECT_GE(verified_purity(r, 20000, 300 + static_cast<std::uint64_t>(seed)), 0.99);
    }
  }
}

TEST(BoxOptimizer, SameSeedSameBoxForAnyThreadCount) {
  for (BoxMode mode : {BoxMode::certified, BoxMode::probabilistic}) {
    const BoxRun one = run_box("ball-10d", with(mode, 4), 1);
    const BoxRun two = run_box("ball-10d", with(mode, 4), 2);
    EXPECT_EQ(one.result.box, two.result.box);
    EXPECT_EQ(one.result.evaluations, two.result.evaluations);
    EXPECT_EQ(one.result.history.size(), two.result.history.size());
    const BoxRun other = run_box("ball-10d", with(mode, 5), 2);
    EXPECT_NE(one.result.box, other.result.box);
  }
}

TEST(BoxOptimizer, StartSearchFindsATinyGoodRegionFromABadReference) {
  // A ball of radius 0.06 around (0.8, 0.2, 0.7) in [0,1]^3 (0.09 % of the
  // space); the reference (0, 0, 0) is far outside it. The space-filling
  // sample holds no good design, so local searches of the margin find one.
  const LoadedProblem lp = ball_in_unit_cube("tiny", 0.06);
  Evaluator ev(lp.model, threads(1));
  const BoxResult r = optimize_box(lp.problem, ev, BoxOptions{});
  // 0.09 % of the space: the doubled space-filling sample (up to 750 designs
  // here) or the local searches find it.
  EXPECT_TRUE(r.start.method == "local search" || r.start.method == "space-filling sample") << r.start.method;
  EXPECT_GE(r.start.worst_margin, 0.0);
  EXPECT_TRUE(r.certified) << r.message;
  // The largest cube in a ball of radius 0.06 has half-width 0.06 / sqrt(3).
  double far2 = 0;
  const double c[3] = {0.8, 0.2, 0.7};
  for (std::size_t i = 0; i < 3; ++i) {
    const double f = std::max(std::fabs(r.box.lower(i) - c[i]), std::fabs(r.box.upper(i) - c[i]));
    far2 += f * f;
  }
  EXPECT_LE(std::sqrt(far2), 0.06 * (1 + 1e-12));
  EXPECT_GE(std::cbrt(r.box.volume()) / (2 * 0.06 / std::sqrt(3.0)), 0.9);
}

TEST(BoxOptimizer, FixedVariableLeavesTheAnalyticInterval) {
  // F2 fixed at 600 kN: F1 + 600 kN >= 811.2 kN and F1 <= 600 kN.
  BoxOptions o;
  o.fixed["F2"] = 600e3;
  const BoxRun r = run_box("crash2d", o);
  EXPECT_TRUE(r.result.certified);
  EXPECT_EQ(r.result.box.lower(1), 600e3);
  EXPECT_EQ(r.result.box.upper(1), 600e3);
  // The refinement stops when it would gain less than 1e-4 of the width.
  const double tol = 1e-4 * (600e3 - 211.2e3);
  EXPECT_NEAR(r.result.box.lower(0), 211.2e3, tol);
  EXPECT_NEAR(r.result.box.upper(0), 600e3, tol);
  EXPECT_TRUE(crash_good(r.result.box.lower(0), 600e3));
  EXPECT_TRUE(crash_good(r.result.box.upper(0), 600e3));
}

TEST(BoxOptimizer, WeightsAndMinimumWidthsShapeTheBox) {
  // Ball in 2-D (r^2 = 1/2): maximising 2 log w1 + log w2 under h1^2 + h2^2 <= r^2
  // gives h1^2 = 2 h2^2, i.e. h1 / h2 = sqrt 2.
  BoxOptions w;
  w.weights["x1"] = 2.0;
  const BoxRun rw = run_box("ball-2d", w);
  EXPECT_TRUE(rw.result.certified);
  EXPECT_GE(ball_worst_margin(rw.result.box), 0.0);
  EXPECT_NEAR(rw.result.box.width(0) / rw.result.box.width(1), std::sqrt(2.0), 0.05);
  // A minimum width of 1.2 for x2 (the optimum has 1.0): the box keeps it and stays good.
  BoxOptions m;
  m.min_widths["x2"] = 1.2;
  const BoxRun rm = run_box("ball-2d", m);
  EXPECT_TRUE(rm.result.certified) << rm.result.message;
  EXPECT_GE(rm.result.box.width(1), 1.2 - 1e-9);
  EXPECT_GE(ball_worst_margin(rm.result.box), 0.0);
}

TEST(BoxOptimizer, TheBudgetIsNeverExceeded) {
  for (BoxMode mode : {BoxMode::certified, BoxMode::probabilistic}) {
    BoxOptions o = with(mode, 1);
    o.max_evaluations = 700;
    const BoxRun r = run_box("ball-10d", o);
    EXPECT_LE(r.result.evaluations, 700U);
    EXPECT_FALSE(r.result.converged);
    EXPECT_FALSE(r.result.message.empty());
  }
}

TEST(BoxOptimizer, InvalidOptionsAreInputErrors) {
  const LoadedProblem lp = load_problem(example("crash2d"));
  Evaluator ev(lp.model, threads(1));
  BoxOptions a;
  a.fixed["F3"] = 1.0;
  EXPECT_THROW(BoxOptimizer(lp.problem, ev, a), InputError);
  BoxOptions b;
  b.fixed["F1"] = 2e6;  // outside [1e5, 1e6]
  EXPECT_THROW(BoxOptimizer(lp.problem, ev, b), InputError);
  BoxOptions c;
  c.target_purity = 1.0;
  std::string why;
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_NE(why.find("target_purity: "), std::string::npos) << why;
  EXPECT_THROW(BoxOptimizer(lp.problem, ev, c), InputError);
  BoxOptions d;
  d.min_growth_rate = 0.1;
  d.initial_growth_rate = 0.05;
  EXPECT_FALSE(d.IsValid());
  EXPECT_TRUE(BoxOptions{}.IsValid());
}

TEST(BoxOptimizer, HistoryAndSummaryDescribeTheRun) {
  const BoxRun r = run_box("crash2d", with(BoxMode::certified, 2));
  const auto& h = r.result.history;
  ASSERT_FALSE(h.empty());
  EXPECT_EQ(h.front().phase, BoxPhase::explore);
  bool consolidate = false, certify = false;
  for (std::size_t i = 0; i < h.size(); ++i) {
    EXPECT_EQ(h[i].iteration, i + 1);
    if (i) {
      EXPECT_GE(h[i].evaluations, h[i - 1].evaluations);
    }
    consolidate |= h[i].phase == BoxPhase::consolidate;
    certify |= h[i].phase == BoxPhase::certify;
    EXPECT_GE(h[i].good_fraction, 0.0);
    EXPECT_LE(h[i].good_fraction, 1.0);
  }
  EXPECT_TRUE(consolidate);
  EXPECT_TRUE(certify);
  EXPECT_LE(h.back().evaluations, r.result.evaluations);
  const std::string brief = r.result.BriefReport();
  EXPECT_NE(brief.find("certified"), std::string::npos) << brief;
  EXPECT_NE(brief.find(std::to_string(r.result.evaluations) + " evaluations"), std::string::npos) << brief;
  const std::string full = r.result.FullReport();
  EXPECT_NE(full.find("explore"), std::string::npos) << full;
  EXPECT_NE(full.find("no violation found"), std::string::npos) << full;
}

TEST(BoxOptimizer, LocalSearchFindsAStartWhereSamplingCannot) {
  // A ball of radius 0.02 (3.4e-5 of the space) and a start budget of 300:
  // the sample (at most 150 designs) almost surely misses it, the local
  // maximisations of the margin from the best sampled designs find it.
  const LoadedProblem lp = ball_in_unit_cube("needle", 0.02);
  Evaluator ev(lp.model, threads(1));
  DesignArchive archive(3, 1);
  const StartResult r = find_start_design(lp.problem, ev, lp.problem.design_space(), lp.problem.reference(), StartOptions{}, archive, 300);
  ASSERT_TRUE(r.found) << r.detail;
  EXPECT_EQ(r.method, "local search");
  EXPECT_GE(r.worst_margin, 0.0);
  EXPECT_LE(r.evaluations, 300u);
}
