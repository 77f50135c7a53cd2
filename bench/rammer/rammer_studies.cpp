// Studies of the rammer model behind docs/rammer-model.md: the calibration,
// the sensitivities of the QoIs to the free parameters, and the numerical
// convergence (window, tolerance, sampling, periodicity, start).
//
//   build/bench/rammer_studies calibrate [model.toml]
//   build/bench/rammer_studies sensitivity [model.toml]
//   build/bench/rammer_studies convergence [model.toml]
//   build/bench/rammer_studies robustness [model.toml] [samples]
//
// It prints Markdown tables. Each dynamic run starts from the static
// equilibrium unless a study says otherwise.
#include <cmath>
#include <cstdio>
#include <ctime>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "solspace/rammer/dynamic_case.hpp"
#include "solspace/rammer/parameters.hpp"
#include "solspace/rammer/static_case.hpp"

using namespace solspace::rammer;

namespace {

constexpr double kTargetAhv = 14.31;   // Table 13
constexpr double kTargetUz = 0.065;    // Table 1
constexpr double kTargetTheta = 6.56;  // Table 1

double cpu_ms(std::clock_t since) { return 1000.0 * static_cast<double>(std::clock() - since) / CLOCKS_PER_SEC; }

DynamicCaseResult dynamic(const RammerParameters& p, const DynamicOptions& o = {}) {
  DynamicCaseResult r = simulate_dynamic_case(p, o);
  if (!r.ok) std::fprintf(stderr, "  (dynamic run failed: %s)\n", r.failure.c_str());
  return r;
}

// Secant iteration for f(x) = target, from x0 and x1.
double secant(const std::function<double(double)>& f, double target, double x0, double x1, double tol, int max_it,
              const char* what) {
  double f0 = f(x0) - target, f1 = f(x1) - target;
  for (int it = 0; it < max_it && std::abs(f1) > tol; ++it) {
    const double x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
    x0 = x1;
    f0 = f1;
    x1 = x2;
    f1 = f(x1) - target;
    std::printf("| %s | %.6g | %+.3e |\n", what, x1, f1);
  }
  return x1;
}

int calibrate(const RammerParameters& base) {
  std::printf("## Calibration\n\n| step | value | residual |\n|---|---|---|\n");
  RammerParameters p = base;
  auto theta_of = [&](double pretwist) {
    RammerParameters q = p;
    q.mount_pretwist_deg = pretwist;
    return solve_static_case(q).theta;
  };
  p.mount_pretwist_deg = secant(theta_of, kTargetTheta, 0.0, 0.5, 1e-5, 20, "mount pretwist (deg)");
  auto ahv_of = [&](double radius) {
    RammerParameters q = p;
    q.crank_radius = radius;
    return dynamic(q).a_hv;
  };
  p.crank_radius = secant(ahv_of, kTargetAhv, 0.0250, 0.0255, 1e-3, 20, "crank radius (m)");
  const StaticCaseResult s = solve_static_case(p);
  const DynamicCaseResult d = dynamic(p);
  std::printf("\n| QoI | model | paper | deviation |\n|---|---|---|---|\n");
  std::printf("| a_hv (m/s^2) | %.3f | %.2f | %+.2f %% |\n", d.a_hv, kTargetAhv, 100 * (d.a_hv / kTargetAhv - 1));
  std::printf("| u_z (m) | %.5f | %.3f | %+.2f %% |\n", s.u_z, kTargetUz, 100 * (s.u_z / kTargetUz - 1));
  std::printf("| theta (deg) | %.4f | %.2f | %+.2f %% |\n", s.theta, kTargetTheta, 100 * (s.theta / kTargetTheta - 1));
  std::printf("\ncalibrated: crank_radius = %.5f m, pretwist = %.4f deg\n", p.crank_radius, p.mount_pretwist_deg);
  std::printf("static readings from the unloaded state: theta %.3f deg, u_z %.4f m; of the 100 N alone: theta %.3f deg, "
              "u_z %.4f m\n",
              s.theta_total, s.u_z_total, s.theta_total - s.theta_gravity, s.u_z_total - s.u_z_gravity);
  RammerParameters untwisted = p;
  untwisted.mount_pretwist_deg = 0.0;
  const StaticCaseResult s0 = solve_static_case(untwisted);
  std::printf("without pretwist: theta %.3f deg, u_z %.4f m (unloaded); %.3f deg, %.4f m (100 N alone)\n", s0.theta_total,
              s0.u_z_total, s0.theta_total - s0.theta_gravity, s0.u_z_total - s0.u_z_gravity);
  std::printf("dynamic: a_hwx %.3f, a_hwz %.3f m/s^2, unweighted RMS x %.2f z %.2f, jump %.1f mm, peak soil force %.1f kN, "
              "speed %.3f m/s, settled after %d cycles (period %d)\n",
              d.a_hwx, d.a_hwz, d.a_rms_x, d.a_rms_z, d.jump_height * 1e3, d.peak_soil_force * 1e-3, d.mean_speed,
              d.settle_cycles, d.period_cycles);
  return 0;
}

struct Knob {
  const char* name;
  double* (*get)(RammerParameters&);
  double relative_step;
};

int sensitivity(const RammerParameters& base) {
  const std::vector<Knob> knobs = {
      {"crank_radius", [](RammerParameters& p) { return &p.crank_radius; }, 0.02},
      {"mount pretwist", [](RammerParameters& p) { return &p.mount_pretwist_deg; }, 0.2},
      {"soil stiffness", [](RammerParameters& p) { return &p.soil_stiffness; }, 0.5},
      {"soil friction", [](RammerParameters& p) { return &p.soil_friction; }, 0.2},
      {"friction velocity", [](RammerParameters& p) { return &p.soil_friction_velocity; }, 0.5},
      {"main spring preload", [](RammerParameters& p) { return &p.spring_preload; }, 0.0},
      {"origin height", [](RammerParameters& p) { return &p.origin_height; }, 0.1},
      {"rod length", [](RammerParameters& p) { return &p.rod_length; }, 0.1},
      {"sole length (front)", [](RammerParameters& p) { return &p.sole_front; }, 0.1},
      {"body cog z", [](RammerParameters& p) { return &p.body_cog.y(); }, 0.0},
      {"follow gain", [](RammerParameters& p) { return &p.hand_follow_gain; }, 0.5},
  };
  const DynamicCaseResult d0 = dynamic(base);
  const StaticCaseResult s0 = solve_static_case(base);
  std::printf("## Sensitivities (central differences)\n\n");
  std::printf("| parameter | value | step | a_hv | u_z | theta | jump (mm) | speed (m/s) |\n|---|---|---|---|---|---|---|---|\n");
  std::printf("| (base) | | | %.3f | %.5f | %.4f | %.1f | %.3f |\n", d0.a_hv, s0.u_z, s0.theta, d0.jump_height * 1e3,
              d0.mean_speed);
  for (const Knob& k : knobs) {
    RammerParameters lo = base, hi = base;
    const double v = *k.get(lo);
    const double h = k.relative_step > 0 ? k.relative_step * std::abs(v) : (k.name[0] == 'm' ? 100.0 : 0.05);
    *k.get(lo) = v - h;
    *k.get(hi) = v + h;
    const DynamicCaseResult dl = dynamic(lo), dh = dynamic(hi);
    const StaticCaseResult sl = solve_static_case(lo), sh = solve_static_case(hi);
    std::printf("| %s | %.4g | +-%.3g | %.3f .. %.3f | %.5f .. %.5f | %.4f .. %.4f | %.1f .. %.1f | %.3f .. %.3f |\n", k.name,
                v, h, dl.a_hv, dh.a_hv, sl.u_z, sh.u_z, sl.theta, sh.theta, dl.jump_height * 1e3, dh.jump_height * 1e3,
                dl.mean_speed, dh.mean_speed);
    std::fflush(stdout);
  }
  return 0;
}

int convergence(const RammerParameters& base) {
  std::printf("## Numerical convergence\n\n| run | a_hv | a_hwx | a_hwz | settle cycles | steps | CPU ms |\n|---|---|---|---|---|---|---|\n");
  auto row = [](const char* what, const RammerParameters& p, const DynamicOptions& o) {
    const std::clock_t c = std::clock();
    const DynamicCaseResult r = dynamic(p, o);
    std::printf("| %s | %.4f | %.4f | %.4f | %d | %zu | %.1f |\n", what, r.a_hv, r.a_hwx, r.a_hwz, r.settle_cycles,
                r.statistics.accepted_steps, cpu_ms(c));
    std::fflush(stdout);
    return r;
  };
  const DynamicCaseResult ref = row("defaults", base, {});
  for (int w : {4, 8, 16}) {
    DynamicOptions o;
    o.window_cycles = w;
    const std::string what = "window " + std::to_string(w) + " cycles";
    row(what.c_str(), base, o);
  }
  RammerParameters t = base;
  t.simulation.relative_tolerance /= 10;
  t.simulation.absolute_tolerance /= 10;
  row("tolerances / 10", t, {});
  t.simulation.relative_tolerance /= 10;
  t.simulation.absolute_tolerance /= 10;
  row("tolerances / 100", t, {});
  RammerParameters s = base;
  s.simulation.samples_per_cycle *= 2;
  row("samples per cycle x 2", s, {});
  RammerParameters q = base;
  q.simulation.periodicity_tolerance /= 10;
  row("periodicity tolerance / 10", q, {});
  RammerParameters m = base;
  m.simulation.max_step /= 5;
  row("max step / 5", m, {});
  DynamicOptions warm;
  warm.start = &ref.end_state;
  row("warm start from the settled state", base, warm);
  return 0;
}

// Random designs in the box of Table 2: how many settle, and how fast.
int robustness(const RammerParameters& base, int samples) {
  struct Bound {
    const char* name;
    double lo, hi;
  };
  const Bound bounds[] = {{"c_x", 0.532, 0.836}, {"c_z", 0.77, 1.21},   {"c_ry", 3.85, 6.05},
                          {"x1", -0.10, 0.10},   {"z1", 0.20, 0.325},   {"x2", 0.13, 0.33},
                          {"z2", 0.22, 0.32},    {"x3", 0.512, 0.612},  {"z3", 0.25, 0.339}};
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const DynamicCaseResult ref = dynamic(base);
  int ok = 0;
  double ms_cold = 0, ms_warm = 0, worst = 0;
  std::printf("## Robustness over the design space (%d random designs)\n\n", samples);
  for (int i = 0; i < samples; ++i) {
    RammerParameters p = base;
    for (const Bound& b : bounds) design_value(p.design, b.name) = b.lo + (b.hi - b.lo) * u(rng);
    std::clock_t c = std::clock();
    const DynamicCaseResult cold = simulate_dynamic_case(p);
    ms_cold += cpu_ms(c);
    DynamicOptions o;
    o.start = &ref.end_state;
    c = std::clock();
    const DynamicCaseResult warm = simulate_dynamic_case(p, o);
    ms_warm += cpu_ms(c);
    if (cold.ok && warm.ok) {
      ++ok;
      worst = std::max(worst, std::abs(warm.a_hv / cold.a_hv - 1));
    } else {
      std::printf("design %d: cold %s / warm %s\n", i, cold.ok ? "ok" : cold.failure.c_str(),
                  warm.ok ? "ok" : warm.failure.c_str());
    }
    std::printf("design %3d: a_hv cold %.3f (%d cycles) warm %.3f (%d cycles)\n", i, cold.a_hv, cold.settle_cycles,
                warm.a_hv, warm.settle_cycles);
    std::fflush(stdout);
  }
  std::printf("\n%d of %d settled; largest warm/cold difference in a_hv %.3f %%; mean CPU cold %.1f ms, warm %.1f ms\n",
              ok, samples, 100 * worst, ms_cold / samples, ms_warm / samples);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: rammer_studies calibrate|sensitivity|convergence|robustness [model.toml] [samples]\n");
    return 2;
  }
  const std::string study = argv[1];
  const std::string file = argc > 2 ? argv[2] : std::string(SOLSPACE_SOURCE_DIR) + "/examples/rammer/model.toml";
  const RammerParameters p = read_rammer_parameters(file);
  if (study == "calibrate") return calibrate(p);
  if (study == "sensitivity") return sensitivity(p);
  if (study == "convergence") return convergence(p);
  if (study == "robustness") return robustness(p, argc > 3 ? std::atoi(argv[3]) : 20);
  std::fprintf(stderr, "unknown study '%s'\n", study.c_str());
  return 2;
}
