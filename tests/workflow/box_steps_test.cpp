// The box, verify and verify-boxes workflow steps, against the crash
// problem's analytic optimal box (F1 in [294.5, 516.7] kN, F2 in [516.7,
// 627.8] kN), and their settings errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;
using solspace::test::run_cli;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json json_file(const fs::path& p) { return nlohmann::json::parse(slurp(p)); }

const std::string kCrash = std::string(SOLSPACE_SOURCE_DIR) + "/examples/crash2d/problem.toml";

// The crash problem without its workflow, with `workflow` appended.
std::string crash_with(const std::string& workflow) {
  std::string text = slurp(kCrash);
  text = text.substr(0, text.find("[workflow]"));
  return text + "\n[box.analytic]\nF1 = [2.945e5, 5.167e5]\nF2 = [5.167e5, 6.278e5]\n\n[box.too-big]\nF1 = [2.5e5, 6e5]\nF2 = [5e5, 7e5]\n\n" +
         workflow;
}

}  // namespace

TEST(WorkflowBoxSteps, CertifiedBoxIsVerifiedAndGivenBoxesAreChecked) {
  solspace::test::TempDir tmp;
  const auto problem = tmp.write("p.toml", crash_with(R"(
[workflow]
seed = 4

[[workflow.step]]
kind = "box"

[[workflow.step]]
kind = "verify"
samples = 5000

[[workflow.step]]
kind = "verify-boxes"
samples = 2000

[[workflow.step]]
kind = "validate"
designs = ["box-centre"]
)"));
  const fs::path out = tmp / "out";
  const auto r = run_cli({"run", problem.string(), "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;

  const auto box = json_file(out / "01-box" / "box.json");
  EXPECT_TRUE(box["certified"].get<bool>());
  EXPECT_EQ(box["mode"], "certified");
  const auto& v = box["variables"];
  const double area = (v["F1"]["upper"].get<double>() - v["F1"]["lower"].get<double>()) *
                      (v["F2"]["upper"].get<double>() - v["F2"]["lower"].get<double>()) / 1e6;  // kN^2
  EXPECT_GE(area, 0.95 * 222.2 * 111.1);
  EXPECT_LE(area, 1.001 * 222.2 * 111.1);  // no fully good box is larger
  EXPECT_LE(box["evaluations"].get<int>(), 4000);  // typically about 2,000 (issue: at most 5,000)
  EXPECT_TRUE(fs::exists(out / "01-box" / "requirements.csv"));

  const auto verify = json_file(out / "02-verify" / "verify.json");
  EXPECT_EQ(verify["samples"], 5000);
  EXPECT_EQ(verify["good"], 5000);
  EXPECT_FALSE(verify["violates"].get<bool>());

  // The given boxes, in the order listed by the problem: the analytic one
  // holds, the too-big one is flagged with the requirements that fail.
  const auto boxes = json_file(out / "03-verify-boxes" / "boxes.json");
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_EQ(boxes[0]["name"], "analytic");
  EXPECT_EQ(boxes[1]["name"], "too-big");
  EXPECT_TRUE(boxes[1]["violates"].get<bool>());
  EXPECT_LT(boxes[1]["good"].get<int>(), 2000);
  EXPECT_FALSE(boxes[1]["failures"].empty());

  const auto validation = json_file(out / "04-validate" / "validation.json");
  ASSERT_EQ(validation.size(), 1u);
  EXPECT_TRUE(validation[0]["good"].get<bool>());
  EXPECT_NEAR(validation[0]["design"]["F1"].get<double>(), 0.5 * (v["F1"]["lower"].get<double>() + v["F1"]["upper"].get<double>()), 1e-6);
}

TEST(WorkflowBoxSteps, BoxOnASurrogateIsVerifiedOnTheModel) {
  solspace::test::TempDir tmp;
  const auto problem = tmp.write("p.toml", crash_with(R"(
[workflow]
seed = 2

[[workflow.step]]
kind = "sample"
n = 300

[[workflow.step]]
kind = "surrogate"
model = "gp"
folds = 0
qois = ["order", "a_max", "E_rem"]   # not the problem's order: the box must map them by name

[[workflow.step]]
kind = "box"
on = "surrogate"
mode = "probabilistic"

[[workflow.step]]
kind = "verify"
samples = 2000
search = false
)"));
  const fs::path out = tmp / "out";
  const auto r = run_cli({"run", problem.string(), "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto box = json_file(out / "03-box" / "box.json");
  EXPECT_NE(box["computed_on"].get<std::string>().find("surrogate"), std::string::npos);
  const auto m = json_file(out / "run.json");
  EXPECT_EQ(m["steps"][2]["evaluations"], 0);  // no system-model evaluation: all on the surrogate
  EXPECT_GT(m["steps"][2]["other_evaluations"].get<int>(), 1000);
  // The crash QoIs are linear in F1 and F2, which a GP reproduces closely:
  // the box checked on the true model is at least 97 % good.
  const auto verify = json_file(out / "04-verify" / "verify.json");
  EXPECT_GE(verify["good"].get<double>() / verify["samples"].get<double>(), 0.97);
}

TEST(WorkflowBoxSteps, ABoxOnASurrogateThatMissesARequiredQoiIsRefused) {
  solspace::test::TempDir tmp;
  const auto problem = tmp.write("p.toml", crash_with(R"(
[workflow]
[[workflow.step]]
kind = "sample"
n = 100

[[workflow.step]]
kind = "surrogate"
model = "gp"
folds = 0
qois = ["E_rem"]

[[workflow.step]]
kind = "box"
on = "surrogate"
)"));
  const fs::path out = tmp / "out";
  const auto r = run_cli({"run", problem.string(), "-o", out.string()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("does not predict 'a_max'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "03-box" / "box.json"));
  EXPECT_TRUE(fs::exists(out / "02-surrogate" / "model.json"));  // what was done is kept
}

TEST(WorkflowBoxSteps, BadBoxSettingsAreInputErrorsNamingTheKey) {
  solspace::test::TempDir tmp;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"[[workflow.step]]\nkind = \"box\"\nmode = \"strict\"\n", "unknown mode 'strict'"},
      {"[[workflow.step]]\nkind = \"box\"\nfix = [\"F7\"]\n", "unknown variable 'F7'"},
      {"[[workflow.step]]\nkind = \"box\"\nmin_width = { F1 = \"wide\" }\n", "'F1' must be a number"},
      {"[[workflow.step]]\nkind = \"box\"\non = \"surrogate\"\n", "needs an earlier 'surrogate' step"},
      {"[[workflow.step]]\nkind = \"verify\"\n", "needs an earlier 'box' step"},
      {"[[workflow.step]]\nkind = \"verify\"\nbox = \"nonesuch\"\n", "unknown box 'nonesuch'"},
      {"[[workflow.step]]\nkind = \"verify-boxes\"\nboxes = [\"analytic\", \"other\"]\n", "unknown box 'other'"},
      {"[[workflow.step]]\nkind = \"verify\"\nbox = \"analytic\"\nsamples = 0\n", "'verify'.samples: must be an integer from 1 to"},
      {"[[workflow.step]]\nkind = \"box\"\ntarget_purity = 1.5\n", "target_purity: must lie strictly between 0 and 1"},
      {"[[workflow.step]]\nkind = \"box\"\nfix = { F1 = 2e6 }\n", "lies outside its range"},
      // Each error names its own key.
      {"[[workflow.step]]\nkind = \"box\"\nsamples_per_iteration = 5\n", "'box'.samples_per_iteration: must be 0 (automatic) or at least 10"},
      {"[[workflow.step]]\nkind = \"box\"\nweight = { F1 = -1 }\n", "'box'.weight: 'F1' = -1 must be a finite number >= 0"},
      {"[[workflow.step]]\nkind = \"box\"\nmin_width = { F9 = 1 }\n", "'box'.min_width: unknown variable 'F9'"},
      {"[[workflow.step]]\nkind = \"box\"\ntrim = \"best-of\"\n", "'box'.trim: unknown method 'best-of'; choose best, greedy, centre-first or classic"},
      {"[[workflow.step]]\nkind = \"verify\"\nbox = \"analytic\"\nconfidence = 0\n", "'verify'.confidence: must lie strictly between 0 and 1"},
      {"[[workflow.step]]\nkind = \"verify\"\nbox = \"missing.json\"\n", "does not exist"},
      {"[[workflow.step]]\nkind = \"verify-boxes\"\nboxes = []\n", "is empty"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto p = tmp.write("bad" + std::to_string(i) + ".toml", crash_with("[workflow]\n" + cases[i].first));
    const auto r = run_cli({"check", p.string()});
    EXPECT_EQ(r.exit_code, 2) << cases[i].first << r.err;
    EXPECT_NE(r.err.find(cases[i].second), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(".toml:"), std::string::npos) << r.err;
  }
}
