#include "solspace/rammer/static_case.hpp"

#include <cmath>

#include <fmt/format.h>

#include "solspace/mbs/elements.hpp"
#include "solspace/rammer/assembly.hpp"

namespace solspace::rammer {

namespace {
struct Deflection {
  bool ok = false;
  double theta = 0.0, u_z = 0.0, compression = 0.0;
  mbs::StaticSummary summary;
};

Deflection solve(const RammerParameters& p) {
  RammerAssembly a = assemble_rammer(p, AssemblyKind::static_case);
  mbs::State s = a.system.make_state();
  mbs::StaticOptions opt;
  opt.residual_tolerance = 1e-9;
  Deflection out;
  out.summary = mbs::solve_static(a.system, s, opt);
  out.ok = out.summary.converged;
  mbs::Workspace ws = a.system.make_workspace();
  a.system.compute_kinematics(s.time, s.y, ws, true);
  const mbs::Vec2 handle = ws.kinematics.point_position(a.top, a.handle_point);
  out.theta = -mbs::rad_to_deg(s.q()[static_cast<std::size_t>(a.top_coordinates) + 2]);
  out.u_z = a.handle_unloaded.y() - handle.y();
  out.compression = -s.q()[0];
  return out;
}
}  // namespace

StaticCaseResult solve_static_case(const RammerParameters& p) {
  StaticCaseResult r;
  const Deflection total = solve(p);
  RammerParameters gravity_only = p;
  gravity_only.static_force = 0.0;
  const Deflection gravity = solve(gravity_only);
  r.summary = total.summary;
  r.residual = std::max(total.summary.residual, gravity.summary.residual);
  if (!total.ok || !gravity.ok) {
    r.failure = "static load case: " + (total.ok ? gravity.summary : total.summary).BriefReport();
    return r;
  }
  r.ok = true;
  r.theta_total = total.theta;
  r.u_z_total = total.u_z;
  r.theta_gravity = gravity.theta;
  r.u_z_gravity = gravity.u_z;
  r.spring_compression = total.compression;
  if (p.static_reference == StaticReference::unloaded) {
    r.theta = r.theta_total;
    r.u_z = r.u_z_total;
  } else {
    r.theta = r.theta_total - r.theta_gravity;
    r.u_z = r.u_z_total - r.u_z_gravity;
  }
  return r;
}

}  // namespace solspace::rammer
