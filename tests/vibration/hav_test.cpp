// Frequency-weighted RMS, a_hv, A(8) and the EU exposure values.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "solspace/core/error.hpp"
#include "solspace/vibration/hav.hpp"

namespace solspace::vibration {
namespace {

constexpr double kPi = std::numbers::pi;

std::vector<double> tones(double fs, std::size_t n, std::vector<std::pair<double, double>> amplitude_frequency) {
  std::vector<double> x(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (auto [a, f] : amplitude_frequency) x[i] += a * std::sin(2.0 * kPi * f * static_cast<double>(i) / fs);
  return x;
}

// A frequency with a whole number of periods in `window` samples.
double whole_periods(double f, double fs, std::size_t window) {
  return std::round(f * static_cast<double>(window) / fs) * fs / static_cast<double>(window);
}

bool mentions(const std::vector<std::string>& warnings, const std::string& text) {
  for (const auto& w : warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

TEST(Rms, OfKnownSignals) {
  EXPECT_EQ(rms(std::vector<double>{}), 0.0);
  EXPECT_DOUBLE_EQ(rms(std::vector<double>(7, -3.0)), 3.0);
  EXPECT_NEAR(rms(tones(1000.0, 1000, {{2.0, 50.0}})), 2.0 / std::sqrt(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(rms(std::vector<double>{3.0, 4.0}), std::sqrt(12.5));
}

TEST(Hav, TotalValueOfThreeAxesWithKnownWeightedRms) {
  const double fs = 5000.0;
  const std::size_t n = 4 * 5000;
  const HavAnalyzer analyzer(fs);
  // The default window starts after the settling time; pick frequencies with
  // whole periods in it, so each weighted RMS is |Wh| A / sqrt(2) per tone.
  const std::size_t first = static_cast<std::size_t>(std::ceil(wh_settling_time_s() * fs - 1e-6));
  const std::size_t window = n - first;
  const double fx = whole_periods(12.5, fs, window), fy = whole_periods(80.0, fs, window),
               fz1 = whole_periods(31.5, fs, window), fz2 = whole_periods(400.0, fs, window);
  const auto x = tones(fs, n, {{4.0, fx}});
  const auto y = tones(fs, n, {{10.0, fy}});
  const auto z = tones(fs, n, {{3.0, fz1}, {20.0, fz2}});
  const std::vector<AxisSignal> axes = {{Axis::x, x}, {Axis::y, y}, {Axis::z, z}};
  const HavSummary s = analyzer.analyse(axes);

  const double ex = wh_magnitude(fx) * 4.0 / std::sqrt(2.0), ey = wh_magnitude(fy) * 10.0 / std::sqrt(2.0);
  const double ez = std::hypot(wh_magnitude(fz1) * 3.0, wh_magnitude(fz2) * 20.0) / std::sqrt(2.0);
  ASSERT_EQ(s.axes.size(), 3u);
  EXPECT_NEAR(*s.a_hw(Axis::x) / ex, 1.0, 0.01);
  EXPECT_NEAR(*s.a_hw(Axis::y) / ey, 1.0, 0.01);
  EXPECT_NEAR(*s.a_hw(Axis::z) / ez, 1.0, 0.01);
  EXPECT_NEAR(s.a_hv / std::sqrt(ex * ex + ey * ey + ez * ez), 1.0, 0.01);
  const std::vector<double> a_hw = {s.axes[0].a_hw, s.axes[1].a_hw, s.axes[2].a_hw};
  EXPECT_NEAR(s.a_hv, vibration_total_value(a_hw), 1e-12 * s.a_hv);

  EXPECT_TRUE(s.settling_discarded);
  EXPECT_EQ(s.first_sample, first);
  EXPECT_NEAR(s.discarded_s(), wh_settling_time_s(), 1.0 / fs);
  EXPECT_DOUBLE_EQ(s.duration_s, static_cast<double>(window) / fs);
  EXPECT_TRUE(s.warnings.empty());
  EXPECT_NE(s.Summary().find("a_hv"), std::string::npos);
}

TEST(Hav, TwoInPlaneAxesAsInThePaper) {
  const double fs = 20000.0;
  const auto x = tones(fs, 40000, {{5.0, 40.0}});
  const auto z = tones(fs, 40000, {{5.0, 40.0}});
  const std::vector<AxisSignal> axes = {{Axis::x, x}, {Axis::z, z}};
  const HavSummary s = analyse_hav(axes, fs);
  EXPECT_FALSE(s.a_hw(Axis::y));
  EXPECT_NEAR(s.a_hv, std::sqrt(2.0) * *s.a_hw(Axis::x), 1e-12);
  // a_hv is linear in the signal amplitude.
  auto x3 = x, z3 = z;
  for (double& v : x3) v *= -3.0;
  for (double& v : z3) v *= -3.0;
  const std::vector<AxisSignal> scaled = {{Axis::x, x3}, {Axis::z, z3}};
  EXPECT_NEAR(analyse_hav(scaled, fs).a_hv, 3.0 * s.a_hv, 1e-12 * s.a_hv);
}

TEST(Hav, ExplicitWindow) {
  const double fs = 5000.0;
  const auto x = tones(fs, 10000, {{1.0, 100.0}, {2.0, 7.0}});
  HavOptions options;
  options.window_start_s = 0.5;
  options.window_end_s = 1.5;
  const AxisSignal axis{Axis::x, x};
  const HavSummary s = HavAnalyzer(fs, options).analyse(std::span<const AxisSignal>(&axis, 1));
  EXPECT_FALSE(s.settling_discarded);
  EXPECT_EQ(s.first_sample, 2500u);
  EXPECT_EQ(s.window_samples, 5001u);  // 0.5 s and 1.5 s both included
  const auto y = weight_wh(x, fs);
  EXPECT_NEAR(s.axes[0].a_hw, rms(std::span<const double>(y).subspan(2500, 5001)), 1e-12);

  // A window that starts inside the settling time is allowed, with a warning.
  options.window_start_s = 0.0;
  const HavSummary early = HavAnalyzer(fs, options).analyse(std::span<const AxisSignal>(&axis, 1));
  EXPECT_TRUE(mentions(early.warnings, "settle"));
}

TEST(Hav, WarnsWhereTheWeightingIsNotAccurateAndForShortRecords) {
  const double fs = 1000.0;
  const auto x = tones(fs, 800, {{1.0, 20.0}});
  const AxisSignal axis{Axis::x, x};
  const HavSummary s = analyse_hav(std::span<const AxisSignal>(&axis, 1), fs);
  EXPECT_TRUE(mentions(s.warnings, "accurate to 1 % only"));
  EXPECT_TRUE(mentions(s.warnings, "only 0.553 s analysed"));
  EXPECT_FALSE(s.band.covers_nominal());
}

TEST(Hav, RejectsBadInput) {
  const double fs = 5000.0;
  const auto x = tones(fs, 5000, {{1.0, 20.0}});
  const HavAnalyzer analyzer(fs);
  auto one = [&](std::span<const double> v) {
    const AxisSignal a{Axis::x, v};
    return analyzer.analyse(std::span<const AxisSignal>(&a, 1));
  };
  EXPECT_THROW(analyzer.analyse({}), InputError);
  const std::vector<AxisSignal> twice = {{Axis::x, x}, {Axis::x, x}};
  EXPECT_THROW(analyzer.analyse(twice), InputError);
  const std::vector<double> shorter(x.begin(), x.begin() + 4000);
  const std::vector<AxisSignal> lengths = {{Axis::x, x}, {Axis::z, shorter}};
  EXPECT_THROW(analyzer.analyse(lengths), InputError);
  auto with_nan = x;
  with_nan[77] = std::nan("");
  EXPECT_THROW(one(with_nan), InputError);
  EXPECT_THROW(one(std::vector<double>{1.0}), InputError);
  // Shorter than the settling time that is skipped by default.
  EXPECT_THROW(one(std::vector<double>(1000, 1.0)), InputError);

  HavOptions late;
  late.window_start_s = 0.5;
  late.window_end_s = 2.0;  // the record ends at 1 s
  EXPECT_THROW(HavAnalyzer(fs, late).analyse(std::vector<AxisSignal>{{Axis::x, x}}), InputError);
  HavOptions tiny;
  tiny.window_start_s = 0.5;
  tiny.window_end_s = 0.5001;  // no room for 2 samples
  EXPECT_THROW(HavAnalyzer(fs, tiny).analyse(std::vector<AxisSignal>{{Axis::x, x}}), InputError);
  HavOptions backwards;
  backwards.window_start_s = 0.5;
  backwards.window_end_s = 0.2;
  std::string why;
  EXPECT_FALSE(backwards.IsValid(&why));
  EXPECT_NE(why.find("after its start"), std::string::npos);
  EXPECT_THROW(HavAnalyzer(fs, backwards), InputError);
}

TEST(Hav, RejectsARateTooLowForTheBand) {
  for (double fs : {50.0, 200.0, 0.9 * wh_minimum_sample_rate_hz()}) {
    try {
      HavAnalyzer analyzer(fs);
      ADD_FAILURE() << "accepted " << fs << " Hz";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("too low for the Wh band"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(HavAnalyzer(500.0));
}

// ISO 5349-2:2001, worked example: a_hv = 7.4 m/s^2 for 2.5 h gives A(8) = 4.1 m/s^2.
TEST(Exposure, WorkedExampleOfIso5349Part2) {
  const double a8 = daily_exposure_a8(7.4, 2.5);
  EXPECT_NEAR(a8, 4.1, 0.05);
  EXPECT_NEAR(a8, 7.4 * std::sqrt(2.5 / 8.0), 1e-12);
}

TEST(Exposure, SeveralOperationsAddAsEnergy) {
  const std::vector<Operation> ops = {{7.4, 2.5}, {3.0, 4.0}, {12.0, 0.25}};
  const double a8 = daily_exposure_a8(ops);
  double partial = 0.0;
  for (const auto& op : ops) partial += std::pow(daily_exposure_a8(op.a_hv, op.exposure_hours), 2);
  EXPECT_NEAR(a8, std::sqrt(partial), 1e-12);
  EXPECT_NEAR(daily_exposure_a8(std::vector<Operation>{{7.4, 2.5}}), daily_exposure_a8(7.4, 2.5), 1e-15);
  // Splitting one operation in two changes nothing.
  EXPECT_NEAR(daily_exposure_a8(std::vector<Operation>{{7.4, 1.0}, {7.4, 1.5}}), daily_exposure_a8(7.4, 2.5), 1e-12);
  // Eight hours at a constant a_hv give A(8) = a_hv.
  EXPECT_DOUBLE_EQ(daily_exposure_a8(3.3, 8.0), 3.3);
  EXPECT_EQ(daily_exposure_a8(std::vector<Operation>{}), 0.0);
}

TEST(Exposure, TimesToTheActionAndLimitValues) {
  for (double a_hv : {1.0, 2.5, 5.0, 7.4, 14.49}) {
    const double to_action = hours_to_action_value(a_hv), to_limit = hours_to_limit_value(a_hv);
    EXPECT_NEAR(daily_exposure_a8(a_hv, to_action), kExposureActionValue, 1e-12);
    EXPECT_NEAR(daily_exposure_a8(a_hv, to_limit), kExposureLimitValue, 1e-12);
    EXPECT_NEAR(to_limit / to_action, 4.0, 1e-12);  // (5 / 2.5)^2
  }
  EXPECT_DOUBLE_EQ(hours_to_action_value(2.5), 8.0);
  EXPECT_DOUBLE_EQ(hours_to_limit_value(5.0), 8.0);
  EXPECT_TRUE(std::isinf(hours_to_action_value(0.0)));
  EXPECT_NEAR(hours_to_action_value(7.4), 8.0 * std::pow(2.5 / 7.4, 2), 1e-12);
}

TEST(Exposure, RejectsNegativeOrNonFiniteValues) {
  EXPECT_THROW(daily_exposure_a8(-1.0, 2.0), InputError);
  EXPECT_THROW(daily_exposure_a8(1.0, -2.0), InputError);
  EXPECT_THROW(daily_exposure_a8(std::nan(""), 2.0), InputError);
  EXPECT_THROW(daily_exposure_a8(std::vector<Operation>{{1.0, INFINITY}}), InputError);
  EXPECT_THROW(hours_to_action_value(-3.0), InputError);
  EXPECT_THROW(vibration_total_value(std::vector<double>{1.0, -1.0}), InputError);
}

}  // namespace
}  // namespace solspace::vibration
