#include "solspace/surrogate/training_data.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <fmt/format.h>

#include "solspace/core/error.hpp"

namespace solspace {

void SkippedRows::add(std::size_t line, std::string reason) {
  ++count;
  if (lines.size() < kept) {
    lines.push_back(line);
    reasons.push_back(std::move(reason));
  }
}

std::string SkippedRows::describe() const {
  if (count == 0) return "";
  std::string s = fmt::format("{} row{} skipped (", count, count == 1 ? "" : "s");
  for (std::size_t i = 0; i < lines.size(); ++i) s += fmt::format("{}line {}: {}", i ? "; " : "", lines[i], reasons[i]);
  if (count > lines.size()) s += "; ...";
  return s + ")";
}

namespace {

std::string trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return std::string(s);
}

std::string lowercase(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += fmt::format("{}'{}'", s.empty() ? "" : ", ", n);
  return s;
}

std::vector<std::size_t> require_columns(const CsvTable& csv, const std::vector<std::string>& names, const char* what) {
  std::vector<std::size_t> cols;
  std::vector<std::string> missing;
  for (const auto& n : names) {
    if (auto c = csv.column(n)) cols.push_back(*c);
    else missing.push_back(n);
  }
  if (!missing.empty()) {
    std::string header;
    for (const auto& h : csv.header) header += fmt::format("{}{}", header.empty() ? "" : ", ", h);
    throw InputError(fmt::format("{}: missing the {} column{} {} (the header has: {})", csv.source, what,
                                 missing.size() == 1 ? "" : "s", joined(missing), header));
  }
  return cols;
}

// Fills inputs, outputs, lines and skipped from the CSV rows.
void read_rows(const CsvTable& csv, TrainingData& data) {
  const auto in_cols = require_columns(csv, data.input_names, "variable");
  const auto out_cols = require_columns(csv, data.output_names, "QoI");
  const auto status_col = csv.column("status");
  const auto error_col = csv.column("error");
  const std::size_t d = in_cols.size(), q = out_cols.size();

  std::vector<double> in_values, out_values;
  std::vector<double> row_in(d), row_out(q);
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const std::size_t line = csv.lines[r];
    if (status_col) {
      const std::string status = lowercase(trimmed(csv.rows[r][*status_col]));
      if (status == "failed") {
        const std::string why = error_col ? trimmed(csv.rows[r][*error_col]) : std::string();
        data.skipped.add(line, why.empty() ? "status failed" : "status failed: " + why);
        continue;
      }
      if (status != "ok")
        throw InputError(fmt::format("{}:{}: column 'status': expected 'ok' or 'failed', found '{}'", csv.source, line,
                                     csv.rows[r][*status_col]));
    }
    std::string skip;
    auto read = [&](std::size_t col, double& value) {
      const std::string text = trimmed(csv.rows[r][col]);
      if (text.empty()) {
        skip = fmt::format("'{}' is empty", csv.header[col]);
        return false;
      }
      value = csv.number(r, col);  // InputError for text that is not a number
      if (!std::isfinite(value)) {
        skip = fmt::format("'{}' is {}", csv.header[col], std::isnan(value) ? "NaN" : "infinite");
        return false;
      }
      return true;
    };
    bool ok = true;
    for (std::size_t j = 0; ok && j < d; ++j) ok = read(in_cols[j], row_in[j]);
    for (std::size_t j = 0; ok && j < q; ++j) ok = read(out_cols[j], row_out[j]);
    if (!ok) {
      data.skipped.add(line, skip);
      continue;
    }
    in_values.insert(in_values.end(), row_in.begin(), row_in.end());
    out_values.insert(out_values.end(), row_out.begin(), row_out.end());
    data.lines.push_back(line);
  }
  const auto n = static_cast<Eigen::Index>(data.lines.size());
  data.inputs = Eigen::Map<Matrix>(in_values.data(), n, static_cast<Eigen::Index>(d));
  data.outputs = Eigen::Map<Matrix>(out_values.data(), n, static_cast<Eigen::Index>(q));
}

}  // namespace

TrainingData columns_from_csv(const CsvTable& csv, const std::vector<std::string>& input_names,
                              const std::vector<std::string>& output_names) {
  TrainingData data;
  data.source = csv.source;
  data.input_names = input_names;
  data.output_names = output_names;
  read_rows(csv, data);
  return data;
}

TrainingData read_columns(const std::string& path, const std::vector<std::string>& input_names,
                          const std::vector<std::string>& output_names) {
  return columns_from_csv(read_csv_file(path), input_names, output_names);
}

