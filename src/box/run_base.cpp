#include "solspace/box/run_base.hpp"

#include <fmt/format.h>

#include "solspace/core/clock.hpp"
#include "solspace/core/error.hpp"

namespace solspace {

BoxRunBase::BoxRunBase(const Problem& problem, Evaluator& evaluator, const BoxOptions& options)
    : problem_(problem),
      evaluator_(evaluator),
      options_(options),
      dims_(problem.dims()),
      archive_(problem.dims(), problem.requirements.size()),
      evaluations_before_(evaluator.evaluations()),
      space_(problem.design_space()) {
  trim_settings_.method = options.trim;
  trim_settings_.weights.assign(dims_, 1.0);
  trim_settings_.min_widths.assign(dims_, 0.0);
  trim_settings_.frozen.assign(dims_, false);
  for (const auto& [name, v] : options.fixed) {
    const std::size_t i = *problem.variable_index(name);
    space_.set(i, v, v);
    trim_settings_.frozen[i] = true;
  }
  for (std::size_t i = 0; i < dims_; ++i) free_dims_ += space_.width(i) > 0.0;
  for (const auto& [name, w] : options.min_widths) trim_settings_.min_widths[*problem.variable_index(name)] = w;
  for (const auto& [name, w] : options.weights) trim_settings_.weights[*problem.variable_index(name)] = w;
}

Box BoxRunBase::clip_start_box(const Box& start_box) const {
  if (start_box.dims() != dims_) throw InputError(fmt::format("start box: {} variables, the problem has {}", start_box.dims(), dims_));
  Box b = start_box.intersection(space_);
  for (std::size_t i = 0; i < dims_; ++i)
    if (space_.width(i) == 0.0) b.set(i, space_.lower(i), space_.upper(i));
  if (!b.is_valid()) throw InputError("start box: it does not overlap the design space");
  return b;
}

void BoxRunBase::complete(BoxResult& result, const Box& box, std::size_t budget, std::size_t batch) const {
  result.problem = problem_.name;
  for (const auto& q : problem_.requirements) result.requirement_ids.push_back(q.id);
  result.box = box.dims() ? box : space_;
  result.design_space = problem_.design_space();
  result.volume_fraction = result.box.volume_fraction(space_);
  result.evaluations = used();
  result.budget = budget;
  result.samples_per_iteration = batch;
  result.seconds = seconds_since(started_);
}

}  // namespace solspace
