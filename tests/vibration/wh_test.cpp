// The Wh weighting: the analog response against the closed-form transfer
// function, and the digital filter against the analog one through tones.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "solspace/core/error.hpp"
#include "solspace/vibration/hav.hpp"
#include "solspace/vibration/wh.hpp"

namespace solspace::vibration {
namespace {

constexpr double kPi = std::numbers::pi;

// |H|^2 of each part written out in real arithmetic, from ISO 5349-1 Table A.1.
double closed_form_magnitude(double f) {
  const double x = f / std::pow(10.0, 0.8), y = f / std::pow(10.0, 3.1), z = f / (100.0 / (2.0 * kPi));
  const double q1 = 1.0 / std::sqrt(2.0), q4 = 0.64;
  const double high = x * x * x * x / ((1.0 - x * x) * (1.0 - x * x) + x * x / (q1 * q1));
  const double low = 1.0 / ((1.0 - y * y) * (1.0 - y * y) + y * y / (q1 * q1));
  const double transition = (1.0 + z * z) / ((1.0 - z * z) * (1.0 - z * z) + z * z / (q4 * q4));
  return std::sqrt(high * low * transition);
}

std::vector<double> sine(double amplitude, double f, double fs, std::size_t n, double phase = 0.0) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = amplitude * std::sin(2.0 * kPi * f * static_cast<double>(i) / fs + phase);
  return x;
}

// A tone near `f` adjusted to an integer number of periods in a window of at
// least 1 s and 8 periods, after discarding 1 s of transient.
struct Tone {
  double frequency_hz;  // the adjusted frequency
  double amplitude;
  std::size_t discard, window;
};
Tone make_tone(double f, double fs, double amplitude) {
  Tone t{};
  t.amplitude = amplitude;
  t.discard = static_cast<std::size_t>(std::lround(fs));
  t.window = static_cast<std::size_t>(std::lround(std::max(1.0, 8.0 / f) * fs));
  const double periods = std::round(f * static_cast<double>(t.window) / fs);
  t.frequency_hz = periods * fs / static_cast<double>(t.window);
  return t;
}
double weighted_tone_rms(const Tone& t, double fs) {
  const auto x = sine(t.amplitude, t.frequency_hz, fs, t.discard + t.window);
  const auto y = weight_wh(x, fs);
  return rms(std::span<const double>(y).subspan(t.discard, t.window));
}

std::vector<double> third_octave_centres(int first, int last) {
  std::vector<double> f;
  for (int n = first; n <= last; ++n) f.push_back(std::pow(10.0, n / 10.0));
  return f;
}

TEST(WhResponse, MatchesTheClosedFormTransferFunction) {
  for (double f = 0.01; f < 1e5; f *= 1.07) {
    EXPECT_NEAR(wh_magnitude(f) / closed_form_magnitude(f), 1.0, 1e-12) << "f = " << f;
    EXPECT_NEAR(std::abs(wh_high_pass_response(f) * wh_low_pass_response(f) * wh_transition_response(f)),
                closed_form_magnitude(f), 1e-12 * closed_form_magnitude(f));
  }
}

TEST(WhResponse, HasTheShapeOfTheStandard) {
  // Band-limiting corners: each Butterworth part is -3 dB at its corner.
  EXPECT_NEAR(std::abs(wh_high_pass_response(kWhF1Hz)), 1.0 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(std::abs(wh_low_pass_response(kWhF2Hz)), 1.0 / std::sqrt(2.0), 1e-12);
  // Acceleration-velocity transition: unit gain at DC, |H_t| -> f4^2 / (f3 f) well above f4.
  EXPECT_NEAR(std::abs(wh_transition_response(1e-6)), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(wh_transition_response(500.0)) * 500.0 / (kWhF4Hz * kWhF4Hz / kWhF3Hz), 1.0, 2e-3);
  // The transition is real at DC and tends to -90 degrees (velocity-proportional).
  EXPECT_NEAR(std::arg(wh_transition_response(1e4)), -kPi / 2.0, 2e-3);
  EXPECT_DOUBLE_EQ(wh_magnitude_db(100.0), 20.0 * std::log10(wh_magnitude(100.0)));
}

class ToneAtRate : public ::testing::TestWithParam<double> {};

// The acceptance test: one-third-octave centres 4 Hz (n = 6) to 1250 Hz (n = 31).
TEST_P(ToneAtRate, WeightedRmsMatchesTheAnalogWeightingWithinOnePercent) {
  const double fs = GetParam();
  const WhFilter filter(fs);
  const double amplitude = 3.7;
  double worst = 0.0;
  for (double f : third_octave_centres(6, 31)) {
    ASSERT_LE(f, std::min(1260.0, fs / 4.0 + 10.0));
    const Tone t = make_tone(f, fs, amplitude);
    const double measured = weighted_tone_rms(t, fs);
    const double analog = wh_magnitude(t.frequency_hz) * amplitude / std::sqrt(2.0);
    const double digital = std::abs(filter.response(t.frequency_hz)) * amplitude / std::sqrt(2.0);
    EXPECT_NEAR(measured / analog, 1.0, 0.01) << "f = " << t.frequency_hz << " Hz at fs = " << fs;
    // Cross-check of the time-domain filter and its frequency response.
    EXPECT_NEAR(measured / digital, 1.0, 1e-6) << "f = " << t.frequency_hz;
    worst = std::max(worst, std::abs(measured / analog - 1.0));
  }
  RecordProperty("worst_tone_error_percent", std::to_string(100.0 * worst));
}

INSTANTIATE_TEST_SUITE_P(Rates, ToneAtRate, ::testing::Values(5000.0, 20000.0));

TEST(WhFilter, TheAccurateBandIsWhereTonesAreRight) {
  for (double fs : {500.0, 1000.0, 5000.0, 20000.0}) {
    const WhBand band = wh_accurate_band(fs);
    ASSERT_GT(band.high_hz, band.low_hz);
    EXPECT_LE(band.max_error, 0.01);
    // Just inside the upper edge a tone is within 1 %, beyond it (when below Nyquist) it is not.
    const Tone inside = make_tone(0.98 * band.high_hz, fs, 1.0);
    EXPECT_NEAR(weighted_tone_rms(inside, fs) / (wh_magnitude(inside.frequency_hz) / std::sqrt(2.0)), 1.0, 0.01)
        << "fs = " << fs;
    if (1.15 * band.high_hz < 0.45 * fs) {
      const Tone outside = make_tone(1.15 * band.high_hz, fs, 1.0);
      EXPECT_GT(std::abs(weighted_tone_rms(outside, fs) / (wh_magnitude(outside.frequency_hz) / std::sqrt(2.0)) - 1.0),
                0.01)
          << "fs = " << fs;
    }
  }
  EXPECT_TRUE(wh_accurate_band(5000.0).covers(4.0, 1250.0));
  EXPECT_TRUE(wh_accurate_band(20000.0).covers_nominal());
  // At 500 Hz the band ends well below 1250 Hz: this is what the outputs warn about.
  const WhBand low = wh_accurate_band(500.0);
  EXPECT_FALSE(low.covers_nominal());
  EXPECT_GT(low.high_hz, 100.0);
  EXPECT_LT(low.high_hz, 250.0);
}

TEST(WhFilter, SamplingRateAdviceIsConsistentWithTheBand) {
  const double minimum = wh_minimum_sample_rate_hz();
  EXPECT_GE(wh_accurate_band(minimum * 1.01).high_hz, kWhDefaultMinimumBandHighHz);
  EXPECT_LT(wh_accurate_band(minimum * 0.99).high_hz, kWhDefaultMinimumBandHighHz);
  EXPECT_LT(minimum, 500.0);  // the issue asks for rates "from about 500 Hz upward"

  const double full = wh_full_band_sample_rate_hz();
  EXPECT_FALSE(wh_accurate_band(full * 0.99).covers_nominal());
  // Every rate above it covers the band (the band does not shrink again).
  for (double fs = full * 1.001; fs < 2e5; fs *= 1.05) EXPECT_TRUE(wh_accurate_band(fs).covers_nominal()) << fs;
  EXPECT_GT(full, 2.0 * kWhNominalHighHz);
  EXPECT_LT(full, 5000.0);
}

TEST(WhFilter, BilinearDesignIsNotAccurateEnoughNearAQuarterOfTheRate) {
  // Why the matched design: the bilinear transform, even pre-warped per
  // section, compresses the 1/f slope of the a-v transition near Nyquist.
  const WhFilter bilinear(5000.0, WhDesign::bilinear);
  EXPECT_GT(std::abs(wh_relative_error(bilinear, 1000.0)), 0.05);
  const WhFilter matched(5000.0);
  EXPECT_LT(std::abs(wh_relative_error(matched, 1000.0)), 0.01);
  EXPECT_STREQ(wh_design_name(WhDesign::bilinear), "bilinear");
}

TEST(WhFilter, IsLinear) {
  const double fs = 5000.0;
  const std::size_t n = 6000;
  std::vector<double> a(n), b(n), mix(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / fs;
    a[i] = std::sin(2 * kPi * 12.0 * t) + 0.3 * std::cos(2 * kPi * 210.0 * t) + 0.7;
    b[i] = std::exp(-3.0 * t) * std::sin(2 * kPi * 47.0 * t) + ((i * 7919) % 13) * 0.05;
    mix[i] = 2.5 * a[i] - 1.75 * b[i];
  }
  const auto ya = weight_wh(a, fs), yb = weight_wh(b, fs), ymix = weight_wh(mix, fs);
  double scale = 0.0;
  for (double v : ymix) scale = std::max(scale, std::abs(v));
  for (std::size_t i = 0; i < n; ++i) ASSERT_NEAR(ymix[i], 2.5 * ya[i] - 1.75 * yb[i], 1e-12 * scale) << i;
}

TEST(WhFilter, AConstantOffsetCausesNoTransient) {
  const double fs = 5000.0;
  const auto tone = sine(2.0, 80.0, fs, 5000);
  auto shifted = tone;
  for (double& v : shifted) v += 9.81;
  const auto y = weight_wh(tone, fs), ys = weight_wh(shifted, fs);
  for (std::size_t i = 0; i < y.size(); ++i) ASSERT_NEAR(ys[i], y[i], 1e-9) << i;
  const std::vector<double> constant(1000, -4.0);
  for (double v : weight_wh(constant, fs)) ASSERT_EQ(v, 0.0);
}

TEST(WhFilter, TransientIsBelowATenthOfAPercentAfterTheSettlingTime) {
  const double settling = wh_settling_time_s();
  EXPECT_NEAR(settling, std::log(1000.0) / (2.0 * kPi * kWhF1Hz / (2.0 * kWhQ1)), 1e-12);
  for (double fs : {5000.0, 20000.0}) {
    const WhFilter filter(fs);
    for (double f : {1.0, 4.0, 6.3, 16.0, 31.5, 100.0, 1000.0}) {
      for (double phase : {0.0, kPi / 2.0}) {  // a smooth start and a jump of the full amplitude
        const auto x = sine(1.0, f, fs, static_cast<std::size_t>(1.5 * fs), phase);
        const auto y = filter.apply(x);
        const auto h = filter.response(f);
        double after = 0.0;
        for (auto i = static_cast<std::size_t>(std::ceil(settling * fs)); i < y.size(); ++i) {
          const double steady = std::abs(h) * std::sin(2 * kPi * f * static_cast<double>(i) / fs + phase + std::arg(h));
          after = std::max(after, std::abs(y[i] - steady));
        }
        EXPECT_LT(after, 1e-3) << "f = " << f << " fs = " << fs << " phase = " << phase;
      }
    }
  }
}

TEST(WhFilter, IsStableAndMinimumPhaseAtEveryRate) {
  for (double fs = kWhMinimumDesignRateHz; fs < 2e6; fs *= 1.13) {
    const WhFilter filter(fs);
    for (const Biquad& s : filter.sections()) {
      // Poles of z^2 + a1 z + a2 inside the unit circle (Jury's conditions).
      EXPECT_LT(std::abs(s.a2), 1.0) << fs;
      EXPECT_LT(std::abs(s.a1), 1.0 + s.a2) << fs;
      // Zeros inside or on it.
      const std::complex<double> root = std::sqrt(std::complex<double>(s.b1 * s.b1 - 4.0 * s.b0 * s.b2));
      EXPECT_LE(std::abs((-s.b1 + root) / (2.0 * s.b0)), 1.0 + 1e-9) << fs;
      EXPECT_LE(std::abs((-s.b1 - root) / (2.0 * s.b0)), 1.0 + 1e-9) << fs;
    }
    // Positive gain where Wh is near 1: the weighted signal is not inverted.
    EXPECT_NEAR(std::arg(filter.response(12.0) / wh_response(12.0)), 0.0, 0.5) << fs;
  }
}

TEST(WhFilter, WeightedMeanSquareAgreesWithTheStoredSignal) {
  const double fs = 8000.0;
  const WhFilter filter(fs);
  std::vector<double> x(9000);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::sin(0.01 * static_cast<double>(i * i % 1000)) + 0.1 * i / 9000.0;
  const auto y = filter.apply(x);
  double sum = 0.0;
  for (std::size_t i = 2000; i < 7000; ++i) sum += y[i] * y[i];
  EXPECT_NEAR(filter.weighted_mean_square(x, 2000, 5000), sum / 5000.0, 1e-12 * sum / 5000.0);
  // In place gives the same.
  auto inplace = x;
  filter.apply(inplace, inplace);
  EXPECT_EQ(inplace, y);
  EXPECT_THROW(filter.weighted_mean_square(x, 8000, 2000), std::invalid_argument);
}

TEST(WhFilter, ConcurrentCallsGiveTheSameResults) {
  const std::vector<double> rates = {5000.0, 20000.0, 1234.5, 5000.0};
  std::vector<std::vector<double>> signals, expected;
  for (std::size_t k = 0; k < rates.size(); ++k) {
    signals.push_back(sine(1.0 + k, 50.0 + 10.0 * k, rates[k], 20000));
    expected.push_back(WhFilter(rates[k]).apply(signals.back()));
  }
  std::vector<int> mismatches(rates.size(), 0);
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < rates.size(); ++k)
    threads.emplace_back([&, k] {
      for (int rep = 0; rep < 20; ++rep) {
        // Alternate rates on one thread, to exercise the per-thread design cache.
        const std::size_t j = (k + static_cast<std::size_t>(rep)) % rates.size();
        if (weight_wh(signals[j], rates[j]) != expected[j]) ++mismatches[k];
      }
    });
  for (auto& t : threads) t.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

TEST(WhFilter, RejectsUnusableRates) {
  EXPECT_THROW(WhFilter(50.0), InputError);
  EXPECT_THROW(WhFilter(std::nan("")), InputError);
  EXPECT_THROW(weight_wh(std::vector<double>(10, 0.0), -5.0), InputError);
  EXPECT_THROW(wh_settling_time_s(0.0), std::invalid_argument);
}

TEST(WhFilter, EmptySignalGivesEmptyOutput) {
  EXPECT_TRUE(weight_wh(std::vector<double>{}, 5000.0).empty());
}

}  // namespace
}  // namespace solspace::vibration
