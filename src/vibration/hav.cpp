#include "solspace/vibration/hav.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "solspace/core/enum_names.hpp"
#include "solspace/core/error.hpp"

namespace solspace::vibration {
namespace {

// Below this the lowest weighted components (f1 = 6.3 Hz) are averaged over
// only a few periods, so the RMS depends on where the window cuts them.
constexpr double kShortDurationS = 1.0;

std::string hz(double f) {
  if (f >= 1000.0) return fmt::format("{:.3g} kHz", f / 1000.0);
  return fmt::format("{:.3g} Hz", f);
}

void require_non_negative(double value, const char* what) {
  if (!std::isfinite(value) || value < 0.0)
    throw InputError(fmt::format("daily exposure: {} must be a finite value >= 0, got {}", what, value));
}

InputError rate_too_low(double fs, const HavOptions& options, const std::string& reach) {
  const double needed = wh_minimum_sample_rate_hz(options.minimum_band_high_hz, options.band_tolerance);
  const double full = wh_full_band_sample_rate_hz(options.band_tolerance);
  return InputError(fmt::format(
      "sampling rate {:.6g} Hz is too low for the Wh band: {}; the weighting must be accurate to {:g} % up to at "
      "least {} (which needs {:.4g} Hz), and the full band to 1250 Hz needs {:.4g} Hz",
      fs, reach, options.band_tolerance * 100.0, hz(options.minimum_band_high_hz), needed, full));
}

double checked_rate(double fs, const HavOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("hand-arm vibration options: " + why);
  if (!std::isfinite(fs) || fs <= 0.0)
    throw InputError(fmt::format("hand-arm vibration: the sampling rate must be a positive number, got {} Hz", fs));
  if (fs < kWhMinimumDesignRateHz)
    throw rate_too_low(fs, options, fmt::format("the digital weighting needs at least {:g} Hz", kWhMinimumDesignRateHz));
  return fs;
}

}  // namespace

double rms(std::span<const double> samples) {
  if (samples.empty()) return 0.0;
  double sum = 0.0;
  for (double v : samples) sum += v * v;
  return std::sqrt(sum / static_cast<double>(samples.size()));
}

namespace {
constexpr EnumName<Axis> kAxes[] = {{Axis::x, "x"}, {Axis::y, "y"}, {Axis::z, "z"}};
}  // namespace

const char* axis_name(Axis axis) { return name_of(kAxes, axis).data(); }  // the names are literals: 0-terminated

bool HavOptions::IsValid(std::string* why) const {
  auto fail = [why](std::string message) {
    if (why) *why = std::move(message);
    return false;
  };
  if (window_start_s && !(std::isfinite(*window_start_s) && *window_start_s >= 0.0))
    return fail(fmt::format("window_start_s must be >= 0 s, got {}", *window_start_s));
  if (window_end_s && !std::isfinite(*window_end_s))
    return fail(fmt::format("window_end_s must be finite, got {}", *window_end_s));
  if (window_start_s && window_end_s && !(*window_end_s > *window_start_s))
    return fail(fmt::format("the window end ({} s) must lie after its start ({} s)", *window_end_s, *window_start_s));
  if (!(settling_residual > 0.0 && settling_residual < 1.0))
    return fail(fmt::format("settling_residual must lie in (0, 1), got {}", settling_residual));
  if (!(band_tolerance > 0.0 && band_tolerance < 1.0))
    return fail(fmt::format("band_tolerance must lie in (0, 1), got {}", band_tolerance));
  if (!(minimum_band_high_hz > 0.0 && std::isfinite(minimum_band_high_hz)))
    return fail(fmt::format("minimum_band_high_hz must be a positive frequency, got {}", minimum_band_high_hz));
  return true;
}

std::optional<double> HavSummary::a_hw(Axis axis) const {
  for (const auto& a : axes)
    if (a.axis == axis) return a.a_hw;
  return std::nullopt;
}

std::string HavSummary::Summary(bool with_warnings) const {
  std::string s;
  const double record_s = record_samples > 0 ? static_cast<double>(record_samples - 1) / sample_rate_hz : 0.0;
  s += fmt::format("record      {} samples at {:.6g} Hz ({:.6g} s)\n", record_samples, sample_rate_hz, record_s);
  s += fmt::format("window      {:.6g} s to {:.6g} s after the first sample: {:.6g} s analysed{}\n", window_start_s,
                   window_start_s + static_cast<double>(window_samples - 1) / sample_rate_hz, duration_s,
                   settling_discarded ? fmt::format(", the first {:.3g} s discarded as filter settling", window_start_s)
                                      : std::string());
  s += fmt::format("Wh band     {}\n", band.describe());
  for (const auto& a : axes) s += fmt::format("a_hw,{}      {:.4g} m/s^2\n", axis_name(a.axis), a.a_hw);
  s += fmt::format("a_hv        {:.4g} m/s^2 over {} ax{}\n", a_hv, axes.size(), axes.size() == 1 ? "is" : "es");
  if (with_warnings)
    for (const auto& w : warnings) s += "warning: " + w + "\n";
  return s;
}

HavAnalyzer::HavAnalyzer(double fs, HavOptions options)
    : options_(std::move(options)), filter_(checked_rate(fs, options_)), band_(wh_accurate_band(filter_, options_.band_tolerance)) {
  if (band_.high_hz < options_.minimum_band_high_hz)
    throw rate_too_low(fs, options_, fmt::format("at this rate it is accurate to {:g} % only up to {}",
                                                 options_.band_tolerance * 100.0, hz(band_.high_hz)));
}

HavSummary HavAnalyzer::analyse(std::span<const AxisSignal> axes) const {
  const double fs = filter_.sample_rate_hz();
  if (axes.empty()) throw InputError("hand-arm vibration: no acceleration axis given");
  const std::size_t n = axes[0].acceleration.size();
  for (std::size_t i = 0; i < axes.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j)
      if (axes[j].axis == axes[i].axis)
        throw InputError(fmt::format("hand-arm vibration: axis {} is given twice", axis_name(axes[i].axis)));
    if (axes[i].acceleration.size() != n)
      throw InputError(fmt::format("hand-arm vibration: axis {} has {} samples, axis {} has {}", axis_name(axes[i].axis),
                                   axes[i].acceleration.size(), axis_name(axes[0].axis), n));
    for (std::size_t k = 0; k < n; ++k)
      if (!std::isfinite(axes[i].acceleration[k]))
        throw InputError(fmt::format("hand-arm vibration: axis {} sample {} is {}, expected a finite acceleration",
                                     axis_name(axes[i].axis), k, axes[i].acceleration[k]));
  }
  if (n < 2)
    throw InputError(fmt::format("hand-arm vibration: the record has {} sample{}; at least 2 are needed", n,
                                 n == 1 ? "" : "s"));

