// Reading uniformly sampled signals: each bad input gets an InputError that
// names the file and line.
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "solspace/core/csv.hpp"
#include "solspace/core/error.hpp"
#include "solspace/vibration/signal_csv.hpp"

namespace solspace::vibration {
namespace {

std::string error_of(const std::string& text, const std::vector<std::string>& columns = {"ax"}) {
  try {
    sampled_signals(parse_csv(text, "sig.csv"), "t", columns);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SignalCsv, ReadsEvenlySampledColumns) {
  std::string text = "t,ax,az\n";
  for (int i = 0; i < 100; ++i) text += fmt::format("{},{},{}\n", 1.0 + i * 0.001, i, -i);
  const auto s = sampled_signals(parse_csv(text, "sig.csv"), "t", {"az", "ax"});
  EXPECT_EQ(s.samples(), 100u);
  EXPECT_NEAR(s.sample_rate_hz, 1000.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.start_time_s, 1.0);
  EXPECT_EQ(s.names, (std::vector<std::string>{"az", "ax"}));
  EXPECT_EQ(s.values[0][5], -5.0);
  EXPECT_EQ(s.values[1][5], 5.0);
}

TEST(SignalCsv, AcceptsTimesWrittenWithFewDigits) {
  // 20 kHz with times rounded to 1 us: steps of 50 +- 1 us.
  std::string text = "t,ax\n";
  for (int i = 0; i < 2000; ++i) text += fmt::format("{:.6f},0\n", i / 20000.0 + 1e-7 * ((i * 37) % 5));
  EXPECT_EQ(error_of(text), "");
}

TEST(SignalCsv, RejectsEachBadInput) {
  EXPECT_NE(error_of("").find("empty"), std::string::npos);
  EXPECT_NE(error_of("t,ax\n").find("no data rows"), std::string::npos);
  EXPECT_NE(error_of("t,ax\n0,1\n").find("1 sample"), std::string::npos);
  EXPECT_NE(error_of("t,ax\n0,1\n0.001,2\n0.0005,3\n").find("sig.csv:4: time 0.0005 s does not increase"),
            std::string::npos);
  EXPECT_NE(error_of("t,ax\n0,1\n0.001,2\n0.001,3\n").find("does not increase"), std::string::npos);
  // A dropped sample: the message points at the row after the gap.
  EXPECT_NE(error_of("t,ax\n0,1\n0.001,2\n0.003,3\n0.004,4\n0.005,5\n")
                .find("sig.csv:4: uneven time steps: from 0.001 s to 0.003 s is a step of 0.002 s"),
            std::string::npos);
  // A slow drift of the step, each step within tolerance of the next.
  std::string drift = "t,ax\n";
  double t = 0.0;
  for (int i = 0; i < 400; ++i, t += 0.001 * (1.0 + 0.0005 * i)) drift += fmt::format("{},0\n", t);
  EXPECT_NE(error_of(drift).find("uneven time steps"), std::string::npos);
  EXPECT_NE(error_of(drift).find("the step drifts"), std::string::npos);
  EXPECT_NE(error_of("t,ax\n0,1\n0.001,nan\n0.002,3\n").find("sig.csv:3: column 'ax': nan is not a valid sample"),
            std::string::npos);
  EXPECT_NE(error_of("t,ax\n0,1\n0.001,inf\n").find("not a valid sample"), std::string::npos);
  EXPECT_NE(error_of("t,ax\nnan,1\n0.001,2\n").find("column 't'"), std::string::npos);
  EXPECT_NE(error_of("t,ax\n0,1\n0.001,abc\n").find("expected a number"), std::string::npos);
  EXPECT_NE(error_of("t,ax\n0,1\n0.001,2\n", {"ay"}).find("missing column 'ay'"), std::string::npos);
  EXPECT_NE(error_of("time,ax\n0,1\n0.001,2\n").find("missing column 't'"), std::string::npos);
}

}  // namespace
}  // namespace solspace::vibration
