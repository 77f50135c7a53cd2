#include <gtest/gtest.h>

#include "solspace/core/error.hpp"
#include "solspace/core/toml_reader.hpp"

using namespace solspace;

namespace {
std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(TomlReader, UnknownKeyIsLocatedAndSuggestsTheClosestKey) {
  const auto t = parse_toml_string("[v]\nname = \"x\"\nuper = 3\n", "p.toml");
  TomlReader r(*t["v"].as_table(), "p.toml", "[v]");
  const auto m = message_of([&] { r.reject_unknown_keys({"name", "lower", "upper"}); });
  EXPECT_NE(m.find("p.toml:3"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'upper'"), std::string::npos) << m;
}

TEST(TomlReader, WrongTypeNamesTheFieldAndTheType) {
  const auto t = parse_toml_string("lower = \"zero\"\n", "p.toml");
  TomlReader r(t, "p.toml", "[[variable]] 'x'");
  const auto m = message_of([&] { (void)r.number("lower"); });
  EXPECT_NE(m.find("p.toml:1:"), std::string::npos) << m;
  EXPECT_NE(m.find("lower"), std::string::npos) << m;
  EXPECT_NE(m.find("expected a number, found a string"), std::string::npos) << m;
}

TEST(TomlReader, SyntaxErrorHasLineAndColumn) {
  const auto m = message_of([] { parse_toml_string("a = 1\nb = [1, 2\n", "bad.toml"); });
  EXPECT_NE(m.find("bad.toml:"), std::string::npos) << m;
  EXPECT_NE(m.find("TOML syntax error"), std::string::npos) << m;
}

TEST(TomlReader, IntegersAreNumbers) {
  const auto t = parse_toml_string("n = 3\n", "p.toml");
  TomlReader r(t, "p.toml", "x");
  EXPECT_DOUBLE_EQ(r.number("n"), 3.0);
  EXPECT_EQ(r.integer("n"), 3);
}