  const double settling = wh_settling_time_s(options_.settling_residual);
  const double last_time = static_cast<double>(n - 1) / fs;
  const double start = options_.window_start_s.value_or(settling);
  const double end = options_.window_end_s.value_or(last_time);
  const double slack = 1e-6;  // of a sample step, for times read from text
  if (!options_.window_start_s && start >= last_time)
    throw InputError(fmt::format(
        "hand-arm vibration: the record lasts {:.6g} s, not longer than the {:.3g} s the Wh filter needs to settle, "
        "which is discarded by default; give a longer record or choose the window explicitly",
        last_time, settling));
  if (start > last_time + slack / fs)
    throw InputError(fmt::format("hand-arm vibration: the window starts at {:.6g} s, after the last sample ({:.6g} s)",
                                 start, last_time));
  if (end > last_time + 0.5 / fs)
    throw InputError(fmt::format("hand-arm vibration: the window ends at {:.6g} s, after the last sample ({:.6g} s)",
                                 end, last_time));
  if (!(end > start))
    throw InputError(fmt::format("hand-arm vibration: the window end ({:.6g} s) must lie after its start ({:.6g} s)",
                                 end, start));
  const auto first = static_cast<std::size_t>(std::max(0.0, std::ceil(start * fs - slack)));
  const auto last = std::min(n - 1, static_cast<std::size_t>(std::floor(end * fs + slack)));
  if (last < first + 1)
    throw InputError(fmt::format(
        "hand-arm vibration: the window {:.6g} s to {:.6g} s holds fewer than 2 samples at {:.6g} Hz", start, end, fs));

