#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "solspace/core/csv.hpp"
#include "solspace/core/error.hpp"

using namespace solspace;

TEST(Csv, DoublesRoundTripExactly) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int i = 0; i < 2000; ++i) {
    const double v = u(rng) * std::pow(10.0, static_cast<double>(i % 40 - 20));
    EXPECT_EQ(parse_double(format_double(v)).value(), v);
  }
  EXPECT_EQ(parse_double(format_double(std::numeric_limits<double>::denorm_min())).value(),
            std::numeric_limits<double>::denorm_min());
  EXPECT_TRUE(std::isnan(parse_double("nan").value()));
  EXPECT_FALSE(parse_double("abc").has_value());
  EXPECT_FALSE(parse_double("1.5x").has_value());
  EXPECT_FALSE(parse_double("").has_value());
}

TEST(Csv, QuotedFieldsWithCommasQuotesAndNewlines) {
  CsvWriter w({"a", "b"});
  w.field(std::string_view("x, \"y\"")).field(std::string_view("line1\nline2"));
  w.end_row();
  const CsvTable t = parse_csv(w.str(), "mem");
  ASSERT_EQ(t.rows.size(), 1U);
  EXPECT_EQ(t.rows[0][0], "x, \"y\"");
  EXPECT_EQ(t.rows[0][1], "line1\nline2");
}

TEST(Csv, RaggedRowNamesItsLine) {
  try {
    parse_csv("a,b\n1,2\n3\n", "data.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("data.csv:3"), std::string::npos) << e.what();
  }
}

TEST(Csv, EmptyFileIsAnInputError) { EXPECT_THROW(parse_csv("", "empty.csv"), InputError); }

TEST(Csv, CrLfAndMissingFinalNewline) {
  const CsvTable t = parse_csv("t,ax\r\n0,1\r\n0.1,2", "win.csv");
  ASSERT_EQ(t.rows.size(), 2U);
  EXPECT_EQ(t.header[1], "ax");
  EXPECT_DOUBLE_EQ(t.number(1, 1), 2.0);
  EXPECT_EQ(t.lines[1], 3U);
}
