#pragma once
// Detailed design by optimisation (NLopt): find design details whose
// component properties meet their requirements.
//
// Objective `centre` generalises the paper's eq. 5: minimise the largest
// normalised distance of the properties from the middle of their required
// ranges, max_k |q_k - mid_k| / half_width_k (below 1 means inside every
// range), subject to every requirement as a constraint. Objective `margin`
// maximises the worst normalised requirement margin instead.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "solspace/core/json.hpp"
#include "solspace/core/problem.hpp"
#include "solspace/models/evaluator.hpp"

namespace solspace::component {

enum class Objective { centre, margin };
std::string_view to_string(Objective o);
std::optional<Objective> objective_from_string(std::string_view s);

// Local algorithms of NLopt. COBYLA and SLSQP handle the requirements as
// constraints; the others (no constraint support) minimise the objective
// plus an exact penalty on violated requirements.
enum class Algorithm { cobyla, slsqp, bobyqa, neldermead, sbplx };
std::string_view to_string(Algorithm a);
std::optional<Algorithm> algorithm_from_string(std::string_view s);
std::vector<std::string> algorithm_names();

struct OptimizeOptions {
  Objective objective = Objective::centre;
  Algorithm algorithm = Algorithm::cobyla;
  std::vector<double> start;        // in variable order; empty: the reference design
  std::size_t max_evaluations = 300;
  double xtol_rel = 1e-4;           // on the variables normalised to [0, 1]
  double initial_step = 0.1;        // fraction of each variable's range
  double fd_step = 1e-3;            // SLSQP's finite-difference step, fraction of the range

  bool IsValid(std::string* why = nullptr) const;
};

struct OptimizeIteration {
  std::size_t evaluation = 0;
  double objective = 0.0;       // the objective (penalised for penalty algorithms)
  double worst_margin = 0.0;    // of the requirements, at this design
  bool feasible = false;        // every requirement holds
  bool failed = false;          // the evaluation failed
};

struct OptimizeResult {
  std::vector<double> design;   // the best design found (feasible ones first)
  std::vector<double> qois;
  std::vector<double> margins;  // per requirement
  double objective = 0.0;
  bool feasible = false;
  std::size_t evaluations = 0;
  std::string stop_reason;      // NLopt's
  std::vector<OptimizeIteration> history;

  Json to_json(const Problem& problem, const OptimizeOptions& options) const;
  std::string history_csv() const;
  std::string BriefReport(const Problem& problem) const;
};

// Runs the optimisation. Every model evaluation goes through `evaluator`.
OptimizeResult optimize_design(const Problem& problem, Evaluator& evaluator, const OptimizeOptions& options);

// The objective value of evaluated QoIs (exposed for tests).
double centre_objective(const Problem& problem, std::span<const double> qois);

}  // namespace solspace::component
