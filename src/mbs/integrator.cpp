#include "solspace/mbs/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <boost/numeric/odeint.hpp>
#include <fmt/format.h>

#include "solspace/core/enum_names.hpp"

namespace solspace::mbs {

namespace odeint = boost::numeric::odeint;

bool IntegratorOptions::IsValid(std::string* why) const {
  auto bad = [why](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1.0)) return bad("relative_tolerance must be in (0, 1)");
  if (!(absolute_tolerance > 0.0 && std::isfinite(absolute_tolerance))) return bad("absolute_tolerance must be > 0");
  if (!(rate_absolute_tolerance >= 0.0 && std::isfinite(rate_absolute_tolerance)))
    return bad("rate_absolute_tolerance must be >= 0");
  if (!(max_step > 0.0 && std::isfinite(max_step))) return bad("max_step must be > 0");
  if (!(min_step > 0.0 && min_step < max_step)) return bad("min_step must be in (0, max_step)");
  if (!(initial_step >= min_step && initial_step <= max_step)) return bad("initial_step must be in [min_step, max_step]");
  if (!(contact_step >= min_step && contact_step <= max_step)) return bad("contact_step must be in [min_step, max_step]");
  if (max_steps == 0) return bad("max_steps must be > 0");
  if (!(max_step_growth > 1.0 && max_step_growth <= 10.0)) return bad("max_step_growth must be in (1, 10]");
  return true;
}

namespace {
constexpr EnumName<IntegrationStatus> kStatuses[] = {{IntegrationStatus::ok, "ok"},
                                                     {IntegrationStatus::stopped, "stopped"},
                                                     {IntegrationStatus::step_limit, "step limit"},
                                                     {IntegrationStatus::step_size_underflow, "step size underflow"},
                                                     {IntegrationStatus::non_finite, "non-finite state"}};
}  // namespace

std::string to_string(IntegrationStatus status) { return std::string(name_of(kStatuses, status)); }

namespace {
using StateVector = std::vector<double>;
using Dopri5 = odeint::runge_kutta_dopri5<StateVector>;

// The error norm of odeint's default checker (max over the components of
// |err| / (atol + rtol (|x| + dt |dx/dt|))), with one absolute tolerance per
// component: the coordinates, their rates and the auxiliary states carry
// different units.
class ComponentErrorChecker {
 public:
  using value_type = double;
  using algebra_type = odeint::range_algebra;
  using operations_type = odeint::default_operations;
  ComponentErrorChecker() = default;
  ComponentErrorChecker(std::vector<double> atol, double rtol) : atol_(std::move(atol)), rtol_(rtol) {}
  template <class State, class Deriv, class Err, class Time>
  double error(algebra_type&, const State& x_old, const Deriv& dxdt_old, Err& x_err, Time dt) const {
    double worst = 0.0;
    const double adt = std::abs(dt);
    for (std::size_t i = 0; i < x_err.size(); ++i) {
      const double scale = atol_[i] + rtol_ * (std::abs(x_old[i]) + adt * std::abs(dxdt_old[i]));
      worst = std::max(worst, std::abs(x_err[i]) / scale);
    }
    return worst;
  }
  template <class State, class Deriv, class Err, class Time>
  double error(const State& x_old, const Deriv& dxdt_old, Err& x_err, Time dt) const {
    algebra_type a;
    return error(a, x_old, dxdt_old, x_err, dt);
  }

 private:
  std::vector<double> atol_;
  double rtol_ = 1e-6;
};

// odeint's step adjuster with the growth per step capped at max_growth (odeint
// allows 5): a step after a hard impact that grows less is rejected less often.
class CappedStepAdjuster {
 public:
  using time_type = double;
  using value_type = double;
  CappedStepAdjuster(double max_dt = 0.0, double max_growth = 5.0) : max_dt_(max_dt), max_growth_(max_growth) {}
  double decrease_step(double dt, double error, int error_order) const {
    dt *= std::max(0.9 * std::pow(error, -1.0 / (error_order - 1)), 0.2);
    return max_dt_ > 0.0 ? std::min(dt, max_dt_) : dt;
  }
  double increase_step(double dt, double error, int stepper_order) const {
    if (error < 0.5) {
      error = std::max(std::pow(max_growth_ / 0.9, -static_cast<double>(stepper_order)), error);
      dt *= 0.9 * std::pow(error, -1.0 / stepper_order);
      if (max_dt_ > 0.0) dt = std::min(dt, max_dt_);
    }
    return dt;
  }
  bool check_step_size_limit(double dt) const { return max_dt_ <= 0.0 || dt <= max_dt_; }
  double get_max_dt() const { return max_dt_; }

