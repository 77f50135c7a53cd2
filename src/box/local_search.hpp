#pragma once
// A bounded local minimisation over the unit cube with NLopt's derivative-free
// local algorithms (deterministic, so that results do not depend on anything
// but the inputs). Private to the box module.
#include <cstddef>
#include <functional>
#include <vector>

#include "solspace/box/options.hpp"

namespace solspace::detail {

// `objective(z)` returns the value to minimise and may return false through
// `stop` to end the search early (a failure found, the budget spent).
struct LocalProblem {
  std::size_t dims = 0;
  std::function<double(const std::vector<double>& z, bool& stop)> objective;
};

// Minimises from `start` (inside [0,1]^dims) with at most `max_evaluations`
// objective calls; returns the number of calls made. The caller tracks the
// best point inside the objective.
std::size_t minimise_in_unit_cube(const LocalProblem& problem, std::vector<double> start, LocalOptimizer algorithm,
                                  std::size_t max_evaluations, double x_tolerance, double initial_step = 0.1);

}  // namespace solspace::detail
