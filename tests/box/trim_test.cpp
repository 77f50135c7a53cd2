// The trimming step: cuts against bad samples, checked against brute force,
// and the slope trim against a violation, checked against its linear model.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "solspace/box/trim.hpp"

using namespace solspace;

namespace {

Matrix rows(const std::vector<std::vector<double>>& r) {
  Matrix m(static_cast<Eigen::Index>(r.size()), r.empty() ? 0 : static_cast<Eigen::Index>(r[0].size()));
  for (std::size_t i = 0; i < r.size(); ++i)
    for (std::size_t j = 0; j < r[i].size(); ++j) m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = r[i][j];
  return m;
}

bool in_interior(const Box& b, std::span<const double> x) {
  for (std::size_t i = 0; i < b.dims(); ++i)
    if (!(x[i] > b.lower(i) && x[i] < b.upper(i))) return false;
  return true;
}

std::size_t count_inside(const Box& b, const Matrix& pts) {
  std::size_t n = 0;
  for (Eigen::Index r = 0; r < pts.rows(); ++r) n += b.contains(row_span(pts, r)) ? 1 : 0;
  return n;
}

Matrix uniform(std::mt19937_64& rng, std::size_t n, const Box& box) {
  Matrix m(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(box.dims()));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (std::size_t j = 0; j < box.dims(); ++j) m(r, static_cast<Eigen::Index>(j)) = box.lower(j) + u(rng) * box.width(j);
  return m;
}

// The most good points any box with faces at the original faces or at bad
// coordinates can hold without a bad point in its interior (2-D).
std::size_t brute_force_best(const Box& box, const Matrix& good, const Matrix& bad) {
  std::vector<std::vector<double>> faces(2);
  for (std::size_t j = 0; j < 2; ++j) {
    faces[j] = {box.lower(j), box.upper(j)};
    for (Eigen::Index r = 0; r < bad.rows(); ++r) faces[j].push_back(bad(r, static_cast<Eigen::Index>(j)));
  }
  std::size_t best = 0;
  for (double l0 : faces[0])
    for (double u0 : faces[0])
      for (double l1 : faces[1])
        for (double u1 : faces[1]) {
          if (l0 > u0 || l1 > u1) continue;
          const Box b({l0, l1}, {u0, u1});
          bool pure = true;
          for (Eigen::Index r = 0; r < bad.rows() && pure; ++r) pure = !in_interior(b, row_span(bad, r));
          if (pure) best = std::max(best, count_inside(b, good));
        }
  return best;
}

}  // namespace

TEST(Trim, OneBadSampleGetsTheCheapestCut) {
  // Good designs on a 10 x 10 grid in [0,10]^2; one bad design at (7.5, 2.5).
  std::vector<std::vector<double>> g;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) g.push_back({i + 0.5, j + 0.5});
  const Box box({0, 0}, {10, 10});
  TrimSettings s;
  const TrimResult r = trim_box(box, rows(g), rows({{7.6, 2.5}}), s);
  // Moving the upper x face to 7.6 loses the two columns x = 8.5, 9.5 (20);
  // every other cut loses more (x lower: 80, y lower: 30, y upper: 70).
  EXPECT_EQ(r.good_lost, 20U);
  EXPECT_EQ(r.good_kept, 80U);
  EXPECT_EQ(r.cuts, 1U);
  EXPECT_EQ(r.bad_excluded, 1U);
  EXPECT_DOUBLE_EQ(r.box.upper(0), 7.6);
  EXPECT_DOUBLE_EQ(r.box.lower(1), 0.0);
}

TEST(Trim, VolumeBreaksTiesBetweenCutsThatLoseNothing) {
  // No good design near the bad one: every cut loses nothing, and the one
  // closest to its face (relative to the width) keeps the most volume.
  const Box box({0, 0}, {10, 100});
  const TrimResult r = trim_box(box, rows({{5, 50}}), rows({{9, 3}}), TrimSettings{});
  EXPECT_EQ(r.good_lost, 0U);
  // Candidates keep 9/10 (x upper), 1/10 (x lower), 3/100, 97/100 (y lower): y lower wins.
  EXPECT_DOUBLE_EQ(r.box.lower(1), 3.0);
  EXPECT_DOUBLE_EQ(r.box.upper(0), 10.0);
  // With weight 0 on x, a cut in x costs no size at all and wins.
  TrimSettings wx;
  wx.weights = {0.0, 1.0};
  EXPECT_DOUBLE_EQ(trim_box(box, rows({{5, 50}}), rows({{9, 3}}), wx).box.lower(1), 0.0);
}