 private:
  double max_dt_;
  double max_growth_;
};

using Controlled = odeint::controlled_runge_kutta<Dopri5, ComponentErrorChecker, CappedStepAdjuster>;

struct Rhs {
  const System* system;
  Workspace* ws;
  bool* failed;
  std::size_t* count;
  void operator()(const StateVector& y, StateVector& dydt, double t) const {
    ++*count;
    if (!system->derivatives(t, y, dydt, *ws)) {
      *failed = true;
      std::fill(dydt.begin(), dydt.end(), 0.0);  // keep the stepper's arithmetic finite; the step is discarded
    }
  }
};

constexpr int kInteriorChecks = 8;

std::vector<double> component_tolerances(const System& s, const IntegratorOptions& o) {
  const auto n = static_cast<std::size_t>(s.coordinates());
  std::vector<double> atol(static_cast<std::size_t>(s.state_size()), o.absolute_tolerance);
  const double rates = o.rate_absolute_tolerance > 0.0 ? o.rate_absolute_tolerance : o.absolute_tolerance;
  for (std::size_t i = n; i < 2 * n; ++i) atol[i] = rates;
  return atol;
}

struct Gap {
  double gap = 1.0;
  double rate = 0.0;
};

}  // namespace

struct Integrator::Impl {
  const System& system;
  IntegratorOptions options;
  Workspace ws;
  Workspace check_ws;  // for the in-step contact check, so that ws keeps the step's end
  Controlled stepper;
  State current;  // current.y is the state at the start of the next step
  StateVector dxdt_old, x_new, dxdt_new;
  mutable StateVector interpolated;
  std::vector<int> contacts;
  std::vector<Gap> gaps_old, gaps_new;
  double dt = 0.0;
  double approach_limit = std::numeric_limits<double>::infinity();
  double last_t0 = 0.0, last_t1 = 0.0;
  bool failed = false;
  IntegratorStatistics stats;

  Impl(const System& s, IntegratorOptions o)
      : system(s), options(std::move(o)), ws(s.make_workspace()), check_ws(s.make_workspace()),
        stepper(ComponentErrorChecker(component_tolerances(s, options), options.relative_tolerance),
                CappedStepAdjuster(options.max_step, options.max_step_growth)) {
    for (std::size_t e = 0; e < s.force_elements().size(); ++e)
      if (s.force_elements()[e]->is_contact()) contacts.push_back(static_cast<int>(e));
    gaps_old.resize(contacts.size());
    gaps_new.resize(contacts.size());
  }

  Rhs rhs() { return Rhs{&system, &ws, &failed, &stats.rhs_evaluations}; }

  // Gaps of every contact from the kinematics left in the workspace by the last evaluation.
  void read_gaps(std::vector<Gap>& out) const {
    for (std::size_t c = 0; c < contacts.size(); ++c)
      system.force_elements()[static_cast<std::size_t>(contacts[c])]->gap(ws.kinematics, out[c].gap, out[c].rate);
  }

  double approach_bound(const std::vector<Gap>& gaps) const {
    double limit = std::numeric_limits<double>::infinity();
    if (!options.approach_bound) return limit;
    for (const Gap& g : gaps)
      if (g.gap > 0.0 && g.rate < 0.0) limit = std::min(limit, std::max(g.gap / -g.rate, options.contact_step));
    return limit;
  }

  // A contact open at both ends of the step whose gap turned from closing to
  // opening has a minimum inside the step: look at the dense output there.
  bool passed_over_contact(double t0, double t1) {
    bool suspicious = false;
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      const Gap& a = gaps_old[c];
      const Gap& b = gaps_new[c];
      suspicious = suspicious || (a.gap > 0.0 && b.gap > 0.0 && a.rate < 0.0 && b.rate > 0.0);
    }
    if (!suspicious) return false;
    for (int k = 1; k < kInteriorChecks; ++k) {
      const double t = t0 + (t1 - t0) * k / kInteriorChecks;
      stepper.stepper().calc_state(t, interpolated, current.y, dxdt_old, t0, x_new, dxdt_new, t1);
      system.compute_kinematics(t, interpolated, check_ws);
      for (int e : contacts) {
        double gap = 0.0, rate = 0.0;
        system.force_elements()[static_cast<std::size_t>(e)]->gap(check_ws.kinematics, gap, rate);
        if (gap < 0.0) return true;
      }
    }
    return false;
  }
};

Integrator::Integrator(const System& system, IntegratorOptions options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("IntegratorOptions: " + why);
  impl_ = std::make_unique<Impl>(system, std::move(options));
}
Integrator::~Integrator() = default;
Integrator::Integrator(Integrator&&) noexcept = default;
Integrator& Integrator::operator=(Integrator&&) noexcept = default;

const State& Integrator::state() const { return impl_->current; }
const IntegratorStatistics& Integrator::statistics() const { return impl_->stats; }
const IntegratorOptions& Integrator::options() const { return impl_->options; }
const System& Integrator::system() const { return impl_->system; }

