// The dynamic load case and the rammer's multibody system: invariants
// (energy), analytic natural frequencies, numerical convergence, the Wh
// weighting cross-checked in the frequency domain, failures, and the
// paper's reference value.
#include <cmath>
#include <complex>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "solspace/mbs/integrator.hpp"
#include "solspace/mbs/statics.hpp"
#include "solspace/rammer/assembly.hpp"
#include "solspace/rammer/dynamic_case.hpp"
#include "solspace/vibration/wh.hpp"

namespace solspace::rammer {
namespace {

const std::string kModelFile = std::string(SOLSPACE_SOURCE_DIR) + "/examples/rammer/model.toml";

RammerParameters reference() { return read_rammer_parameters(kModelFile); }

// One run of the reference, shared by the tests that only read it.
const DynamicCaseResult& reference_run() {
  static const DynamicCaseResult r = simulate_dynamic_case(reference());
  return r;
}

// With every damper, the contact and friction off and the drive (almost)
// still, the rammer's equations of motion conserve energy.
TEST(RammerDynamics, EnergyIsConservedWithoutDampingAndContact) {
  RammerParameters p = reference();
  p.frequency = 1e-9;  // the drive stands still
  p.mount_damping_x = p.mount_damping_z = p.mount_damping_ry = 0.0;
  p.spring_damping = 0.0;
  p.soil_stiffness = 0.0;
  p.soil_damping = 0.0;
  p.soil_friction = 0.0;
  p.hand_damping_x = p.hand_damping_z = 0.0;
  const RammerAssembly a = assemble_rammer(p, AssemblyKind::dynamic);
  mbs::State s = a.system.make_state();
  s.q()[2] = 0.01;    // pitch
  s.q()[3] = 0.004;   // plate slide
  s.q()[4] = 2e-4;    // mount deflection
  s.q()[6] = -0.03;   // top module rotation
  s.u()[0] = 0.3;
  s.u()[1] = 0.5;
  s.u()[6] = 1.0;
  mbs::Workspace ws = a.system.make_workspace();
  a.system.compute_kinematics(0.0, s.y, ws);
  const std::size_t hand = static_cast<std::size_t>(2 * a.system.coordinates() + a.system.auxiliary_offset(a.hand));
  const mbs::Vec2 h = ws.kinematics.point_position(a.top, a.handle_point);
  s.y[hand + OperatorHand::anchor_x] = h.x() + 0.01;
  s.y[hand + OperatorHand::anchor_z] = h.y() - 0.02;
  auto energy = [&](double t, const std::vector<double>& y) {
    return a.system.kinetic_energy(t, y, ws) + a.system.potential_energy(t, y, ws);
  };
  const double e0 = energy(0.0, s.y);
  mbs::IntegratorOptions o;
  o.relative_tolerance = 1e-10;
  o.absolute_tolerance = 1e-12;
  mbs::Integrator integ(a.system, o);
  ASSERT_TRUE(integ.start(s).ok());
  double worst = 0.0, swing = 0.0;
  ASSERT_TRUE(integ
                  .advance_to(0.3,
                              [&](double, double t1) {
                                const std::vector<double> y(integ.step_end().begin(), integ.step_end().end());
                                worst = std::max(worst, std::abs(energy(t1, y) - e0));
                                swing = std::max(swing, a.system.kinetic_energy(t1, y, ws));
                                return true;
                              })
                  .ok());
  EXPECT_GT(swing, 1.0) << "the test should move the machine";
  EXPECT_LT(worst, 1e-6 * swing);
}

// The top module on its mount, the body held: the small-amplitude natural
// frequencies of the multibody model match the 3-DOF eigenproblem
// det(K - w^2 M) = 0 written down by hand.
TEST(RammerDynamics, TopModuleOnItsMountHasTheAnalyticNaturalFrequencies) {
  RammerParameters p = reference();
  p.gravity = 0.0;  // no geometric stiffness from the weight
  p.static_force = 0.0;
  p.mount_pretwist_deg = 0.0;
  const RammerAssembly a = assemble_rammer(p, AssemblyKind::static_case);
  const mbs::State s = a.system.make_state();
  const mbs::LinearModel lin = mbs::linearize(a.system, s);
  // Hold the body: drop its slide (coordinate 0).
  mbs::LinearModel top;
  top.mass = lin.mass.bottomRightCorner(3, 3);
  top.stiffness = lin.stiffness.bottomRightCorner(3, 3);
  top.damping = lin.damping.bottomRightCorner(3, 3);
  const std::vector<double> f = mbs::natural_frequencies(top);

  // Coordinates: the mount point's displacement (x, z, local frame) and the rotation.
  const auto& d = p.design;
  const double rx = d.x2 - d.x1, rz = d.z2 - d.z1;  // mount -> centre of gravity
  Eigen::Matrix3d jac;
  jac << 1, 0, -rz, 0, 1, rx, 0, 0, 1;
  const Eigen::Matrix3d m =
      jac.transpose() * Eigen::Vector3d(p.top_module.mass, p.top_module.mass, p.top_module.inertia).asDiagonal() * jac;
  const Eigen::Matrix3d k =
      Eigen::Vector3d(p.mount_stiffness_x(), p.mount_stiffness_z(), p.mount_stiffness_ry()).asDiagonal();
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> es(k, m);
  ASSERT_EQ(f.size(), 3U);
  for (int i = 0; i < 3; ++i) {
    const double analytic = std::sqrt(es.eigenvalues()(i)) / (2 * mbs::kPi);
    EXPECT_NEAR(f[static_cast<std::size_t>(i)], analytic, 1e-5 * analytic) << "mode " << i;
  }
  EXPECT_GT(f[0], 2.0);  // the rocking mode, a few Hz: it isolates the holding point
  EXPECT_LT(f[0], 6.0);
  // The damping of the linear model is the mount's.
  EXPECT_NEAR(top.damping(2, 2), p.mount_damping_ry_si(), 1e-6 * p.mount_damping_ry_si());
}

// The paper's reference value a_hv = 14.31 m/s^2 (Table 13), within 3 %.
TEST(RammerDynamics, ReferenceDesignReproducesThePapersVibration) {
  const DynamicCaseResult& r = reference_run();
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_NEAR(r.a_hv, 14.31, 0.03 * 14.31);
  EXPECT_GE(r.period_cycles, 1);
  EXPECT_LE(r.period_cycles, 2);  // it runs close to a period doubling: a small alternation is possible
  // A working rammer: it hops clear of the soil, travels forward at about
  // 10-15 m/min, and the soil force per blow is tens of kN.
  EXPECT_GT(r.jump_height, 0.03);
  EXPECT_LT(r.jump_height, 0.15);
  EXPECT_GT(r.mean_speed, 0.1);
  EXPECT_LT(r.mean_speed, 0.4);
  EXPECT_GT(r.peak_soil_force, 5e3);
  EXPECT_LT(r.peak_soil_force, 2e5);
  EXPECT_NEAR(r.a_hv, std::hypot(r.a_hwx, r.a_hwz), 1e-12);
}

TEST(RammerDynamics, TighterToleranceChangesAhvByLessThanOnePercent) {
  RammerParameters p = reference();
  p.simulation.relative_tolerance /= 10;
  p.simulation.absolute_tolerance /= 10;
  p.simulation.rate_absolute_tolerance /= 10;
  const DynamicCaseResult tight = simulate_dynamic_case(p);
  ASSERT_TRUE(tight.ok) << tight.failure;
  EXPECT_NEAR(tight.a_hv, reference_run().a_hv, 0.01 * reference_run().a_hv);
  // It did work harder: more steps per simulated second.
  EXPECT_GT(static_cast<double>(tight.statistics.accepted_steps) / tight.simulated_time,
            1.2 * static_cast<double>(reference_run().statistics.accepted_steps) / reference_run().simulated_time);
}

TEST(RammerDynamics, DoublingTheWindowChangesAhvByLessThanOnePercent) {
  DynamicOptions o;
  o.window_cycles = 2 * reference().simulation.window_cycles;
  const DynamicCaseResult longer = simulate_dynamic_case(reference(), o);
  ASSERT_TRUE(longer.ok) << longer.failure;
  EXPECT_EQ(longer.window_cycles, 2 * reference_run().window_cycles);
  EXPECT_NEAR(longer.a_hv, reference_run().a_hv, 0.01 * reference_run().a_hv);
}

// The steady state does not remember where the crank stood at the start.
TEST(RammerDynamics, SteadyStateIsIndependentOfTheStartPhase) {
  RammerParameters p = reference();
  p.crank_phase_deg = 180.0;
  const DynamicCaseResult r = simulate_dynamic_case(p);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_NEAR(r.a_hv, reference_run().a_hv, 0.005 * reference_run().a_hv);
}

// The time-domain Wh filter over the periodic window against the weighting
// of its Fourier series with the analog |Wh(f)| of ISO 5349-1.
TEST(RammerDynamics, WeightedRmsAgreesWithTheFrequencyDomain) {
  const DynamicCaseResult& r = reference_run();
  ASSERT_TRUE(r.ok) << r.failure;
  const double fs = reference().simulation.samples_per_cycle * reference().frequency;
  auto weighted = [fs](const std::vector<double>& x) {
    const std::size_t n = x.size();
    double ms = 0.0;
    for (std::size_t k = 1; k <= n / 2; ++k) {
      std::complex<double> c = 0.0;
      for (std::size_t j = 0; j < n; ++j)
        c += x[j] * std::polar(1.0, -2.0 * mbs::kPi * static_cast<double>(k * j) / static_cast<double>(n));
      const double w = std::abs(vibration::wh_response(static_cast<double>(k) * fs / static_cast<double>(n)));
      ms += (k == n / 2 ? 1.0 : 2.0) * std::norm(c) * w * w / static_cast<double>(n * n);
    }
    return std::sqrt(ms);
  };
  EXPECT_NEAR(weighted(r.window_a_x), r.a_hwx, 0.01 * r.a_hwx);
  EXPECT_NEAR(weighted(r.window_a_z), r.a_hwz, 0.01 * r.a_hwz);
  // The weighting matters: unweighted and weighted RMS differ.
  EXPECT_GT(std::abs(r.a_rms_x - r.a_hwx), 0.05 * r.a_hwx);
}

// Absurd but valid parameters end in a failed run with its reason, quickly.
TEST(RammerDynamics, AbsurdParametersFailCleanly) {
  struct Case {
    const char* what;
    void (*change)(RammerParameters&);
    const char* reason;
  };
  const Case cases[] = {
      {"a huge crank", [](RammerParameters& p) { p.crank_radius = 0.09; p.rod_length = 0.2; }, ""},
      {"no soil", [](RammerParameters& p) { p.soil_stiffness = 0.0; }, "no static equilibrium"},
      {"too few cycles allowed", [](RammerParameters& p) { p.simulation.max_settle_cycles = 4; }, "no periodic state"},
      {"too few steps allowed", [](RammerParameters& p) { p.simulation.max_steps = 1000; }, "step limit"},
      {"an ice rink", [](RammerParameters& p) { p.soil_friction = 0.0; p.hand_stiffness_x = 0.0; p.hand_damping_x = 0.0; p.simulation.max_settle_cycles = 30; }, ""},
  };
  for (const Case& c : cases) {
    RammerParameters p = reference();
    c.change(p);
    const DynamicCaseResult r = simulate_dynamic_case(p);
    if (r.ok) {
      // A machine that still settles is fine, but it must be a finite, periodic result.
      EXPECT_TRUE(std::isfinite(r.a_hv)) << c.what;
      EXPECT_GT(r.period_cycles, 0) << c.what;
      continue;
    }
    EXPECT_FALSE(r.failure.empty()) << c.what;
    EXPECT_NE(r.failure.find(c.reason), std::string::npos) << c.what << ": " << r.failure;
  }
  // An invalid value never reaches the integrator.
  RammerParameters bad = reference();
  bad.design.c_z = -1.0;
  const DynamicCaseResult r = simulate_dynamic_case(bad);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.failure.find("invalid parameters"), std::string::npos) << r.failure;
}

TEST(RammerDynamics, HugeCrankIsAFailureNotACrash) {
  RammerParameters p = reference();
  p.crank_radius = 0.09;
  p.rod_length = 0.2;
  const DynamicCaseResult r = simulate_dynamic_case(p);
  EXPECT_FALSE(r.ok) << "a 180 mm stroke should not give a periodic hop";
  EXPECT_FALSE(r.failure.empty());
}

TEST(RammerDynamics, RecordedSeriesCoversTheRun) {
  DynamicOptions o;
  o.record = true;
  const DynamicCaseResult r = simulate_dynamic_case(reference(), o);
  ASSERT_TRUE(r.ok) << r.failure;
  const RammerTimeSeries& s = r.series;
  ASSERT_FALSE(s.time.empty());
  EXPECT_NEAR(s.time.back(), r.simulated_time, 1e-9);
  EXPECT_EQ(s.a_x.size(), s.time.size());
  EXPECT_EQ(s.a_wz.size(), s.time.size());
  EXPECT_EQ(s.soil_force.size(), s.time.size());
  // The recorded window is the evaluated one.
  const std::size_t n = r.window_a_z.size();
  for (std::size_t j = 0; j < n; j += 37) EXPECT_NEAR(s.a_z[s.a_z.size() - n + j], r.window_a_z[j], 1e-9);
  // A record of a failed run is kept, to show why.
  RammerParameters p = reference();
  p.simulation.max_settle_cycles = 4;
  const DynamicCaseResult f = simulate_dynamic_case(p, o);
  EXPECT_FALSE(f.ok);
  EXPECT_FALSE(f.series.time.empty());
}

}  // namespace
}  // namespace solspace::rammer
