#include "solspace/box/retained.hpp"

#include <algorithm>
#include <limits>

#include "solspace/core/classification.hpp"

namespace solspace {

RetainedSpace estimate_retained_space(const Problem& problem, Evaluator& evaluator, const Box& box,
                                      double box_good_fraction, std::size_t samples, std::uint64_t seed,
                                      SamplingMethod method) {
  RetainedSpace r;
  // A variable the box holds at one value is fixed: the share is then of the
  // good designs in the slice of the design space at that value, since no
  // sample of the whole space would land on it.
  Box space = problem.design_space();
  for (std::size_t i = 0; i < space.dims(); ++i)
    if (box.width(i) == 0.0 && space.width(i) > 0.0) {
      space.set(i, box.lower(i), box.lower(i));
      r.fixed_variables.push_back(problem.variables[i].name);
    }
  r.space_samples = samples;
  r.box_good_fraction = box_good_fraction;
  r.volume_fraction = box.volume_fraction(space);
  if (samples > 0) {
    const Matrix x = sample_box(method, space, samples, seed);
    const ClassifiedBatch c = classify(problem, evaluator.evaluate(x));
    r.evaluations = samples;
    for (std::size_t i = 0; i < samples; ++i) {
      if (!c.good(i)) continue;
      ++r.space_good;
      if (box.contains(row_span(x, static_cast<Eigen::Index>(i)))) ++r.space_good_inside;
    }
  }
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  r.space_good_fraction = samples ? static_cast<double>(r.space_good) / static_cast<double>(samples) : nan;
  // Sampling noise can push the ratio above 1 for boxes holding most good designs.
  r.share = r.space_good ? std::min(1.0, box_good_fraction * r.volume_fraction / r.space_good_fraction) : nan;
  r.direct_share = r.space_good ? static_cast<double>(r.space_good_inside) / static_cast<double>(r.space_good) : nan;
  return r;
}

}  // namespace solspace
