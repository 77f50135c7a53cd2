// Verification, the retained solution space and the box file, against the
// crash problem's analytic truth.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "analytic.hpp"
#include "solspace/box/optimizer.hpp"
#include "solspace/box/outputs.hpp"
#include "solspace/box/verify.hpp"
#include "solspace/core/box_file.hpp"
#include "solspace/core/csv.hpp"
#include "solspace/core/files.hpp"
#include "solspace/problem/load.hpp"
#include "temp_dir.hpp"

using namespace solspace;
using namespace solspace::test;

namespace {
// The analytic optimal box and the good region: the triangle with vertices
// (405.6, 405.6), (183.36, 627.84), (627.84, 627.84) kN.
const Box kOptimal({294.48e3, 516.72e3}, {516.72e3, 627.84e3});
const double kGoodArea = 0.5 * (627.84e3 - 183.36e3) * (627.84e3 - 405.6e3);
}  // namespace

TEST(Verify, TheDesignSpaceIsFlaggedWithItsGoodFractionAndFailures) {
  const LoadedProblem lp = load_problem(example("crash2d"));
  Evaluator ev(lp.model, threads(1));
  VerifyOptions o;
  o.samples = 20000;
  const Verification v = verify_box(lp.problem, ev, lp.problem.design_space(), o);
  const double truth = kGoodArea / (900e3 * 900e3);  // 0.0610
  EXPECT_NEAR(v.good_fraction(), truth, 0.005);
  EXPECT_LT(v.statement.lower_bound, v.good_fraction());
  EXPECT_GT(v.statement.lower_bound, truth - 0.01);
  EXPECT_TRUE(v.violates);
  EXPECT_EQ(v.good + v.bad + v.failed, v.samples);
  ASSERT_FALSE(v.failures.empty());
  // Every requirement fails somewhere; E_rem (F1 + F2 < 811.2 kN) holds the
  // lower-left half of the space, so its failures reach down to the lower bounds.
  EXPECT_EQ(v.failures.size(), 3U);
  for (const auto& f : v.failures) {
    if (lp.problem.requirements[f.requirement].qoi != "E_rem") continue;
    EXPECT_LT(f.region.lower(0), 110e3);
    EXPECT_LT(f.region.lower(1), 110e3);
    EXPECT_LT(f.region.upper(0) + f.region.lower(1), 811.2e3 + 1);
    EXPECT_LT(f.worst_margin, 0.0);
  }
  EXPECT_TRUE(v.worst_case.violates);
}

TEST(Verify, TheAnalyticOptimumPassesAndIsTightAtItsCorners) {
  const LoadedProblem lp = load_problem(example("crash2d"));
  Evaluator ev(lp.model, threads(1));
  VerifyOptions o;
  o.samples = 20000;
  o.space_samples = 40000;
  const Verification v = verify_box(lp.problem, ev, kOptimal, o);
  EXPECT_FALSE(v.violates);
  EXPECT_EQ(v.good, v.samples);
  EXPECT_TRUE(v.failures.empty());
  EXPECT_TRUE(v.worst_case.searched);
  EXPECT_GT(v.worst_case.evaluations, 0U);
  EXPECT_GE(v.worst_case.worst_margin, -1e-12);
  EXPECT_LT(v.worst_case.worst_margin, 1e-9);  // the corners sit on the constraints
  // Retained solution space: box area / good area = 24695 / 49373 = 0.500.
  ASSERT_TRUE(v.retained.has_value());
  const double truth = kOptimal.volume() / kGoodArea;
  EXPECT_NEAR(v.retained->share, truth, 0.03);
  EXPECT_NEAR(v.retained->direct_share, truth, 0.03);
  EXPECT_EQ(v.evaluations, ev.evaluations());
}

TEST(Verify, ABadCornerIsFoundEvenWhenTheSampleMissesIt) {
  // The optimal box with F1's upper limit 1 kN too high: only a sliver near
  // the corner (516.72 .. 517.72, 516.72) violates F1 <= F2.
  const LoadedProblem lp = load_problem(example("crash2d"));
  Evaluator ev(lp.model, threads(1));
  Box b = kOptimal;
  b.set_upper(0, 517.72e3);
  VerifyOptions o;
  o.samples = 500;
  const Verification v = verify_box(lp.problem, ev, b, o);
  EXPECT_TRUE(v.violates);
  EXPECT_TRUE(v.worst_case.violates);
  EXPECT_EQ(lp.problem.requirements[v.worst_case.requirement].qoi, "order");
  EXPECT_NEAR(v.worst_case.design[0], 517.72e3, 1e-6);
  EXPECT_NEAR(v.worst_case.design[1], 516.72e3, 1e-6);
}

TEST(Verify, RetainedSpaceOfABoxWithAFixedVariableIsMeasuredInItsSlice) {
  // F1 fixed at 450 kN: the good F2 are [max(811.2 - 450, 450), 627.84] kN,
  // 177.84 kN long; the box keeps F2 in [500, 600] kN, a share of 100 / 177.84.
  const LoadedProblem lp = load_problem(example("crash2d"));
  Evaluator ev(lp.model, threads(1));
  const Box box({450e3, 500e3}, {450e3, 600e3});
  const RetainedSpace rs = estimate_retained_space(lp.problem, ev, box, 1.0, 4000, 5);
  const double truth = 100.0 / 177.84;
  EXPECT_NEAR(rs.share, truth, 0.01);
  EXPECT_NEAR(rs.direct_share, truth, 0.01);
  ASSERT_EQ(rs.fixed_variables.size(), 1U);
  EXPECT_EQ(rs.fixed_variables[0], "F1");
}

TEST(BoxFile, WrittenFieldsReadBack) {
  const LoadedProblem lp = load_problem(example("crash2d"));
  Evaluator ev(lp.model, threads(1));
  BoxOptions o;
  o.seed = 4;
  const BoxResult r = optimize_box(lp.problem, ev, o);
  const RetainedSpace rs = estimate_retained_space(lp.problem, ev, r.box, r.purity.good_fraction(), 4000, 9);
  const nlohmann::ordered_json j = box_json(lp.problem, r, o, &rs);
  for (const char* key : {"problem", "mode", "variables", "volume_fraction", "purity", "worst_case", "evaluations",
                          "start_design", "history", "retained_solution_space"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["mode"], "certified");
  EXPECT_EQ(j["variables"]["F1"]["unit"], "N");
  EXPECT_EQ(j["purity"]["samples"].get<std::size_t>(), r.purity.samples);
  EXPECT_EQ(j["worst_case"]["violates"], false);
  EXPECT_EQ(j["evaluations"].get<std::size_t>(), r.evaluations);
  EXPECT_EQ(j["history"].size(), r.history.size());
  EXPECT_TRUE(j["history"][0]["phase"] == "explore");
  test::TempDir dir;
  const auto path = dir / "box.json";
  write_file_atomically(path, j.dump(2));
  EXPECT_EQ(read_box_file(lp.problem, path.string()), r.box);  // doubles survive the JSON round trip

  const CsvTable t = parse_csv(component_requirements_csv(lp.problem, r.box), "table.csv");
  EXPECT_EQ(t.header, (std::vector<std::string>{"number", "variable", "description", "unit", "lower", "upper", "width_percent"}));
  ASSERT_EQ(t.rows.size(), 2U);
  EXPECT_EQ(t.rows[1][1], "F2");
  EXPECT_NEAR(t.number(1, 6), 100.0 * r.box.width(1) / 900e3, 1e-9);
}
