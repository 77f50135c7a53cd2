// solspace simulate PROBLEM.toml [--design NAME] [--set VAR=VALUE ...] [-o RUN.csv]
// Runs the rammer model's dynamic and static load cases for one design and
// writes the dynamic run's time series.
#include <cmath>

#include <fmt/format.h>

#include "command.hpp"
#include "common.hpp"
#include "solspace/core/csv.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/files.hpp"
#include "solspace/rammer/rammer_model.hpp"

namespace solspace::cli {
namespace {

struct SimulateOptions {
  std::string problem;
  std::string design = "reference";
  std::vector<std::string> set;
  std::string output;
};

std::string series_csv(const TimeSeries& s) {
  CsvWriter w(s.names);
  const std::size_t rows = s.columns.empty() ? 0 : s.columns[0].size();
  for (std::size_t i = 0; i < rows; ++i) {
    for (const auto& c : s.columns) w.field(c[i]);
    w.end_row();
  }
  return w.str();
}

int run_simulate(const SimulateOptions& o) {
  const LoadedProblem lp = load(o.problem);
  const Problem& p = lp.problem;
  const auto* model = lp.model.extract<rammer::RammerModel>();
  if (!model)
    throw InputError(fmt::format("{}: simulate runs the rammer model ([model] type = \"rammer\"); this problem's model is '{}'",
                                 p.origin(), lp.model.name()));
  const std::vector<double> x = select_design(p, o.design, o.set);
  rammer::DynamicOptions dopt;
  dopt.record = true;
  const rammer::RammerEvaluation e = model->evaluate_design(x, dopt);
  if (!o.output.empty() && !e.dynamics.series.time.empty()) write_file_atomically(o.output, series_csv(rammer::recorded_series(e)));

  fmt::print("problem: {}\ndesign: {}{}\n\n", p.name, o.design, o.set.empty() ? "" : " (modified with --set)");
  std::vector<std::vector<std::string>> rows;
  for (std::size_t v = 0; v < p.variables.size(); ++v)
    rows.push_back({p.variables[v].name, fmt_num(x[v], 8), p.variables[v].unit});
  fmt::print("{}\n", text_table({"variable", "value", "unit"}, rows));

  const rammer::DynamicCaseResult& d = e.dynamics;
  const rammer::StaticCaseResult& s = e.statics;
  if (s.ok)
    fmt::print("static load case ({} N at the holding point): theta {:.4g} deg, u_z {:.4g} m from the {} state;\n"
               "  from the unloaded state {:.4g} deg, {:.4g} m; of the force alone {:.4g} deg, {:.4g} m\n\n",
               model->parameters().static_force, s.theta, s.u_z, rammer::to_string(model->parameters().static_reference),
               s.theta_total, s.u_z_total, s.theta_total - s.theta_gravity, s.u_z_total - s.u_z_gravity);
  if (!e.ok) {
    fmt::print("status: FAILED: {}\n", e.failure);
    if (!d.series.time.empty())
      fmt::print("simulated {:.3f} s in {} steps{}\n", d.simulated_time, d.statistics.accepted_steps,
                 o.output.empty() ? "" : "; time series -> " + o.output);
    return 0;
  }
  rows.clear();
  const auto names = rammer::rammer_output_names();
  for (std::size_t q = 0; q < names.size(); ++q) {
    const auto qi = p.qoi_index(names[q]);
    rows.push_back({names[q], fmt_num(e.outputs[q], 6), qi ? p.qois[*qi].unit : ""});
  }
  fmt::print("{}\n", text_table({"QoI", "value", "unit"}, rows));
  fmt::print("dynamic load case: settled after {} crank cycles ({:.3f} s, period {} cycle{}), window of {} cycles from "
             "t = {:.3f} s;\n  {} integration steps ({} rejected, {} refined at impacts), {} right-hand sides\n",
             d.settle_cycles, d.simulated_time, d.period_cycles, d.period_cycles == 1 ? "" : "s", d.window_cycles,
             d.window_start, d.statistics.accepted_steps, d.statistics.rejected_steps, d.statistics.contact_rejections,
             d.statistics.rhs_evaluations);
  fmt::print("unweighted RMS at the holding point: a_x {:.4g}, a_z {:.4g} m/s^2\n", d.a_rms_x, d.a_rms_z);
  if (!o.output.empty())
    fmt::print("time series ({} samples at {:.1f} Hz) -> {}\n", d.series.time.size(), d.series.sample_rate, o.output);
  return 0;
}

SOLSPACE_COMMAND({"simulate", "Run the rammer model for one design and write the time series of the dynamic load case", 25,
                  [](CLI::App& sub) {
  auto o = std::make_shared<SimulateOptions>();
  sub.add_option("PROBLEM", o->problem, "problem file (TOML) with [model] type = \"rammer\"")->required();
  sub.add_option("--design", o->design, "named design to start from")->default_str("reference");
  sub.add_option("--set", o->set, "override a variable: VAR=VALUE (repeatable)");
  sub.add_option("-o,--output", o->output, "time series CSV to write");
  sub.footer("Example: solspace simulate examples/rammer/problem.toml --design final -o final-run.csv\n"
             "CSV columns (SI units, angles in deg): time, crank_angle, in_window (1 inside the evaluation window),\n"
             "a_x, a_z (holding point, rammer local frame), a_wx, a_wz (Wh-weighted), body_x, body_z, body_pitch,\n"
             "top_x, top_z, top_pitch (relative to the body), plate_x, plate_z (sole centre; z above the soil), soil_force (N).");
  return [o] { return run_simulate(*o); };
}});

}  // namespace
}  // namespace solspace::cli
