#pragma once
// What every box algorithm's run shares (the optimiser's and the frugal
// mode's): the problem, the evaluator and the options; the design space with
// the fixed variables collapsed to their values; an archive of the run's own
// evaluations and the count it started from; and the result's common fields.
#include <chrono>
#include <cstddef>

#include "solspace/box/archive.hpp"
#include "solspace/box/optimizer.hpp"
#include "solspace/box/options.hpp"
#include "solspace/box/trim.hpp"
#include "solspace/core/box.hpp"
#include "solspace/core/problem.hpp"
#include "solspace/models/evaluator.hpp"

namespace solspace {

class BoxRunBase {
 protected:
  // The options must have been validated against the problem.
  BoxRunBase(const Problem& problem, Evaluator& evaluator, const BoxOptions& options);

  // Evaluations this run made (the evaluator may have made others before).
  std::size_t used() const { return evaluator_.evaluations() - evaluations_before_; }
  // A start box clipped to the space, with the fixed variables at their
  // values; InputError when it has the wrong size or lies outside.
  Box clip_start_box(const Box& start_box) const;
  // The fields every result has: the problem, the box and its volume
  // fraction, the evaluations, the budget, the batch and the time.
  void complete(BoxResult& result, const Box& box, std::size_t budget, std::size_t batch) const;

  const Problem& problem_;
  Evaluator& evaluator_;
  const BoxOptions& options_;
  std::size_t dims_;                // the problem's variables
  DesignArchive archive_;           // every design this run evaluated, with its margins
  std::size_t evaluations_before_;  // the evaluator's count when the run began (see used())
  Box space_;                       // the design space with fixed variables collapsed
  std::size_t free_dims_ = 0;       // the variables of non-zero width in space_
  TrimSettings trim_settings_;      // fixed variables, minimum widths and weights by index
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

}  // namespace solspace
