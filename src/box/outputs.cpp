#include "solspace/box/outputs.hpp"

#include <cmath>

#include "solspace/core/csv.hpp"
#include "solspace/core/files.hpp"
#include "solspace/core/json.hpp"

namespace solspace {
namespace {

// The seed stream of the retained space's design-space sample, apart from
// the optimiser's own (box/optimizer.cpp).
constexpr std::uint64_t kRetainedSpaceStream = 77;

using json = nlohmann::ordered_json;

// JSON has no infinity or NaN: such numbers are written as null.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// {var: value}; {} when nothing was found.
json design_object(const Problem& p, const std::vector<double>& x) {
  return x.size() == p.variables.size() ? design_values_json(p, x) : json::object();
}

}  // namespace

json purity_json(const PurityStatement& s) {
  return json{{"samples", s.samples},         {"good", s.good},
              {"target", s.target},           {"confidence", s.confidence},
              {"lower_bound", s.lower_bound}, {"probability", s.probability},
              {"required", s.required},       {"boxes_tested", s.boxes_tested},
              {"holds", s.holds()}};
}

json worst_case_json(const Problem& p, const WorstCaseResult& w) {
  json j;
  j["design"] = design_object(p, w.design);
  j["margins"] = json::object();
  for (std::size_t k = 0; k < p.requirements.size() && k < w.margins.size(); ++k) j["margins"][p.requirements[k].id] = number(w.margins[k]);
  j["worst_margin"] = w.found() ? number(w.worst_margin) : json(nullptr);
  j["requirement"] = w.requirement < p.requirements.size() ? json(p.requirements[w.requirement].id) : json(nullptr);
  j["violates"] = w.violates;
  j["failed"] = w.failed;
  if (w.failed) j["error"] = w.error;
  j["searched"] = w.searched;
  j["evaluations"] = w.evaluations;
  j["seeds"] = w.seeds;
  j["corners"] = w.corners;
  j["all_corners"] = w.all_corners;
  j["local_searches"] = w.local_searches;
  return j;
}

json retained_json(const RetainedSpace& r) {
  json j{{"share", number(r.share)},
         {"direct_share", number(r.direct_share)},
         {"space_samples", r.space_samples},
         {"space_good", r.space_good},
         {"space_good_inside", r.space_good_inside},
         {"space_good_fraction", number(r.space_good_fraction)},
         {"box_good_fraction", number(r.box_good_fraction)},
         {"evaluations", r.evaluations}};
  if (!r.fixed_variables.empty()) j["fixed_variables"] = r.fixed_variables;
  return j;
}

json box_json(const Problem& p, const BoxResult& r, const BoxOptions& o, const RetainedSpace* retained) {
  json j;
  j["problem"] = p.name;
  j["mode"] = std::string(to_string(r.mode));
  j["certified"] = r.certified;
  j["converged"] = r.converged;
  j["message"] = r.message;
  j["seed"] = r.seed;
  j["variables"] = box_variables_json(p, r.box);
  j["volume_fraction"] = r.volume_fraction;
  j["purity"] = purity_json(r.purity);
  j["worst_case"] = worst_case_json(p, r.worst_case);
  j["evaluations"] = r.evaluations;
  j["start_design"] = design_object(p, r.start.design);
  j["start"] = json{{"method", r.start.method},
                    {"detail", r.start.detail},
                    {"reference_good", r.start.reference_good},
                    {"reference_violations", r.start.reference_violations},
                    {"evaluations", r.start.evaluations}};
  // Per phase; in frugal mode true-model evaluations only (the GPs' are in
  // "frugal"). No times: the file is the same on every run of a seed.
  auto phase = [](const BoxResult::Phase& ph) { return json{{"iterations", ph.iterations}, {"evaluations", ph.evaluations}}; };
  j["phases"] = json{{"start", phase(r.phases.start)},         {"explore", phase(r.phases.explore)},
                     {"consolidate", phase(r.phases.consolidate)}, {"certify", phase(r.phases.certify)},
                     {"refine", phase(r.phases.refine)},       {"statement", phase(r.phases.statement)}};
  if (r.frugal)
    j["frugal"] = json{{"rounds", r.frugal->rounds},
                       {"initial_evaluations", r.frugal->initial},
                       {"acquired_evaluations", r.frugal->acquisitions},
                       {"worst_case_evaluations", r.phases.certify.evaluations},
                       {"statement_evaluations", r.phases.statement.evaluations},
                       {"gp_points", r.frugal->gp_points},
                       {"surrogate_evaluations", r.frugal->surrogate_evaluations},
                       {"stopped", r.frugal->stopped},
                       {"kappa", o.frugal.kappa}};
  j["history"] = json::array();
  for (const auto& h : r.history)
    j["history"].push_back(json{{"iteration", h.iteration},
                                {"phase", std::string(to_string(h.phase))},
                                {"volume_fraction", h.volume_fraction},
                                {"good_fraction", h.good_fraction},
                                {"growth_rate", h.growth_rate},
                                {"samples", h.samples},
                                {"evaluations", h.evaluations}});
  if (retained) j["retained_solution_space"] = retained_json(*retained);
  json opt;
  opt["samples_per_iteration"] = r.samples_per_iteration;
  opt["budget"] = r.budget;
  opt["target_purity"] = o.target_purity;
  opt["confidence"] = o.confidence;
  opt["growth_rate"] = json{{"initial", o.initial_growth_rate}, {"min", o.min_growth_rate}, {"max", o.max_growth_rate}};
  opt["target_good_fraction"] = o.target_good_fraction;
  opt["trim"] = std::string(to_string(o.trim));
  opt["fixed"] = o.fixed;
  opt["min_widths"] = o.min_widths;
  opt["weights"] = o.weights;
  // Margins and purity in this file are against the requirements tightened by it.
  opt["margin_reserve"] = o.margin_reserve;
  j["options"] = opt;
  return j;
}

std::optional<RetainedSpace> retained_space_of(const Problem& p, Evaluator& evaluator, const BoxResult& r,
                                               const BoxOptions& o, std::size_t space_samples) {
  if (space_samples == 0 || !r.start.found) return std::nullopt;
  return estimate_retained_space(p, evaluator, r.box, r.purity.good_fraction(), space_samples,
                                 derive_seed(o.seed, kRetainedSpaceStream));
}

WrittenBox write_box_outputs(const Problem& p, Evaluator& evaluator, const BoxResult& r, const BoxOptions& o,
                             const BoxOutputs& out) {
  WrittenBox written;
  written.retained = retained_space_of(p, evaluator, r, o, out.space_samples);
  written.box = box_json(p, r, o, written.retained ? &*written.retained : nullptr);
  written.box.update(out.extra);
  write_json_file(out.box_file, written.box);
  write_file_atomically(out.requirements_file, component_requirements_csv(p, r.box));
  return written;
}

json verification_json(const Problem& p, const Verification& v) {
  json j;
  j["problem"] = p.name;
  j["variables"] = box_variables_json(p, v.box);
  j["samples"] = v.samples;
  j["good"] = v.good;
  j["bad"] = v.bad;
  j["failed"] = v.failed;
  if (v.failed) j["first_error"] = v.first_error;
  j["good_fraction"] = v.good_fraction();
  j["lower_bound"] = v.statement.lower_bound;
  j["confidence"] = v.statement.confidence;
  j["target"] = v.statement.target;
  j["probability"] = v.statement.probability;
  j["failures"] = json::array();
  for (const auto& f : v.failures) {
    json region = json::object();
    for (std::size_t i = 0; i < p.variables.size(); ++i)
      region[p.variables[i].name] = json{{"lower", f.region.lower(i)}, {"upper", f.region.upper(i)}};
    j["failures"].push_back(json{{"requirement", p.requirements[f.requirement].id},
                                 {"condition", p.requirements[f.requirement].describe()},
                                 {"count", f.count},
                                 {"region", region},
                                 {"worst_margin", number(f.worst_margin)},
                                 {"worst_design", design_object(p, f.worst_design)}});
  }
  j["worst_case"] = worst_case_json(p, v.worst_case);
  j["violates"] = v.violates;
  if (v.retained) j["retained_solution_space"] = retained_json(*v.retained);
  j["evaluations"] = v.evaluations;
  j["seconds"] = v.seconds;
  return j;
}

std::vector<ComponentRequirementRow> component_requirements(const Problem& p, const Box& box) {
  std::vector<ComponentRequirementRow> rows;
  for (std::size_t i = 0; i < p.variables.size(); ++i) {
    const auto& v = p.variables[i];
    const double range = v.upper - v.lower;
    rows.push_back({i + 1, v.name, v.description, v.unit, box.lower(i), box.upper(i),
                    range > 0.0 ? 100.0 * box.width(i) / range : 100.0});
  }
  return rows;
}

std::string component_requirements_csv(const Problem& p, const Box& box) {
  CsvWriter w({"number", "variable", "description", "unit", "lower", "upper", "width_percent"});
  for (const auto& r : component_requirements(p, box)) {
    w.field(static_cast<long long>(r.number)).field(r.variable).field(r.description).field(r.unit);
    w.field(r.lower).field(r.upper).field(r.width_percent);
    w.end_row();
  }
  return w.str();
}

}  // namespace solspace
