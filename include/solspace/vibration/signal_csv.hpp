#pragma once
// Reading uniformly sampled signals from CSV: a time column in s and one or
// more signal columns. Everything a weighting needs checked is checked here,
// with the file and line in the message: an empty file, too few rows, a
// missing column, NaN or infinite values, and time steps that decrease or are
// uneven.
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "solspace/core/csv.hpp"

namespace solspace::vibration {

struct SampledSignals {
  std::string source;                    // file name, for messages
  std::string time_column;
  std::vector<std::string> names;        // the signal columns, as asked for
  std::vector<std::vector<double>> values;  // one vector per name
  double start_time_s = 0.0;             // time of the first row
  double step_s = 0.0;                   // (last - first) / (rows - 1)
  double sample_rate_hz = 0.0;           // 1 / step_s
  std::size_t samples() const { return values.empty() ? 0 : values.front().size(); }
};

// A time step may differ from the typical (median) step, and a time from the
// even grid of the mean step through the first row, by this fraction of a
// step: room for times written with few digits, none for a dropped sample or
// a variable-step solver.
inline constexpr double kTimeStepTolerance = 0.1;

// Reads `time_column` and `columns` (at least one) from a parsed table.
// Throws InputError naming the file and line for: no data rows, a single row,
// a missing column, a non-numeric, NaN or infinite value, a time that does
// not increase, or uneven steps.
SampledSignals sampled_signals(const CsvTable& table, const std::string& time_column,
                               const std::vector<std::string>& columns);
SampledSignals read_sampled_signals(const std::string& path, const std::string& time_column,
                                    const std::vector<std::string>& columns);

// The mean step of strictly increasing, evenly spaced times; InputError
// otherwise. `source` and `lines` (the file line of each time, may be empty)
// locate the message.
double uniform_time_step(std::span<const double> times, const std::string& source, std::span<const std::size_t> lines);

}  // namespace solspace::vibration
