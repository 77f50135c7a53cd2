// The compensation space through the CLI and the workflow, on the 3-D ball
// with x3 late (examples/ball-3d-late): `solspace box` (the file's late
// variable, --plain, --late), `verify` of the early box on the true model,
// `evaluate --late-interval`, and the compensation step against the plain box.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;
using solspace::test::run_cli;

namespace {

const std::string kBall = std::string(SOLSPACE_SOURCE_DIR) + "/examples/ball-3d-late/problem.toml";

nlohmann::json json_file(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

double area(const nlohmann::json& box) {
  double a = 1;
  for (const char* v : {"x1", "x2"}) a *= box["variables"][v]["upper"].get<double>() - box["variables"][v]["lower"].get<double>();
  return a;
}

}  // namespace

TEST(CompensationCli, BoxVerifyAndEvaluateWithALateVariable) {
  solspace::test::TempDir tmp;
  const auto late = tmp.path() / "late.json", plain = tmp.path() / "plain.json";
  auto r = run_cli({"box", kBall, "--space-samples", "0", "-q", "-o", late.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("admissible x3"), std::string::npos) << r.out;
  const auto box = json_file(late);
  EXPECT_FALSE(box["variables"].contains("x3"));
  EXPECT_GE(area(box), 0.95 * 2.0);
  EXPECT_EQ(box["late"]["variable"], "x3");
  // The late search tries x3 = 1, -1, then 0 first (first-good): the ends are bad off the axis.
  EXPECT_GE(box["late"]["model_evaluations"].get<std::size_t>(), 3 * box["late"]["early_designs"].get<std::size_t>());
  EXPECT_EQ(box["late"]["stop"], "first-good");
  ASSERT_EQ(box["late"]["centre_intervals"].size(), 1u);

  r = run_cli({"box", kBall, "--plain", "--space-samples", "0", "-q", "-o", plain.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto pb = json_file(plain);
  ASSERT_TRUE(pb["variables"].contains("x3"));
  EXPECT_GE(area(box) / area(pb), 0.95 * 1.5);

  // The early box on the true model: every sampled early design has a good x3.
  r = run_cli({"verify", kBall, "--box", late.string(), "-n", "500", "--space-samples", "0", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto v = nlohmann::json::parse(r.out);
  EXPECT_EQ(v["good"], 500);
  EXPECT_GE(v["late"]["model_evaluations"].get<std::size_t>(), 500u * 3);
  // verify reads the late variable and the search settings from the box file:
  // a box computed with a 5-point grid is checked with it, --plain on it is an
  // error naming the file, and the plain box is verified as a plain box.
  const auto coarse = tmp.path() / "coarse.json";
  r = run_cli({"box", kBall, "--late-grid", "5", "--budget", "1500", "--space-samples", "0", "-q", "-o", coarse.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = run_cli({"verify", kBall, "--box", coarse.string(), "-n", "200", "--space-samples", "0", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["late"]["grid"], 5);
  r = run_cli({"verify", kBall, "--box", coarse.string(), "--plain", "-n", "200"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("coarse.json: late.variable"), std::string::npos) << r.err;
  r = run_cli({"verify", kBall, "--box", plain.string(), "-n", "500", "--space-samples", "0", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out).contains("late"));
  r = run_cli({"verify", kBall, "--box", plain.string(), "--late", "x3", "-n", "200"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("variables.x3"), std::string::npos) << r.err;
  // The plain box's projection is inside the early box: a box 10 % wider than the optimum is not.
  const auto wide = tmp.write("wide.json", R"({"variables": {"x1": {"lower": -0.78, "upper": 0.78}, "x2": {"lower": -0.78, "upper": 0.78}}})");
  r = run_cli({"verify", kBall, "--box", wide.string(), "-n", "500", "--space-samples", "0"});
  EXPECT_EQ(r.exit_code, 3) << r.out;

  // Any design's admissible late values: at (0.6, 0) |x3| <= 0.8.
  r = run_cli({"evaluate", kBall, "--set", "x1=0.6", "--set", "x2=0", "--late-interval", "x3", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto e = nlohmann::json::parse(r.out);
  ASSERT_EQ(e["late_intervals"]["intervals"].size(), 1u);
  EXPECT_NEAR(e["late_intervals"]["intervals"][0][0].get<double>(), -0.8, 2e-3);
  EXPECT_NEAR(e["late_intervals"]["intervals"][0][1].get<double>(), 0.8, 2e-3);

  // Errors name the flag.
  r = run_cli({"box", kBall, "--late", "x9", "-o", late.string()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--late"), std::string::npos) << r.err;
  r = run_cli({"box", kBall, "--fix", "x3", "-o", late.string()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("late variable"), std::string::npos) << r.err;
}

TEST(CompensationCli, TheWorkflowStepComparesWithThePlainBoxAndVerifies) {
  solspace::test::TempDir tmp;
  const auto out = tmp.path() / "run";
  const auto r = run_cli({"run", kBall, "-o", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto run = json_file(out / "run.json");
  const nlohmann::json* step = nullptr;
  for (const auto& s : run["steps"])
    if (s["kind"] == "compensation") step = &s;
  ASSERT_NE(step, nullptr);
  const auto& sum = (*step)["summary"];
  EXPECT_EQ(sum["late"], "x3");
  EXPECT_GE(sum["plain"]["ratio"].get<double>(), 0.95 * 1.5) << sum.dump(2);
  // The volume fractions: the early box's of [-1, 1]^2, the plain box's projection of it.
  EXPECT_NEAR(sum["volume_fraction"].get<double>(), 0.5, 0.025);
  EXPECT_NEAR(sum["plain"]["projected_volume_fraction"].get<double>(), 1.0 / 3.0, 0.02);
  EXPECT_EQ(sum["verify"]["good"], sum["verify"]["samples"]);
  EXPECT_FALSE(sum["verify"]["violates"].get<bool>());
  EXPECT_TRUE(fs::exists(out / "report.html"));
}

TEST(CompensationCli, StepSettingsErrorsNameTheKey) {
  solspace::test::TempDir tmp;
  std::ifstream in(kBall);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  text = text.substr(0, text.find("[workflow]"));
  const auto p = tmp.write("p.toml", text + "[workflow]\n[[workflow.step]]\nkind = \"compensation\"\nlate = \"x7\"\n");
  auto r = run_cli({"check", p.string()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE((r.out + r.err).find("late"), std::string::npos) << r.out << r.err;
  EXPECT_NE((r.out + r.err).find("x7"), std::string::npos) << r.out << r.err;
  const auto q = tmp.write("q.toml", text + "[workflow]\n[[workflow.step]]\nkind = \"compensation\"\nlate_grid = 1\n");
  r = run_cli({"check", q.string()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE((r.out + r.err).find("late_grid"), std::string::npos) << r.out << r.err;
  // One key of the step (on the 4th line after the problem text): `check`
  // fails with an error naming the file, that line and `expected`.
  std::string line = ":";
  line += std::to_string(std::count(text.begin(), text.end(), '\n') + 4);
  line += ":";
  auto expect_error_at_key = [&](const std::string& name, const std::string& setting, const std::string& expected) {
    const auto f = tmp.write(name, text + "[workflow]\n[[workflow.step]]\nkind = \"compensation\"\n" + setting + "\n");
    const auto c = run_cli({"check", f.string()});
    EXPECT_NE(c.exit_code, 0) << setting;
    EXPECT_NE((c.out + c.err).find(name + line), std::string::npos) << c.out << c.err;
    EXPECT_NE((c.out + c.err).find(expected), std::string::npos) << c.out << c.err;
  };
  expect_error_at_key("s.toml", "late_stop = \"fastest\"", "late_stop");
  expect_error_at_key("t.toml", "start = \"plain\"", "start");
  // The box options' new keys, in the step.
  expect_error_at_key("r.toml", "margin_reserve = 1.5", "margin_reserve");
  expect_error_at_key("l.toml", "local_starts = -1", "local_starts");
  // start = "box" without a box step before it: an error at the key, before anything runs.
  expect_error_at_key("u.toml", "start = \"box\"", "needs an earlier 'box' step");
}
