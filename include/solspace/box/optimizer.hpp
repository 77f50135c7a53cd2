#pragma once
// The solution-box optimiser: the largest box of admissible ranges, one
// interval per variable, such that every design in it is good.
//
//   start        the reference design, or a good design found by a search
//   explore      grow the box, sample it, trim it against the bad samples;
//                the growth rate adapts towards a target good fraction
//   consolidate  no growth: sample and trim until the purity statement holds
//                on samples drawn after the last trim
//   certify      (certified mode) search the box for its worst design; trim
//                against a violation and search again until none is found
//   refine       (certified mode) push faces outward while the worst-case
//                search on the added slab finds no violation
//
// The purity statement always rests on uniform samples in the final box that
// did not shape it. docs/solution-boxes.md describes the algorithm.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "solspace/box/options.hpp"
#include "solspace/box/purity.hpp"
#include "solspace/box/start.hpp"
#include "solspace/box/worst_case.hpp"
#include "solspace/core/box.hpp"
#include "solspace/core/problem.hpp"
#include "solspace/models/evaluator.hpp"

namespace solspace {

enum class BoxPhase { explore, consolidate, certify, refine };
std::string_view to_string(BoxPhase p);

struct BoxIteration {
  std::size_t iteration = 0;     // counts over all phases
  BoxPhase phase = BoxPhase::explore;
  double volume_fraction = 0.0;  // of the box after the iteration
  double good_fraction = 0.0;    // of the designs evaluated in the iteration
  double growth_rate = 0.0;      // for the next iteration (0 outside exploration)
  std::size_t samples = 0;       // designs evaluated in the iteration
  std::size_t evaluations = 0;   // all evaluations so far
};

// What a run found, and an account of how (in the manner of Ceres'
// Solver::Summary: BriefReport(), FullReport()).
struct BoxResult {
  struct Phase {
    std::size_t iterations = 0;
    std::size_t evaluations = 0;
    double seconds = 0.0;
  };
  // "statement": the fresh purity samples of certified mode.
  struct Phases {
    Phase start, explore, consolidate, certify, refine, statement;
  };
  // Frugal mode: where the true-model evaluations went, and what the GPs cost.
  // The phases above count true evaluations only: start, explore (the first
  // sample and the rounds' acquisitions), certify (the true worst-case
  // searches) and statement.
  struct Frugal {
    std::size_t rounds = 0;
    std::size_t initial = 0;       // the first space-filling sample
    std::size_t acquisitions = 0;  // chosen by the GPs in the rounds
    std::size_t gp_points = 0;     // training points of the last fit
    std::size_t surrogate_evaluations = 0;  // GP predictions of the rounds' box runs
    double surrogate_seconds = 0.0;         // fitting the GPs and computing their boxes
    std::string stopped;           // why the rounds ended
  };

  std::string problem;                       // the problem's name
  std::vector<std::string> requirement_ids;  // in the problem's order, for the reports
  BoxMode mode = BoxMode::certified;
  std::uint64_t seed = 1;
  Box box;
  Box design_space;
  double volume_fraction = 0.0;  // box volume / design-space volume (of the variables not fixed)
  PurityStatement purity;
  // Certified mode: the final worst-case search. Probabilistic mode: the worst
  // design of the purity sample (searched = false).
  WorstCaseResult worst_case;
  StartResult start;
  std::vector<BoxIteration> history;
  Phases phases;
  std::optional<Frugal> frugal;  // frugal mode only
  std::size_t sample_trims = 0;      // trims against bad samples
  std::size_t rollbacks = 0;         // exploration iterations undone after an overshoot
  std::size_t violation_trims = 0;   // trims against violations the worst-case search found
  std::size_t searches = 0;          // worst-case searches
  std::size_t evaluations = 0;
  std::size_t budget = 0;
  std::size_t samples_per_iteration = 0;
  double seconds = 0.0;
  // certified: the final worst-case search (on the true model) found no violation; converged:
  // the run reached its statement within the budget.
  bool certified = false;
  bool converged = false;
  std::string message;  // why a run did not converge, or "" when it did

  std::string BriefReport() const;  // one line
  std::string FullReport() const;   // several lines: phases, statement, worst case
};

class BoxOptimizer {
 public:
  // Throws InputError when the options are invalid or name unknown variables.
  BoxOptimizer(const Problem& problem, Evaluator& evaluator, BoxOptions options);
  // `start_box`, when given, replaces the start search: exploration begins
  // from it (clipped to the design space).
  BoxResult run(const std::optional<Box>& start_box = std::nullopt);

 private:
  Problem problem_;  // with the options' margin reserve
  Evaluator& evaluator_;
  BoxOptions options_;
};

BoxResult optimize_box(const Problem& problem, Evaluator& evaluator, const BoxOptions& options,
                       const std::optional<Box>& start_box = std::nullopt);

}  // namespace solspace
