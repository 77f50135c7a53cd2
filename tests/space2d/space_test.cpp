// Product spaces: volume, sampling, the space file's round trip, the problem
// file's [[space.group]] errors, and verification catching a polygon that
// holds a bad design.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "solspace/core/error.hpp"
#include "solspace/core/json.hpp"
#include "solspace/problem/load.hpp"
#include "solspace/space2d/optimizer.hpp"
#include "solspace/space2d/space.hpp"
#include "solspace/space2d/verify.hpp"

using namespace solspace;

namespace {

std::string example(const std::string& name) { return std::string(SOLSPACE_SOURCE_DIR) + "/examples/" + name + "/problem.toml"; }

Polygon disc(double r, std::size_t n) {
  Polygon p;
  for (std::size_t k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
    p.push_back({r * std::cos(a), r * std::sin(a)});
  }
  return p;
}

ProductSpace disc_space(double r, double h) {
  ProductSpace s{Box({-1, -1, -h}, {1, 1, h}), {{0, 1, disc(r, 32)}}};
  s.update_bounds();
  return s;
}

TEST(ProductSpace, VolumeAndSamplesInside) {
  const ProductSpace s = disc_space(0.5, 0.25);
  const Box design({-1, -1, -1}, {1, 1, 1});
  const double expect = polygon_area(s.groups[0].polygon) * 0.5 / 8.0;
  EXPECT_NEAR(s.volume_fraction(design), expect, 1e-12);
  const Matrix x = s.sample(SamplingMethod::sobol, 4096, 3);
  double mean_r2 = 0;
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    ASSERT_TRUE(s.contains(row_span(x, r)));
    mean_r2 += x(r, 0) * x(r, 0) + x(r, 1) * x(r, 1);
  }
  // Uniform in a disc of radius 0.5: E[r^2] = 0.5^2 / 2 (the 32-gon is a little smaller).
  EXPECT_NEAR(mean_r2 / static_cast<double>(x.rows()), 0.125, 0.003);
}