TEST(Trim, ResultsArePureAndCountsAreConsistent) {
  std::mt19937_64 rng(11);
  const Box box({-1, 0, 5}, {1, 2, 6});
  for (TrimMethod m : {TrimMethod::best, TrimMethod::greedy, TrimMethod::centre_first, TrimMethod::classic}) {
    for (int k = 0; k < 50; ++k) {
      const Matrix good = uniform(rng, 200, box), bad = uniform(rng, 30, box);
      TrimSettings s;
      s.method = m;
      const TrimResult r = trim_box(box, good, bad, s);
      EXPECT_TRUE(r.box.is_inside(box));
      for (Eigen::Index i = 0; i < bad.rows(); ++i) EXPECT_FALSE(in_interior(r.box, row_span(bad, i)));
      EXPECT_EQ(r.good_kept, count_inside(r.box, good));
      EXPECT_EQ(r.good_kept + r.good_lost, 200U);
      EXPECT_EQ(r.bad_excluded, 30U);
      EXPECT_EQ(r.bad_remaining, 0U);
    }
  }
}

TEST(Trim, ImprovedTrimsComeCloserToTheBruteForceOptimumThanTheClassicTrim) {
  // Random sample sets in the unit square (40 good, 6 bad designs): the most
  // good designs any pure box keeps, by brute force, against each method.
  std::mt19937_64 rng(3);
  const Box box({0, 0}, {1, 1});
  const TrimMethod methods[] = {TrimMethod::classic, TrimMethod::centre_first, TrimMethod::greedy, TrimMethod::best};
  int optimal[4] = {0, 0, 0, 0};
  double gap[4] = {0, 0, 0, 0};
  const int trials = 200;
  for (int k = 0; k < trials; ++k) {
    const Matrix good = uniform(rng, 40, box), bad = uniform(rng, 6, box);
    const std::size_t best = brute_force_best(box, good, bad);
    std::size_t kept[4];
    for (int m = 0; m < 4; ++m) {
      TrimSettings s;
      s.method = methods[m];
      kept[m] = trim_box(box, good, bad, s).good_kept;
      ASSERT_LE(kept[m], best);
      optimal[m] += kept[m] == best;
      gap[m] += static_cast<double>(best - kept[m]) / static_cast<double>(best);
    }
    EXPECT_GE(kept[3], std::max({kept[0], kept[1], kept[2]}));  // best of the three
  }
  // Measured on these 200 sets: the mean share of good designs lost beyond
  // the optimum is 9.0 % (classic), 6.9 % (centre-first), 3.1 % (greedy) and
  // 1.3 % (best); best finds the optimum in 85 % of the sets.
  EXPECT_LT(gap[2], 0.6 * gap[0]);
  EXPECT_LT(gap[3], 0.3 * gap[0]);
  EXPECT_GT(optimal[2], optimal[0]);
  EXPECT_GT(optimal[3], trials * 3 / 4);
}

TEST(Trim, MinimumWidthsAndFrozenVariablesRestrictTheCuts) {
  const Box box({0, 0}, {10, 10});
  const Matrix bad = rows({{9, 9}});
  TrimSettings s;
  s.min_widths = {9.5, 0.0};  // an x cut would leave 9 < 9.5
  const TrimResult r = trim_box(box, rows({{5, 5}}), bad, s);
  EXPECT_DOUBLE_EQ(r.box.upper(0), 10.0);
  EXPECT_DOUBLE_EQ(r.box.upper(1), 9.0);
  s.frozen = {false, true};  // now no allowed cut is left
  const TrimResult stuck = trim_box(box, rows({{5, 5}}), bad, s);
  EXPECT_EQ(stuck.bad_remaining, 1U);
  EXPECT_EQ(stuck.bad_excluded, 0U);
  EXPECT_EQ(stuck.box, box);
}

TEST(Trim, ZeroWidthVariablesDoNotHideBadDesigns) {
  // x2 fixed at 3: a bad design with x2 = 3 lies in the box and must be cut in x1.
  const Box box({0, 3}, {10, 3});
  TrimSettings s;
  s.frozen = {false, true};
  const TrimResult r = trim_box(box, rows({{2, 3}}), rows({{8, 3}, {5, 4}}), s);
  EXPECT_DOUBLE_EQ(r.box.upper(0), 8.0);
  EXPECT_EQ(r.cuts, 1U);
}

