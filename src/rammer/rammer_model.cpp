#include "solspace/rammer/rammer_model.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "solspace/core/error.hpp"
#include "solspace/core/toml_reader.hpp"

namespace solspace::rammer {

const std::vector<std::string>& rammer_output_names() {
  static const std::vector<std::string> names = {"a_hv",      "a_hwx",       "a_hwz",           "u_z",
                                                 "theta",     "v_forward",   "jump_height",     "peak_soil_force",
                                                 "settle_cycles"};
  return names;
}

struct RammerModel::Data {
  RammerParameters parameters;
  std::vector<std::string> variables;
};

RammerModel::RammerModel(RammerParameters parameters, const std::vector<std::string>& variables) {
  auto d = std::make_shared<Data>();
  std::string why;
  if (!parameters.IsValid(&why)) throw InputError("rammer parameters: " + why);
  const auto& known = design_variable_names();
  for (const auto& v : variables) {
    if (std::find(known.begin(), known.end(), v) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      const std::string hint = closest_match(v, known);
      throw InputError(fmt::format("variable '{}' is not a rammer design variable{}; the rammer knows: {}", v,
                                   hint.empty() ? "" : fmt::format(" (did you mean '{}'?)", hint), list));
    }
  }
  d->parameters = std::move(parameters);
  d->variables = variables;
  data_ = d;
}

const RammerParameters& RammerModel::parameters() const { return data_->parameters; }
const std::vector<std::string>& RammerModel::variables() const { return data_->variables; }

RammerParameters RammerModel::parameters_for(std::span<const double> design) const {
  RammerParameters p = data_->parameters;
  if (design.size() != data_->variables.size())
    throw std::invalid_argument(fmt::format("rammer: a design has {} values, the problem {} variables", design.size(),
                                            data_->variables.size()));
  for (std::size_t i = 0; i < design.size(); ++i) design_value(p.design, data_->variables[i]) = design[i];
  return p;
}

RammerEvaluation RammerModel::evaluate_design(std::span<const double> design, const DynamicOptions& options) const {
  RammerEvaluation e;
  const RammerParameters p = parameters_for(design);
  std::string why;
  if (!p.IsValid(&why)) {
    e.failure = "invalid design: " + why;
    return e;
  }
  e.statics = solve_static_case(p);
  if (!e.statics.ok) {
    e.failure = e.statics.failure;
    return e;
  }
  e.dynamics = simulate_dynamic_case(p, options);
  if (!e.dynamics.ok) {
    e.failure = e.dynamics.failure;
    return e;
  }
  const DynamicCaseResult& d = e.dynamics;
  e.outputs = {d.a_hv,
               d.a_hwx,
               d.a_hwz,
               e.statics.u_z,
               e.statics.theta,
               d.mean_speed,
               d.jump_height * 1e3,
               d.peak_soil_force * 1e-3,
               static_cast<double>(d.settle_cycles)};
  e.ok = true;
  return e;
}

TimeSeries RammerModel::time_series(std::span<const double> design) const {
  DynamicOptions options;
  options.record = true;
  return recorded_series(evaluate_design(design, options));
}

TimeSeries recorded_series(const RammerEvaluation& e) {
  const RammerTimeSeries& s = e.dynamics.series;
  if (s.time.empty()) throw RuntimeError(fmt::format("rammer: no time series: {}", e.failure));
  TimeSeries ts;
  const double start = e.dynamics.window_start, end = e.dynamics.ok ? e.dynamics.simulated_time : -1.0;
  std::vector<double> in_window(s.time.size());
  for (std::size_t i = 0; i < s.time.size(); ++i) in_window[i] = s.time[i] > start + 1e-12 && s.time[i] <= end + 1e-12;
  ts.names = {"time", "crank_angle", "in_window", "a_x", "a_z", "a_wx", "a_wz", "body_x", "body_z", "body_pitch",
              "top_x", "top_z", "top_pitch", "plate_x", "plate_z", "soil_force"};
  ts.units = {"s", "deg", "", "m/s^2", "m/s^2", "m/s^2", "m/s^2", "m", "m", "deg", "m", "m", "deg", "m", "m", "N"};
  ts.columns = {s.time, s.crank_angle, in_window, s.a_x, s.a_z, s.a_wx, s.a_wz, s.body_x, s.body_z, s.body_pitch,
                s.top_x, s.top_z, s.top_pitch, s.plate_x, s.plate_z, s.soil_force};
  ts.note = e.ok ? fmt::format("Holding-point accelerations in the rammer's local frame; a_w* are Wh-weighted (ISO 5349-1). "
                               "Settled after {} crank cycles; the QoIs use the window of {} cycles from t = {:.3f} s "
                               "(a_hv = {:.3g} m/s^2).",
                               e.dynamics.settle_cycles, e.dynamics.window_cycles, e.dynamics.window_start, e.dynamics.a_hv)
                 : fmt::format("The run failed: {}", e.failure);
  return ts;
}

void RammerModel::evaluate(const Matrix& designs, EvaluationBatch& out) const {
  for (Eigen::Index i = 0; i < designs.rows(); ++i) {
    const auto row = static_cast<std::size_t>(i);
    RammerEvaluation e;
    try {
      e = evaluate_design(row_span(designs, i));
    } catch (const std::exception& ex) {
      out.fail(row, fmt::format("rammer: {}", ex.what()));
      continue;
    }
    if (!e.ok) {
      out.fail(row, e.failure);
      continue;
    }
    for (std::size_t q = 0; q < e.outputs.size(); ++q) out.values(i, static_cast<Eigen::Index>(q)) = e.outputs[q];
  }
}

Model make_rammer_model(const ModelContext& ctx) {
  TomlReader r(ctx.model_table, ctx.file, "[model]");
  std::vector<std::string> allowed = {"type", "parameters"};
  for (const auto& k : simulation_setting_keys()) allowed.push_back(k);
  r.reject_unknown_keys(allowed);
  const std::string file = r.string("parameters");
  const std::filesystem::path path = std::filesystem::path(file).is_absolute() ? std::filesystem::path(file)
                                                                              : ctx.base_dir / file;
  if (!std::filesystem::exists(path))
    r.fail("parameters", fmt::format("the parameter file '{}' does not exist", path.string()));
  RammerParameters p = read_rammer_parameters(path.string());
  apply_simulation_overrides(r, p.simulation);
  std::string why;
  if (!p.simulation.IsValid(&why)) r.fail("type", "invalid simulation override: " + why);
  std::vector<std::string> names;
  for (const auto& v : ctx.problem.variables) names.push_back(v.name);
  try {
    return RammerModel(std::move(p), names);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", r.where(), e.what()));
  }
}

}  // namespace solspace::rammer