TEST(ProductSpace, SpaceFileRoundTrip) {
  const LoadedProblem lp = load_problem(example("ball-3d-disc"));
  const ProductSpace s = disc_space(0.6, 0.4);
  Json j;
  j["variables"] = box_variables_json(lp.problem, s.box);
  j["groups"] = groups_json(lp.problem, s);
  const auto path = std::filesystem::temp_directory_path() / "solspace-space2d-roundtrip.json";
  write_json_file(path.string(), j);
  const ProductSpace r = read_space_file(lp.problem, path.string());
  ASSERT_EQ(r.groups.size(), 1u);
  EXPECT_EQ(r.groups[0].x, 0u);
  EXPECT_EQ(r.groups[0].y, 1u);
  ASSERT_EQ(r.groups[0].polygon.size(), s.groups[0].polygon.size());
  for (std::size_t k = 0; k < r.groups[0].polygon.size(); ++k) {
    EXPECT_DOUBLE_EQ(r.groups[0].polygon[k].x, s.groups[0].polygon[k].x);
    EXPECT_DOUBLE_EQ(r.groups[0].polygon[k].y, s.groups[0].polygon[k].y);
  }
  EXPECT_EQ(r.box, s.box);
  // A plain box file reads as a space without groups.
  Json b;
  b["variables"] = box_variables_json(lp.problem, s.box);
  write_json_file(path.string(), b);
  EXPECT_TRUE(read_space_file(lp.problem, path.string()).groups.empty());
  const auto file_error = [&](const Json& file, const std::string& needle) {
    write_json_file(path.string(), file);
    try {
      read_space_file(lp.problem, path.string());
      ADD_FAILURE() << "expected an InputError for " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  // A group naming an unknown variable is an error naming the field.
  j["groups"][0]["variables"][1] = "nope";
  file_error(j, "groups[0].variables: unknown variable 'nope'");
  // Polygons that sampling and the worst-case search cannot take: a bow tie
  // (edges that cross), a notch (not convex), a vertex outside the design space.
  const auto vertex_error = [&](Json vertices, const std::string& needle) {
    Json k = j;  // as j says, convex or not
    k["groups"][0]["variables"][1] = lp.problem.variables[1].name;
    k["groups"][0]["vertices"] = std::move(vertices);
    file_error(k, "groups[0].vertices: " + needle);
  };
  vertex_error(Json::parse("[[-0.5, -0.5], [0.5, 0.5], [0.5, -0.1], [-0.5, 0.5]]"), "the polygon is not convex");
  vertex_error(Json::parse("[[-0.5, -0.5], [0.5, -0.5], [0.0, -0.2], [0.5, 0.5], [-0.5, 0.5]]"), "the polygon is not convex");
  vertex_error(Json::parse("[[-0.5, -0.5], [5.0, -0.5], [-0.5, 0.5]]"), "vertex (5, -0.5) lies outside the design space");
  // "convex": false: a simple non-convex polygon is read; crossing edges and
  // vertices outside the design space are still refused.
  j["groups"][0]["variables"][1] = lp.problem.variables[1].name;
  j["convex"] = false;
  const Json notch = Json::parse("[[-0.5, -0.5], [0.5, -0.5], [0.0, -0.2], [0.5, 0.5], [-0.5, 0.5]]");
  j["groups"][0]["vertices"] = notch;
  write_json_file(path.string(), j);
  const ProductSpace nc = read_space_file(lp.problem, path.string());
  ASSERT_EQ(nc.groups[0].polygon.size(), 5u);
  EXPECT_NEAR(polygon_area(nc.groups[0].polygon), 1.0 - 0.5 * 1.0 * 0.5, 1e-12);  // the triangle cut in from x = 0.5 to (0, -0.2)
  vertex_error(Json::parse("[[-0.5, -0.5], [0.5, 0.5], [0.5, -0.1], [-0.5, 0.5]]"), "the polygon is not simple: its edges cross");
  vertex_error(Json::parse("[[-0.5, -0.5], [5.0, -0.5], [0.0, -0.2], [-0.5, 0.5]]"), "vertex (5, -0.5) lies outside the design space");
  j["convex"] = "no";
  file_error(j, ": convex: expected true or false");
  std::filesystem::remove(path);
}

// A problem in a, b, c (each in [0, 1]) with one QoI `s` and its requirement, then `tail`.
std::string problem_in_abc(const std::string& expression, const std::string& requirement, const std::string& tail) {
  return R"toml([problem]
name = "p"
[model]
type = "expression"
[[variable]]
name = "a"
lower = 0
upper = 1
[[variable]]
name = "b"
lower = 0
upper = 1
[[variable]]
name = "c"
lower = 0
upper = 1
[[qoi]]
name = "s"
expression = ")toml" + expression + R"toml("
[[requirement]]
qoi = "s"
)toml" + requirement + "\n" + tail;
}

std::string problem_with_space(const std::string& space) { return problem_in_abc("a + b + c", "max = 2", space); }

void expect_space_error(const std::string& space, const std::string& needle, const std::string& field = "variables") {
  const LoadedProblem lp = load_problem_from_string(problem_with_space(space), "spaces.toml");
  try {
    read_space_groups(lp.problem);
    FAIL() << "expected an InputError for " << space;
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("spaces.toml:"), std::string::npos) << m;  // file and line
    EXPECT_NE(m.find(field), std::string::npos) << m;
    EXPECT_NE(m.find(needle), std::string::npos) << m;
  }
}

