// step-1: the solution-space method in C++, on the smallest vibrating system.
//
// A machine of mass m stands on an elastic mount (stiffness k, damping ratio
// zeta) and is shaken at f = 30 Hz by its own unbalance. Two requirements
// conflict:
//   - vibration isolation: the force transmitted to the floor is at most 30 %
//     of the exciting force (transmissibility T <= 0.3), which wants a SOFT
//     mount and little damping;
//   - static stiffness: the mount sags at most 4 mm under the machine's
//     weight, which wants a STIFF mount.
// Which pairs (k, zeta) meet both, and which *ranges* can the mount's
// supplier be given so that any mount inside them does?
//
// The program follows the paper's steps 1 and 2: a system model (here a
// closed form), a sample classified against the requirements, then the
// largest box of admissible ranges with a stated purity, and its independent
// verification. `solspace run` does the same for a problem file
// (docs/problem-file.md); here every piece is built in code.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "solspace/box/optimizer.hpp"
#include "solspace/box/verify.hpp"
#include "solspace/core/classification.hpp"
#include "solspace/models/evaluator.hpp"
#include "solspace/sampling/sampling.hpp"

using namespace solspace;

// Step 1, the system model. Any type with these members can be a Model (see
// models/model.hpp): the inputs it takes, the QoIs it computes, and a batch
// evaluation that writes one row per design. It keeps no state between calls,
// so every thread may share it (ThreadSafety::constant).
struct MountedMachine {
  double mass = 120.0;       // kg
  double frequency = 30.0;   // Hz, the unbalance's speed
  double gravity = 9.81;     // m/s^2

  std::vector<std::string> input_names() const { return {"k", "zeta"}; }
  std::vector<std::string> output_names() const { return {"T", "sag"}; }
  ThreadSafety thread_safety() const { return ThreadSafety::constant; }

  void evaluate(const Matrix& designs, EvaluationBatch& out) const {
    for (Eigen::Index i = 0; i < designs.rows(); ++i) {
      const double k = designs(i, 0), zeta = designs(i, 1);
      // Base-excitation transmissibility of one degree of freedom at the
      // frequency ratio r = f / f_n.
      const double natural = std::sqrt(k / mass) / (2.0 * std::numbers::pi);
      const double r = frequency / natural;
      const double damping = 2.0 * zeta * r;
      out.values(i, 0) = std::sqrt((1.0 + damping * damping) / ((1.0 - r * r) * (1.0 - r * r) + damping * damping));
      out.values(i, 1) = 1e3 * mass * gravity / k;  // mm
    }
  }
};

// The design space, the QoIs and the requirements. A problem file says the
// same in TOML ([variables], [qois], [requirements]).
Problem mount_problem() {
  Problem p;
  p.name = "mount";
  p.variables = {{"k", "N/m", "mount stiffness", 1.0e5, 1.0e6, 4.0e5},
                 {"zeta", "-", "damping ratio", 0.01, 0.5, 0.1}};
  p.qois = {{"T", "-", "force transmissibility at 30 Hz"}, {"sag", "mm", "static deflection"}};
  // Normalised margins: `scale` makes the two requirements comparable.
  const Requirement isolation{.id = "R1", .qoi = "T", .qoi_index = 0, .min = std::nullopt, .max = 0.3, .scale = 0.3, .group = "dynamic"};
  const Requirement sag{.id = "R2", .qoi = "sag", .qoi_index = 1, .min = std::nullopt, .max = 4.0, .scale = 4.0, .group = "static"};
  p.requirements = {isolation, sag};
  return p;
}

int main() {
  const Problem problem = mount_problem();

  // The Evaluator runs the model on a batch of designs, on every hardware
  // thread; the results do not depend on their number.
  Evaluator evaluator(Model(MountedMachine{}));

  // A first look: 1000 Sobol points over the design space, classified.
  const Matrix designs = sample_box(SamplingMethod::sobol, problem.design_space(), 1000, /*seed=*/1);
  const ClassifiedBatch classes = classify(problem, evaluator.evaluate(designs));
  std::printf("sample: %zu designs, %zu good, %zu bad, %zu failed\n", classes.size(), classes.count(DesignClass::good),
              classes.count(DesignClass::bad), classes.count(DesignClass::failed));

  // Step 2, the solution box: the largest box in which every design is good.
  // Certified mode backs its sampled purity with a worst-case search.
  BoxOptions options;
  options.mode = BoxMode::certified;
  options.seed = 1;
  const BoxResult result = optimize_box(problem, evaluator, options);
  std::printf("%s\n", result.FullReport().c_str());
  for (std::size_t j = 0; j < problem.dims(); ++j)
    std::printf("  %-5s in [%.6g, %.6g] %s\n", problem.variables[j].name.c_str(), result.box.lower(j), result.box.upper(j),
                problem.variables[j].unit.c_str());

  // Trust, but verify: fresh samples with another seed, and a worst-case
  // search, on the same model.
  VerifyOptions check;
  check.samples = 2000;
  check.seed = 2;
  const Verification v = verify_box(problem, evaluator, result.box, check);
  std::printf("verification: %zu of %zu samples good, %zu bad; %s\n", v.good, v.samples, v.bad,
              v.violates ? "the box VIOLATES a requirement" : "no violation found");
  return v.violates || !result.converged ? 1 : 0;
}
