#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "solspace/core/enum_names.hpp"

using namespace solspace;

namespace {
enum class Colour { red, grey, blue };
constexpr EnumName<Colour> kColours[] = {{Colour::red, "red"}, {Colour::grey, "grey"}, {Colour::grey, "gray"}};

// A table carrying more per value than the name.
struct Solver {
  Colour value;
  std::string_view name;
  int order;
};
constexpr Solver kSolvers[] = {{Colour::red, "fast", 1}, {Colour::blue, "exact", 4}};
}  // namespace

// The lookups are constexpr: a table can be checked at compile time.
static_assert(name_of(kColours, Colour::grey) == "grey");
static_assert(value_of(kColours, "gray") == Colour::grey);
static_assert(!value_of(kColours, "Grey").has_value());

TEST(EnumNames, TheFirstEntryOfAValueIsItsNameAndLaterOnesAreAliases) {
  EXPECT_EQ(name_of(kColours, Colour::red), "red");
  EXPECT_EQ(name_of(kColours, Colour::grey), "grey");
  EXPECT_EQ(value_of(kColours, "grey"), Colour::grey);
  EXPECT_EQ(value_of(kColours, "gray"), Colour::grey);
  EXPECT_EQ(enum_names(kColours), (std::vector<std::string>{"red", "grey"}));
}

TEST(EnumNames, AValueOrNameNotInTheTableIsNamedAsSuch) {
  EXPECT_EQ(name_of(kColours, Colour::blue), "?");
  EXPECT_FALSE(value_of(kColours, "").has_value());
  EXPECT_FALSE(value_of(kColours, "blue").has_value());
}

TEST(EnumNames, TablesMayCarryMoreThanTheName) {
  EXPECT_EQ(name_of(kSolvers, Colour::blue), "exact");
  EXPECT_EQ(value_of(kSolvers, "fast"), Colour::red);
  EXPECT_EQ(entry_of(kSolvers, Colour::blue).order, 4);
  EXPECT_EQ(enum_names(kSolvers), (std::vector<std::string>{"fast", "exact"}));
}
