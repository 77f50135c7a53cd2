// `solspace box` and `solspace verify` as a user sees them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "analytic.hpp"
#include "cli.hpp"
#include "solspace/core/csv.hpp"
#include "solspace/core/files.hpp"
#include "temp_dir.hpp"

using namespace solspace;
using test::run_cli;

TEST(BoxCli, BoxWritesTheBoxFileAndTheComponentRequirements) {
  test::TempDir dir;
  const std::string out = (dir / "crash-box.json").string();
  const auto r = run_cli({"box", test::example("crash2d"), "--seed", "2", "--space-samples", "4000", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("Component requirements"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("width % of range"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("retained solution space"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(read_file(out));
  EXPECT_EQ(j["problem"], "Front crash, two force levels");
  EXPECT_EQ(j["mode"], "certified");
  const double f1l = j["variables"]["F1"]["lower"], f1u = j["variables"]["F1"]["upper"];
  const double f2l = j["variables"]["F2"]["lower"], f2u = j["variables"]["F2"]["upper"];
  EXPECT_TRUE(test::crash_good(f1l, f2l) && test::crash_good(f1u, f2l) && test::crash_good(f1l, f2u) && test::crash_good(f1u, f2u));
  EXPECT_NEAR(j["volume_fraction"].get<double>(), (f1u - f1l) * (f2u - f2l) / (900e3 * 900e3), 1e-12);
  for (const char* k : {"samples", "good", "target", "confidence", "lower_bound"}) EXPECT_TRUE(j["purity"].contains(k)) << k;
  for (const char* k : {"design", "margins", "violates", "evaluations"}) EXPECT_TRUE(j["worst_case"].contains(k)) << k;
  EXPECT_TRUE(j["start_design"].contains("F1"));
  EXPECT_LE(j["evaluations"].get<int>(), 5000);
  for (const auto& h : j["history"]) {
    const std::string phase = h["phase"];
    EXPECT_TRUE(phase == "explore" || phase == "consolidate" || phase == "certify" || phase == "refine") << phase;
    for (const char* k : {"iteration", "volume_fraction", "good_fraction", "growth_rate"}) EXPECT_TRUE(h.contains(k)) << k;
  }
  const CsvTable t = read_csv_file((dir / "crash-box-requirements.csv").string());
  ASSERT_EQ(t.rows.size(), 2U);
  EXPECT_EQ(t.number(0, 4), f1l);
  EXPECT_EQ(t.number(0, 5), f1u);

  const auto v = run_cli({"verify", test::example("crash2d"), "--box", out, "-n", "4000", "--json"});
  ASSERT_EQ(v.exit_code, 0) << v.err << v.out;
  const auto vj = nlohmann::json::parse(v.out);
  EXPECT_EQ(vj["violates"], false);
  EXPECT_EQ(vj["good"], 4000);
  EXPECT_GT(vj["lower_bound"].get<double>(), 0.999);
}

TEST(BoxCli, VerifyFlagsABadBoxWithExitCode3) {
  test::TempDir dir;
  const auto box = dir.write("space.json", R"({"variables": {"F1": {"lower": 3e5, "upper": 5e5}}})");
  const auto r = run_cli({"verify", test::example("crash2d"), "--box", box.string(), "-n", "2000", "--space-samples", "0"});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.out.find("VIOLATES"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("E_rem"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("worst-case search"), std::string::npos) << r.out;
}

TEST(BoxCli, BadOptionsAreInputErrors) {
  test::TempDir dir;
  const std::string out = (dir / "b.json").string();
  auto r = run_cli({"box", test::example("crash2d"), "--mode", "sure", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--mode"), std::string::npos) << r.err;
  r = run_cli({"box", test::example("crash2d"), "--fix", "F9", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("F9"), std::string::npos) << r.err;
  r = run_cli({"box", test::example("crash2d"), "--target-purity", "1.2", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--target-purity: must lie strictly between 0 and 1"), std::string::npos) << r.err;
  // Each error names its own flag.
  r = run_cli({"box", test::example("crash2d"), "--samples-per-iteration", "5", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--samples-per-iteration: must be 0 (automatic) or at least 10"), std::string::npos) << r.err;
  r = run_cli({"box", test::example("crash2d"), "--min-width", "F9=1", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--min-width: unknown variable 'F9'"), std::string::npos) << r.err;
  r = run_cli({"box", test::example("crash2d"), "--min-width", "F1=2e6", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--min-width: 'F1' = 2000000 must lie in [0, 900000]"), std::string::npos) << r.err;
  r = run_cli({"verify", test::example("crash2d"), "--box", out, "--confidence", "1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--confidence: must lie strictly between 0 and 1"), std::string::npos) << r.err;
}

TEST(BoxCli, MarginReserveMaxCornersAndLateStopFlagsAreChecked) {
  test::TempDir dir;
  const std::string out = (dir / "b.json").string();
  auto r = run_cli({"box", test::example("crash2d"), "--margin-reserve", "1.5", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--margin-reserve: must lie in [0, 1)"), std::string::npos) << r.err;
  r = run_cli({"box", test::example("crash2d"), "--margin-reserve", "0.01", "--mode", "frugal", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--margin-reserve"), std::string::npos) << r.err;
  r = run_cli({"box", test::example("crash2d"), "--max-corners", "0", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--max-corners"), std::string::npos) << r.err;
  r = run_cli({"box", test::example("ball-3d-late"), "--late-stop", "fastest", "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--late-stop"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));  // refused before anything is written
  // A valid reserve is recorded in the box file, and the box keeps it on the requirements.
  r = run_cli({"box", test::example("crash2d"), "--margin-reserve", "0.02", "--space-samples", "0", "-q", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto box = nlohmann::json::parse(solspace::read_file(out));
  EXPECT_DOUBLE_EQ(box["options"]["margin_reserve"].get<double>(), 0.02);
  EXPECT_GE(box["worst_case"]["worst_margin"].get<double>(), 0.0);  // against the tightened requirements
  r = run_cli({"verify", test::example("crash2d"), "--box", out, "-n", "2000", "--space-samples", "0", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_GE(nlohmann::json::parse(r.out)["worst_case"]["worst_margin"].get<double>(), 0.02 - 1e-6);
}
