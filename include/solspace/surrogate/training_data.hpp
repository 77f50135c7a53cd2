#pragma once
// Training data for a surrogate: design variables in, QoIs out, read from a
// samples CSV (from `solspace sample`, or any external CSV with one column per
// variable and per QoI). Rows of failed runs, or with NaN or empty values, are
// skipped and reported.
#include <cstddef>
#include <string>
#include <vector>

#include "solspace/core/csv.hpp"
#include "solspace/core/matrix.hpp"
#include "solspace/core/problem.hpp"

namespace solspace {

// What was skipped while reading, and why (the first few rows only).
struct SkippedRows {
  std::size_t count = 0;
  std::vector<std::size_t> lines;    // file lines of the first few skipped rows
  std::vector<std::string> reasons;  // one per entry of `lines`

  void add(std::size_t line, std::string reason);
  // "3 rows skipped (line 5: status failed: solver diverged; line 9: a_hv is NaN; ...)"; "" when none.
  std::string describe() const;
  static constexpr std::size_t kept = 5;
};

struct TrainingData {
  std::string source;                    // file name, for messages
  std::vector<std::string> input_names;  // design variables, in this order
  std::vector<double> lower, upper;      // the design space; inputs are normalised to its unit cube
  std::vector<std::string> output_names; // QoIs, in this order
  Matrix inputs;                         // rows x inputs
  Matrix outputs;                        // rows x outputs
  std::vector<std::size_t> lines;        // the file line of each row (0 when built in code)
  std::vector<Requirement> requirements; // on the outputs; qoi_index refers to output_names
  SkippedRows skipped;

  std::size_t rows() const { return static_cast<std::size_t>(inputs.rows()); }
  // Throws InputError naming the source when the data cannot train a surrogate:
  // fewer rows than inputs + 2, a constant input or output column, or bounds
  // that are not a proper design space.
  void check_trainable() const;
  TrainingData subset(const std::vector<std::size_t>& rows) const;
};

// Reads training data for `problem`: every variable is required (its bounds
// normalise the inputs), and the QoIs named in `qois` (all of the problem's
// QoIs when empty). The requirements on the chosen QoIs come along.
TrainingData read_training_data(const std::string& path, const Problem& problem,
                                const std::vector<std::string>& qois = {});
TrainingData training_data_from_csv(const CsvTable& csv, const Problem& problem, const std::vector<std::string>& qois = {});
// Reads the named columns only; no design space (lower/upper stay empty). For
// checking a saved surrogate on held-out data.
TrainingData read_columns(const std::string& path, const std::vector<std::string>& input_names,
                          const std::vector<std::string>& output_names);
TrainingData columns_from_csv(const CsvTable& csv, const std::vector<std::string>& input_names,
                              const std::vector<std::string>& output_names);

}  // namespace solspace
