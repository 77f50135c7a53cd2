#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "solspace/core/classification.hpp"
#include "solspace/core/problem.hpp"

using namespace solspace;

TEST(Requirement, MarginIsNormalisedAndPositiveWhenFulfilled) {
  Requirement r;
  r.qoi = "a";
  r.max = 8.0;
  r.scale = 8.0;
  EXPECT_DOUBLE_EQ(r.margin(4.0), 0.5);
  EXPECT_DOUBLE_EQ(r.margin(8.0), 0.0);
  EXPECT_TRUE(r.holds(8.0));
  EXPECT_DOUBLE_EQ(r.margin(12.0), -0.5);
  EXPECT_FALSE(r.holds(12.0));
}

TEST(Requirement, TwoSidedMarginIsTheCloserLimit) {
  Requirement r;
  r.qoi = "x";
  r.min = 2.0;
  r.max = 6.0;
  r.scale = 2.0;
  EXPECT_DOUBLE_EQ(r.margin(4.0), 1.0);
  EXPECT_DOUBLE_EQ(r.margin(5.0), 0.5);
  EXPECT_DOUBLE_EQ(r.margin(1.0), -0.5);
  EXPECT_EQ(r.describe(), "2 <= x <= 6");
}

TEST(Requirement, DescriptionRoundsToSixDigitsButTheBoundStaysExact) {
  Requirement r;
  r.qoi = "c_x";
  r.min = 0.5480052053541622;
  r.max = 0.826849006836158;
  EXPECT_EQ(r.describe(), "0.548005 <= c_x <= 0.826849");
  EXPECT_TRUE(r.holds(0.5480052053541622));
  EXPECT_FALSE(r.holds(0.5480052));
}

TEST(Requirement, NaNNeverHolds) {
  Requirement r;
  r.max = 1.0;
  EXPECT_EQ(r.margin(std::nan("")), -std::numeric_limits<double>::infinity());
  EXPECT_FALSE(r.holds(std::nan("")));
}

TEST(Classification, FailedIsItsOwnClassAndNeverGood) {
  Problem p;
  p.qois = {{"a", "", ""}, {"b", "", ""}};
  Requirement ra;
  ra.qoi = "a";
  ra.qoi_index = 0;
  ra.max = 1.0;
  Requirement rb;
  rb.qoi = "b";
  rb.qoi_index = 1;
  rb.min = 0.0;
  p.requirements = {ra, rb};
  EvaluationBatch r;
  r.resize(4, 2);
  r.values << 0.5, 1.0,   // good
      2.0, 1.0,           // violates a
      2.0, -1.0,          // violates a and b
      0.0, 0.0;
  r.fail(3, "crashed");
  const auto c = classify(p, r);
  EXPECT_EQ(c.classes[0], DesignClass::good);
  EXPECT_EQ(c.classes[1], DesignClass::bad);
  EXPECT_EQ(c.violated_names(p, 1), "a");
  EXPECT_EQ(c.violated_names(p, 2), "a;b");
  EXPECT_EQ(c.classes[3], DesignClass::failed);
  EXPECT_FALSE(c.good(3));
  EXPECT_TRUE(c.violated(3).empty());
  EXPECT_EQ(c.count(DesignClass::good), 1U);
  EXPECT_EQ(c.worst_margin[3], -std::numeric_limits<double>::infinity());
}
