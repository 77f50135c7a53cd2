#pragma once
// The Wh frequency weighting for hand-transmitted vibration (ISO 5349-1:2001
// Annex A, parameters exact as in ISO 8041): the analog response, a digital
// filter that applies it to a uniformly sampled acceleration signal, and the
// band over which that filter is accurate at a given sampling rate.
//
// Everything here is a pure function or an immutable value: safe to call
// from many threads at once.
#include <array>
#include <complex>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace solspace::vibration {

// ISO 8041 Table 3 / ISO 5349-1 Table A.1 (exact values, not the rounded ones).
inline constexpr double kWhF1Hz = 6.3095734448019334;    // 10^0.8, band-limiting high-pass
inline constexpr double kWhF2Hz = 1258.9254117941675;    // 10^3.1, band-limiting low-pass
inline constexpr double kWhQ1 = 0.70710678118654746;     // 1/sqrt(2)
inline constexpr double kWhQ2 = 0.70710678118654746;     // 1/sqrt(2)
inline constexpr double kWhF3Hz = 15.915494309189533;    // 100/(2 pi), a-v transition zero
inline constexpr double kWhF4Hz = 15.915494309189533;    // 100/(2 pi), a-v transition poles
inline constexpr double kWhQ4 = 0.64;
inline constexpr double kWhK = 1.0;

// The band the tone-accuracy claim is made for: the one-third-octave bands
// 4 Hz to 1250 Hz (exact centres 10^0.6 and 10^3.1 Hz), which contain the
// Wh pass band f1..f2.
inline constexpr double kWhNominalLowHz = 3.9810717055349722;   // 10^0.6
inline constexpr double kWhNominalHighHz = 1258.9254117941675;  // 10^3.1

// The analog responses, H(j 2 pi f). wh_response is the product of the three.
std::complex<double> wh_high_pass_response(double frequency_hz);
std::complex<double> wh_low_pass_response(double frequency_hz);
std::complex<double> wh_transition_response(double frequency_hz);
std::complex<double> wh_response(double frequency_hz);
double wh_magnitude(double frequency_hz);
double wh_magnitude_db(double frequency_hz);  // 20 log10 |Wh|

// One second-order section, y[n] = b0 x[n] + b1 x[n-1] + b2 x[n-2] - a1 y[n-1] - a2 y[n-2].
struct Biquad {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;
  std::complex<double> response(double frequency_hz, double sample_rate_hz) const;
};

// How the digital sections are designed. The poles are the analog poles
// mapped exactly (z = exp(sT)); the numerators are fitted to the analog
// magnitude (see docs/hav.md). Bilinear is the textbook design with
// pre-warping at each section's corner, kept for comparison: it is too
// inaccurate near fs/4 for the 1 % claim.
enum class WhDesign { matched_magnitude, bilinear };
const char* wh_design_name(WhDesign design);

// The lowest sampling rate the filter can be designed for (the a-v
// transition poles must lie well below Nyquist). wh_accurate_band() says how
// far the accuracy reaches at a given rate.
inline constexpr double kWhMinimumDesignRateHz = 100.0;

// The digital Wh weighting at one sampling rate: three biquads (high-pass,
// low-pass, a-v transition), designed once, applied to any number of signals.
// The filter starts as if the signal had held its first value forever, so a
// constant offset produces no transient; a vibration that starts abruptly
// still does (see wh_settling_time_s()).
class WhFilter {
 public:
  // Throws InputError unless the rate is finite and at least kWhMinimumDesignRateHz.
  explicit WhFilter(double sample_rate_hz, WhDesign design = WhDesign::matched_magnitude);

  double sample_rate_hz() const { return sample_rate_hz_; }
  WhDesign design() const { return design_; }
  // High-pass, low-pass, a-v transition.
  const std::array<Biquad, 3>& sections() const { return sections_; }
  // The digital response at a frequency, z = exp(j 2 pi f / fs).
  std::complex<double> response(double frequency_hz) const;

  // Weighted signal, the same length as the input (which may alias `out`).
  void apply(std::span<const double> signal, std::span<double> out) const;
  std::vector<double> apply(std::span<const double> signal) const;
  // Mean square of the weighted signal over samples [first, first + count),
  // filtering from sample 0 but storing nothing. count must be >= 1.
  double weighted_mean_square(std::span<const double> signal, std::size_t first, std::size_t count) const;

 private:
  double sample_rate_hz_;
  WhDesign design_;
  std::array<Biquad, 3> sections_;
};

// The weighted signal; the start contains the filter transient. Each thread
// keeps its last design (about 7 us to make), so repeated calls at one rate
// cost only the filtering, about 3 ns per sample.
std::vector<double> weight_wh(std::span<const double> signal, double sample_rate_hz);
void weight_wh(std::span<const double> signal, double sample_rate_hz, std::span<double> out);

// |H_digital(f)| / |H_analog(f)| - 1: the relative error of a steady tone's
// weighted RMS at f.
double wh_relative_error(const WhFilter& filter, double frequency_hz);

// The frequencies over which the digital weighting at a sampling rate matches
// the analog |Wh| within a tolerance: a steady tone anywhere in
// [low_hz, high_hz] gets its weighted RMS right to `tolerance`. The band is
// searched from kWhBandSearchLowHz up to Nyquist.
inline constexpr double kWhBandSearchLowHz = 0.1;
struct WhBand {
  double sample_rate_hz = 0.0;
  double tolerance = 0.01;
  double low_hz = 0.0;
  double high_hz = 0.0;
  double max_error = 0.0;  // largest |relative error| found within the band
  bool covers(double from_hz, double to_hz) const { return low_hz <= from_hz && to_hz <= high_hz; }
  // Whether the band holds the one-third-octave bands 4 Hz to 1250 Hz.
  bool covers_nominal() const { return covers(kWhNominalLowHz, kWhNominalHighHz); }
  std::string describe() const;  // "0.1 Hz to 1.49 kHz within 1 % at 5 kHz"
};
WhBand wh_accurate_band(const WhFilter& filter, double tolerance = 0.01);
WhBand wh_accurate_band(double sample_rate_hz, double tolerance = 0.01);

// Sampling-rate advice. The minimum is the rate at which the 1 % band just
// reaches `band_high_hz` (100 Hz by default: above it |Wh| < 0.16); the full
// band rate is the lowest at which it covers 4 Hz to 1250 Hz. Both are
// computed from the filter design (and cached for the defaults).
inline constexpr double kWhDefaultMinimumBandHighHz = 100.0;
double wh_minimum_sample_rate_hz(double band_high_hz = kWhDefaultMinimumBandHighHz, double tolerance = 0.01);
double wh_full_band_sample_rate_hz(double tolerance = 0.01);

// Time for the slowest filter mode (the high-pass poles, decay rate
// 2 pi f1 / (2 Q1) = 28 1/s) to decay to `residual` of its initial size:
// 0.246 s for 1e-3. Independent of the sampling rate.
double wh_settling_time_s(double residual = 1e-3);

}  // namespace solspace::vibration