  HavSummary out;
  out.sample_rate_hz = fs;
  out.record_samples = n;
  out.first_sample = first;
  out.window_samples = last - first + 1;
  out.window_start_s = static_cast<double>(first) / fs;
  out.duration_s = static_cast<double>(out.window_samples) / fs;
  out.settling_discarded = !options_.window_start_s;
  out.band = band_;
  double sum = 0.0;
  for (const auto& a : axes) {
    const double a_hw = std::sqrt(filter_.weighted_mean_square(a.acceleration, first, out.window_samples));
    out.axes.push_back({a.axis, a_hw});
    sum += a_hw * a_hw;
  }
  out.a_hv = std::sqrt(sum);

  if (!band_.covers_nominal())
    out.warnings.push_back(fmt::format(
        "at {:.6g} Hz sampling the Wh weighting is accurate to {:g} % only from {} to {} (ISO 5349-1 covers 4 Hz to "
        "1250 Hz); vibration above {} is not weighted to the standard; sample at {:.4g} Hz or more for the full band",
        fs, band_.tolerance * 100.0, hz(band_.low_hz), hz(band_.high_hz), hz(band_.high_hz),
        wh_full_band_sample_rate_hz(band_.tolerance)));
  if (options_.window_start_s && out.window_start_s < settling)
    out.warnings.push_back(fmt::format(
        "the window starts {:.3g} s after the first sample, within the {:.3g} s the Wh filter needs to settle: the "
        "result includes part of the filter transient",
        out.window_start_s, settling));
  if (out.duration_s < kShortDurationS)
    out.warnings.push_back(fmt::format(
        "only {:.3g} s analysed: components near f1 = 6.3 Hz are averaged over a few periods, so the RMS depends on "
        "where the window cuts them",
        out.duration_s));
  return out;
}

HavSummary analyse_hav(std::span<const AxisSignal> axes, double fs, const HavOptions& options) {
  return HavAnalyzer(fs, options).analyse(axes);
}

double weighted_rms(std::span<const double> acceleration, double fs) {
  const AxisSignal axis{Axis::x, acceleration};
  return analyse_hav(std::span<const AxisSignal>(&axis, 1), fs).axes.front().a_hw;
}

double vibration_total_value(std::span<const double> a_hw) {
  double sum = 0.0;
  for (double a : a_hw) {
    if (!std::isfinite(a) || a < 0.0)
      throw InputError(fmt::format("vibration total value: a_hw must be a finite value >= 0, got {}", a));
    sum += a * a;
  }
  return std::sqrt(sum);
}

double daily_exposure_a8(double a_hv, double exposure_hours) {
  require_non_negative(a_hv, "a_hv (m/s^2)");
  require_non_negative(exposure_hours, "the exposure time (h)");
  return a_hv * std::sqrt(exposure_hours / kReferenceDurationHours);
}

double daily_exposure_a8(std::span<const Operation> operations) {
  double sum = 0.0;
  for (const auto& op : operations) {
    require_non_negative(op.a_hv, "an operation's a_hv (m/s^2)");
    require_non_negative(op.exposure_hours, "an operation's exposure time (h)");
    sum += op.a_hv * op.a_hv * op.exposure_hours;
  }
  return std::sqrt(sum / kReferenceDurationHours);
}

double hours_to_reach_a8(double a_hv, double a8) {
  require_non_negative(a_hv, "a_hv (m/s^2)");
  require_non_negative(a8, "the A(8) to reach (m/s^2)");
  if (a_hv == 0.0) return INFINITY;
  const double ratio = a8 / a_hv;
  return kReferenceDurationHours * ratio * ratio;
}

double hours_to_action_value(double a_hv) { return hours_to_reach_a8(a_hv, kExposureActionValue); }
double hours_to_limit_value(double a_hv) { return hours_to_reach_a8(a_hv, kExposureLimitValue); }

}  // namespace solspace::vibration
