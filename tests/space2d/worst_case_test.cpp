// The 2-D space's worst-case search on a linear margin, where the worst
// design is a corner known in closed form: every corner without a focus,
// only the corners holding a moved part with one, and the memo's reuse.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "solspace/problem/load.hpp"
#include "solspace/space2d/optimizer.hpp"

using namespace solspace;

namespace {

// q = x1 + 2 x2 + 3 x3 <= 4 on [0, 1]^3: margin (4 - q) / 1.
LoadedProblem linear_problem() {
  std::string toml = "[problem]\nname = \"linear\"\n[model]\ntype = \"expression\"\n";
  for (const char* v : {"x1", "x2", "x3"}) toml += std::string("[[variable]]\nname = \"") + v + "\"\nlower = 0\nupper = 1\nreference = 0\n";
  toml += "[[qoi]]\nname = \"q\"\nexpression = \"x1 + 2 * x2 + 3 * x3\"\n[[requirement]]\nqoi = \"q\"\nmax = 4\nscale = 1\n";
  return load_problem_from_string(toml, "linear.toml");
}

// (x1, x2) a pentagon, x3 in [0.2, 0.6].
ProductSpace pentagon_space() {
  ProductSpace s;
  s.box = Box({0, 0, 0.2}, {1, 1, 0.6});
  s.groups.push_back({0, 1, {{0.1, 0.1}, {0.7, 0.1}, {0.9, 0.5}, {0.5, 0.9}, {0.1, 0.6}}});
  s.update_bounds();
  return s;
}

double margin(double x1, double x2, double x3) { return 4.0 - (x1 + 2 * x2 + 3 * x3); }

// The smallest margin over the corners: the vertex with the largest x1 + 2 x2, with the chosen x3.
double worst_corner(const ProductSpace& s, double x3) {
  double w = std::numeric_limits<double>::infinity();
  for (const Point2& v : s.groups[0].polygon) w = std::min(w, margin(v.x, v.y, x3));
  return w;
}

WorstCaseOptions corners_only() {
  WorstCaseOptions o;
  o.local_starts = 0;
  return o;
}

}  // namespace

TEST(Space2dWorstCase, EveryCornerWithoutAFocus) {
  const LoadedProblem lp = linear_problem();
  Evaluator ev(lp.model);
  const ProductSpace s = pentagon_space();
  const WorstCaseResult w = find_worst_in_space(lp.problem, ev, s, corners_only());
  EXPECT_TRUE(w.all_corners);
  EXPECT_EQ(w.corners, 10u);  // 5 vertices x 2 ends
  EXPECT_NEAR(w.worst_margin, worst_corner(s, 0.6), 1e-12);  // (0.5, 0.9), x3 = 0.6: 4 - 4.1
  EXPECT_TRUE(w.violates);
}

TEST(Space2dWorstCase, AFocusHoldsTheMovedEndAndTheMovedVertex) {
  const LoadedProblem lp = linear_problem();
  Evaluator ev(lp.model);
  const ProductSpace s = pentagon_space();
  // The lower end of x3 moved to 0.2: only corners with x3 = 0.2.
  const WorstCaseResult low = find_worst_in_space(lp.problem, ev, s, corners_only(), std::numeric_limits<std::size_t>::max(),
                                                  nullptr, {{2, 0.2}});
  EXPECT_FALSE(low.all_corners);
  EXPECT_EQ(low.corners, 5u);
  // Its worst corner (0.5, 0.9, 0.2) has the margin 1.1; the edge midpoint
  // (0.7, 0.7) with x3 at its centre 0.4 is worse: 0.7. No violation seen.
  EXPECT_NEAR(worst_corner(s, 0.2), 1.1, 1e-12);
  EXPECT_NEAR(low.worst_margin, margin(0.7, 0.7, 0.4), 1e-12);
  EXPECT_FALSE(low.violates);

  // A vertex moved to about (0.72, 0.12): held at its nearest vertex (0.7, 0.1),
  // so the violating corner (0.5, 0.9, 0.6) is not among the corners; the
  // worst design is the edge midpoint (0.7, 0.7) with x3 at its centre 0.4.
  const WorstCaseResult vertex = find_worst_in_space(lp.problem, ev, s, corners_only(), std::numeric_limits<std::size_t>::max(),
                                                     nullptr, {{0, 0.72}, {1, 0.12}});
  EXPECT_EQ(vertex.corners, 2u);
  EXPECT_NEAR(vertex.worst_margin, margin(0.7, 0.7, 0.4), 1e-12);
  EXPECT_FALSE(vertex.violates);
  // The vertex nearest (0.52, 0.93) is the worst one: the violating corner is found.
  const WorstCaseResult worst = find_worst_in_space(lp.problem, ev, s, corners_only(), std::numeric_limits<std::size_t>::max(),
                                                    nullptr, {{0, 0.52}, {1, 0.93}});
  EXPECT_NEAR(worst.worst_margin, worst_corner(s, 0.6), 1e-12);
  EXPECT_TRUE(worst.violates);
}

TEST(Space2dWorstCase, TheMemoEvaluatesOnlyWhatChanged) {
  const LoadedProblem lp = linear_problem();
  Evaluator ev(lp.model);
  ProductSpace s = pentagon_space();
  SearchMemo memo(lp.problem);
  const WorstCaseResult first = find_worst_in_space(lp.problem, ev, s, corners_only(), std::numeric_limits<std::size_t>::max(), &memo);
  EXPECT_GT(first.evaluations, 10u);  // corners, edge midpoints, centre
  const WorstCaseResult again = find_worst_in_space(lp.problem, ev, s, corners_only(), std::numeric_limits<std::size_t>::max(), &memo);
  EXPECT_EQ(again.evaluations, 0u);
  EXPECT_EQ(again.worst_margin, first.worst_margin);
  s.box.set_upper(2, 0.5);  // the upper end moved: its 5 corners are new, and the centre and edge midpoints (x3 at its centre)
  const WorstCaseResult moved = find_worst_in_space(lp.problem, ev, s, corners_only(), std::numeric_limits<std::size_t>::max(), &memo);
  EXPECT_EQ(moved.evaluations, 5u + 1u + 5u);
  EXPECT_NEAR(moved.worst_margin, worst_corner(s, 0.5), 1e-12);
}
