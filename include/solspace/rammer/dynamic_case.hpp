#pragma once
// The dynamic load case: the crank turns at f relative to the body, the
// machine jumps on the soil, the operator walks along.
//
// The run starts from the static equilibrium of the machine standing on the
// soil (or, on request, from a periodic state of another design: a warm
// start) and integrates crank cycle by crank cycle. The state at each cycle
// boundary is a point of the Poincare map; the response has settled when
// the map repeats itself with a period of P = 1..max_period cycles, to
// periodicity_tolerance relative to the orbit's size, at two successive
// boundaries. The evaluation window is the last whole periods before that
// point (window_cycles rounded up to a multiple of P): they are already
// periodic, so no cycles are spent after settling.
//
// a_x and a_z are the holding point's accelerations in the rammer's local
// frame (the body frame: z along the main axis); a_hwx and a_hwz their
// ISO 5349-1 Wh-weighted RMS over the window, a_hv = sqrt(a_hwx^2 + a_hwz^2)
// (the paper's eq. 3). The weighting runs over the periodic continuation of
// the window, so its transient has died out before the window starts.
#include <string>
#include <vector>

#include "solspace/mbs/integrator.hpp"
#include "solspace/rammer/parameters.hpp"

namespace solspace::rammer {

// A state at a crank-cycle boundary of a settled run, with the forward
// position moved to zero: a start for the run of a nearby design.
struct PeriodicState {
  std::vector<double> y;      // the dynamic system's state vector
  double hand_offset_x = 0.0; // holding point minus anchor, global x
  double hand_offset_z = 0.0;
  bool empty() const { return y.empty(); }
};

struct DynamicOptions {
  bool record = false;      // keep the time series of the whole run (solspace simulate)
  int window_cycles = 0;    // override the parameters' window (0: keep it)
  const PeriodicState* start = nullptr;  // warm start; nullptr: from the static equilibrium
};

// Sampled at samples_per_cycle * f over the whole run (record = true).
struct RammerTimeSeries {
  double sample_rate = 0.0;  // Hz
  std::vector<double> time, crank_angle;              // s, deg (0..360)
  std::vector<double> a_x, a_z;                       // m/s^2, holding point, local frame
  std::vector<double> a_wx, a_wz;                     // m/s^2, Wh-weighted (transient at the start)
  std::vector<double> body_x, body_z, body_pitch;     // m, m, deg (pitch change from the unloaded state)
  std::vector<double> top_x, top_z, top_pitch;        // top module centre of gravity; pitch relative to the body
  std::vector<double> plate_x, plate_z;               // sole centre, m (plate_z: height above the soil)
  std::vector<double> soil_force;                     // N, total normal force
};

struct DynamicCaseResult {
  bool ok = false;
  std::string failure;  // why it failed, for the evaluation record
  double a_hv = 0.0, a_hwx = 0.0, a_hwz = 0.0;  // m/s^2
  double a_rms_x = 0.0, a_rms_z = 0.0;          // unweighted, m/s^2
  double mean_speed = 0.0;       // m/s, forward
  double jump_height = 0.0;      // m, largest height of the sole's centre above the soil
  double peak_soil_force = 0.0;  // N
  int settle_cycles = 0;         // crank cycles simulated until the state was periodic
  int period_cycles = 0;         // the period of the steady state, in crank cycles
  double periodicity = 0.0;      // Poincare residual when it settled
  int window_cycles = 0;
  double window_start = 0.0;     // s
  double simulated_time = 0.0;   // s
  mbs::IntegratorStatistics statistics;
  std::vector<double> window_a_x, window_a_z;  // the window's samples, at samples_per_cycle * f
  PeriodicState end_state;       // the state at the end of the run (a warm start for others)
  RammerTimeSeries series;
};

DynamicCaseResult simulate_dynamic_case(const RammerParameters& p, const DynamicOptions& options = {});

}  // namespace solspace::rammer
