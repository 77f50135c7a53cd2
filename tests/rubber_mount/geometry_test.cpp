// The mount's parameters: names, validity and the bonded lengths that the
// validity check relies on.
#include <gtest/gtest.h>

#include <cmath>

#include "solspace/rubber_mount/geometry.hpp"

using solspace::rubber_mount::MountGeometry;

TEST(MountGeometry, ReferenceIsTable9AndValid) {
  const auto g = MountGeometry::reference();
  EXPECT_DOUBLE_EQ(g.D, 41.25);
  EXPECT_DOUBLE_EQ(g.t, 29.3);
  EXPECT_DOUBLE_EQ(g.h1, 17.0);
  EXPECT_DOUBLE_EQ(g.h2, 15.0);
  EXPECT_DOUBLE_EQ(g.t_l1, 3.1);
  EXPECT_DOUBLE_EQ(g.t_l2, 3.05);
  std::string why;
  EXPECT_TRUE(g.IsValid(&why)) << why;
}

TEST(MountGeometry, ParametersByName) {
  MountGeometry g;
  for (const auto& name : MountGeometry::parameter_names()) {
    ASSERT_TRUE(g.get(name).has_value()) << name;
    EXPECT_TRUE(g.set(name, *g.get(name) + 0.25));
  }
  EXPECT_DOUBLE_EQ(g.D, 41.5);
  EXPECT_FALSE(g.set("diameter", 40.0));
  EXPECT_FALSE(g.get("diameter").has_value());
  EXPECT_NE(g.Summary().find("t_l2 = 3.3"), std::string::npos) << g.Summary();
}

// The bonded length on the horizontal arm, computed by hand: the lug face at
// z = h1/2 + t_l1 runs from the lug corner x = h2/2 + t_l2 to the arm's tip
// radius; the core face from the relief circle to the tip.
TEST(MountGeometry, BondedLengthsFollowTheSection) {
  MountGeometry g;
  g.r_c = 0.0;
  const double r_tip = g.D / 2 - g.g_x;
  const double lug = std::sqrt(r_tip * r_tip - std::pow(g.h1 / 2 + g.t_l1, 2)) - (g.h2 / 2 + g.t_l2);
  const double core = std::sqrt(r_tip * r_tip - std::pow(g.h1 / 2, 2)) - g.h2 / 2;
  EXPECT_NEAR(g.bonded_length_horizontal(), std::min(lug, core), 1e-12);
  // The relief circle shortens the layers from the inside.
  MountGeometry relieved = g;
  relieved.r_c = 16.0;  // reaches past the lug corners
  EXPECT_LT(relieved.bonded_length_horizontal(), g.bonded_length_horizontal());
  EXPECT_LT(relieved.bonded_length_vertical(), g.bonded_length_vertical());
}

TEST(MountGeometry, InvalidGeometriesAreExplained) {
  std::string why;
  MountGeometry g;
  g.t_l1 = 0.0;
  EXPECT_FALSE(g.IsValid(&why));
  EXPECT_NE(why.find("t_l1 must be positive"), std::string::npos) << why;

  g = MountGeometry{};
  g.D = std::nan("");
  EXPECT_FALSE(g.IsValid(&why));
  EXPECT_NE(why.find("D must be positive"), std::string::npos) << why;

  g = MountGeometry{};
  g.h1 = 30.0;  // the arms no longer fit
  EXPECT_FALSE(g.IsValid(&why));
  EXPECT_NE(why.find("do not fit"), std::string::npos) << why;

  g = MountGeometry{};
  g.r_c = 18.0;  // the relief leaves the vertical arm's layer a sliver
  EXPECT_FALSE(g.IsValid(&why));
  EXPECT_NE(why.find("vertical arm"), std::string::npos) << why;

  g = MountGeometry{};
  g.g_z = 11.0;
  EXPECT_FALSE(g.IsValid(&why));
  EXPECT_NE(why.find("clearances"), std::string::npos) << why;
}
