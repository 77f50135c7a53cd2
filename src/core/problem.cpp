#include "solspace/core/problem.hpp"

#include <cmath>

#include <fmt/format.h>

#include "solspace/core/error.hpp"

namespace solspace {

double Requirement::margin(double value) const {
  if (std::isnan(value)) return -std::numeric_limits<double>::infinity();
  double m = std::numeric_limits<double>::infinity();
  if (max) m = std::min(m, *max - value);
  if (min) m = std::min(m, value - *min);
  return m / scale;
}

// Six significant digits: the text is for people; files carry the exact bounds.
std::string Requirement::describe() const {
  if (min && max) return fmt::format("{:.6g} <= {} <= {:.6g}", *min, qoi, *max);
  if (max) return fmt::format("{} <= {:.6g}", qoi, *max);
  if (min) return fmt::format("{} >= {:.6g}", qoi, *min);
  return qoi;
}

Box Problem::design_space() const {
  std::vector<double> lo, hi;
  lo.reserve(variables.size());
  hi.reserve(variables.size());
  for (const auto& v : variables) {
    lo.push_back(v.lower);
    hi.push_back(v.upper);
  }
  return Box(std::move(lo), std::move(hi));
}

std::vector<double> Problem::reference() const {
  std::vector<double> r;
  r.reserve(variables.size());
  for (const auto& v : variables) r.push_back(v.reference);
  return r;
}

std::optional<std::size_t> Problem::variable_index(const std::string& n) const {
  for (std::size_t i = 0; i < variables.size(); ++i)
    if (variables[i].name == n) return i;
  return std::nullopt;
}

std::optional<std::size_t> Problem::qoi_index(const std::string& n) const {
  for (std::size_t i = 0; i < qois.size(); ++i)
    if (qois[i].name == n) return i;
  return std::nullopt;
}

const NamedDesign* Problem::find_design(const std::string& n) const {
  for (const auto& d : designs)
    if (d.name == n) return &d;
  return nullptr;
}

const NamedBox* Problem::find_box(const std::string& n) const {
  for (const auto& b : boxes)
    if (b.name == n) return &b;
  return nullptr;
}

Problem with_margin_reserve(const Problem& problem, double reserve) {
  Problem p = problem;
  if (reserve == 0.0) return p;
  for (auto& r : p.requirements) {
    if (r.max) *r.max -= reserve * r.scale;
    if (r.min) *r.min += reserve * r.scale;
    if (r.min && r.max && *r.min > *r.max)
      throw InputError(fmt::format("{}: requirement {}: a margin reserve of {} leaves no admissible values", problem.origin(), r.id, reserve));
  }
  return p;
}

std::string Problem::origin() const { return source.empty() ? std::string("problem") : source.string(); }

std::filesystem::path Problem::folder() const {
  return source.has_parent_path() ? source.parent_path() : std::filesystem::path(".");
}

}  // namespace solspace
