#include "solspace/surrogate/surrogate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "random.hpp"
#include "solspace/core/csv.hpp"
#include "solspace/core/enum_names.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/parallel.hpp"

namespace solspace {

using surrogate_detail::derive_seed;
using surrogate_detail::name_hash;
using surrogate_detail::Rng;

namespace {
constexpr EnumName<SurrogateKind> kKinds[] = {{SurrogateKind::mlp, "mlp"}, {SurrogateKind::gp, "gp"}};
}  // namespace

std::string_view to_string(SurrogateKind k) { return name_of(kKinds, k); }
std::optional<SurrogateKind> parse_surrogate_kind(std::string_view name) { return value_of(kKinds, name); }
std::string surrogate_kind_choices() { return enum_choices(kKinds); }

bool SurrogateOptions::IsValid(std::string* why) const {
  std::string inner;
  if (kind == SurrogateKind::mlp && !mlp.IsValid(&inner)) {
    if (why) *why = "mlp: " + inner;
    return false;
  }
  if (kind == SurrogateKind::gp && !gp.IsValid(&inner)) {
    if (why) *why = "gp: " + inner;
    return false;
  }
  return true;
}

std::string SurrogateOptions::describe() const {
  return fmt::format("{}, seed {}", kind == SurrogateKind::mlp ? mlp.describe() : gp.describe(), seed);
}

bool CrossValidationOptions::IsValid(std::string* why) const {
  if (folds < 2) {
    if (why) *why = "folds must be >= 2";
    return false;
  }
  return true;
}

Surrogate::Surrogate(SurrogateKind kind, std::vector<SurrogateInput> inputs, std::vector<SurrogateOutput> outputs,
                     std::vector<Requirement> requirements, SurrogateProvenance provenance)
    : kind_(kind), inputs_(std::move(inputs)), outputs_(std::move(outputs)), requirements_(std::move(requirements)),
      provenance_(std::move(provenance)) {
  if (inputs_.empty()) throw std::invalid_argument("a surrogate needs at least one input");
  if (outputs_.empty()) throw std::invalid_argument("a surrogate needs at least one output");
  std::set<std::string> names;
  Eigen::VectorXd lo(static_cast<Eigen::Index>(inputs_.size())), hi(lo.size());
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    const auto& in = inputs_[i];
    if (in.name.empty() || !names.insert(in.name).second)
      throw std::invalid_argument(fmt::format("input {}: the name '{}' is empty or repeated", i + 1, in.name));
    if (!(in.upper > in.lower) || !std::isfinite(in.lower) || !std::isfinite(in.upper))
      throw std::invalid_argument(fmt::format("input '{}': the bounds [{}, {}] are not a proper range", in.name, in.lower, in.upper));
    lo[static_cast<Eigen::Index>(i)] = in.lower;
    hi[static_cast<Eigen::Index>(i)] = in.upper;
  }
  input_scaling_ = AffineScaling::unit_cube(lo, hi);
  names.clear();
  const auto d = static_cast<Eigen::Index>(inputs_.size());
  for (std::size_t j = 0; j < outputs_.size(); ++j) {
    const auto& out = outputs_[j];
    if (out.name.empty() || !names.insert(out.name).second)
      throw std::invalid_argument(fmt::format("output {}: the name '{}' is empty or repeated", j + 1, out.name));
    if (!(out.sd > 0.0) || !std::isfinite(out.sd) || !std::isfinite(out.mean))
      throw std::invalid_argument(fmt::format("output '{}': the scaling (mean {}, sd {}) is invalid", out.name, out.mean, out.sd));
    const bool is_mlp = std::holds_alternative<MlpNetwork>(out.regressor);
    if (is_mlp != (kind_ == SurrogateKind::mlp))
      throw std::invalid_argument(fmt::format("output '{}': the regressor is not of kind {}", out.name, to_string(kind_)));
    const Eigen::Index ins = is_mlp ? std::get<MlpNetwork>(out.regressor).inputs() : std::get<GaussianProcess>(out.regressor).inputs();
    if (ins != d)
      throw std::invalid_argument(fmt::format("output '{}': the regressor takes {} inputs, the surrogate has {}", out.name, ins, d));
  }
  for (const auto& r : requirements_)
    if (r.qoi_index >= outputs_.size() || outputs_[r.qoi_index].name != r.qoi)
      throw std::invalid_argument(fmt::format("requirement '{}' is on '{}', which is not an output", r.id, r.qoi));
}

