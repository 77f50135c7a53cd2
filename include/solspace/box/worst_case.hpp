#pragma once
// The worst-case search: the design in a box with the smallest worst
// normalised requirement margin. A box is certified when this search finds no
// design with a negative margin (and no failed evaluation).
//
// Seeds are evaluated in batches (in parallel through the Evaluator): the
// corners (all of them, or a selection in many dimensions, followed by a
// corner descent), the face centres, the centre, edge midpoints in few
// dimensions, and the designs already known in the box. Local searches (NLopt,
// derivative-free, deterministic) then start from the most critical distinct
// seeds. The search is deterministic for a given seed and any thread count.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "solspace/box/archive.hpp"
#include "solspace/box/options.hpp"
#include "solspace/core/box.hpp"
#include "solspace/core/problem.hpp"
#include "solspace/models/evaluator.hpp"

namespace solspace {

// One design the search examined.
struct ExaminedDesign {
  std::vector<double> design;
  std::vector<double> margins;
  double worst_margin = 0.0;
};

struct WorstCaseResult {
  std::vector<double> design;   // the worst design found (empty when nothing was examined)
  std::vector<double> margins;  // its normalised margins, one per requirement (-inf when its evaluation failed)
  double worst_margin = std::numeric_limits<double>::infinity();
  std::size_t requirement = std::numeric_limits<std::size_t>::max();  // index of the worst requirement
  bool violates = false;        // worst_margin < 0, or the evaluation failed
  bool failed = false;
  std::string error;
  bool searched = false;        // false: the worst of a sample, without a search
  std::size_t evaluations = 0;  // model evaluations this search made
  std::size_t seeds = 0;        // designs examined as starting points (evaluated or known)
  std::size_t corners = 0;      // corners evaluated (including the corner descent)
  bool all_corners = false;     // every corner of the box was evaluated
  std::size_t local_searches = 0;
  bool budget_exhausted = false;
  // The most critical designs examined (options.critical_designs of them,
  // lowest margin first, one per pattern of faces; the worst one included).
  std::vector<ExaminedDesign> critical;

  bool found() const { return !design.empty(); }
};

// `known`: designs evaluated before (those inside `box` are used as seeds, at
// no cost). Every design this search evaluates is appended to `record` when
// given (it may be the same archive as `known`). At most `budget` evaluations.
WorstCaseResult find_worst_case(const Problem& problem, Evaluator& evaluator, const Box& box,
                                const WorstCaseOptions& options, const DesignArchive* known = nullptr,
                                DesignArchive* record = nullptr,
                                std::size_t budget = std::numeric_limits<std::size_t>::max());

// At most this many evaluations does find_worst_case() make with these
// options on a box of `free_dims` free variables: the corners (all, or
// max_corners and a corner descent), the face centres, the centre, the edge
// midpoints, and the local searches.
std::size_t worst_case_evaluation_bound(const WorstCaseOptions& options, std::size_t free_dims);

// The slope of requirement `requirement`'s normalised margin at `point` (whose
// margins are `margins`), by forward differences of step `step` x the box
// width into the box, one batch of evaluations (recorded in `record` when
// given). Components that cannot be computed (a failed evaluation, a variable
// of zero width) are 0.
std::vector<double> margin_slope(const Problem& problem, Evaluator& evaluator, const Box& box,
                                 std::span<const double> point, std::span<const double> margins,
                                 std::size_t requirement, DesignArchive* record = nullptr, double step = 1e-3);

// The worst design among the archive rows `indices` (searched = false).
WorstCaseResult worst_known_design(const DesignArchive& archive, const std::vector<std::size_t>& indices);

}  // namespace solspace
