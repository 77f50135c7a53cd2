#include "solspace/box/options.hpp"

#include <cmath>

#include <fmt/format.h>

#include "solspace/core/enum_names.hpp"
#include "solspace/core/problem.hpp"

namespace solspace {
namespace {

constexpr EnumName<BoxMode> kModes[] = {
    {BoxMode::certified, "certified"}, {BoxMode::probabilistic, "probabilistic"}, {BoxMode::frugal, "frugal"}};
constexpr EnumName<TrimMethod> kTrims[] = {{TrimMethod::best, "best"},
                                        {TrimMethod::greedy, "greedy"},
                                        {TrimMethod::centre_first, "centre-first"},
                                        {TrimMethod::classic, "classic"}};
constexpr EnumName<LocalOptimizer> kLocal[] = {{LocalOptimizer::bobyqa, "bobyqa"},
                                            {LocalOptimizer::cobyla, "cobyla"},
                                            {LocalOptimizer::nelder_mead, "nelder-mead"},
                                            {LocalOptimizer::sbplx, "sbplx"}};

bool in_open_unit(double v) { return v > 0.0 && v < 1.0; }

std::optional<OptionError> error(std::string key, std::string message) { return OptionError{std::move(key), std::move(message)}; }

// Ceres' IsValid() on top of Validate().
bool valid(const std::optional<OptionError>& e, std::string* why) {
  if (e && why) *why = e->text();
  return !e;
}

std::string unknown_variable(const Problem& p, const std::string& name) {
  return fmt::format("unknown variable '{}' (not in problem '{}')", name, p.name);
}

// The scalar options of the optimiser.
std::optional<OptionError> validate_settings(const BoxOptions& o) {
  if (o.samples_per_iteration != 0 && o.samples_per_iteration < 10)
    return error("samples_per_iteration", fmt::format("must be 0 (automatic) or at least 10, not {}", o.samples_per_iteration));
  if (!in_open_unit(o.exploration_share)) return error("exploration_share", "must lie in (0, 1)");
  if (!(o.min_growth_rate > 0.0)) return error("min_growth_rate", "must be positive");
  if (!(o.max_growth_rate >= o.min_growth_rate) || !(o.max_growth_rate <= 1.0))
    return error("max_growth_rate", fmt::format("the growth-rate bounds must satisfy 0 < min ({}) <= max ({}) <= 1",
                                                o.min_growth_rate, o.max_growth_rate));
  if (!(o.initial_growth_rate >= o.min_growth_rate && o.initial_growth_rate <= o.max_growth_rate))
    return error("initial_growth_rate", fmt::format("{} must lie between the growth-rate bounds [{}, {}]", o.initial_growth_rate,
                                                    o.min_growth_rate, o.max_growth_rate));
  if (!in_open_unit(o.target_good_fraction)) return error("target_good_fraction", "must lie in (0, 1)");
  if (!(o.overshoot_fraction >= 0.0 && o.overshoot_fraction < 1.0)) return error("overshoot_fraction", "must lie in [0, 1)");
  if (o.stall_iterations < 1) return error("stall_iterations", "must be at least 1");
  if (!(o.stall_growth >= 0.0)) return error("stall_growth", "must not be negative");
  if (o.max_iterations < 1) return error("max_iterations", "must be at least 1");
  if (!in_open_unit(o.target_purity))
    return error("target_purity", fmt::format("must lie strictly between 0 and 1, not {}", o.target_purity));
  if (!in_open_unit(o.confidence)) return error("confidence", fmt::format("must lie strictly between 0 and 1, not {}", o.confidence));
  if (!(o.proof_effort >= 0.0)) return error("proof_effort", "must not be negative");
  if (!(o.refine_share >= 0.0 && o.refine_share <= 1.0)) return error("refine_share", "must lie in [0, 1]");
  if (!(o.margin_reserve >= 0.0 && o.margin_reserve < 1.0))
    return error("margin_reserve", fmt::format("must lie in [0, 1) (normalised margin units), not {}", o.margin_reserve));
  if (o.margin_reserve > 0.0 && o.mode == BoxMode::frugal)
    return error("margin_reserve", "applies to the certified and probabilistic modes, not to frugal");
  return std::nullopt;
}

// The variable `name` of `p`; nullptr without a problem or when it has none of that name.
const Variable* find_variable(const Problem* p, const std::string& name) {
  const auto i = p ? p->variable_index(name) : std::nullopt;
  return i ? &p->variables[*i] : nullptr;
}

// The per-variable options; with a problem also against its variables.
std::optional<OptionError> validate_variables(const BoxOptions& o, const Problem* p) {
  for (const auto& [name, v] : o.fixed) {
    const Variable* var = find_variable(p, name);
    if (p && !var) return error("fix", unknown_variable(*p, name));
    if (var && !(v >= var->lower && v <= var->upper))
      return error("fix", fmt::format("'{}' = {} lies outside its range [{}, {}]", name, v, var->lower, var->upper));
    if (!std::isfinite(v)) return error("fix", fmt::format("'{}' = {} must be finite", name, v));
  }
  for (const auto& [name, v] : o.min_widths) {
    const Variable* var = find_variable(p, name);
    if (p && !var) return error("min_width", unknown_variable(*p, name));
    if (var && !(v >= 0.0 && v <= var->upper - var->lower))
      return error("min_width", fmt::format("'{}' = {} must lie in [0, {}] (the width of its range)", name, v, var->upper - var->lower));
    if (!(v >= 0.0) || !std::isfinite(v)) return error("min_width", fmt::format("'{}' = {} must be a finite number >= 0", name, v));
    if (v > 0.0 && o.fixed.count(name)) return error("min_width", fmt::format("'{}' is fixed and cannot have a minimum width", name));
  }
  for (const auto& [name, v] : o.weights) {
    if (p && !find_variable(p, name)) return error("weight", unknown_variable(*p, name));
    if (!(v >= 0.0) || !std::isfinite(v)) return error("weight", fmt::format("'{}' = {} must be a finite number >= 0", name, v));
  }
  return std::nullopt;
}

std::optional<OptionError> validate_box(const BoxOptions& o, const Problem* p) {
  if (auto e = validate_settings(o)) return e;
  if (auto e = validate_variables(o, p)) return e;
  if (p && o.margin_reserve > 0.0)
    for (const auto& r : p->requirements)
      if (r.min && r.max && *r.max - *r.min <= 2.0 * o.margin_reserve * r.scale)
        return error("margin_reserve", fmt::format("{} leaves requirement {} ({}) no admissible values", o.margin_reserve, r.id, r.describe()));
  if (p && o.mode == BoxMode::frugal) {
    // The GPs' linear trend needs the free variables + 3 points.
    const std::size_t need = p->dims() - std::min(p->dims(), o.fixed.size()) + 3;
    if (o.frugal.initial_designs != 0 && o.frugal.initial_designs < need)
      return error("frugal.initial_designs", fmt::format("must be 0 (automatic) or at least {} (the free variables + 3), not {}", need,
                                                         o.frugal.initial_designs));
    if (o.frugal.gp_points != 0 && o.frugal.gp_points < need)
      return error("frugal.gp_points", fmt::format("must be 0 (automatic) or at least {} (the free variables + 3), not {}", need,
                                                   o.frugal.gp_points));
  }
  if (auto e = o.worst_case.Validate()) return e;
  return o.frugal.Validate();
}

}  // namespace

std::string_view to_string(BoxMode m) { return name_of(kModes, m); }
std::optional<BoxMode> box_mode_from_string(std::string_view n) { return value_of(kModes, n); }
std::vector<std::string> box_mode_names() { return enum_names(kModes); }
std::string_view to_string(TrimMethod m) { return name_of(kTrims, m); }
std::optional<TrimMethod> trim_method_from_string(std::string_view n) { return value_of(kTrims, n); }
std::string_view to_string(LocalOptimizer m) { return name_of(kLocal, m); }
std::optional<LocalOptimizer> local_optimizer_from_string(std::string_view n) { return value_of(kLocal, n); }

std::optional<OptionError> WorstCaseOptions::Validate() const {
  if (max_corners < 1) return error("worst_case.max_corners", "must be at least 1");
  if (!(tolerance > 0.0 && tolerance < 1.0)) return error("worst_case.tolerance", "must lie in (0, 1)");
  return std::nullopt;
}

bool WorstCaseOptions::IsValid(std::string* why) const { return valid(Validate(), why); }

std::optional<OptionError> FrugalOptions::Validate() const {
  if (initial_designs != 0 && initial_designs < 2) return error("frugal.initial_designs", "must be 0 (automatic) or at least 2");
  if (max_rounds < 1) return error("frugal.max_rounds", "must be at least 1");
  if (!(kappa >= 0.0 && kappa <= 10.0)) return error("frugal.kappa", fmt::format("must lie in [0, 10], not {}", kappa));
  if (!(stable_change > 0.0 && stable_change < 1.0)) return error("frugal.stable_change", "must lie in (0, 1)");
  if (stable_rounds < 1) return error("frugal.stable_rounds", "must be at least 1");
  if (gp_points != 0 && gp_points < 10) return error("frugal.gp_points", "must be 0 (automatic) or at least 10");
  return std::nullopt;
}

std::optional<OptionError> BoxOptions::Validate() const { return validate_box(*this, nullptr); }
std::optional<OptionError> BoxOptions::Validate(const Problem& problem) const { return validate_box(*this, &problem); }
bool BoxOptions::IsValid(std::string* why) const { return valid(Validate(), why); }

std::optional<OptionError> parse_box_mode(std::string_view name, BoxMode& mode) {
  const auto m = box_mode_from_string(name);
  if (!m) return error("mode", fmt::format("unknown mode '{}'; choose {}", name, enum_choices(kModes)));
  mode = *m;
  return std::nullopt;
}

std::optional<OptionError> parse_trim_method(std::string_view name, TrimMethod& trim) {
  const auto t = trim_method_from_string(name);
  if (!t) return error("trim", fmt::format("unknown method '{}'; choose {}", name, enum_choices(kTrims)));
  trim = *t;
  return std::nullopt;
}

std::optional<OptionError> fix_at_reference(const Problem& problem, const std::vector<std::string>& names,
                                            std::map<std::string, double>& fixed) {
  for (const auto& name : names) {
    const auto i = problem.variable_index(name);
    if (!i) return error("fix", unknown_variable(problem, name));
    fixed[name] = problem.variables[*i].reference;
  }
  return std::nullopt;
}

std::size_t BoxOptions::samples_for(std::size_t d) const {
  return samples_per_iteration ? samples_per_iteration : std::max<std::size_t>(100, 10 * d);
}

std::size_t BoxOptions::budget_for(std::size_t d) const {
  if (max_evaluations) return max_evaluations;
  return mode == BoxMode::frugal ? 1000 + 100 * d : 3000 + 1000 * d;
}

}  // namespace solspace
