#include "solspace/surrogate/surrogate_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "solspace/core/error.hpp"
#include "solspace/core/toml_reader.hpp"
#include "solspace/surrogate/surrogate_file.hpp"

namespace solspace {

bool SurrogateModelOptions::IsValid(std::string* why) const {
  if (!(kappa >= 0.0) || !std::isfinite(kappa)) {
    if (why) *why = "kappa must be a finite number >= 0";
    return false;
  }
  return true;
}

SurrogateModel::SurrogateModel(std::shared_ptr<const Surrogate> surrogate, const std::vector<std::string>& variable_names,
                               const std::vector<Requirement>& requirements, SurrogateModelOptions options, std::string label)
    : surrogate_(std::move(surrogate)), variable_names_(variable_names), options_(options), label_(std::move(label)) {
  std::string why;
  if (!options_.IsValid(&why)) throw InputError(label_ + ": " + why);
  if (options_.conservative && !surrogate_->predicts_sd())
    throw InputError(fmt::format("{}: conservative mode needs a GP surrogate (this one is an {}, which has no standard deviation)",
                                 label_, to_string(surrogate_->kind())));
  const auto inputs = surrogate_->input_names();
  for (const auto& name : inputs) {
    auto it = std::find(variable_names.begin(), variable_names.end(), name);
    if (it == variable_names.end())
      throw InputError(fmt::format("{}: the surrogate's input '{}' is not a variable of the problem", label_, name));
    columns_.push_back(static_cast<Eigen::Index>(it - variable_names.begin()));
  }
  for (const auto& name : variable_names)
    if (std::find(inputs.begin(), inputs.end(), name) == inputs.end())
      throw InputError(fmt::format("{}: the problem's variable '{}' is not an input of the surrogate, so it would be ignored; "
                                   "train the surrogate with it or remove it from the problem",
                                   label_, name));
  bind(requirements);
}

void SurrogateModel::bind(const std::vector<Requirement>& requirements) {
  const auto outputs = surrogate_->output_names();
  requirements_.assign(outputs.size(), {});
  for (const auto& r : requirements) {
    auto it = std::find(outputs.begin(), outputs.end(), r.qoi);
    if (it != outputs.end()) requirements_[static_cast<std::size_t>(it - outputs.begin())].push_back(r);
  }
}

SurrogateModel SurrogateModel::with_requirements(const std::vector<Requirement>& requirements) const {
  SurrogateModel m = *this;
  m.bind(requirements);
  return m;
}

std::size_t SurrogateModel::bound_requirements() const {
  std::size_t n = 0;
  for (const auto& r : requirements_) n += r.size();
  return n;
}

std::string SurrogateModel::name() const {
  std::string s = fmt::format("surrogate ({}", to_string(surrogate_->kind()));
  if (options_.conservative) s += fmt::format(", conservative kappa={}", options_.kappa);
  if (!label_.empty()) s += ", " + label_;
  return s + ")";
}

double SurrogateModel::conservative_value(double mean, double sd, double kappa, const std::vector<const Requirement*>& requirements) {
  if (requirements.empty()) return mean;
  const double hi = mean + kappa * sd, lo = mean - kappa * sd;
  double worst_hi = std::numeric_limits<double>::infinity(), worst_lo = worst_hi;
  for (const auto* r : requirements) {
    worst_hi = std::min(worst_hi, r->margin(hi));
    worst_lo = std::min(worst_lo, r->margin(lo));
  }
  // The feasible set of one QoI is an interval, so both ends meet every
  // requirement exactly when the worse end does.
  return worst_lo < worst_hi ? lo : hi;
}

void SurrogateModel::evaluate(const Matrix& designs, EvaluationBatch& out) const {
  const auto d = static_cast<Eigen::Index>(columns_.size());
  Matrix x(designs.rows(), d);
  for (Eigen::Index i = 0; i < designs.rows(); ++i)
    for (Eigen::Index j = 0; j < d; ++j) x(i, j) = designs(i, columns_[static_cast<std::size_t>(j)]);
  Matrix mean, sd;
  surrogate_->predict(x, mean, options_.conservative ? &sd : nullptr);
  if (!options_.conservative) {
    out.values = mean;
    return;
  }
  std::vector<std::vector<const Requirement*>> reqs(requirements_.size());
  for (std::size_t j = 0; j < requirements_.size(); ++j)
    for (const auto& r : requirements_[j]) reqs[j].push_back(&r);
  for (Eigen::Index i = 0; i < mean.rows(); ++i)
    for (Eigen::Index j = 0; j < mean.cols(); ++j)
      out.values(i, j) = conservative_value(mean(i, j), sd(i, j), options_.kappa, reqs[static_cast<std::size_t>(j)]);
}

namespace {

// The design space of `problem` against the surrogate's training data; "" when it fits.
std::string extrapolation(const Surrogate& surrogate, const Problem& problem) {
  // The slack allows for the gap random samples leave at the bounds (~width / n).
  for (const auto& in : surrogate.inputs()) {
    const auto idx = problem.variable_index(in.name);
    if (!idx) continue;  // reported by the SurrogateModel constructor
    const auto& var = problem.variables[*idx];
    const double slack = 0.05 * (in.upper - in.lower);
    if (var.lower < in.data_min - slack || var.upper > in.data_max + slack)
      return fmt::format("the design space of '{}' [{}, {}] reaches beyond the surrogate's training data [{}, {}]; "
                         "sample the wider range and retrain, or set extrapolate = true",
                         in.name, var.lower, var.upper, in.data_min, in.data_max);
  }
  return "";
}

std::vector<std::string> variable_names(const Problem& problem) {
  std::vector<std::string> names;
  for (const auto& v : problem.variables) names.push_back(v.name);
  return names;
}

}  // namespace

Model make_surrogate_model(const ModelContext& ctx) {
  TomlReader rd(ctx.model_table, ctx.file, "[model]");
  rd.reject_unknown_keys({"type", "file", "conservative", "kappa", "extrapolate"});
  const std::string file = rd.string("file");
  const std::filesystem::path path = std::filesystem::path(file).is_absolute() ? std::filesystem::path(file) : ctx.base_dir / file;
  SurrogateModelOptions options;
  options.conservative = rd.boolean_or("conservative", false);
  options.kappa = rd.number_or("kappa", 2.0);
  if (!options.IsValid()) rd.fail("kappa", "expected a finite number >= 0");
  if (rd.has("kappa") && !options.conservative) rd.fail("kappa", "is only used with conservative = true");
  const bool extrapolate = rd.boolean_or("extrapolate", false);

  auto surrogate = std::make_shared<const Surrogate>(load_surrogate(path));
  const std::string label = rd.where("file") + " '" + path.string() + "'";
  // The requirements are not read yet; bind_surrogate_model supplies them.
  SurrogateModel model(surrogate, variable_names(ctx.problem), ctx.problem.requirements, options, label);
  if (!extrapolate)
    if (const auto why = extrapolation(*surrogate, ctx.problem); !why.empty()) rd.fail("file", why);
  return Model(std::move(model));
}

Model surrogate_model_for(const Problem& problem, const std::filesystem::path& file, SurrogateModelOptions options,
                          bool extrapolate) {
  auto surrogate = std::make_shared<const Surrogate>(load_surrogate(file));
  SurrogateModel model(surrogate, variable_names(problem), problem.requirements, options, file.string());
  if (!extrapolate)
    if (const auto why = extrapolation(*surrogate, problem); !why.empty()) throw InputError(file.string() + ": " + why);
  return bind_surrogate_model(Model(std::move(model)), problem);
}

Model bind_surrogate_model(Model model, const Problem& problem) {
  const auto* sm = model.extract<SurrogateModel>();
  if (!sm) return model;
  SurrogateModel bound = sm->with_requirements(problem.requirements);
  if (bound.options().conservative && bound.bound_requirements() == 0)
    throw InputError(fmt::format("{}: conservative mode needs requirements on the surrogate's QoIs; the problem has none",
                                 bound.label()));
  return Model(std::move(bound));
}

ModelType surrogate_model_type() {
  return {"surrogate", "a saved MLP or GP surrogate (solspace surrogate train)", make_surrogate_model, {}, bind_surrogate_model};
}

}  // namespace solspace
