// The model type "rubber_mount" through the problem loader: the shipped
// example, variable mapping by name, bad input, failed evaluations with their
// reasons, and parallel evaluation.
#include <gtest/gtest.h>

#include <cmath>

#include "solspace/core/error.hpp"
#include "solspace/models/evaluator.hpp"
#include "solspace/problem/load.hpp"
#include "solspace/rubber_mount/model.hpp"
#include "solspace/rubber_mount/stiffness.hpp"

using namespace solspace;

namespace {

const std::string kExample = std::string(SOLSPACE_SOURCE_DIR) + "/examples/rammer/rubber-mount.toml";

// A problem with the given variables (name, lower, upper, reference) and [model] lines.
std::string problem_text(const std::string& variables, const std::string& model_extra = "") {
  return "[problem]\nname = \"mount\"\n[model]\ntype = \"rubber_mount\"\n" + model_extra + variables;
}
std::string variable(const std::string& name, double lo, double hi, double ref) {
  return "[[variable]]\nname = \"" + name + "\"\nunit = \"mm\"\nlower = " + std::to_string(lo) +
         "\nupper = " + std::to_string(hi) + "\nreference = " + std::to_string(ref) + "\n";
}
std::string load_error(const std::string& text) {
  try {
    (void)load_problem_from_string(text, "mount.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

}  // namespace

// The example's named design `reference` gives Table 8 within 5 %.
TEST(RubberMountModel, ExampleReferenceDesignReproducesTable8) {
  const auto lp = load_problem(kExample);
  const auto* ref = lp.problem.find_design("reference");
  ASSERT_NE(ref, nullptr);
  EXPECT_EQ(lp.model.output_names(), (std::vector<std::string>{"c_x", "c_z", "c_ry"}));
  EXPECT_EQ(lp.model.thread_safety(), ThreadSafety::constant);
  Matrix x(1, static_cast<Eigen::Index>(ref->values.size()));
  for (std::size_t j = 0; j < ref->values.size(); ++j) x(0, static_cast<Eigen::Index>(j)) = ref->values[j];
  const auto out = lp.model.evaluate(x);
  ASSERT_TRUE(out.ok(0)) << out.errors[0];
  EXPECT_LT(rel(out.values(0, 0), 0.76), 0.05);
  EXPECT_LT(rel(out.values(0, 1), 1.10), 0.05);
  EXPECT_LT(rel(out.values(0, 2), 5.12), 0.05);
  // The reference is outside the component requirements (c_ry too low), as in the paper.
  const auto& req = lp.problem.requirements;
  ASSERT_EQ(req.size(), 3U);
  EXPECT_FALSE(req[2].holds(out.values(0, 2)));
}

// Parameters that are not variables keep their reference values: a problem
// varying only D gives, at D's reference, the reference mount.
TEST(RubberMountModel, AbsentParametersTakeTheirReferenceValues) {
  const auto lp = load_problem_from_string(problem_text(variable("D", 40, 44, 41.25)), "mount.toml");
  Matrix x(2, 1);
  x << 41.25, 43.0;
  const auto out = lp.model.evaluate(x);
  ASSERT_TRUE(out.ok(0) && out.ok(1));
  const auto direct = rubber_mount::compute_stiffness(rubber_mount::MountGeometry::reference());
  EXPECT_DOUBLE_EQ(out.values(0, 0), direct.c_x);
  EXPECT_DOUBLE_EQ(out.values(0, 2), direct.c_ry);
  EXPECT_GT(out.values(1, 2), out.values(0, 2));  // larger bore: stiffer in rotation
  // A [model.reference] override applies to parameters that are not variables.
  const auto lp2 = load_problem_from_string(
      problem_text(variable("D", 40, 44, 41.25), "[model.reference]\nt = 32.0\n"), "mount.toml");
  const auto out2 = lp2.model.evaluate(x.topRows(1));
  ASSERT_TRUE(out2.ok(0));
  EXPECT_GT(out2.values(0, 0), 1.05 * out.values(0, 0));
}

TEST(RubberMountModel, BadInputIsAnInputErrorNamingTheField) {
  auto e = load_error(problem_text(variable("diameter", 40, 44, 41.25)));
  EXPECT_NE(e.find("'diameter' is not a rubber-mount parameter"), std::string::npos) << e;
  EXPECT_NE(e.find("D, t, h1, h2, t_l1, t_l2"), std::string::npos) << e;
  e = load_error(problem_text(variable("t_l", 2, 4, 3)));
  EXPECT_NE(e.find("did you mean"), std::string::npos) << e;
  e = load_error(problem_text(variable("D", 40, 44, 41.25), "mesh_sise = 2.0\n"));
  EXPECT_NE(e.find("mesh_sise"), std::string::npos) << e;
  e = load_error(problem_text(variable("D", 40, 44, 41.25), "element = \"hex20\"\n"));
  EXPECT_NE(e.find("\"tet10\" or \"tet4\""), std::string::npos) << e;
  e = load_error(problem_text(variable("D", 40, 44, 41.25), "mesh_size = -1\n"));
  EXPECT_NE(e.find("mesh size must be positive"), std::string::npos) << e;
  e = load_error(problem_text(variable("D", 40, 44, 41.25), "[model.reference]\nr_c = 30.0\n"));
  EXPECT_NE(e.find("reference geometry is invalid"), std::string::npos) << e;
  e = load_error(problem_text("[[variable]]\nname = \"D\"\nunit = \"m\"\nlower = 0.04\nupper = 0.044\n"));
  EXPECT_NE(e.find("unit 'm'"), std::string::npos) << e;
  e = load_error(problem_text(variable("D", 40, 44, 41.25)) + "[[qoi]]\nname = \"c_y\"\n");
  EXPECT_NE(e.find("c_y"), std::string::npos) << e;
}

// An impossible geometry, a mesh failure and an untrustworthy solve fail
// those designs with their reasons; the other designs are unaffected.
TEST(RubberMountModel, FailuresAreRecordedWithTheirReasons) {
  const auto lp = load_problem_from_string(problem_text(variable("h1", 5, 40, 17)), "mount.toml");
  Matrix x(2, 1);
  x << 40.0, 17.0;
  EvaluatorOptions one;
  one.threads = 1;
  Evaluator ev(lp.model, one);
  const auto out = ev.evaluate(x);
  EXPECT_FALSE(out.ok(0));
  EXPECT_NE(out.errors[0].find("invalid mount geometry"), std::string::npos) << out.errors[0];
  EXPECT_TRUE(out.ok(1)) << out.errors[1];

  // A clearance below OpenCASCADE's tolerance: valid on paper, but the arm's
  // tip merges with the bore, and the mesh finds rubber nodes on both parts.
  const auto lp2 = load_problem_from_string(problem_text(variable("g_x", 1e-9, 2, 0.59)), "mount.toml");
  Matrix gap(2, 1);
  gap << 1e-8, 0.59;
  const auto meshed = lp2.model.evaluate(gap);
  ASSERT_FALSE(meshed.ok(0));
  EXPECT_NE(meshed.errors[0].find("rubber mount FE model failed"), std::string::npos) << meshed.errors[0];
  EXPECT_NE(meshed.errors[0].find("touch both metal parts"), std::string::npos) << meshed.errors[0];
  EXPECT_TRUE(meshed.ok(1)) << meshed.errors[1];

  rubber_mount::RubberMountOptions strict;
  strict.solver.min_pivot_ratio = 0.5;  // rejects every factorisation
  const Model m(rubber_mount::RubberMountModel(strict, {"h1"}));
  const auto failed = m.evaluate(x.bottomRows(1));
  ASSERT_FALSE(failed.ok(0));
  EXPECT_NE(failed.errors[0].find("singular or ill-conditioned"), std::string::npos) << failed.errors[0];
}

// Concurrent evaluations (meshing serialised, solves in parallel) give the
// same numbers as one thread.
TEST(RubberMountModel, ParallelEvaluationMatchesSerial) {
  const auto lp = load_problem(kExample);
  Matrix x(4, 6);
  x << 41.25, 29.3, 17.0, 15.0, 3.1, 3.05,  //
      42.9, 29.5, 16.8, 15.5, 3.1, 3.075,    // the paper's optimised design
      40.5, 27.0, 16.0, 14.0, 3.3, 3.2,      //
      43.5, 31.0, 18.0, 16.0, 2.9, 2.8;
  EvaluatorOptions one, two;
  one.threads = 1;
  two.threads = 2;
  Evaluator serial(lp.model, one);
  Evaluator parallel(lp.model, two);
  const auto a = serial.evaluate(x);
  const auto b = parallel.evaluate(x);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    ASSERT_TRUE(a.ok(static_cast<std::size_t>(i))) << a.errors[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < 3; ++j) EXPECT_EQ(a.values(i, j), b.values(i, j));
  }
}
