#include <gtest/gtest.h>

#include "cli.hpp"
#include "solspace/component/cascade.hpp"
#include "solspace/core/error.hpp"
#include "solspace/problem/load.hpp"
#include "temp_dir.hpp"

using namespace solspace;
using namespace solspace::component;

namespace {
const char* kComponent = R"(
[problem]
name = "mount"
[model]
type = "expression"
[[variable]]
name = "a"
lower = 0
upper = 1
[[qoi]]
name = "k"
unit = "kN/mm"
expression = "2*a"
[[qoi]]
name = "m"
expression = "a^2"
[[requirement]]
qoi = "m"
max = 0.5
[[requirement]]
qoi = "k"
max = 100
[cascade]
[[cascade.map]]
qoi = "k"
variable = "c_x"
factor = 2.0
)";

const char* kBox = R"({"problem": "system", "variables": {"c_x": {"lower": 0.3, "upper": 0.4, "unit": "kN/mm"},
                        "z1": {"lower": 0.31, "upper": 0.31, "unit": "m"}}})";

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Cascade, BoxRangesBecomeRequirementsWithTheFactor) {
  test::TempDir dir;
  const auto box = dir.write("box.json", kBox);
  const auto lp = load_problem_from_string(kComponent, "mount.toml");
  const auto spec = read_cascade_spec(lp.problem);
  const auto r = cascade(read_system_box(box.string()), lp.problem, spec);
  ASSERT_EQ(r.requirements.size(), 1U);
  EXPECT_DOUBLE_EQ(r.requirements[0].lower, 0.6);
  EXPECT_DOUBLE_EQ(r.requirements[0].upper, 0.8);
  EXPECT_EQ(r.requirements[0].unit, "kN/mm");
  const Problem p = with_requirements(lp.problem, r);
  // The file's requirement on k is replaced; the one on m stays.
  ASSERT_EQ(p.requirements.size(), 2U);
  EXPECT_EQ(p.requirements[0].qoi, "m");
  EXPECT_EQ(p.requirements[1].qoi, "k");
  EXPECT_TRUE(p.requirements[1].holds(0.7));
  EXPECT_FALSE(p.requirements[1].holds(0.81));
  EXPECT_DOUBLE_EQ(p.requirements[1].scale, 0.1);
}

TEST(Cascade, MappingToAnUnknownBoxVariableIsAnError) {
  test::TempDir dir;
  const auto box = dir.write("box.json", kBox);
  std::string text = kComponent;
  text.replace(text.find("variable = \"c_x\""), 16, "variable = \"c_y\"");
  const auto lp = load_problem_from_string(text, "mount.toml");
  const auto m = error_of([&] { cascade(read_system_box(box.string()), lp.problem, read_cascade_spec(lp.problem)); });
  EXPECT_NE(m.find("has no variable 'c_y'"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'c_x'"), std::string::npos) << m;
}

TEST(Cascade, MappingAQoiTheModelLacksIsAnError) {
  std::string text = kComponent;
  text.replace(text.find("qoi = \"k\"\nvariable"), 9, "qoi = \"kk\"");
  const auto lp = load_problem_from_string(text, "mount.toml");
  const auto m = error_of([&] { read_cascade_spec(lp.problem); });
  EXPECT_NE(m.find("mount.toml:"), std::string::npos) << m;
  EXPECT_NE(m.find("no QoI 'kk'"), std::string::npos) << m;
}

TEST(Cascade, AnEmptyRequiredRangeIsAnError) {
  test::TempDir dir;
  const auto box = dir.write("box.json", kBox);
  std::string text = kComponent;
  text.replace(text.find("variable = \"c_x\""), 16, "variable = \"z1\"");
  const auto lp = load_problem_from_string(text, "mount.toml");
  const auto m = error_of([&] { cascade(read_system_box(box.string()), lp.problem, read_cascade_spec(lp.problem)); });
  EXPECT_NE(m.find("empty range"), std::string::npos) << m;
}

TEST(Cascade, CliPrintsAndWritesTheRequirements) {
  test::TempDir dir;
  const auto box = dir.write("box.json", kBox);
  const auto problem = dir.write("mount.toml", kComponent);
  const auto out = (dir / "req.json").string();
  const auto r = test::run_cli({"cascade", box.string(), problem.string(), "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("0.6"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "req.csv"));
  const auto bad = test::run_cli({"cascade", (dir / "missing.json").string(), problem.string()});
  EXPECT_EQ(bad.exit_code, 2);
}