TrainingData training_data_from_csv(const CsvTable& csv, const Problem& problem, const std::vector<std::string>& qois) {
  std::vector<std::string> inputs, outputs;
  for (const auto& v : problem.variables) inputs.push_back(v.name);
  std::vector<std::string> problem_qois;
  for (const auto& q : problem.qois) problem_qois.push_back(q.name);
  if (qois.empty()) {
    outputs = problem_qois;
  } else {
    for (const auto& name : qois) {
      if (!problem.qoi_index(name))
        throw InputError(fmt::format("QoI '{}' is not a QoI of {} (its QoIs: {})", name, problem.origin(), joined(problem_qois)));
      if (std::find(outputs.begin(), outputs.end(), name) != outputs.end())
        throw InputError(fmt::format("QoI '{}' is selected twice", name));
      outputs.push_back(name);
    }
  }
  if (inputs.empty()) throw InputError(fmt::format("{}: the problem has no variables", problem.origin()));
  if (outputs.empty()) throw InputError(fmt::format("{}: the problem has no QoIs to train a surrogate for", problem.origin()));

  TrainingData data = columns_from_csv(csv, inputs, outputs);
  for (const auto& v : problem.variables) {
    data.lower.push_back(v.lower);
    data.upper.push_back(v.upper);
  }
  for (const auto& req : problem.requirements) {
    auto it = std::find(outputs.begin(), outputs.end(), req.qoi);
    if (it == outputs.end()) continue;
    Requirement r = req;
    r.qoi_index = static_cast<std::size_t>(it - outputs.begin());
    data.requirements.push_back(std::move(r));
  }
  return data;
}

TrainingData read_training_data(const std::string& path, const Problem& problem, const std::vector<std::string>& qois) {
  return training_data_from_csv(read_csv_file(path), problem, qois);
}

void TrainingData::check_trainable() const {
  const std::size_t n = rows(), d = input_names.size();
  const std::string skip_note = skipped.count ? "; " + skipped.describe() : std::string();
  if (lower.size() != d || upper.size() != d)
    throw InputError(fmt::format("{}: no design space for the {} inputs (bounds are needed to normalise them)", source, d));
  for (std::size_t j = 0; j < d; ++j)
    if (!(upper[j] > lower[j]) || !std::isfinite(lower[j]) || !std::isfinite(upper[j]))
      throw InputError(fmt::format("{}: variable '{}': the design space [{}, {}] has no width", source, input_names[j],
                                   lower[j], upper[j]));
  if (n < d + 2)
    throw InputError(fmt::format("{}: only {} usable row{} for {} input variable{}; a surrogate needs at least {}{}", source,
                                 n, n == 1 ? "" : "s", d, d == 1 ? "" : "s", d + 2, skip_note));
  auto constant = [&](const Matrix& m, Eigen::Index j) {
    for (Eigen::Index i = 1; i < m.rows(); ++i)
      if (m(i, j) != m(0, j)) return false;
    return true;
  };
  for (std::size_t j = 0; j < d; ++j)
    if (constant(inputs, static_cast<Eigen::Index>(j)))
      throw InputError(fmt::format("{}: variable '{}' has the same value ({}) in all {} usable rows, so a surrogate cannot "
                                   "learn its effect; sample it over its range [{}, {}]",
                                   source, input_names[j], inputs(0, static_cast<Eigen::Index>(j)), n, lower[j], upper[j]));
  for (std::size_t j = 0; j < output_names.size(); ++j)
    if (constant(outputs, static_cast<Eigen::Index>(j)))
      throw InputError(fmt::format("{}: QoI '{}' has the same value ({}) in all {} usable rows; there is nothing to learn "
                                   "(leave it out with --qoi, or check the simulator's output)",
                                   source, output_names[j], outputs(0, static_cast<Eigen::Index>(j)), n));
}

TrainingData TrainingData::subset(const std::vector<std::size_t>& rows) const {
  TrainingData s;
  s.source = source;
  s.input_names = input_names;
  s.lower = lower;
  s.upper = upper;
  s.output_names = output_names;
  s.requirements = requirements;
  s.inputs.resize(static_cast<Eigen::Index>(rows.size()), inputs.cols());
  s.outputs.resize(static_cast<Eigen::Index>(rows.size()), outputs.cols());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    s.inputs.row(static_cast<Eigen::Index>(i)) = inputs.row(static_cast<Eigen::Index>(rows[i]));
    s.outputs.row(static_cast<Eigen::Index>(i)) = outputs.row(static_cast<Eigen::Index>(rows[i]));
    s.lines.push_back(lines.empty() ? 0 : lines[rows[i]]);
  }
  return s;
}

}  // namespace solspace
