#pragma once
// Hand-arm vibration per ISO 5349-1: the frequency-weighted RMS per axis
// a_hw, the vibration total value a_hv over the axes present, the daily
// exposure A(8) for one or several operations, and the times to the exposure
// action and limit values of EU Directive 2002/44/EC.
//
// All functions are pure and HavAnalyzer is immutable after construction:
// safe to use from many threads at once.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "solspace/vibration/wh.hpp"

namespace solspace::vibration {

// Root mean square of the samples; 0 for an empty span.
double rms(std::span<const double> samples);

enum class Axis { x, y, z };
const char* axis_name(Axis axis);  // "x", "y", "z"

// One axis of a hand-arm acceleration record in m/s^2, sampled at the rate
// the analyser was made for.
struct AxisSignal {
  Axis axis;
  std::span<const double> acceleration;
};

struct HavOptions {
  // The part of the record the RMS is taken over, in seconds from the first
  // sample (t = 0). The weighting always runs from the first sample.
  // Unset start: skip the filter's settling time, wh_settling_time_s(settling_residual).
  // Unset end: up to the last sample.
  std::optional<double> window_start_s;
  std::optional<double> window_end_s;
  double settling_residual = 1e-3;
  // The accuracy that defines the band the weighting is trusted in.
  double band_tolerance = 0.01;
  // A rate whose accurate band does not reach this frequency is rejected.
  double minimum_band_high_hz = kWhDefaultMinimumBandHighHz;

  bool IsValid(std::string* why = nullptr) const;
};

struct AxisResult {
  Axis axis;
  double a_hw;  // frequency-weighted RMS, m/s^2
};

struct HavSummary {
  std::vector<AxisResult> axes;  // in the order given
  double a_hv = 0.0;             // vibration total value, m/s^2
  double sample_rate_hz = 0.0;
  std::size_t record_samples = 0;
  std::size_t first_sample = 0;  // the RMS window, in samples
  std::size_t window_samples = 0;
  double window_start_s = 0.0;   // from the first sample
  double duration_s = 0.0;       // window_samples / sample_rate_hz: T of the RMS
  bool settling_discarded = false;  // the window start was the automatic settling time
  WhBand band;                   // where the weighting is accurate at this rate
  std::vector<std::string> warnings;

  std::optional<double> a_hw(Axis axis) const;
  double discarded_s() const { return window_start_s; }
  std::string Summary(bool with_warnings = true) const;  // a few lines for people
};

// The analysis at one sampling rate: the filter and its accurate band are
// computed once, then analyse() is cheap and const.
class HavAnalyzer {
 public:
  // Throws InputError when the options are invalid or the rate is too low
  // for the band (the message gives the rate needed).
  explicit HavAnalyzer(double sample_rate_hz, HavOptions options = {});

  // Throws InputError for no axes, an axis given twice, axes of different
  // lengths, non-finite samples, or a window outside the record.
  HavSummary analyse(std::span<const AxisSignal> axes) const;

  const WhFilter& filter() const { return filter_; }
  const WhBand& band() const { return band_; }
  const HavOptions& options() const { return options_; }

 private:
  HavOptions options_;
  WhFilter filter_;
  WhBand band_;
};

HavSummary analyse_hav(std::span<const AxisSignal> axes, double sample_rate_hz, const HavOptions& options = {});

// The frequency-weighted RMS of one axis with the default window (the
// settling time skipped). InputError when the record is shorter than that.
double weighted_rms(std::span<const double> acceleration, double sample_rate_hz);

// a_hv = sqrt(sum a_hw^2) over the axes given (ISO 5349-1 eq. 1, or the two
// in-plane axes of a planar model).
double vibration_total_value(std::span<const double> a_hw);

// EU Directive 2002/44/EC, hand-arm vibration, standardised to 8 h.
inline constexpr double kExposureActionValue = 2.5;  // m/s^2
inline constexpr double kExposureLimitValue = 5.0;   // m/s^2
inline constexpr double kReferenceDurationHours = 8.0;

// A(8) = a_hv sqrt(T / 8 h) (ISO 5349-1 eq. 2). InputError for a negative or
// non-finite value.
double daily_exposure_a8(double a_hv, double exposure_hours);

// Several operations i with a_hv,i for T_i: A(8) = sqrt(sum a_hv,i^2 T_i / 8 h)
// (ISO 5349-1 eq. 3).
struct Operation {
  double a_hv = 0.0;
  double exposure_hours = 0.0;
};
double daily_exposure_a8(std::span<const Operation> operations);

// The daily exposure time at which A(8) reaches `a8`: 8 h (a8 / a_hv)^2;
// infinity when a_hv is 0.
double hours_to_reach_a8(double a_hv, double a8);
double hours_to_action_value(double a_hv);  // a8 = 2.5 m/s^2
double hours_to_limit_value(double a_hv);   // a8 = 5 m/s^2

}  // namespace solspace::vibration
