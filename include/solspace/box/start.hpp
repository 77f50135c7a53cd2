#pragma once
// The start of a box run: a good design to grow the box from. The reference
// design when it is good; otherwise the best good design of a space-filling
// sample of the design space; otherwise the result of local maximisations of
// the worst normalised margin (NLopt, derivative-free) from the most
// promising designs.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "solspace/box/archive.hpp"
#include "solspace/box/options.hpp"
#include "solspace/core/box.hpp"
#include "solspace/core/problem.hpp"
#include "solspace/models/evaluator.hpp"

namespace solspace {

struct StartOptions {
  std::uint64_t seed = 1;
  std::size_t samples = 0;            // space-filling sample; 0: max(32, 8 (d + 1))
  std::size_t local_starts = 3;
  std::size_t local_evaluations = 0;  // per local search; 0: 30 (d + 1)
  LocalOptimizer local_optimizer = LocalOptimizer::bobyqa;
};

struct StartResult {
  std::vector<double> design;
  bool found = false;          // a good design was found
  bool reference_good = false;
  std::string method;          // "reference", "space-filling sample", "local search", "start box"
  std::string detail;          // how, in words
  double worst_margin = -std::numeric_limits<double>::infinity();
  std::string reference_violations;  // the requirements the reference violates (';'-separated)
  std::size_t evaluations = 0;
};

// Searches `space` (the design space, with fixed variables collapsed to their
// value). `reference` is tried first. Every evaluation goes into `archive`.
StartResult find_start_design(const Problem& problem, Evaluator& evaluator, const Box& space,
                              const std::vector<double>& reference, const StartOptions& options,
                              DesignArchive& archive, std::size_t budget = std::numeric_limits<std::size_t>::max());

}  // namespace solspace