IntegrationResult Integrator::start(const State& state, bool keep_step_size) {
  Impl& s = *impl_;
  if (static_cast<int>(state.y.size()) != s.system.state_size())
    throw std::invalid_argument(fmt::format("Integrator::start: state has {} entries, the system needs {}",
                                            state.y.size(), s.system.state_size()));
  s.current = state;
  const std::size_t size = state.y.size();
  s.dxdt_old.assign(size, 0.0);
  s.x_new.assign(size, 0.0);
  s.dxdt_new.assign(size, 0.0);
  s.interpolated.assign(size, 0.0);
  s.failed = false;
  s.rhs()(s.current.y, s.dxdt_old, s.current.time);
  if (s.failed)
    return {IntegrationStatus::non_finite, fmt::format("the equations of motion are not finite at t = {} s", state.time)};
  s.read_gaps(s.gaps_old);
  s.approach_limit = s.approach_bound(s.gaps_old);
  if (!keep_step_size || !(s.dt > 0.0)) s.dt = s.options.initial_step;
  return {};
}

IntegrationResult Integrator::advance_to(double t_end) {
  return advance_to(t_end, [](double, double) { return true; });
}

IntegrationResult Integrator::advance_to(double t_end, FunctionRef<bool(double, double)> on_step) {
  Impl& s = *impl_;
  double& t = s.current.time;
  auto rhs = s.rhs();
  while (t < t_end) {
    if (s.stats.accepted_steps + s.stats.rejected_steps + s.stats.contact_rejections >= s.options.max_steps)
      return {IntegrationStatus::step_limit,
              fmt::format("step limit: more than {} steps before t = {:.4f} s", s.options.max_steps, t)};
    const double remaining = t_end - t;
    double h = std::min({s.dt, s.options.max_step, s.approach_limit});
    // Finish exactly at t_end when the rest is about a step long; never with
    // a step above max_step, which the stepper would refuse without trying.
    if (h >= 0.99 * remaining && remaining <= s.options.max_step) h = remaining;
    double t_try = t;
    double h_next = h;
    const auto result = s.stepper.try_step(rhs, s.current.y, s.dxdt_old, t_try, s.x_new, s.dxdt_new, h_next);
    if (s.failed) {
      s.failed = false;
      ++s.stats.rejected_steps;
      s.dt = 0.25 * h;
      if (s.dt < s.options.min_step)
        return {IntegrationStatus::non_finite,
                fmt::format("the equations of motion became non-finite at t = {:.6f} s", t)};
      continue;
    }
    if (result == odeint::fail) {
      ++s.stats.rejected_steps;
      s.dt = h_next;
      if (!(s.dt >= s.options.min_step))
        return {IntegrationStatus::step_size_underflow,
                fmt::format("step size fell below {:g} s at t = {:.6f} s", s.options.min_step, t)};
      continue;
    }
    bool finite = true;
    for (double v : s.x_new) finite = finite && std::isfinite(v);
    if (!finite)
      return {IntegrationStatus::non_finite, fmt::format("the state became non-finite at t = {:.6f} s", t)};
    s.read_gaps(s.gaps_new);
    // Steps down to contact_step are refined; a graze shorter than that is let through.
    if (h > s.options.contact_step && s.passed_over_contact(t, t_try)) {
      ++s.stats.contact_rejections;
      s.dt = std::max(0.25 * h, s.options.contact_step);
      continue;
    }
    ++s.stats.accepted_steps;
    s.stats.smallest_step = s.stats.accepted_steps == 1 ? h : std::min(s.stats.smallest_step, h);
    s.stats.largest_step = std::max(s.stats.largest_step, h);
    s.last_t0 = t;
    s.last_t1 = h == remaining ? t_end : t_try;
    s.dt = h_next;
    s.approach_limit = s.approach_bound(s.gaps_new);
    const bool go_on = on_step(s.last_t0, s.last_t1);
    t = s.last_t1;
    std::swap(s.current.y, s.x_new);
    std::swap(s.dxdt_old, s.dxdt_new);
    std::swap(s.gaps_old, s.gaps_new);
    if (!go_on) return {IntegrationStatus::stopped, {}};
  }
  return {};
}

std::span<const double> Integrator::step_end() const { return impl_->x_new; }
const Kinematics& Integrator::step_end_kinematics() const { return impl_->ws.kinematics; }

void Integrator::interpolate(double t, std::span<double> y) const {
  const Impl& s = *impl_;
  // Inside on_step the step's start is still s.current.y and its end s.x_new.
  s.interpolated.resize(s.x_new.size());
  s.stepper.stepper().calc_state(t, s.interpolated, s.current.y, s.dxdt_old, s.last_t0, s.x_new, s.dxdt_new,
                                 s.last_t1);
  std::copy(s.interpolated.begin(), s.interpolated.end(), y.begin());
}

}  // namespace solspace::mbs
