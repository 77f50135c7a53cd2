#pragma once
// Time integration of a System with Boost.Odeint's Dormand-Prince 5(4)
// stepper (adaptive steps, dense output of order 4).
//
// Contacts are resolved, not stepped over:
//   - while a contact point approaches the ground, the step is bounded by the
//     time it needs to get there (but not below contact_step), so the step
//     that starts the impact begins close to it and the error control sees
//     the contact force from its first stage on;
//   - a step at whose ends a contact is open but whose gap turned from closing
//     to opening (a minimum inside the step) is checked on its dense output;
//     if the gap dips below zero there, the step is rejected and retried with
//     a quarter of its length (but not below contact_step): a whole impact
//     inside one step longer than contact_step cannot pass unseen.
#include <cstddef>
#include <memory>
#include <span>
#include <string>

#include "solspace/mbs/function_ref.hpp"
#include "solspace/mbs/system.hpp"

namespace solspace::mbs {

struct IntegratorOptions {
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-8;      // coordinates (m, rad) and auxiliary states
  double rate_absolute_tolerance = 0.0;  // coordinate rates (m/s, rad/s); 0: absolute_tolerance
  double initial_step = 1e-5;     // s
  double max_step = 2e-3;         // s
  double min_step = 1e-12;        // s: below this the integration fails
  double contact_step = 2e-5;     // s: the approach bound and the in-step check never ask for less
  bool approach_bound = true;     // bound steps by the time to impact (off only to test the in-step check)
  std::size_t max_steps = 1'000'000;  // accepted plus rejected, per Integrator
  double max_step_growth = 5.0;   // largest factor by which a step may exceed the one before

  bool IsValid(std::string* why = nullptr) const;
};

enum class IntegrationStatus { ok, stopped, step_limit, step_size_underflow, non_finite };
std::string to_string(IntegrationStatus status);

struct IntegrationResult {
  IntegrationStatus status = IntegrationStatus::ok;
  std::string message;
  bool ok() const { return status == IntegrationStatus::ok || status == IntegrationStatus::stopped; }
};

struct IntegratorStatistics {
  std::size_t accepted_steps = 0;
  std::size_t rejected_steps = 0;     // by the error control
  std::size_t contact_rejections = 0; // steps that would have passed over an impact
  std::size_t rhs_evaluations = 0;
  double smallest_step = 0.0;
  double largest_step = 0.0;
};

class Integrator {
 public:
  Integrator(const System& system, IntegratorOptions options);
  ~Integrator();
  Integrator(Integrator&&) noexcept;
  Integrator& operator=(Integrator&&) noexcept;

  // Starts (or restarts) from `state`. Call it again after changing the state
  // from outside (an event that moves an anchor, a discrete update); with
  // keep_step_size the step size the controller had reached is kept.
  IntegrationResult start(const State& state, bool keep_step_size = false);
  // Advances to exactly t_end. After each accepted step [t0, t1] it calls
  // on_step(t0, t1); inside the callback, interpolate() gives the state at
  // any time of that step. The callback returns false to stop at t1.
  IntegrationResult advance_to(double t_end, FunctionRef<bool(double, double)> on_step);
  IntegrationResult advance_to(double t_end);
  // The state at time t within the last accepted step (dense output).
  void interpolate(double t, std::span<double> y) const;
  // Inside on_step: the state at the step's end and the kinematics there.
  std::span<const double> step_end() const;
  const Kinematics& step_end_kinematics() const;

  const State& state() const;
  const IntegratorStatistics& statistics() const;
  const IntegratorOptions& options() const;
  const System& system() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace solspace::mbs
