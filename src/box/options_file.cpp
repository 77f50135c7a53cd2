#include "solspace/box/options_file.hpp"

#include <fmt/format.h>

namespace solspace {
namespace {

void fail_at_key(const TomlReader& s, const std::optional<OptionError>& e) {
  if (e) s.fail(e->key, e->message);
}

// A per-variable table `{ VAR = number }` (its names are validated with the options).
std::map<std::string, double> variable_table(const TomlReader& s, const char* key) {
  std::map<std::string, double> out;
  const toml::table* t = s.optional_table(key);
  if (!t) {
    if (s.has(key)) s.fail(key, "expected a table of variable = value, e.g. { c_x = 0.05 }");
    return out;
  }
  for (const auto& [k, v] : *t) {
    const std::string name(k.str());
    if (!v.is_number()) s.fail(key, fmt::format("'{}' must be a number", name));
    out[name] = v.value<double>().value();
  }
  return out;
}

// `fix` is a list of variable names (held at their reference) or a table of values.
std::map<std::string, double> fixed_variables(const TomlReader& s, const Problem& p) {
  if (s.has("fix") && s.node("fix")->is_table()) return variable_table(s, "fix");
  std::map<std::string, double> out;
  if (s.has("fix")) fail_at_key(s, fix_at_reference(p, s.string_list("fix"), out));
  return out;
}

// The [box] frugal = { ... } table (the frugal mode's settings).
FrugalOptions frugal_options(const TomlReader& s) {
  FrugalOptions f;
  const toml::table* t = s.optional_table("frugal");
  if (!t) {
    if (s.has("frugal")) s.fail("frugal", "expected a table, e.g. { batch = 20, kappa = 2 }");
    return f;
  }
  const TomlReader r(*t, s.file(), s.context() + " frugal");
  r.reject_unknown_keys({"initial_designs", "batch", "max_rounds", "kappa", "stable_change", "stable_rounds", "gp_points"});
  f.initial_designs = r.count("initial_designs", f.initial_designs, 0, kMaxDesignCount);
  f.batch = r.count("batch", f.batch, 0, kMaxDesignCount);
  f.max_rounds = r.count("max_rounds", f.max_rounds, 1, 100000);
  f.kappa = r.number_or("kappa", f.kappa);
  f.stable_change = r.number_or("stable_change", f.stable_change);
  f.stable_rounds = r.count("stable_rounds", f.stable_rounds, 1, 1000);
  f.gp_points = r.count("gp_points", f.gp_points, 0, kMaxDesignCount);
  if (const auto e = f.Validate()) r.fail(e->key.substr(e->key.find('.') + 1), e->message);
  return f;
}

// The worst-case search's keys, the same in box and verify settings.
void read_worst_case_keys(const TomlReader& s, WorstCaseOptions& w) {
  w.max_corners = s.count("max_corners", w.max_corners, 1, kMaxDesignCount);
  w.local_starts = s.count("local_starts", w.local_starts, 0, 1000);
}

}  // namespace

const std::vector<std::string>& box_option_keys() {
  static const std::vector<std::string> keys = {"mode",       "budget", "samples_per_iteration", "target_purity", "confidence",
                                                "trim",       "fix",    "min_width",             "weight",        "frugal",
                                                "max_corners", "local_starts", "margin_reserve", "refine_share"};
  return keys;
}

BoxOptions read_box_options(const TomlReader& s, const Problem& p) {
  BoxOptions o;
  fail_at_key(s, parse_box_mode(s.string_or("mode", std::string(to_string(o.mode))), o.mode));
  fail_at_key(s, parse_trim_method(s.string_or("trim", std::string(to_string(o.trim))), o.trim));
  o.max_evaluations = s.count("budget", o.max_evaluations, 0, kMaxDesignCount);
  o.samples_per_iteration = s.count("samples_per_iteration", o.samples_per_iteration, 0, kMaxDesignCount);
  o.target_purity = s.number_or("target_purity", o.target_purity);
  o.confidence = s.number_or("confidence", o.confidence);
  o.fixed = fixed_variables(s, p);
  o.min_widths = variable_table(s, "min_width");
  o.weights = variable_table(s, "weight");
  o.frugal = frugal_options(s);
  read_worst_case_keys(s, o.worst_case);
  o.margin_reserve = s.number_or("margin_reserve", o.margin_reserve);
  o.refine_share = s.number_or("refine_share", o.refine_share);
  // Settings that would do nothing are an error, not a silent default.
  if (s.has("frugal") && o.mode != BoxMode::frugal)
    s.fail("frugal", fmt::format("applies only with mode = \"frugal\" (the mode here is {})", to_string(o.mode)));
  fail_at_key(s, o.Validate(p));
  return o;
}

const std::vector<std::string>& verify_option_keys() {
  static const std::vector<std::string> keys = {"samples", "method", "target_purity", "confidence", "search", "space_samples", "max_corners", "local_starts"};
  return keys;
}

VerifyOptions read_verify_options(const TomlReader& s) {
  VerifyOptions o;
  o.samples = s.count("samples", o.samples, 1, kMaxDesignCount);
  fail_at_key(s, parse_verify_method(s.string_or("method", std::string(to_string(o.method))), o.method));
  o.target_purity = s.number_or("target_purity", o.target_purity);
  o.confidence = s.number_or("confidence", o.confidence);
  o.worst_case_search = s.boolean_or("search", o.worst_case_search);
  o.space_samples = s.count("space_samples", o.space_samples, 0, kMaxDesignCount);
  read_worst_case_keys(s, o.worst_case);
  fail_at_key(s, o.Validate());
  return o;
}

}  // namespace solspace
