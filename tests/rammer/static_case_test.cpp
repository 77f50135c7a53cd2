// The static load case (Figure 4): a genuine equilibrium, checked by free-body
// balances that do not go through the generalized coordinates, and against
// a hand calculation of the moments about the mount.
#include <cmath>

#include <gtest/gtest.h>

#include "solspace/mbs/elements.hpp"
#include "solspace/mbs/statics.hpp"
#include "solspace/rammer/assembly.hpp"
#include "solspace/rammer/static_case.hpp"

namespace solspace::rammer {
namespace {

const std::string kModelFile = std::string(SOLSPACE_SOURCE_DIR) + "/examples/rammer/model.toml";

TEST(RammerStatic, EquilibriumBalancesForcesAndMoments) {
  const RammerParameters p = read_rammer_parameters(kModelFile);
  const RammerAssembly a = assemble_rammer(p, AssemblyKind::static_case);
  mbs::State s = a.system.make_state();
  mbs::StaticOptions opt;
  opt.residual_tolerance = 1e-9;
  const mbs::StaticSummary sum = mbs::solve_static(a.system, s, opt);
  ASSERT_TRUE(sum.converged) << sum.BriefReport();
  EXPECT_LT(sum.residual, 1e-9);

  mbs::Workspace ws = a.system.make_workspace();
  a.system.compute_kinematics(s.time, s.y, ws, true);
  const mbs::Kinematics& kin = ws.kinematics;
  // The top module: mount load + its weight + the hand force = 0, force and moment.
  const auto& mount = static_cast<const mbs::Bushing&>(*a.system.force_elements()[static_cast<std::size_t>(a.mount)]);
  mbs::Vec2 f_mount;
  double t_mount = 0.0;
  mount.load_on_b(kin, f_mount, t_mount);
  const mbs::Vec2 weight(0.0, -p.top_module.mass * p.gravity);
  const mbs::Vec2 hand(0.0, -p.static_force);
  EXPECT_NEAR((f_mount + weight + hand).norm(), 0.0, 1e-7);
  const mbs::Vec2 cog = kin.body(a.top).position;
  const mbs::Vec2 mount_point = kin.point_position(a.top, a.system.joint(a.top).child_point);
  const mbs::Vec2 handle = kin.point_position(a.top, a.handle_point);
  const double moment = t_mount + mbs::cross(mount_point - cog, f_mount) + mbs::cross(handle - cog, hand);
  EXPECT_NEAR(moment, 0.0, 1e-7);
  // Body, top module and mechanism along the main axis: the main spring carries
  // the axial part of their weight and of the hand force.
  const auto& spring = static_cast<const mbs::SpringDamper&>(*a.system.force_elements()[static_cast<std::size_t>(a.spring)]);
  const double upper = (p.total_mass() - p.plate.mass) * p.gravity + p.static_force;
  EXPECT_NEAR(-spring.tension(kin), upper * std::cos(p.tilt()), 1e-6);
}

// theta against a hand calculation: the moment of the weight and the hand
// force about the mount, with the lever arms of the rotated top module,
// balanced by the rotational stiffness (the mount's translational deflection,
// 0.1 mm, shifts the levers by 0.02 %: within the tolerance on theta, and
// added to u_z below).
TEST(RammerStatic, RotationMatchesMomentBalanceAboutTheMount) {
  RammerParameters p = read_rammer_parameters(kModelFile);
  p.mount_pretwist_deg = 0.0;
  const StaticCaseResult r = solve_static_case(p);
  ASSERT_TRUE(r.ok) << r.failure;
  const double alpha = p.tilt();
  auto lever = [&](double x, double z, double theta) {
    // local offset from the mount, turned by the tilt and by -theta (handle down)
    const double gx = std::cos(alpha) * x - std::sin(alpha) * z;
    const double gz = std::sin(alpha) * x + std::cos(alpha) * z;
    return std::cos(-theta) * gx - std::sin(-theta) * gz;  // horizontal lever
  };
  const auto& d = p.design;
  auto residual = [&](double th) {
    const double m = p.static_force * lever(d.x3 - d.x1, d.z3 - d.z1, th) +
                     p.top_module.mass * p.gravity * lever(d.x2 - d.x1, d.z2 - d.z1, th);
    return p.mount_stiffness_ry() * th - m;
  };
  double th = 0.1;
  for (int i = 0; i < 40; ++i) th -= residual(th) / ((residual(th + 1e-7) - residual(th - 1e-7)) / 2e-7);
  EXPECT_NEAR(r.theta_total, mbs::rad_to_deg(th), 0.005);
  // u_z: the holding point drops with the rotation and with the body on the main spring.
  const double hx = d.x3 - d.x1, hz = d.z3 - d.z1;
  const double gx = std::cos(alpha) * hx - std::sin(alpha) * hz, gz = std::sin(alpha) * hx + std::cos(alpha) * hz;
  const double drop_rotation = gz - (std::sin(-th) * gx + std::cos(-th) * gz);
  const double upper = (p.total_mass() - p.plate.mass) * p.gravity + p.static_force;
  const double drop_spring = upper * std::cos(alpha) / p.spring_stiffness * std::cos(alpha);
  const double w = p.top_module.mass * p.gravity + p.static_force;  // carried by the mount
  const double dx = -w * std::sin(alpha) / p.mount_stiffness_x(), dz = -w * std::cos(alpha) / p.mount_stiffness_z();
  const double drop_mount = -(std::sin(alpha) * dx + std::cos(alpha) * dz);
  EXPECT_NEAR(r.u_z_total, drop_rotation + drop_spring + drop_mount, 1e-5);
}

TEST(RammerStatic, ReadingsAndTrends) {
  RammerParameters p = read_rammer_parameters(kModelFile);
  const StaticCaseResult unloaded = solve_static_case(p);
  p.static_reference = StaticReference::gravity_loaded;
  const StaticCaseResult loaded = solve_static_case(p);
  ASSERT_TRUE(unloaded.ok && loaded.ok);
  EXPECT_NEAR(unloaded.theta, loaded.theta + loaded.theta_gravity, 1e-12);
  EXPECT_NEAR(unloaded.u_z, loaded.u_z + loaded.u_z_gravity, 1e-12);
  EXPECT_GT(loaded.theta, 0.0);
  // A stiffer rotational mount turns the control bar less; a longer lever more.
  p = read_rammer_parameters(kModelFile);
  p.design.c_ry *= 1.2;
  EXPECT_LT(solve_static_case(p).theta, unloaded.theta);
  p = read_rammer_parameters(kModelFile);
  p.design.x3 += 0.05;
  EXPECT_GT(solve_static_case(p).theta, unloaded.theta);
  // The locked crank's position does not matter.
  p = read_rammer_parameters(kModelFile);
  p.static_crank_phase_deg = 77.0;
  EXPECT_NEAR(solve_static_case(p).theta, unloaded.theta, 1e-9);
}

}  // namespace
}  // namespace solspace::rammer
