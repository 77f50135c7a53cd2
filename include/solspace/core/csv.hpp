#pragma once
// Minimal RFC 4180 CSV: a header row, then rows of fields. Used for samples,
// signals, tables and the command-model protocol. Numbers are written in the
// shortest form that reads back to the same double.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace solspace {

struct CsvTable {
  std::string source;                       // file name, for messages
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> lines;           // the file line of each row (1-based)

  std::optional<std::size_t> column(std::string_view name) const;
  // Throws InputError naming the file when the column is missing.
  std::size_t require_column(std::string_view name) const;
  // Parses a numeric field; InputError with file, line and column on failure.
  // "nan", "inf" are accepted and returned as such; the caller decides.
  double number(std::size_t row, std::size_t col) const;
};

// Reads a whole CSV file. Throws InputError when the file cannot be opened,
// is empty, or a row has a different number of fields than the header.
CsvTable read_csv_file(const std::string& path);
CsvTable parse_csv(std::string_view text, const std::string& source);

// Parses a double exactly as the CSV writer writes it; nullopt when not a number.
std::optional<double> parse_double(std::string_view text);
std::string format_double(double v);

// Quotes a field when needed.
std::string csv_field(std::string_view text);

class CsvWriter {
 public:
  explicit CsvWriter(std::vector<std::string> header);
  CsvWriter& field(std::string_view text);
  CsvWriter& field(double v);
  CsvWriter& field(long long v);
  void end_row();
  const std::string& str() const { return out_; }
  std::size_t columns() const { return columns_; }

 private:
  std::string out_;
  std::size_t columns_;
  std::size_t in_row_ = 0;
};

}  // namespace solspace
