#pragma once
// The retained solution space: the share of all good designs of the design
// space that lie inside the box, i.e. what decoupling the variables into
// independent intervals gives up (the loss the paper names as future work).
//
// It is estimated as a ratio, so that it stays accurate for small boxes:
//   share = (good fraction in the box) x (box volume fraction)
//           / (good fraction of the design space),
// the design space's good fraction from its own sample (Sobol). A direct
// count (good space samples inside the box / good space samples) is reported
// beside it as a cross-check for boxes large enough to hold space samples.
// Variables the box fixes (zero width) are fixed in the space sample too.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "solspace/core/box.hpp"
#include "solspace/core/problem.hpp"
#include "solspace/models/evaluator.hpp"
#include "solspace/sampling/sampling.hpp"

namespace solspace {

struct RetainedSpace {
  std::size_t space_samples = 0;
  std::size_t space_good = 0;          // good designs among the space samples
  std::size_t space_good_inside = 0;   // of those, inside the box
  double space_good_fraction = 0.0;
  double box_good_fraction = 0.0;      // from the box's own sample
  double volume_fraction = 0.0;
  double share = 0.0;                  // the ratio estimate; NaN when no space sample is good
  double direct_share = 0.0;           // space_good_inside / space_good; NaN when no space sample is good
  std::size_t evaluations = 0;
  std::vector<std::string> fixed_variables;  // held at the box's value in the space sample too
};

// Design-space samples for the estimate where `solspace box`, `solspace
// verify` or the box step are not told otherwise.
inline constexpr std::size_t kDefaultSpaceSamples = 2000;

// `box_good_fraction`: the good fraction of a uniform sample in the box (the
// purity sample or a verification sample).
RetainedSpace estimate_retained_space(const Problem& problem, Evaluator& evaluator, const Box& box,
                                      double box_good_fraction, std::size_t samples, std::uint64_t seed,
                                      SamplingMethod method = SamplingMethod::sobol);

}  // namespace solspace
