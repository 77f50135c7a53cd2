// `solspace hav`, run as a user would: exit codes, messages and the JSON.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "solspace/vibration/hav.hpp"
#include "temp_dir.hpp"

namespace solspace::vibration {
namespace {

constexpr double kPi = std::numbers::pi;

class HavCli : public ::testing::Test {
 protected:
  std::string file(const std::string& name, const std::string& content) { return dir_.write(name, content).string(); }

  static test::CliResult run(std::vector<std::string> args) {
    args.insert(args.begin(), "hav");
    return test::run_cli(args);
  }

  // Bad input: exit 2 and a message containing `expected`.
  static void expect_input_error(const std::vector<std::string>& args, const std::string& expected) {
    const auto r = run(args);
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    EXPECT_EQ(r.exit_code, 2) << joined << "\n" << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << "expected '" << expected << "' in:\n" << r.err;
  }

  test::TempDir dir_;
};

// t, ax, az: tones of known weighted RMS, with times written to 9 digits.
std::string tone_csv(double fs, double seconds, const std::string& header = "t,ax,az") {
  std::string text = header + "\n";
  const auto n = static_cast<int>(std::lround(seconds * fs));
  for (int i = 0; i <= n; ++i) {
    const double t = i / fs;
    text += fmt::format("{:.9g},{:.12g},{:.12g}\n", t, 3.0 * std::sin(2 * kPi * 16.0 * t),
                        2.0 * std::sin(2 * kPi * 100.0 * t) + 0.5);
  }
  return text;
}

TEST_F(HavCli, JsonMatchesTheLibrary) {
  const double fs = 5000.0;
  const std::string path = file("tone.csv", tone_csv(fs, 3.0));
  const auto r = run({path, "--json", "--exposure-hours", "2.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"a_hw", "a_hv", "sample_rate_hz", "duration_s", "a8", "time_to_action_value_h",
                          "time_to_limit_value_h"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["a_hw"].size(), 2u);
  EXPECT_FALSE(j["a_hw"].contains("y"));
  EXPECT_NEAR(j["sample_rate_hz"].get<double>(), fs, 1e-6);

  // The same record through the library.
  std::vector<double> x, z;
  for (int i = 0; i <= 15000; ++i) {
    x.push_back(3.0 * std::sin(2 * kPi * 16.0 * i / fs));
    z.push_back(2.0 * std::sin(2 * kPi * 100.0 * i / fs) + 0.5);
  }
  const std::vector<AxisSignal> axes = {{Axis::x, x}, {Axis::z, z}};
  const HavSummary s = analyse_hav(axes, fs);
  EXPECT_NEAR(j["a_hw"]["x"].get<double>(), *s.a_hw(Axis::x), 1e-9);
  EXPECT_NEAR(j["a_hw"]["z"].get<double>(), *s.a_hw(Axis::z), 1e-9);
  EXPECT_NEAR(j["a_hv"].get<double>(), s.a_hv, 1e-9);
  EXPECT_NEAR(j["duration_s"].get<double>(), s.duration_s, 1e-12);
  // And against the analog weighting: 16 Hz and 100 Hz tones, the offset removed.
  EXPECT_NEAR(j["a_hw"]["x"].get<double>() / (3.0 * wh_magnitude(16.0) / std::sqrt(2.0)), 1.0, 0.01);
  EXPECT_NEAR(j["a_hw"]["z"].get<double>() / (2.0 * wh_magnitude(100.0) / std::sqrt(2.0)), 1.0, 0.01);
  EXPECT_NEAR(j["a8"].get<double>(), daily_exposure_a8(s.a_hv, 2.5), 1e-9);
  EXPECT_NEAR(j["time_to_action_value_h"].get<double>(), hours_to_action_value(s.a_hv), 1e-9);
  EXPECT_NEAR(j["time_to_limit_value_h"].get<double>(), hours_to_limit_value(s.a_hv), 1e-9);
  EXPECT_TRUE(j["warnings"].empty());
}

TEST_F(HavCli, ColumnsWindowAndText) {
  const std::string path = file("sig.csv", tone_csv(5000.0, 2.0, "time,acc1,acc2"));
  const auto r = run({path, "--columns", "time,acc1", "--window", "0.5:1.5", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["a8"].is_null());
  EXPECT_EQ(j["a_hw"].size(), 1u);
  EXPECT_EQ(j["columns"]["x"], "acc1");
  EXPECT_NEAR(j["window_s"][0].get<double>(), 0.5, 1e-9);
  EXPECT_NEAR(j["window_s"][1].get<double>(), 1.5, 1e-9);
  EXPECT_NEAR(j["duration_s"].get<double>(), 5001.0 / 5000.0, 1e-9);
  EXPECT_NEAR(j["a_hv"].get<double>(), j["a_hw"]["x"].get<double>(), 1e-12);

  const auto text = run({path, "--columns", "time,acc1,acc2"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("a_hv"), std::string::npos);
  EXPECT_NE(text.out.find("acc2 as y"), std::string::npos);
  EXPECT_NE(text.out.find("discarded as filter settling"), std::string::npos);
}

TEST_F(HavCli, SaysWhereTheWeightingIsNotAccurate) {
  const auto r = run({file("slow.csv", tone_csv(1000.0, 3.0)), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["warnings"].size(), 1u);
  EXPECT_NE(j["warnings"][0].get<std::string>().find("accurate to 1 % only"), std::string::npos);
  EXPECT_LT(j["accurate_band_hz"][1].get<double>(), 1250.0);
  const auto text = run({file("slow2.csv", tone_csv(1000.0, 3.0))});
  EXPECT_NE(text.out.find("warning: at 1000 Hz sampling"), std::string::npos) << text.out;
}

TEST_F(HavCli, ResponseTable) {
  const auto r = run({"--response", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 34u);  // 10^(n/10) Hz, n = 0 .. 33: 1 Hz to 1995 Hz
  for (std::size_t n = 0; n < 34; ++n) {
    const auto& row = j["rows"][n];
    const double f = std::pow(10.0, static_cast<double>(n) / 10.0);
    EXPECT_NEAR(row["frequency_hz"].get<double>(), f, 1e-9 * f);
    EXPECT_NEAR(row["magnitude"].get<double>(), wh_magnitude(f), 1e-12);
    EXPECT_NEAR(row["db"].get<double>(), 20.0 * std::log10(wh_magnitude(f)), 1e-9);
  }
  const auto text = run({"--response"});
  ASSERT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("1995"), std::string::npos);

  const auto digital = run({"--response", "--sample-rate", "500", "--json"});
  ASSERT_EQ(digital.exit_code, 0) << digital.err;
  const auto d = nlohmann::json::parse(digital.out);
  EXPECT_TRUE(d["rows"][33]["digital_magnitude"].is_null());  // above Nyquist
  EXPECT_FALSE(d["rows"][22]["in_accurate_band"].get<bool>());  // 158 Hz > the band edge
  EXPECT_TRUE(d["rows"][20]["in_accurate_band"].get<bool>());   // 100 Hz
  EXPECT_LT(std::abs(d["rows"][20]["error_percent"].get<double>()), 1.0);
}

TEST_F(HavCli, EachBadInputExitsWithTwoAndSaysWhatIsWrong) {
  expect_input_error({file("empty.csv", "")}, "the file is empty");
  expect_input_error({file("header.csv", "t,ax\n")}, "no data rows");
  expect_input_error({file("one.csv", "t,ax\n0,1\n")}, "1 sample; at least 2 rows are needed");
  expect_input_error({file("uneven.csv", "t,ax\n0,1\n0.001,2\n0.003,3\n0.004,4\n0.005,5\n")}, "uneven time steps");
  expect_input_error({file("decreasing.csv", "t,ax\n0,1\n0.001,2\n0.0005,3\n")}, "decreasing.csv:4: time 0.0005 s does not increase");
  expect_input_error({file("nan.csv", "t,ax\n0,1\n0.001,nan\n0.002,3\n")}, "nan.csv:3: column 'ax': nan is not a valid sample");
  expect_input_error({file("nocol.csv", "t,bx\n0,1\n0.001,2\n")}, "missing column: expected any of the acceleration columns ax, ay, az");
  expect_input_error({file("notime.csv", "time,ax\n0,1\n0.001,2\n")}, "missing column 't'");
  const std::string good = file("good.csv", tone_csv(5000.0, 1.0));
  expect_input_error({good, "--columns", "t,ax,aq"}, "missing column 'aq'");
  // 200 Hz sampling: the weighting is not accurate even to 100 Hz.
  expect_input_error({file("slow.csv", tone_csv(200.0, 5.0))}, "sampling rate 200 Hz is too low for the Wh band");
  // Options.
  expect_input_error({good, "--window", "2:3"}, "--window starts at 2 s, after the last sample");
  expect_input_error({good, "--window", "abc"}, "--window 'abc': expected START:END");
  expect_input_error({good, "--exposure-hours=-1"}, "--exposure-hours -1");
  expect_input_error({good, "--response"}, "either a SIGNAL file or --response");
  expect_input_error({}, "give a SIGNAL file");
  expect_input_error({file("short.csv", tone_csv(5000.0, 0.2))}, "not longer than the 0.246 s the Wh filter needs to settle");
  expect_input_error({"--response", "--sample-rate", "20"}, "must be at least 100 Hz");
  expect_input_error({good, "--sample-rate", "500"}, "--sample-rate applies only to --response");
}

}  // namespace
}  // namespace solspace::vibration