std::vector<std::string> Surrogate::input_names() const {
  std::vector<std::string> v;
  for (const auto& i : inputs_) v.push_back(i.name);
  return v;
}

std::vector<std::string> Surrogate::output_names() const {
  std::vector<std::string> v;
  for (const auto& o : outputs_) v.push_back(o.name);
  return v;
}

namespace {

// Predicts one output on normalised inputs (rows are designs).
void predict_normalised(const Regressor& reg, const Eigen::MatrixXd& Z, Eigen::VectorXd& mean, Eigen::VectorXd* sd) {
  if (const auto* net = std::get_if<MlpNetwork>(&reg)) {
    mean.resize(Z.rows());
    std::vector<double> x(static_cast<std::size_t>(Z.cols()));
    for (Eigen::Index i = 0; i < Z.rows(); ++i) {
      for (Eigen::Index j = 0; j < Z.cols(); ++j) x[static_cast<std::size_t>(j)] = Z(i, j);
      mean[i] = net->predict(x);
    }
    if (sd) throw std::logic_error("an MLP surrogate does not predict a standard deviation");
  } else {
    std::get<GaussianProcess>(reg).predict(Z, mean, sd);
  }
}

SurrogateOutput fit_output(const SurrogateOptions& options, const std::string& name, const Eigen::MatrixXd& Xn,
                           const Eigen::VectorXd& y, std::uint64_t seed) {
  SurrogateOutput out;
  out.name = name;
  const double n = static_cast<double>(y.size());
  out.mean = y.mean();
  out.sd = std::sqrt((y.array() - out.mean).square().sum() / (n - 1.0));
  if (!(out.sd > 0.0)) throw InputError(fmt::format("QoI '{}' is constant in a training set; there is nothing to learn", name));
  const Eigen::VectorXd yz = (y.array() - out.mean) / out.sd;
  if (options.kind == SurrogateKind::mlp) {
    MlpOptions o = options.mlp;
    o.seed = seed;
    out.regressor = train_mlp(Xn, yz, o).network;
  } else {
    GpOptions o = options.gp;
    o.seed = seed;
    out.regressor = fit_gp(Xn, yz, o).gp;
  }
  return out;
}

Eigen::MatrixXd normalised_inputs(const TrainingData& data) {
  Eigen::VectorXd lo = Eigen::Map<const Eigen::VectorXd>(data.lower.data(), static_cast<Eigen::Index>(data.lower.size()));
  Eigen::VectorXd hi = Eigen::Map<const Eigen::VectorXd>(data.upper.data(), static_cast<Eigen::Index>(data.upper.size()));
  return AffineScaling::unit_cube(lo, hi).apply(data.inputs);
}

std::uint64_t output_seed(std::uint64_t seed, const std::string& name) { return derive_seed(seed, name_hash(name)); }

}  // namespace

void Surrogate::predict(const Matrix& designs, Matrix& mean, Matrix* sd) const {
  if (designs.cols() != static_cast<Eigen::Index>(inputs_.size()))
    throw std::invalid_argument(fmt::format("Surrogate::predict: designs have {} columns, the surrogate {} inputs",
                                            designs.cols(), inputs_.size()));
  if (sd && !predicts_sd()) throw std::logic_error("an MLP surrogate does not predict a standard deviation");
  const Eigen::MatrixXd Z = input_scaling_.apply(designs);
  const auto q = static_cast<Eigen::Index>(outputs_.size());
  mean.resize(designs.rows(), q);
  if (sd) sd->resize(designs.rows(), q);
  Eigen::VectorXd m, s;
  for (Eigen::Index j = 0; j < q; ++j) {
    const auto& out = outputs_[static_cast<std::size_t>(j)];
    predict_normalised(out.regressor, Z, m, sd ? &s : nullptr);
    for (Eigen::Index i = 0; i < designs.rows(); ++i) {
      mean(i, j) = m[i] * out.sd + out.mean;
      if (sd) (*sd)(i, j) = s[i] * out.sd;
    }
  }
}

Matrix Surrogate::predict(const Matrix& designs) const {
  Matrix mean;
  predict(designs, mean);
  return mean;
}

