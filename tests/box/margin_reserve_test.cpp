// The margin reserve: a box certified against requirements tightened by r
// keeps the margin r on the requirements themselves. On q = x1 + x2 <= 1 in
// [0, 1]^2 with scale 2 the best box is [0, 1/2]^2 (area 1/4); with the
// reserve r the limit is 1 - 2 r and the best box [0, (1 - 2 r)/2]^2.
#include <gtest/gtest.h>

#include <string>

#include "solspace/box/optimizer.hpp"
#include "solspace/core/error.hpp"
#include "solspace/problem/load.hpp"

using namespace solspace;

namespace {

LoadedProblem sum_problem(const std::string& requirement = "max = 1\nscale = 2") {
  std::string toml = "[problem]\nname = \"sum\"\n[model]\ntype = \"expression\"\n";
  for (const char* v : {"x1", "x2"}) toml += std::string("[[variable]]\nname = \"") + v + "\"\nlower = 0\nupper = 1\nreference = 0\n";
  toml += "[[qoi]]\nname = \"q\"\nexpression = \"x1 + x2\"\n[[requirement]]\nqoi = \"q\"\n" + requirement + "\n";
  return load_problem_from_string(toml, "sum.toml");
}

}  // namespace

TEST(MarginReserve, TightensEveryLimitByReserveTimesScale) {
  const LoadedProblem lp = sum_problem("min = 0.2\nmax = 1\nscale = 2");
  const Problem p = with_margin_reserve(lp.problem, 0.05);
  EXPECT_DOUBLE_EQ(*p.requirements[0].max, 0.9);
  EXPECT_DOUBLE_EQ(*p.requirements[0].min, 0.3);
  EXPECT_DOUBLE_EQ(*lp.problem.requirements[0].max, 1.0);  // the original is left alone
  EXPECT_THROW(with_margin_reserve(lp.problem, 0.25), InputError);  // 0.7 > 0.5: no room
}

TEST(MarginReserve, TheCertifiedBoxKeepsTheReserveOnTheTrueRequirement) {
  const LoadedProblem lp = sum_problem();
  for (const double reserve : {0.0, 0.1}) {
    Evaluator ev(lp.model);
    BoxOptions o;
    o.seed = 3;
    o.margin_reserve = reserve;
    const BoxResult r = optimize_box(lp.problem, ev, o);
    ASSERT_TRUE(r.certified) << r.message;
    // The worst corner on the true requirement: margin (1 - (u1 + u2)) / 2 >= reserve.
    const double worst = (1.0 - r.box.upper(0) - r.box.upper(1)) / 2.0;
    EXPECT_GE(worst, reserve - 1e-9) << "reserve " << reserve;
    const double side = (1.0 - 2.0 * reserve) / 2.0;  // the best box's edge on the tightened limit 1 - 2 r
    EXPECT_NEAR(r.box.volume(), side * side, 0.05 * side * side) << "reserve " << reserve;
  }
}

TEST(MarginReserve, IsRefusedOutOfRangeAndWithTheFrugalMode) {
  BoxOptions o;
  o.margin_reserve = -0.1;
  ASSERT_TRUE(o.Validate().has_value());
  EXPECT_EQ(o.Validate()->key, "margin_reserve");
  o.margin_reserve = 0.01;
  o.mode = BoxMode::frugal;
  ASSERT_TRUE(o.Validate().has_value());
  EXPECT_EQ(o.Validate()->key, "margin_reserve");
  // A two-sided requirement 0.2 <= q <= 1 (scale 2) has room for a reserve below 0.2.
  const LoadedProblem lp = sum_problem("min = 0.2\nmax = 1\nscale = 2");
  BoxOptions c;
  c.margin_reserve = 0.19;
  EXPECT_FALSE(c.Validate(lp.problem).has_value());
  c.margin_reserve = 0.2;
  ASSERT_TRUE(c.Validate(lp.problem).has_value());
  EXPECT_EQ(c.Validate(lp.problem)->key, "margin_reserve");
  Evaluator ev(lp.model);
  EXPECT_THROW(optimize_box(lp.problem, ev, c), InputError);
}
