#include "local_search.hpp"

#include <algorithm>
#include <cmath>
#include <exception>

#include <nlopt.hpp>

namespace solspace::detail {
namespace {

struct Context {
  const LocalProblem* problem;
  std::size_t calls = 0;
  std::vector<double> z;
  nlopt::opt* opt = nullptr;
  std::exception_ptr error;  // an exception from the objective, rethrown after NLopt returns
};

double call_objective(unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<Context*>(data);
  (void)grad;  // derivative-free algorithms only
  c->z.assign(x, x + n);
  bool stop = false;
  ++c->calls;
  double v = 0.0;
  try {
    v = c->problem->objective(c->z, stop);
  } catch (...) {
    c->error = std::current_exception();
    c->opt->force_stop();
    return 0.0;
  }
  if (!std::isfinite(v)) v = v > 0 ? 1e300 : -1e300;
  if (stop) c->opt->force_stop();
  return v;
}

nlopt::algorithm to_nlopt(LocalOptimizer a, std::size_t dims) {
  switch (a) {
    case LocalOptimizer::bobyqa: return dims >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_COBYLA;
    case LocalOptimizer::cobyla: return nlopt::LN_COBYLA;
    case LocalOptimizer::nelder_mead: return nlopt::LN_NELDERMEAD;
    case LocalOptimizer::sbplx: return nlopt::LN_SBPLX;
  }
  return nlopt::LN_COBYLA;
}

}  // namespace

std::size_t minimise_in_unit_cube(const LocalProblem& problem, std::vector<double> start, LocalOptimizer algorithm,
                                  std::size_t max_evaluations, double x_tolerance, double initial_step) {
  if (problem.dims == 0 || max_evaluations == 0) return 0;
  nlopt::opt opt(to_nlopt(algorithm, problem.dims), static_cast<unsigned>(problem.dims));
  Context c{&problem, 0, {}, &opt, nullptr};
  opt.set_lower_bounds(std::vector<double>(problem.dims, 0.0));
  opt.set_upper_bounds(std::vector<double>(problem.dims, 1.0));
  opt.set_min_objective(call_objective, &c);
  opt.set_maxeval(static_cast<int>(std::min<std::size_t>(max_evaluations, 1U << 30)));
  opt.set_xtol_abs(x_tolerance);
  opt.set_initial_step(initial_step);
  for (auto& v : start) v = std::clamp(v, 0.0, 1.0);
  double value = 0.0;
  try {
    opt.optimize(start, value);
  } catch (const std::exception&) {
    // forced stop, round-off limits: the best point is tracked by the caller
  }
  if (c.error) std::rethrow_exception(c.error);
  return c.calls;
}

}  // namespace solspace::detail
