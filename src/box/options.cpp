#include "solspace/box/options.hpp"

#include <cmath>

#include <fmt/format.h>

namespace solspace {
namespace {

template <typename E>
struct Named {
  E value;
  std::string_view name;
};

constexpr Named<BoxMode> kModes[] = {{BoxMode::certified, "certified"}, {BoxMode::probabilistic, "probabilistic"}};
constexpr Named<TrimMethod> kTrims[] = {{TrimMethod::best, "best"},
                                        {TrimMethod::greedy, "greedy"},
                                        {TrimMethod::centre_first, "centre-first"},
                                        {TrimMethod::classic, "classic"}};
constexpr Named<LocalOptimizer> kLocal[] = {{LocalOptimizer::bobyqa, "bobyqa"},
                                            {LocalOptimizer::cobyla, "cobyla"},
                                            {LocalOptimizer::nelder_mead, "nelder-mead"},
                                            {LocalOptimizer::sbplx, "sbplx"}};

template <typename E, std::size_t N>
std::string_view name_of(const Named<E> (&table)[N], E v) {
  for (const auto& e : table)
    if (e.value == v) return e.name;
  return "?";
}
template <typename E, std::size_t N>
std::optional<E> value_of(const Named<E> (&table)[N], std::string_view name) {
  for (const auto& e : table)
    if (e.name == name) return e.value;
  return std::nullopt;
}

bool fail(std::string* why, std::string message) {
  if (why) *why = std::move(message);
  return false;
}

bool in_open_unit(double v) { return v > 0.0 && v < 1.0; }

}  // namespace

std::string_view to_string(BoxMode m) { return name_of(kModes, m); }
std::optional<BoxMode> box_mode_from_string(std::string_view n) { return value_of(kModes, n); }
std::vector<std::string> box_mode_names() {
  std::vector<std::string> v;
  for (const auto& e : kModes) v.emplace_back(e.name);
  return v;
}
std::string_view to_string(TrimMethod m) { return name_of(kTrims, m); }
std::optional<TrimMethod> trim_method_from_string(std::string_view n) { return value_of(kTrims, n); }
std::string_view to_string(LocalOptimizer m) { return name_of(kLocal, m); }
std::optional<LocalOptimizer> local_optimizer_from_string(std::string_view n) { return value_of(kLocal, n); }

bool WorstCaseOptions::IsValid(std::string* why) const {
  if (max_corners < 1) return fail(why, "worst_case.max_corners must be at least 1");
  if (!(tolerance > 0.0 && tolerance < 1.0)) return fail(why, "worst_case.tolerance must lie in (0, 1)");
  return true;
}

bool BoxOptions::IsValid(std::string* why) const {
  if (samples_per_iteration != 0 && samples_per_iteration < 10)
    return fail(why, fmt::format("samples_per_iteration must be 0 (automatic) or at least 10, not {}", samples_per_iteration));
  if (!in_open_unit(exploration_share)) return fail(why, "exploration_share must lie in (0, 1)");
  if (!(min_growth_rate > 0.0)) return fail(why, "min_growth_rate must be positive");
  if (!(max_growth_rate >= min_growth_rate) || !(max_growth_rate <= 1.0))
    return fail(why, fmt::format("growth-rate bounds must satisfy 0 < min ({}) <= max ({}) <= 1", min_growth_rate, max_growth_rate));
  if (!(initial_growth_rate >= min_growth_rate && initial_growth_rate <= max_growth_rate))
    return fail(why, fmt::format("initial_growth_rate ({}) must lie between the growth-rate bounds [{}, {}]",
                                 initial_growth_rate, min_growth_rate, max_growth_rate));
  if (!in_open_unit(target_good_fraction)) return fail(why, "target_good_fraction must lie in (0, 1)");
  if (!(overshoot_fraction >= 0.0 && overshoot_fraction < 1.0)) return fail(why, "overshoot_fraction must lie in [0, 1)");
  if (stall_iterations < 1) return fail(why, "stall_iterations must be at least 1");
  if (!(stall_growth >= 0.0)) return fail(why, "stall_growth must not be negative");
  if (max_iterations < 1) return fail(why, "max_iterations must be at least 1");
  if (!in_open_unit(target_purity))
    return fail(why, fmt::format("target purity must lie strictly between 0 and 1, not {}", target_purity));
  if (!in_open_unit(confidence)) return fail(why, fmt::format("confidence must lie strictly between 0 and 1, not {}", confidence));
  if (!(proof_effort >= 0.0)) return fail(why, "proof_effort must not be negative");
  for (const auto& [name, v] : fixed)
    if (!std::isfinite(v)) return fail(why, fmt::format("fixed value of '{}' must be finite", name));
  for (const auto& [name, v] : min_widths)
    if (!(v >= 0.0) || !std::isfinite(v)) return fail(why, fmt::format("minimum width of '{}' must be a finite number >= 0", name));
  for (const auto& [name, v] : weights)
    if (!(v >= 0.0) || !std::isfinite(v)) return fail(why, fmt::format("weight of '{}' must be a finite number >= 0", name));
  for (const auto& [name, v] : fixed)
    if (min_widths.count(name) && min_widths.at(name) > 0.0)
      return fail(why, fmt::format("'{}' is fixed and cannot have a minimum width", name));
  if (!(refine_share >= 0.0 && refine_share <= 1.0)) return fail(why, "refine_share must lie in [0, 1]");
  return worst_case.IsValid(why);
}

std::size_t BoxOptions::samples_for(std::size_t d) const {
  return samples_per_iteration ? samples_per_iteration : std::max<std::size_t>(100, 10 * d);
}

std::size_t BoxOptions::budget_for(std::size_t d) const { return max_evaluations ? max_evaluations : 3000 + 1000 * d; }

}  // namespace solspace
