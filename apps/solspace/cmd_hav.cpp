// solspace hav: hand-arm vibration of a measured or simulated acceleration
// record per ISO 5349-1 (a_hw per axis, a_hv, A(8), EU 2002/44/EC times), or
// the Wh weighting as a reference table (--response).
#include <cctype>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "solspace/core/csv.hpp"
#include "solspace/core/error.hpp"
#include "solspace/vibration/hav.hpp"
#include "solspace/vibration/signal_csv.hpp"
#include "solspace/vibration/wh.hpp"

namespace solspace::cli {
namespace {

namespace vib = solspace::vibration;
using json = nlohmann::ordered_json;

struct HavArgs {
  std::string signal;
  std::string columns;
  std::string window;
  std::optional<double> exposure_hours;
  bool json = false;
  bool response = false;
  std::optional<double> response_rate;
  int per_decade = 10;
};

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string part;
  for (char c : text) {
    if (c == sep) {
      parts.push_back(part);
      part.clear();
    } else if (c != ' ') {
      part += c;
    }
  }
  parts.push_back(part);
  return parts;
}

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// The axis of each acceleration column: from a name ending in x, y or z when
// every column has a different one, otherwise x, y, z in order.
std::vector<vib::Axis> axes_of(const std::vector<std::string>& names) {
  std::vector<vib::Axis> by_name, by_order;
  for (std::size_t i = 0; i < names.size(); ++i) {
    by_order.push_back(static_cast<vib::Axis>(i));
    const char last = names[i].empty() ? '\0' : static_cast<char>(std::tolower(static_cast<unsigned char>(names[i].back())));
    if (last == 'x' || last == 'y' || last == 'z') {
      const auto axis = static_cast<vib::Axis>(last - 'x');
      bool repeated = false;
      for (auto a : by_name) repeated = repeated || a == axis;
      if (!repeated) by_name.push_back(axis);
    }
  }
  return by_name.size() == names.size() ? by_name : by_order;
}

std::pair<std::string, std::vector<std::string>> choose_columns(const CsvTable& table, const std::string& option) {
  if (!option.empty()) {
    auto parts = split(option, ',');
    if (parts.size() < 2 || parts.size() > 4)
      throw InputError(fmt::format("--columns '{}': expected the time column and one to three acceleration columns, "
                                   "e.g. --columns t,ax,az",
                                   option));
    for (std::size_t i = 0; i < parts.size(); ++i) {
      if (parts[i].empty()) throw InputError(fmt::format("--columns '{}': column {} has no name", option, i + 1));
      for (std::size_t j = 0; j < i; ++j)
        if (parts[i] == parts[j]) throw InputError(fmt::format("--columns '{}': column '{}' is named twice", option, parts[i]));
    }
    return {parts.front(), std::vector<std::string>(parts.begin() + 1, parts.end())};
  }
  std::vector<std::string> found;
  for (const char* name : {"ax", "ay", "az"})
    if (table.column(name)) found.push_back(name);
  if (found.empty()) {
    std::string cols;
    for (const auto& h : table.header) cols += (cols.empty() ? "" : ", ") + h;
    throw InputError(fmt::format("{}: missing column: expected any of the acceleration columns ax, ay, az (the header "
                                 "has: {}); name other columns with --columns TIME,COL1[,COL2[,COL3]]",
                                 table.source, cols));
  }
  return {"t", found};
}

// START:END in the file's time; either side may be empty.
std::pair<std::optional<double>, std::optional<double>> parse_window(const std::string& text) {
  const auto parts = split(text, ':');
  auto bad = [&] {
    return InputError(fmt::format("--window '{}': expected START:END in seconds of the time column (either may be "
                                  "empty, e.g. 0.5: or :2), with START < END",
                                  text));
  };
  if (parts.size() != 2) throw bad();
  std::optional<double> start, end;
  if (!parts[0].empty()) {
    start = parse_double(parts[0]);
    if (!start || !std::isfinite(*start)) throw bad();
  }
  if (!parts[1].empty()) {
    end = parse_double(parts[1]);
    if (!end || !std::isfinite(*end)) throw bad();
  }
  if (start && end && !(*end > *start)) throw bad();
  return {start, end};
}

int run_response(const HavArgs& args) {
  if (args.per_decade < 1 || args.per_decade > 1000)
    throw InputError(fmt::format("--per-decade {}: expected 1 to 1000 frequencies per decade", args.per_decade));
  std::optional<vib::WhFilter> filter;
  vib::WhBand band;
  if (args.response_rate) {
    filter.emplace(*args.response_rate);
    band = vib::wh_accurate_band(*filter);
  }
  // 10^(n/N) Hz from 1 Hz to 2000 Hz.
  const int last = static_cast<int>(std::floor(args.per_decade * std::log10(2000.0) + 1e-9));
  json rows = json::array();
  std::string text = fmt::format("Wh frequency weighting (ISO 5349-1), at 10^(n/{}) Hz{}\n", args.per_decade,
                                 args.per_decade == 10 ? ", the one-third-octave band centres" : "");
  if (filter) text += fmt::format("digital filter at {:g} Hz sampling: accurate {}\n", *args.response_rate, band.describe());
  text += filter ? fmt::format("{:>10} {:>10} {:>8} {:>10} {:>9}\n", "f_Hz", "|Wh|", "dB", "digital", "error_%")
                 : fmt::format("{:>10} {:>10} {:>8}\n", "f_Hz", "|Wh|", "dB");
  for (int n = 0; n <= last; ++n) {
    const double f = std::pow(10.0, static_cast<double>(n) / args.per_decade);
    const double m = vib::wh_magnitude(f);
    json row = {{"frequency_hz", f}, {"magnitude", m}, {"db", 20.0 * std::log10(m)}};
    text += fmt::format("{:>10.6g} {:>10.4g} {:>8.2f}", f, m, 20.0 * std::log10(m));
    if (filter) {
      if (f < 0.5 * *args.response_rate) {
        const double d = std::abs(filter->response(f));
        const double e = 100.0 * (d / m - 1.0);
        const bool in_band = band.low_hz <= f && f <= band.high_hz;
        row["digital_magnitude"] = d;
        row["error_percent"] = e;
        row["in_accurate_band"] = in_band;
        text += fmt::format(" {:>10.4g} {:>+9.4f}{}", d, e, in_band ? "" : "  (outside the accurate band)");
      } else {
        row["digital_magnitude"] = nullptr;
        row["error_percent"] = nullptr;
        row["in_accurate_band"] = false;
        text += fmt::format(" {:>10} {:>9}  (above Nyquist)", "-", "-");
      }
    }
    text += "\n";
    rows.push_back(std::move(row));
  }
  if (args.json) {
    json out = {{"weighting", "Wh"}, {"frequencies_per_decade", args.per_decade}};
    if (filter) {
      out["sample_rate_hz"] = *args.response_rate;
      out["design"] = vib::wh_design_name(filter->design());
      out["accurate_band_hz"] = {band.low_hz, band.high_hz};
      out["band_tolerance"] = band.tolerance;
    }
    out["rows"] = std::move(rows);
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::fputs(text.c_str(), stdout);
  }
  return 0;
}

int run_signal(const HavArgs& args) {
  if (args.exposure_hours && !(std::isfinite(*args.exposure_hours) && *args.exposure_hours > 0.0))
    throw InputError(fmt::format("--exposure-hours {}: expected a daily exposure time in hours > 0", *args.exposure_hours));
  const CsvTable table = read_csv_file(args.signal);
  const auto [time_column, columns] = choose_columns(table, args.columns);
  const vib::SampledSignals signals = vib::sampled_signals(table, time_column, columns);
  const double t0 = signals.start_time_s;
  const double t_last = t0 + static_cast<double>(signals.samples() - 1) * signals.step_s;

  vib::HavOptions options;
  if (!args.window.empty()) {
    const auto [start, end] = parse_window(args.window);
    if (start && *start < t0 - 1e-6 * signals.step_s)
      throw InputError(fmt::format("--window starts at {} s, before the first sample ({} s)", *start, t0));
    if (start && *start > t_last)
      throw InputError(fmt::format("--window starts at {} s, after the last sample ({} s)", *start, t_last));
    if (end && *end > t_last + 0.5 * signals.step_s)
      throw InputError(fmt::format("--window ends at {} s, after the last sample ({} s)", *end, t_last));
    if (end && *end <= t0) throw InputError(fmt::format("--window ends at {} s, at or before the first sample ({} s)", *end, t0));
    // An explicit window replaces the automatic settling skip, even when only its end is given.
    options.window_start_s = start ? std::max(0.0, *start - t0) : 0.0;
    if (end) options.window_end_s = *end - t0;
  }

  const auto axes = axes_of(signals.names);
  std::vector<vib::AxisSignal> axis_signals;
  for (std::size_t i = 0; i < axes.size(); ++i) axis_signals.push_back({axes[i], signals.values[i]});
  const vib::HavAnalyzer analyzer(signals.sample_rate_hz, options);
  const vib::HavSummary s = analyzer.analyse(axis_signals);

  // NaN when no exposure time is given (printed as null).
  const double exposure_h = args.exposure_hours.value_or(NAN);
  const double a8 = args.exposure_hours ? vib::daily_exposure_a8(s.a_hv, exposure_h) : NAN;
  const double to_action = vib::hours_to_action_value(s.a_hv);
  const double to_limit = vib::hours_to_limit_value(s.a_hv);
  const double window_start = t0 + s.window_start_s;
  const double window_end = t0 + static_cast<double>(s.first_sample + s.window_samples - 1) / s.sample_rate_hz;

  if (args.json) {
    json a_hw = json::object(), names = json::object();
    for (std::size_t i = 0; i < s.axes.size(); ++i) {
      a_hw[vib::axis_name(s.axes[i].axis)] = s.axes[i].a_hw;
      names[vib::axis_name(s.axes[i].axis)] = signals.names[i];
    }
    json out = {{"a_hw", a_hw},
                {"a_hv", s.a_hv},
                {"sample_rate_hz", s.sample_rate_hz},
                {"duration_s", s.duration_s},
                {"a8", number_or_null(a8)},
                {"time_to_action_value_h", number_or_null(to_action)},
                {"time_to_limit_value_h", number_or_null(to_limit)},
                {"exposure_hours", number_or_null(exposure_h)},
                {"source", args.signal},
                {"columns", names},
                {"window_s", {window_start, window_end}},
                {"discarded_s", s.discarded_s()},
                {"settling_discarded", s.settling_discarded},
                {"accurate_band_hz", {s.band.low_hz, s.band.high_hz}},
                {"band_tolerance", s.band.tolerance},
                {"warnings", s.warnings}};
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }

  std::string text = fmt::format("{}: hand-arm vibration per ISO 5349-1\n", args.signal);
  std::string cols;
  for (std::size_t i = 0; i < s.axes.size(); ++i)
    cols += fmt::format("{}{} as {}", i ? ", " : "", signals.names[i], vib::axis_name(s.axes[i].axis));
  text += fmt::format("columns     time {}; {}\n", time_column, cols);
  text += fmt::format("file times  t = {:.6g} s to {:.6g} s analysed\n", window_start, window_end);
  text += s.Summary(false);
  if (args.exposure_hours)
    text += fmt::format("A(8)        {:.3g} m/s^2 for {:g} h a day\n", a8, exposure_h);
  else
    text += "A(8)        give --exposure-hours H for the daily exposure\n";
  auto hours = [](double h) { return std::isfinite(h) ? fmt::format("{:.3g} h", h) : std::string("never"); };
  text += fmt::format("EU 2002/44/EC: the action value {:g} m/s^2 is reached after {} a day, the limit value {:g} m/s^2 "
                      "after {}\n",
                      vib::kExposureActionValue, hours(to_action), vib::kExposureLimitValue, hours(to_limit));
  for (const auto& w : s.warnings) text += "warning: " + w + "\n";
  std::fputs(text.c_str(), stdout);
  return 0;
}

SOLSPACE_COMMAND({"hav", "Hand-arm vibration of an acceleration record (ISO 5349-1): a_hw, a_hv, A(8); or the Wh table", 60,
                  [](CLI::App& sub) -> std::function<int()> {
                    auto args = std::make_shared<HavArgs>();
                    sub.add_option("SIGNAL", args->signal,
                                   "CSV with a header, a time column in s and one to three acceleration columns in m/s^2");
                    sub.add_option("--columns", args->columns,
                                   "time and acceleration columns, e.g. t,ax,az (default: t and any of ax, ay, az)");
                    sub.add_option("--window", args->window,
                                   "START:END of the RMS window in s of the time column (default: skip the filter "
                                   "settling time)");
                    sub.add_option("--exposure-hours", args->exposure_hours, "daily exposure time in h, for A(8)");
                    sub.add_flag("--json", args->json, "print JSON");
                    sub.add_flag("--response", args->response,
                                 "print the Wh weighting at the one-third-octave band centres, 1 Hz to 2 kHz");
                    sub.add_option("--sample-rate", args->response_rate,
                                   "with --response: add the digital filter's response at this rate in Hz");
                    sub.add_option("--per-decade", args->per_decade,
                                   "with --response: frequencies per decade (default 10)");
                    sub.footer("Examples:\n  solspace hav run/handle.csv --columns t,ax,az --exposure-hours 2.5\n"
                               "  solspace hav --response --sample-rate 5000");
                    return [args, &sub]() {
                      if (args->response) {
                        if (!args->signal.empty())
                          throw InputError("hav: give either a SIGNAL file or --response, not both");
                        for (const char* opt : {"--columns", "--window", "--exposure-hours"})
                          if (sub.count(opt)) throw InputError(fmt::format("hav: {} does not apply to --response", opt));
                        return run_response(*args);
                      }
                      if (args->signal.empty())
                        throw InputError("hav: give a SIGNAL file (CSV with t and ax/ay/az) or --response");
                      for (const char* opt : {"--sample-rate", "--per-decade"})
                        if (sub.count(opt)) throw InputError(fmt::format("hav: {} applies only to --response", opt));
                      return run_signal(*args);
                    };
                  }});

}  // namespace
}  // namespace solspace::cli
