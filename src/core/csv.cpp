#include "solspace/core/csv.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>

#include <fmt/format.h>

#include "solspace/core/error.hpp"
#include "solspace/core/files.hpp"

namespace solspace {

std::optional<std::size_t> CsvTable::column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  return std::nullopt;
}

std::size_t CsvTable::require_column(std::string_view name) const {
  if (auto c = column(name)) return *c;
  std::string cols;
  for (const auto& h : header) cols += (cols.empty() ? "" : ", ") + h;
  throw InputError(fmt::format("{}: missing column '{}' (the header has: {})", source, name, cols));
}

double CsvTable::number(std::size_t row, std::size_t col) const {
  const std::string& text = rows[row][col];
  if (auto v = parse_double(text)) return *v;
  throw InputError(fmt::format("{}:{}: column '{}': expected a number, found '{}'", source, lines[row], header[col], text));
}

std::optional<double> parse_double(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) text.remove_suffix(1);
  if (text.empty()) return std::nullopt;
  if (text.front() == '+') text.remove_prefix(1);
  double v = 0.0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec == std::errc::result_out_of_range) {
    // Denormal or overflow: strtod gives the right rounding or infinity.
    std::string s(text);
    return std::strtod(s.c_str(), nullptr);
  }
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

std::string format_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{}", v);
}

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(text);
  std::string q = "\"";
  for (char c : text) {
    if (c == '"') q += '"';
    q += c;
  }
  q += '"';
  return q;
}

CsvTable parse_csv(std::string_view text, const std::string& source) {
  CsvTable t;
  t.source = source;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, any = false;
  std::size_t line = 1, row_line = 1;
  auto end_field = [&] {
    row.push_back(std::move(field));
    field.clear();
  };
  auto end_row = [&] {
    end_field();
    const bool blank = row.size() == 1 && row[0].empty();
    if (!blank) {
      if (t.header.empty()) {
        t.header = std::move(row);
        for (auto& h : t.header) {
          while (!h.empty() && (h.back() == ' ' || h.back() == '\r')) h.pop_back();
          while (!h.empty() && h.front() == ' ') h.erase(h.begin());
        }
      } else {
        if (row.size() != t.header.size())
          throw InputError(fmt::format("{}:{}: expected {} fields as in the header, found {}", source, row_line,
                                       t.header.size(), row.size()));
        t.rows.push_back(std::move(row));
        t.lines.push_back(row_line);
      }
    }
    row.clear();
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    any = true;
    if (quoted) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        if (c == '\n') ++line;
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      end_field();
    } else if (c == '\n') {
      if (!field.empty() && field.back() == '\r') field.pop_back();
      end_row();
      ++line;
      row_line = line;
    } else {
      field += c;
    }
  }
  if (quoted) throw InputError(fmt::format("{}:{}: unterminated quoted field", source, row_line));
  if (any && (!field.empty() || !row.empty())) end_row();
  if (t.header.empty()) throw InputError(fmt::format("{}: the file is empty (expected a header row)", source));
  return t;
}

CsvTable read_csv_file(const std::string& path) { return parse_csv(read_file(path), path); }

CsvWriter::CsvWriter(std::vector<std::string> header) : columns_(header.size()) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (i) out_ += ',';
    out_ += csv_field(header[i]);
  }
  out_ += '\n';
}

CsvWriter& CsvWriter::field(std::string_view text) {
  if (in_row_++) out_ += ',';
  out_ += csv_field(text);
  return *this;
}

CsvWriter& CsvWriter::field(double v) { return field(std::string_view(format_double(v))); }

CsvWriter& CsvWriter::field(long long v) { return field(std::string_view(fmt::format("{}", v))); }

void CsvWriter::end_row() {
  if (in_row_ != columns_)
    throw std::logic_error(fmt::format("CsvWriter: row has {} fields, header has {}", in_row_, columns_));
  out_ += '\n';
  in_row_ = 0;
}

}  // namespace solspace
