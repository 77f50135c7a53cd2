#pragma once
// The rammer as a solspace Model (`[model] type = "rammer"`): one design in,
// the QoIs of both load cases out. The model is immutable after construction
// and every evaluation builds its own multibody systems and states, so
// concurrent evaluations are safe (ThreadSafety::constant).
//
// [model] keys:
//   type = "rammer"
//   parameters = "model.toml"   the parameter file, relative to the problem file
//   and any [simulation] key of the parameter file (relative_tolerance, ...),
//   which then overrides the file's value.
//
// Design variables map to the rammer by name (c_x, c_z, c_ry in kN/mm, kN/mm,
// N m/deg per mount; x1, z1, x2, z2, x3, z3 in m); the others keep the values
// of the parameter file.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "solspace/models/model.hpp"
#include "solspace/models/registry.hpp"
#include "solspace/rammer/dynamic_case.hpp"
#include "solspace/rammer/parameters.hpp"
#include "solspace/rammer/static_case.hpp"

namespace solspace::rammer {

// The outputs, in order: a_hv, a_hwx, a_hwz (m/s^2), u_z (m), theta (deg),
// v_forward (m/s), jump_height (mm), peak_soil_force (kN), settle_cycles.
const std::vector<std::string>& rammer_output_names();

struct RammerEvaluation {
  bool ok = false;
  std::string failure;
  StaticCaseResult statics;
  DynamicCaseResult dynamics;
  std::vector<double> outputs;  // rammer_output_names() order, when ok
};

class RammerModel {
 public:
  // `variables`: the problem's variable names, in design order. Throws
  // InputError for a name that is not a rammer design variable.
  RammerModel(RammerParameters parameters, const std::vector<std::string>& variables);

  std::vector<std::string> output_names() const { return rammer_output_names(); }
  void evaluate(const Matrix& designs, EvaluationBatch& out) const;
  ThreadSafety thread_safety() const { return ThreadSafety::constant; }
  std::string name() const { return "rammer"; }
  std::size_t preferred_batch_size() const { return 1; }

  const RammerParameters& parameters() const;
  RammerParameters parameters_for(std::span<const double> design) const;
  const std::vector<std::string>& variables() const;
  // One design, with the full results of both load cases. Each dynamic run
  // starts from the design's own static equilibrium.
  RammerEvaluation evaluate_design(std::span<const double> design, const DynamicOptions& options = {}) const;
  // The recorded signals of one design's dynamic run (solspace simulate, the
  // report's time plots): time, crank angle, the window flag, the holding-point
  // accelerations raw and Wh-weighted, the body, top-module and plate
  // positions, and the soil force. Throws RuntimeError when the run fails
  // before it records anything.
  TimeSeries time_series(std::span<const double> design) const;

 private:
  struct Data;
  std::shared_ptr<const Data> data_;
};

// The signals of an evaluation made with DynamicOptions::record, as a TimeSeries.
TimeSeries recorded_series(const RammerEvaluation& evaluation);

// The registry factory for `[model] type = "rammer"`.
Model make_rammer_model(const ModelContext& context);

}  // namespace solspace::rammer
