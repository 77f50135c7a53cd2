#pragma once
// The static load case (Figure 4): crank locked, foot-plate fixed, a
// vertical force at the holding point. theta is the rotation of the control
// bar (the top module), positive when the holding point goes down; u_z the
// holding point's vertical displacement, positive downwards. Both come from a
// Newton solution of the equilibrium equations.
#include <string>

#include "solspace/mbs/statics.hpp"
#include "solspace/rammer/parameters.hpp"

namespace solspace::rammer {

struct StaticCaseResult {
  bool ok = false;
  std::string failure;
  double theta = 0.0;  // deg, from the reference state chosen in the parameters
  double u_z = 0.0;    // m
  // Both readings, from the unloaded state:
  double theta_total = 0.0, u_z_total = 0.0;      // gravity and the force
  double theta_gravity = 0.0, u_z_gravity = 0.0;  // gravity alone
  double spring_compression = 0.0;                // m, main spring, gravity and the force
  double residual = 0.0;                          // largest generalized force left (N or N m)
  mbs::StaticSummary summary;
};

StaticCaseResult solve_static_case(const RammerParameters& p);

}  // namespace solspace::rammer