TEST(SpaceGroups, ProblemFileErrorsNameFileLineAndField) {
  expect_space_error("[[space.group]]\nvariables = [\"a\", \"zz\"]\n", "unknown variable 'zz'");
  expect_space_error("[[space.group]]\nvariables = [\"a\", \"b\"]\n[[space.group]]\nvariables = [\"b\", \"c\"]\n",
                     "'b' is already in group 1");
  expect_space_error("[[space.group]]\nvariables = [\"a\", \"b\", \"c\"]\n", "exactly two variables, not 3");
  const LoadedProblem lp = load_problem_from_string(problem_with_space("[space]\nmax_vertices = 12\n[[space.group]]\nvariables = [\"c\", \"a\"]\n"), "ok.toml");
  const SpaceGroupSettings s = read_space_groups(lp.problem);
  ASSERT_EQ(s.pairs.size(), 1u);
  EXPECT_EQ(s.pairs[0].first, 2u);
  EXPECT_EQ(s.pairs[0].second, 0u);
  EXPECT_EQ(s.max_vertices, 12u);
  EXPECT_TRUE(s.convex);
  const LoadedProblem nc = load_problem_from_string(problem_with_space("[space]\nconvex = false\n[[space.group]]\nvariables = [\"a\", \"b\"]\n"), "nc.toml");
  EXPECT_FALSE(read_space_groups(nc.problem).convex);
  expect_space_error("[space]\nconvex = 1\n[[space.group]]\nvariables = [\"a\", \"b\"]\n", "expected true or false", "convex");
}

// Ball |x| <= 0.9: a disc of radius 0.8 x [-0.3, 0.3] is inside (0.8^2 + 0.3^2 < 0.81);
// radius 0.85 x [-0.3, 0.3] is not (its rim at the interval's ends lies at 0.901).
TEST(VerifySpace, CatchesAPolygonThatHoldsABadDesign) {
  const LoadedProblem lp = load_problem(example("ball-3d-disc"));
  VerifyOptions o;
  o.samples = 2000;
  Evaluator ev(lp.model);
  const Verification good = verify_space(lp.problem, ev, disc_space(0.8, 0.3), o);
  EXPECT_FALSE(good.violates);
  EXPECT_EQ(good.bad, 0u);
  EXPECT_GT(good.worst_case.worst_margin, 0.0);
  const Verification bad = verify_space(lp.problem, ev, disc_space(0.85, 0.3), o);
  EXPECT_TRUE(bad.violates);
  EXPECT_TRUE(bad.worst_case.violates);  // the rim's corners are found, although few samples fall there
  EXPECT_NEAR(bad.worst_case.worst_margin, (0.9 - std::hypot(0.85, 0.3)) / 0.9, 1e-3);
}

// A U-shaped (non-convex) polygon in (a, b) whose only bad designs lie in a disc inside
// its left arm, away from every vertex and edge: the search finds one, and
// every design it evaluates lies in the polygon (the segment from the
// centroid, which lies in the U's gap, would leave it).
TEST(FindWorstInSpace, NonConvexPolygonIsSearchedInsideAndThrough) {
  const LoadedProblem lp = load_problem_from_string(problem_in_abc("(a - 0.175)^2 + (b - 0.6)^2", "min = 0.01", ""), "u.toml");
  const Polygon u{{0.05, 0.05}, {0.95, 0.05}, {0.95, 0.95}, {0.7, 0.95}, {0.7, 0.3}, {0.3, 0.3}, {0.3, 0.95}, {0.05, 0.95}};
  ASSERT_FALSE(polygon_contains(u, polygon_centroid(u)));
  ProductSpace s{Box({0, 0, 0}, {1, 1, 1}), {{0, 1, u}}};  // c: an interval the QoI ignores
  s.update_bounds();
  Evaluator ev(lp.model);
  SearchMemo memo(lp.problem);
  const WorstCaseResult w = find_worst_in_space(lp.problem, ev, s, WorstCaseOptions{}, 2000, &memo);
  EXPECT_TRUE(w.violates);
  ASSERT_EQ(w.design.size(), 3u);
  EXPECT_LT(std::hypot(w.design[0] - 0.175, w.design[1] - 0.6), 0.1);
  ASSERT_GT(memo.archive.size(), 0u);
  for (std::size_t i = 0; i < memo.archive.size(); ++i) {
    const auto x = memo.archive.design(i);
    EXPECT_TRUE(polygon_contains(u, {x[0], x[1]}, 1e-9)) << "(" << x[0] << ", " << x[1] << ")";
  }
}

}  // namespace
