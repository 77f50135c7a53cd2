#pragma once
// Detailed design by design of experiments: sample the design-detail space,
// evaluate every sample, and list those that meet the component requirements
// (the paper's Table 11).
#include <cstdint>
#include <string>

#include "solspace/core/classification.hpp"
#include "solspace/core/evaluation.hpp"
#include "solspace/core/json.hpp"
#include "solspace/core/problem.hpp"
#include "solspace/models/evaluator.hpp"
#include "solspace/sampling/sampling.hpp"

namespace solspace::component {

struct DoeOptions {
  std::size_t samples = 200;
  SamplingMethod method = SamplingMethod::latin_hypercube;
  std::uint64_t seed = 1;
  bool IsValid(std::string* why = nullptr) const;
};

struct DoeResult {
  Matrix designs;
  EvaluationBatch results;
  ClassifiedBatch classes;
  std::vector<std::size_t> admissible;  // rows that meet every requirement, best worst-margin first

  Json to_json(const Problem& problem, const DoeOptions& options) const;
  std::string admissible_table(const Problem& problem, std::size_t max_rows = 20) const;
};

DoeResult run_doe(const Problem& problem, Evaluator& evaluator, const DoeOptions& options);

}  // namespace solspace::component
