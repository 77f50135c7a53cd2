#include "solspace/vibration/signal_csv.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "solspace/core/error.hpp"

namespace solspace::vibration {
namespace {

std::string where(const std::string& source, std::span<const std::size_t> lines, std::size_t i) {
  if (i < lines.size()) return fmt::format("{}:{}", source, lines[i]);
  return fmt::format("{}: sample {}", source, i);
}

}  // namespace

double uniform_time_step(std::span<const double> t, const std::string& source, std::span<const std::size_t> lines) {
  if (t.size() < 2)
    throw InputError(fmt::format("{}: {} sample{}; at least 2 rows are needed to know the sampling rate", source,
                                 t.size(), t.size() == 1 ? "" : "s"));
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1]))
      throw InputError(fmt::format("{}: time {} s does not increase (the row before has {} s); the time column must "
                                   "increase by a constant step",
                                   where(source, lines, i), t[i], t[i - 1]));
  // Each step against the typical (median) step, which a dropped sample or a
  // jump does not move, so the message points at the row where it happens ...
  std::vector<double> steps(t.size() - 1);
  for (std::size_t i = 1; i < t.size(); ++i) steps[i - 1] = t[i] - t[i - 1];
  auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  const double typical = *middle;
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double dt = t[i] - t[i - 1];
    if (std::abs(dt - typical) > kTimeStepTolerance * typical)
      throw InputError(fmt::format(
          "{}: uneven time steps: from {} s to {} s is a step of {:.6g} s, but the typical step is {:.6g} s; the "
          "samples must be evenly spaced (resample the signal to a constant step)",
          where(source, lines, i), t[i - 1], t[i], dt, typical));
  }
  // ... and every time against the even grid of the mean step, which catches
  // a slow drift of the step.
  const double step = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double expected = t.front() + static_cast<double>(i) * step;
    if (std::abs(t[i] - expected) > kTimeStepTolerance * step)
      throw InputError(fmt::format(
          "{}: uneven time steps: time {} s is {:.3g} steps away from the even grid of the mean step {:.6g} s (the "
          "step drifts); the samples must be evenly spaced (resample the signal to a constant step)",
          where(source, lines, i), t[i], std::abs(t[i] - expected) / step, step));
  }
  return step;
}

SampledSignals sampled_signals(const CsvTable& table, const std::string& time_column,
                               const std::vector<std::string>& columns) {
  if (columns.empty()) throw InputError(fmt::format("{}: no signal column asked for", table.source));
  if (table.rows.empty())
    throw InputError(fmt::format("{}: the file has a header but no data rows; expected a time column '{}' and samples",
                                 table.source, time_column));
  SampledSignals out;
  out.source = table.source;
  out.time_column = time_column;
  out.names = columns;
  const std::size_t tcol = table.require_column(time_column);
  std::vector<std::size_t> cols;
  for (const auto& name : columns) cols.push_back(table.require_column(name));

  auto finite = [&](std::size_t row, std::size_t col) {
    const double v = table.number(row, col);
    if (!std::isfinite(v))
      throw InputError(fmt::format("{}:{}: column '{}': {} is not a valid sample; expected a finite number",
                                   table.source, table.lines[row], table.header[col], table.rows[row][col]));
    return v;
  };
  const std::size_t n = table.rows.size();
  std::vector<double> t(n);
  out.values.assign(cols.size(), std::vector<double>(n));
  for (std::size_t r = 0; r < n; ++r) {
    t[r] = finite(r, tcol);
    for (std::size_t c = 0; c < cols.size(); ++c) out.values[c][r] = finite(r, cols[c]);
  }
  out.step_s = uniform_time_step(t, table.source, table.lines);
  out.start_time_s = t.front();
  out.sample_rate_hz = 1.0 / out.step_s;
  return out;
}

SampledSignals read_sampled_signals(const std::string& path, const std::string& time_column,
                                    const std::vector<std::string>& columns) {
  return sampled_signals(read_csv_file(path), time_column, columns);
}

}  // namespace solspace::vibration