TEST(Trim, SlopeTrimMeetsItsLinearTargetAndSharesTheShrinkOptimally) {
  // Margin m(x) = (c - a . x) / c with a = (1, 2, 4), c = 4 on [0,1]^3: the
  // upper corner violates with m = -3/4. The trim moves the three upper faces
  // in until the linearised (here exact) margin at the new corner is
  // overshoot * |m|, maximising the log volume: a_i * width_i equal (KKT).
  const Box box({0, 0, 0}, {1, 1, 1});
  const std::vector<double> a{1, 2, 4};
  const double c = 4;
  const std::vector<double> corner{1, 1, 1};
  const double m = (c - 7.0) / c;
  const std::vector<double> slope{-a[0] / c, -a[1] / c, -a[2] / c};
  const auto t = trim_against_violation(box, corner, m, slope, TrimSettings{}, 0.1);
  ASSERT_TRUE(t.has_value());
  EXPECT_TRUE(t->by_slope);
  double s = 0;
  for (int i = 0; i < 3; ++i) s += a[static_cast<std::size_t>(i)] * t->box.upper(static_cast<std::size_t>(i));
  EXPECT_NEAR((c - s) / c, 0.1 * 0.75, 1e-9);
  // Unclamped widths satisfy a_i u_i = const; the widest (a = 1) is clamped at 1 if needed.
  EXPECT_NEAR(a[1] * t->box.upper(1), a[2] * t->box.upper(2), 1e-9);
  EXPECT_LE(t->box.upper(0), 1.0);
  EXPECT_DOUBLE_EQ(t->box.lower(0), 0.0);
}

TEST(Trim, SlopeTrimRespectsAMinimumWidthNearAFace) {
  // The point lies within 1 % of x's upper face, but snapping that face to it
  // would leave x narrower than its minimum width: only y may move, and the
  // result keeps x's minimum width and still excludes the point's violation.
  const Box box({0, 0}, {10, 10});
  TrimSettings s;
  s.min_widths = {9.95, 0.0};
  const std::vector<double> point{9.93, 9.99};
  const std::vector<double> slope{-0.1, -0.1};  // margin falls toward both upper faces
  const auto t = trim_against_violation(box, point, -0.2, slope, s, 0.1);
  ASSERT_TRUE(t.has_value());
  EXPECT_GE(t->box.width(0), 9.95);
  EXPECT_LT(t->box.upper(1), point[1]);
  // Linearised margin at the new corner (x at its upper face, y at the cut) is positive.
  const double corner = -0.2 - 0.1 * (t->box.upper(0) - point[0]) - 0.1 * (t->box.upper(1) - point[1]);
  EXPECT_GT(corner, 0.0);
}

TEST(Trim, SlopeTrimCutsThroughAnInteriorViolation) {
  // A violation strictly inside the box (zero slope there): one face moves
  // past it by 1 % of the width, in the variable and on the side that keep
  // the most volume.
  const Box box({0, 0}, {10, 10});
  const auto t = trim_against_violation(box, std::vector<double>{8.5, 4}, -0.2, std::vector<double>{0, 0}, TrimSettings{});
  ASSERT_TRUE(t.has_value());
  EXPECT_FALSE(t->by_slope);
  EXPECT_DOUBLE_EQ(t->box.upper(0), 8.4);
  EXPECT_EQ(t->box.lower(1), 0.0);
  // With a slope in the cut variable the cut goes past the point to where the
  // linearised margin reaches overshoot * |margin|: 8.5 - 0.2 * 1.1 / 0.5.
  const auto s = trim_against_violation(box, std::vector<double>{8.5, 4}, -0.2, std::vector<double>{-0.5, 0}, TrimSettings{});
  ASSERT_TRUE(s.has_value());
  EXPECT_NEAR(s->box.upper(0), 8.5 - 0.44, 1e-12);
  // A point 0.5 % of the width from a face counts as on it: no sliver cut.
  const auto f = trim_against_violation(box, std::vector<double>{9.95, 4}, -0.2, std::vector<double>{-0.5, 0}, TrimSettings{});
  ASSERT_TRUE(f.has_value());
  EXPECT_TRUE(f->by_slope);
  EXPECT_NEAR(f->box.upper(0), 9.95 - 0.44, 1e-9);  // from the point, not the face
  // Nothing may move: no trim.
  TrimSettings frozen;
  frozen.frozen = {true, true};
  EXPECT_FALSE(trim_against_violation(box, std::vector<double>{8.5, 4}, -0.2, std::vector<double>{0, 0}, frozen).has_value());
}
