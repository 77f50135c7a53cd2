#include "solspace/rammer/dynamic_case.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "solspace/mbs/elements.hpp"
#include "solspace/mbs/statics.hpp"
#include "solspace/rammer/assembly.hpp"
#include "solspace/rammer/mechanism.hpp"
#include "solspace/vibration/wh.hpp"

namespace solspace::rammer {

using mbs::Vec2;

namespace {

// The Poincare section: the body's height and pitch, the plate's slide, the
// mount's deflection, all seven rates, the operator's hand offset and the
// anchor speed. The forward position is left out: it grows from cycle to cycle.
constexpr std::size_t kSection = 15;
using Section = std::array<double, kSection>;
constexpr std::size_t kMaxPeriod = 16;
using Residuals = std::array<double, kMaxPeriod + 1>;  // [P], P = 1..max_period

// The periodicity test measures the change of the Poincare map against the
// orbit's size: the largest intra-cycle range among the positions and angles
// (m, rad) for those, and among the rates (m/s, rad/s) for the rates. A
// component that hardly moves within a cycle (the body's pitch) thus cannot
// hold the test hostage to integration noise. The floors keep the scales
// meaningful for an orbit that hardly moves at all.
constexpr double kPositionFloor = 1e-4;  // m, rad
constexpr double kRateFloor = 1e-3;      // m/s, rad/s

struct Layout {
  std::size_t n = 0;     // coordinates
  std::size_t hand = 0;  // first auxiliary state of the operator, in y
};

Section section_of(std::span<const double> y, const Layout& l, double hand_x) {
  Section s{};
  for (std::size_t i = 0; i < 6; ++i) s[i] = y[1 + i];        // q1..q6
  for (std::size_t i = 0; i < 7; ++i) s[6 + i] = y[l.n + i];  // u0..u6
  s[13] = hand_x - y[l.hand + OperatorHand::anchor_x];
  s[14] = y[l.hand + OperatorHand::anchor_speed];
  return s;
}

bool is_rate(std::size_t i) { return (i >= 6 && i < 13) || i == 14; }

struct Range {
  Section lo, hi;
  void reset() {
    lo.fill(std::numeric_limits<double>::infinity());
    hi.fill(-std::numeric_limits<double>::infinity());
  }
  void add(const Section& s) {
    for (std::size_t i = 0; i < kSection; ++i) {
      lo[i] = std::min(lo[i], s[i]);
      hi[i] = std::max(hi[i], s[i]);
    }
  }
  // The orbit's size for component i's kind.
  double scale(std::size_t i) const {
    double size = is_rate(i) ? kRateFloor : kPositionFloor;
    for (std::size_t j = 0; j < kSection; ++j)
      if (is_rate(j) == is_rate(i)) size = std::max(size, hi[j] - lo[j]);
    return size;
  }
};

double residual(const Section& a, const Section& b, const Range& range) {
  const double position_scale = range.scale(0), rate_scale = range.scale(6);
  double worst = 0.0;
  for (std::size_t i = 0; i < kSection; ++i)
    worst = std::max(worst, std::abs(a[i] - b[i]) / (is_rate(i) ? rate_scale : position_scale));
  return worst;
}

// The Wh-weighted RMS of one periodic window: the filter runs over copies of
// the window until its transient has died out, then over the window itself.
double weighted_rms_periodic(const vibration::WhFilter& filter, const std::vector<double>& window,
                             std::vector<double>& scratch) {
  const std::size_t n = window.size();
  const double settle = vibration::wh_settling_time_s(1e-4) * filter.sample_rate_hz();
  const std::size_t copies = 1 + static_cast<std::size_t>(std::ceil(settle / static_cast<double>(n)));
  scratch.resize(n * (copies + 1));
  for (std::size_t c = 0; c <= copies; ++c) std::copy(window.begin(), window.end(), scratch.begin() + c * n);
  return std::sqrt(filter.weighted_mean_square(scratch, copies * n, n));
}

double rms_of(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

double soil_force(const RammerAssembly& a, const mbs::Kinematics& kin) {
  double total = 0.0;
  for (int c : {a.front, a.rear}) {
    double fn = 0.0, ft = 0.0;
    static_cast<const mbs::ImpactContact&>(*a.system.force_elements()[static_cast<std::size_t>(c)])
        .contact_force(kin, fn, ft);
    total += fn;
  }
  return total;
}

// What one sampled state gives: the holding point's acceleration in the
// body frame, the soil force, and the sole's position. The top module is a
// free body under its mount, the operator's hand and gravity, so Newton and
// Euler give its acceleration from the state alone, without solving the
// whole system's equations of motion.
struct Sample {
  Vec2 a_local;
  double soil_force = 0.0;
  double sole_height = 0.0;
  double sole_x = 0.0;
};

Sample evaluate_sample(const RammerAssembly& a, const RammerParameters& p, double t, std::span<const double> y,
                       std::size_t hand_aux, mbs::Workspace& ws) {
  Sample out;
  const mbs::System& sys = a.system;
  sys.compute_kinematics(t, y, ws);
  const mbs::Kinematics& kin = ws.kinematics;
  const mbs::BodyState& top = kin.body(a.top);
  const auto& mount = static_cast<const mbs::Bushing&>(*sys.force_elements()[static_cast<std::size_t>(a.mount)]);
  const auto& hand = static_cast<const OperatorHand&>(*sys.force_elements()[static_cast<std::size_t>(a.hand)]);
  Vec2 f_mount;
  double t_mount = 0.0;
  mount.load_on_b(kin, f_mount, t_mount);
  const Vec2 f_hand = hand.force(kin, y.subspan(hand_aux, OperatorHand::count));
  const Vec2 at_mount = kin.point_position(a.top, sys.joint(a.top).child_point) - top.position;
  const Vec2 lever = top.rotation * a.handle_point;
  const Vec2 force = f_mount + f_hand + p.top_module.mass * sys.gravity();
  const double torque = t_mount + mbs::cross(at_mount, f_mount) + mbs::cross(lever, f_hand);
  const double alpha = torque / p.top_module.inertia;
  const double w = top.angular_velocity;
  const Vec2 acc = force / p.top_module.mass + alpha * mbs::perp(lever) - w * w * lever;
  out.a_local = kin.rotation(a.body).inverse_times(acc);
  out.soil_force = soil_force(a, kin);
  const Vec2 sole = kin.point_position(a.plate, a.sole_center);
  out.sole_height = sole.y();
  out.sole_x = sole.x();
  return out;
}

// The sampled states of the most recent cycles: cycle k (1-based), sample j
// (1..per_cycle) at time (k - 1) T + j / fs.
class CycleRing {
 public:
  CycleRing(int cycles, int per_cycle, std::size_t ny)
      : cycles_(cycles), per_cycle_(per_cycle), ny_(ny),
        data_(static_cast<std::size_t>(cycles) * static_cast<std::size_t>(per_cycle) * ny),
        samples_(static_cast<std::size_t>(cycles) * static_cast<std::size_t>(per_cycle)),
        peak_(static_cast<std::size_t>(cycles), 0.0) {}
  std::span<double> slot(int k, int j) { return {data_.data() + row(k, j) * ny_, ny_}; }
  Sample& sample(int k, int j) { return samples_[row(k, j)]; }
  double& peak_force(int k) { return peak_[static_cast<std::size_t>((k - 1) % cycles_)]; }
  // Which cycle's samples a slot holds (0: none yet), and which cycle's
  // samples have been evaluated (accelerations, soil force).
  int& holds(int k) { return holds_[static_cast<std::size_t>((k - 1) % cycles_)]; }
  int& evaluated(int k) { return evaluated_[static_cast<std::size_t>((k - 1) % cycles_)]; }
  int cycles() const { return cycles_; }

 private:
  std::size_t row(int k, int j) const { return static_cast<std::size_t>(((k - 1) % cycles_) * per_cycle_ + (j - 1)); }
  int cycles_, per_cycle_;
  std::size_t ny_;
  std::vector<double> data_;
  std::vector<Sample> samples_;
  std::vector<double> peak_;
  std::vector<int> holds_ = std::vector<int>(static_cast<std::size_t>(cycles_), 0);
  std::vector<int> evaluated_ = std::vector<int>(static_cast<std::size_t>(cycles_), 0);
};

}  // namespace

DynamicCaseResult simulate_dynamic_case(const RammerParameters& p, const DynamicOptions& options) {
  DynamicCaseResult res;
  auto failed = [&res](std::string why) {
    res.ok = false;
    res.failure = std::move(why);
    return res;
  };
  std::string why;
  if (!p.IsValid(&why)) return failed("invalid parameters: " + why);
  const SimulationSettings& set = p.simulation;
  const double alpha = p.tilt();
  const double period = 1.0 / p.frequency;
  const int per_cycle = set.samples_per_cycle;
  const double fs = per_cycle * p.frequency;
  const int max_period = std::min<int>(set.max_period, static_cast<int>(kMaxPeriod));
  const int window_wanted = options.window_cycles > 0 ? options.window_cycles : set.window_cycles;

  // 1. The machine standing on the soil: static equilibrium, the forward
  // position held (without friction at rest nothing else fixes it).
  auto standing_equilibrium = [&](const RammerParameters& q, mbs::State& s0) {
    const RammerAssembly standing = assemble_rammer(q, AssemblyKind::standing);
    s0 = standing.system.make_state();
    const double upper_weight = (q.total_mass() - q.plate.mass) * q.gravity;
    const double compression = upper_weight * std::cos(alpha) / q.spring_stiffness;
    const double k_soil = q.soil_stiffness_si();
    const double sink = k_soil > 0 ? std::pow(0.5 * q.total_mass() * q.gravity / k_soil, 1.0 / q.soil_exponent) : 0.0;
    auto qv = s0.q();
    qv[0] = compression * std::sin(alpha);
    qv[1] = -compression * std::cos(alpha) - sink;
    qv[3] = compression;
    mbs::StaticOptions so;
    so.locked = {0};
    so.residual_tolerance = 1e-6;
    so.max_update = 0.01;
    return mbs::solve_static(standing.system, s0, so);
  };
  mbs::State s0;
  const mbs::StaticSummary standing_sum = standing_equilibrium(p, s0);
  if (!standing_sum.converged)
    return failed("no static equilibrium of the machine on the soil: " + standing_sum.BriefReport());
  // The operator's hold is defined with the crank at mid-stroke (phase 0),
  // whatever the phase the run starts at.
  mbs::State s_hold = s0;
  if (p.crank_phase_deg != 0.0) {
    RammerParameters mid = p;
    mid.crank_phase_deg = 0.0;
    const mbs::StaticSummary hold_sum = standing_equilibrium(mid, s_hold);
    if (!hold_sum.converged)
      return failed("no static equilibrium of the machine on the soil: " + hold_sum.BriefReport());
  }

  // 2. The dynamic system. The operator takes hold where the handle stands
  // and keeps his distance to the sole.
  const RammerAssembly dyn = assemble_rammer(p, AssemblyKind::dynamic);
  const mbs::System& sys = dyn.system;
  Layout layout;
  layout.n = static_cast<std::size_t>(sys.coordinates());
  layout.hand = 2 * layout.n + static_cast<std::size_t>(sys.auxiliary_offset(dyn.hand));
  mbs::Workspace ws = sys.make_workspace();
  mbs::State state = sys.make_state();
  std::copy(s_hold.q().begin(), s_hold.q().end(), state.q().begin());
  sys.compute_kinematics(-p.crank_phase_deg / 360.0 * period, state.y, ws, true);  // crank at phase 0
  const Vec2 handle_static = ws.kinematics.point_position(dyn.top, dyn.handle_point);
  const double hand_distance = ws.kinematics.point_position(dyn.plate, dyn.sole_center).x() - handle_static.x();
  std::copy(s0.q().begin(), s0.q().end(), state.q().begin());
  sys.compute_kinematics(0.0, state.y, ws, true);
  const double sole_start = ws.kinematics.point_position(dyn.plate, dyn.sole_center).x();
  // The anchor starts where the hold puts it relative to the sole; its height is the held handle height.
  state.y[layout.hand + OperatorHand::anchor_x] = sole_start - hand_distance;
  state.y[layout.hand + OperatorHand::anchor_z] = handle_static.y();
  if (options.start) {
    const PeriodicState& start = *options.start;
    if (start.y.size() != state.y.size()) return failed("the warm start does not fit the dynamic system");
    state.y = start.y;
    sys.compute_kinematics(0.0, state.y, ws);
    const Vec2 handle = ws.kinematics.point_position(dyn.top, dyn.handle_point);
    state.y[layout.hand + OperatorHand::anchor_x] = handle.x() - start.hand_offset_x;
    state.y[layout.hand + OperatorHand::anchor_z] = handle_static.y();
    state.y[layout.hand + OperatorHand::distance_integral] = 0.0;
  }

  mbs::IntegratorOptions io;
  io.relative_tolerance = set.relative_tolerance;
  io.absolute_tolerance = set.absolute_tolerance;
  io.rate_absolute_tolerance = set.rate_absolute_tolerance;
  io.max_step = set.max_step;
  io.contact_step = set.contact_step;
  io.initial_step = std::min(1e-5, set.max_step);
  io.min_step = 1e-13;
  io.max_steps = static_cast<std::size_t>(set.max_steps);
  mbs::Integrator integ(sys, io);
  if (auto r = integ.start(state); !r.ok()) return failed("dynamic load case: " + r.message);

  const std::size_t ny = state.y.size();
  sys.compute_kinematics(0.0, state.y, ws);
  std::vector<Section> sections;
  std::vector<Residuals> residuals;
  std::vector<double> boundary_x;  // body forward position at each boundary
  const std::size_t expected = static_cast<std::size_t>(set.max_settle_cycles) + 2;
  sections.reserve(expected);
  residuals.reserve(expected);
  boundary_x.reserve(expected);
  sections.push_back(section_of(state.y, layout, ws.kinematics.point_position(dyn.top, dyn.handle_point).x()));
  residuals.emplace_back().fill(std::numeric_limits<double>::infinity());
  boundary_x.push_back(state.q()[0]);
  double sole_x_prev = ws.kinematics.point_position(dyn.plate, dyn.sole_center).x();
  Range range;

  // Monitors and sampling inside the steps.
  // The window of the longest period and the one a period earlier must fit.
  const int ring_cycles = window_wanted + 2 * max_period;
  CycleRing ring(ring_cycles, per_cycle, ny);
  std::string monitor_failure;
  int k = 0;            // the cycle being integrated (1-based)
  int next_sample = 1;  // within cycle k
  bool sampling = false;  // sample cycle k: only cycles near the periodic state can end up in the window
  const bool record = options.record;
  long record_next = 1;  // sample j at j / fs
  std::vector<double> record_states, record_times;
  if (record) {
    record_states.assign(state.y.begin(), state.y.end());
    record_times.push_back(0.0);
  }
  const double max_pitch = mbs::deg_to_rad(set.max_pitch);
  const double min_spring = 0.1 * dyn.installed_spring_length;
  const auto& spring =
      static_cast<const mbs::SpringDamper&>(*sys.force_elements()[static_cast<std::size_t>(dyn.spring)]);

  auto on_step = [&](double t0, double t1) {
    const std::span<const double> y = integ.step_end();
    const mbs::Kinematics& kin = integ.step_end_kinematics();
    range.add(section_of(y, layout, kin.point_position(dyn.top, dyn.handle_point).x()));
    const double sole_height = kin.point_position(dyn.plate, dyn.sole_center).y();
    if (sole_height > set.max_jump_height) {
      monitor_failure = fmt::format("the machine flies off: the sole is {:.2f} m above the soil at t = {:.3f} s",
                                    sole_height, t1);
      return false;
    }
    if (sole_height < -set.max_jump_height) {
      monitor_failure = fmt::format("the machine sinks into the soil: the sole is {:.2f} m below it at t = {:.3f} s",
                                    -sole_height, t1);
      return false;
    }
    if (std::abs(y[2]) > max_pitch) {
      monitor_failure =
          fmt::format("the machine tips over: pitch {:.1f} deg at t = {:.3f} s", mbs::rad_to_deg(y[2]), t1);
      return false;
    }
    if (spring.length(kin) < min_spring) {
      monitor_failure = fmt::format("the main spring is compressed to {:.3f} m (coil bind) at t = {:.3f} s",
                                    spring.length(kin), t1);
      return false;
    }
    double& peak = ring.peak_force(k);
    peak = std::max(peak, soil_force(dyn, kin));
    const double cycle_start = (k - 1) * period;
    while (sampling && next_sample <= per_cycle) {
      const double t = cycle_start + next_sample / fs;
      if (t > t1 + 1e-12) break;
      integ.interpolate(std::clamp(t, t0, t1), ring.slot(k, next_sample));
      ++next_sample;
    }
    while (record) {
      const double t = static_cast<double>(record_next) / fs;
      if (t > t1 + 1e-12) break;
      const std::size_t row = record_states.size();
      record_states.resize(row + ny);
      integ.interpolate(std::clamp(t, t0, t1), std::span<double>(record_states.data() + row, ny));
      record_times.push_back(t);
      ++record_next;
    }
    return true;
  };

  // The time series of the whole run (also for a failed run: it shows why).
  mbs::Workspace sws = sys.make_workspace();
  const vibration::WhFilter filter(fs);
  auto build_series = [&] {
    if (!record) return;
    RammerTimeSeries& ts = res.series;
    ts = RammerTimeSeries{};
    ts.sample_rate = fs;
    for (std::size_t j = 0; j < record_times.size(); ++j) {
      const double t = record_times[j];
      const std::span<const double> y(record_states.data() + j * ny, ny);
      const Sample smp = evaluate_sample(dyn, p, t, y, layout.hand, sws);
      const mbs::BodyState& top = sws.kinematics.body(dyn.top);
      ts.time.push_back(t);
      ts.crank_angle.push_back(std::fmod(mbs::rad_to_deg(dyn.piston_law->crank_angle(t)), 360.0));
      ts.a_x.push_back(smp.a_local.x());
      ts.a_z.push_back(smp.a_local.y());
      ts.body_x.push_back(sws.kinematics.body(dyn.body).position.x());
      ts.body_z.push_back(sws.kinematics.body(dyn.body).position.y());
      ts.body_pitch.push_back(mbs::rad_to_deg(y[2]));
      ts.top_x.push_back(top.position.x());
      ts.top_z.push_back(top.position.y());
      ts.top_pitch.push_back(mbs::rad_to_deg(y[static_cast<std::size_t>(dyn.top_coordinates) + 2]));
      ts.plate_x.push_back(smp.sole_x);
      ts.plate_z.push_back(smp.sole_height);
      ts.soil_force.push_back(smp.soil_force);
    }
    ts.a_wx = filter.apply(ts.a_x);
    ts.a_wz = filter.apply(ts.a_z);
  };
  auto run_failed = [&](std::string reason) {
    res.statistics = integ.statistics();
    res.simulated_time = integ.state().time;
    build_series();
    return failed(std::move(reason));
  };

  // The holding point's accelerations (and soil force, sole height) of a
  // sampled cycle, evaluated when a window first needs them.
  auto evaluate_cycle = [&](int c) {
    if (ring.evaluated(c) == c) return;
    for (int j = 1; j <= per_cycle; ++j)
      ring.sample(c, j) = evaluate_sample(dyn, p, (c - 1) * period + j / fs, ring.slot(c, j), layout.hand, sws);
    ring.evaluated(c) = c;
  };
  // a_hv of the `w` cycles ending with cycle c, over their periodic continuation.
  std::vector<double> wx, wz, scratch;
  auto window_ahv = [&](int c, int w, double* hwx = nullptr, double* hwz = nullptr) {
    wx.resize(static_cast<std::size_t>(w * per_cycle));
    wz.resize(wx.size());
    for (int cc = c - w + 1; cc <= c; ++cc) evaluate_cycle(cc);
    for (int cc = c - w + 1; cc <= c; ++cc)
      for (int j = 1; j <= per_cycle; ++j) {
        const Sample& smp = ring.sample(cc, j);
        const auto idx = static_cast<std::size_t>((cc - (c - w + 1)) * per_cycle + j - 1);
        wx[idx] = smp.a_local.x();
        wz[idx] = smp.a_local.y();
      }
    const double x = weighted_rms_periodic(filter, wx, scratch), z = weighted_rms_periodic(filter, wz, scratch);
    if (hwx) *hwx = x;
    if (hwz) *hwz = z;
    return std::hypot(x, z);
  };
  std::vector<std::array<double, kMaxPeriod + 1>> block_ahv;  // [k][P]: a_hv of the window ending with cycle k
  block_ahv.reserve(expected);
  block_ahv.emplace_back().fill(std::numeric_limits<double>::quiet_NaN());

  int period_found = 0, window = 0;
  for (;;) {
    ++k;
    range.reset();
    next_sample = 1;
    ring.peak_force(k) = 0.0;
    {
      double closest = std::numeric_limits<double>::infinity();
      for (int P = 1; P <= max_period && P < k; ++P)
        closest = std::min(closest, residuals[static_cast<std::size_t>(k - 1)][static_cast<std::size_t>(P)]);
      sampling = closest < 10.0 * set.periodicity_tolerance;
    }
    ring.holds(k) = sampling ? k : 0;
    const mbs::IntegrationResult r = integ.advance_to(k * period, on_step);
    if (!monitor_failure.empty()) return run_failed(monitor_failure);
    if (!r.ok()) return run_failed("dynamic load case: " + r.message);

    // The Poincare section at the cycle boundary, then the operator's step.
    state = integ.state();
    sys.compute_kinematics(state.time, state.y, ws);
    sections.push_back(section_of(state.y, layout, ws.kinematics.point_position(dyn.top, dyn.handle_point).x()));
    boundary_x.push_back(state.q()[0]);
    Residuals& res_k = residuals.emplace_back();
    res_k.fill(std::numeric_limits<double>::infinity());
    for (int P = 1; P <= max_period && P <= k; ++P)
      res_k[static_cast<std::size_t>(P)] =
          residual(sections[static_cast<std::size_t>(k)], sections[static_cast<std::size_t>(k - P)], range);

    // The operator walks at the sole's mean speed over the last cycle and
    // corrects a share of his mean distance error per cycle.
    double* hand = state.y.data() + layout.hand;
    const double sole_x = ws.kinematics.point_position(dyn.plate, dyn.sole_center).x();
    const double distance_error = hand[OperatorHand::distance_integral] / period - hand_distance;
    hand[OperatorHand::anchor_speed] = (sole_x - sole_x_prev) / period + p.hand_follow_gain * distance_error / period;
    hand[OperatorHand::distance_integral] = 0.0;
    sole_x_prev = sole_x;
    if (auto rs = integ.start(state, true); !rs.ok()) return run_failed("dynamic load case: " + rs.message);

    block_ahv.emplace_back().fill(std::numeric_limits<double>::quiet_NaN());
    // a_hv of the window for period P ending with cycle c, computed when first asked for (NaN: not sampled).
    auto block = [&](int c, int P) {
      double& b = block_ahv[static_cast<std::size_t>(c)][static_cast<std::size_t>(P)];
      if (std::isnan(b)) {
        const int w = (window_wanted + P - 1) / P * P;
        bool sampled = c >= w && k - c + w <= ring.cycles();
        for (int cc = c - w + 1; cc <= c && sampled; ++cc) sampled = ring.holds(cc) == cc;
        if (sampled) b = window_ahv(c, w);
      }
      return b;
    };

    // Settled with period P: the jumping repeats (the Poincare map changes by
    // less than the tolerance per period, at two boundaries in a row) and the
    // window's a_hv has stopped changing, from one period to the next, twice
    // in a row (once can be a turning point of the approach).
    if (k >= set.min_settle_cycles)
      for (int P = 1; P <= max_period && !period_found; ++P) {
        const auto up = static_cast<std::size_t>(P);
        const double now = res_k[up];
        if (!(now < set.periodicity_tolerance && residuals[static_cast<std::size_t>(k - 1)][up] < set.periodicity_tolerance))
          continue;
        if (k <= P) continue;
        // The window's a_hv steady over the last two periods (NaN: not sampled yet).
        if (k <= 2 * P) continue;
        const double a_now = block(k, P), a_before = block(k - P, P), a_earlier = block(k - 2 * P, P);
        if (!(std::abs(a_now - a_before) <= set.ahv_tolerance * a_now &&
              std::abs(a_before - a_earlier) <= set.ahv_tolerance * a_now))
          continue;
        // A period-1 state approached along a decaying spiral (a complex or
        // negative multiplier of the map) nearly repeats after P > 1 cycles
        // too. A true period P > 1 has a one-cycle change well above the
        // tolerance that no longer decays; a smaller alternation is waited
        // out (for half the allowed cycles) as an approach to period 1.
        if (P > 1) {
          const double one_now = res_k[1], one_before = residuals[static_cast<std::size_t>(k - P)][1];
          const bool patient = k < set.max_settle_cycles / 2;  // later, take any repeating state
          if (patient && (one_now < 3.0 * set.periodicity_tolerance || one_now < 0.8 * one_before)) continue;
        }
        period_found = P;
        window = (window_wanted + P - 1) / P * P;
      }
    if (period_found) break;
    if (k >= set.max_settle_cycles) {
      double best = std::numeric_limits<double>::infinity();
      for (int P = 1; P <= max_period && P <= k; ++P) best = std::min(best, res_k[static_cast<std::size_t>(P)]);
      return run_failed(fmt::format("no periodic state after {} crank cycles (Poincare residual {:.2g}, tolerance {:.2g})",
                                    k, best, set.periodicity_tolerance));
    }
  }
  res.settle_cycles = k;
  res.period_cycles = period_found;
  res.periodicity = residuals[static_cast<std::size_t>(k)][static_cast<std::size_t>(period_found)];
  res.window_cycles = window;
  res.window_start = (k - window) * period;
  res.simulated_time = integ.state().time;
  res.mean_speed = -(boundary_x[static_cast<std::size_t>(k)] - boundary_x[static_cast<std::size_t>(k - window)]) /
                   (window * period);
  res.statistics = integ.statistics();

  // 3. The window: the last `window` cycles, already periodic.
  res.a_hv = window_ahv(k, window, &res.a_hwx, &res.a_hwz);
  res.window_a_x = wx;
  res.window_a_z = wz;
  double jump = 0.0, peak = 0.0;
  for (int c = k - window + 1; c <= k; ++c) {
    peak = std::max(peak, ring.peak_force(c));
    for (int j = 1; j <= per_cycle; ++j) {
      peak = std::max(peak, ring.sample(c, j).soil_force);
      jump = std::max(jump, ring.sample(c, j).sole_height);
    }
  }
  res.jump_height = jump;
  res.peak_soil_force = peak;
  res.a_rms_x = rms_of(res.window_a_x);
  res.a_rms_z = rms_of(res.window_a_z);
  if (!std::isfinite(res.a_hv)) return run_failed("the holding point's acceleration is not finite");

  // The end state, moved back to x = 0, as a warm start for nearby designs.
  res.end_state.y = state.y;
  sys.compute_kinematics(state.time, state.y, ws);
  const Vec2 handle_end = ws.kinematics.point_position(dyn.top, dyn.handle_point);
  res.end_state.hand_offset_x = handle_end.x() - state.y[layout.hand + OperatorHand::anchor_x];
  res.end_state.hand_offset_z = handle_end.y() - state.y[layout.hand + OperatorHand::anchor_z];
  const double shift = state.q()[0];
  res.end_state.y[0] -= shift;
  res.end_state.y[layout.hand + OperatorHand::anchor_x] -= shift;
  build_series();
  res.ok = true;
  return res;
}

}  // namespace solspace::rammer