Surrogate train_surrogate(const TrainingData& data, const SurrogateOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("SurrogateOptions: " + why);
  data.check_trainable();
  const auto start = std::chrono::steady_clock::now();
  const Eigen::MatrixXd Xn = normalised_inputs(data);
  std::vector<SurrogateOutput> outputs(data.output_names.size());
  parallel_for(outputs.size(), options.threads, [&](std::size_t j) {
    const Eigen::VectorXd y = data.outputs.col(static_cast<Eigen::Index>(j));
    outputs[j] = fit_output(options, data.output_names[j], Xn, y, output_seed(options.seed, data.output_names[j]));
  });
  std::vector<SurrogateInput> inputs;
  for (std::size_t i = 0; i < data.input_names.size(); ++i) {
    const auto c = data.inputs.col(static_cast<Eigen::Index>(i));
    inputs.push_back({data.input_names[i], data.lower[i], data.upper[i], c.minCoeff(), c.maxCoeff()});
  }
  SurrogateProvenance prov;
  prov.source = data.source;
  prov.rows = data.rows();
  prov.skipped = data.skipped.count;
  prov.seed = options.seed;
  prov.options = options.describe();
  prov.training_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Surrogate(options.kind, std::move(inputs), std::move(outputs), data.requirements, std::move(prov));
}

CrossValidationReport cross_validate(const TrainingData& data, const SurrogateOptions& options,
                                     const CrossValidationOptions& cv) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("SurrogateOptions: " + why);
  if (!cv.IsValid(&why)) throw InputError("cross-validation: " + why);
  data.check_trainable();
  const std::size_t n = data.rows(), k = cv.folds, d = data.input_names.size();
  const std::size_t largest_fold = (n + k - 1) / k;
  if (k > n || n - largest_fold < d + 2)
    throw InputError(fmt::format("{}: {} rows are too few for {}-fold cross-validation with {} inputs (each training part "
                                 "needs at least {} rows); use fewer folds",
                                 data.source, n, k, d, d + 2));
  const auto start = std::chrono::steady_clock::now();
  CrossValidationReport report;
  report.folds = k;
  report.fold.assign(n, 0);
  Rng rng(derive_seed(cv.seed, 0xcf01d));
  const auto order = rng.permutation(n);
  for (std::size_t i = 0; i < n; ++i) report.fold[order[i]] = i % k;

  const Eigen::MatrixXd Xn = normalised_inputs(data);
  const std::size_t q = data.output_names.size();
  report.predicted.resize(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(q));
  parallel_for(k * q, options.threads, [&](std::size_t task) {
    const std::size_t f = task / q, j = task % q;
    std::vector<Eigen::Index> train, test;
    for (std::size_t i = 0; i < n; ++i) (report.fold[i] == f ? test : train).push_back(static_cast<Eigen::Index>(i));
    const Eigen::MatrixXd Xt = Xn(train, Eigen::all), Xv = Xn(test, Eigen::all);
    const Eigen::VectorXd yt = data.outputs.col(static_cast<Eigen::Index>(j))(train);
    const auto& name = data.output_names[j];
    const SurrogateOutput out = fit_output(options, name, Xt, yt, derive_seed(output_seed(options.seed, name), f + 1));
    Eigen::VectorXd m;
    predict_normalised(out.regressor, Xv, m, nullptr);
    for (std::size_t t = 0; t < test.size(); ++t)
      report.predicted(test[t], static_cast<Eigen::Index>(j)) = m[static_cast<Eigen::Index>(t)] * out.sd + out.mean;
  });
  report.accuracy = accuracy_report(data.output_names, data.requirements, data.outputs, report.predicted);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

std::string cross_validation_csv(const TrainingData& data, const CrossValidationReport& cv) {
  std::vector<std::string> header{"line", "fold"};
  for (const auto& q : data.output_names) {
    header.push_back(q);
    header.push_back(q + "_predicted");
  }
  CsvWriter w(header);
  for (std::size_t i = 0; i < data.rows(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    w.field(static_cast<long long>(data.lines[i])).field(static_cast<long long>(cv.fold[i]));
    for (Eigen::Index j = 0; j < data.outputs.cols(); ++j) w.field(data.outputs(r, j)).field(cv.predicted(r, j));
    w.end_row();
  }
  return w.str();
}

}  // namespace solspace
