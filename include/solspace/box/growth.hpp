#pragma once
// Growth of the box in the exploration phase, and the adaptation of the
// growth rate towards a target good fraction.
#include <cstddef>
#include <vector>

#include "solspace/core/box.hpp"

namespace solspace {

struct GrowthSettings {
  double min_rate = 1e-3;
  double max_rate = 0.5;
  double target_good_fraction = 0.8;
};

// Each face of every variable not frozen moves out by rate x that variable's
// width in `space`; the result is clipped to `space`.
Box grow_box(const Box& box, const Box& space, double rate, const std::vector<bool>& frozen = {});

// The next growth rate after an iteration whose grown box had `good` of
// `samples` designs good. For small rates the bad fraction grows in
// proportion to the rate, so the rate is scaled by the square root (damping
// against sampling noise) of target-bad / observed-bad; the observed bad
// fraction is regularised as (bad + 1/2) / (samples + 1), so that an all-good
// iteration still gives a finite, bounded step. The factor is limited to
// [1/2, 2] per iteration, the rate to [min_rate, max_rate].
double adapt_growth_rate(double rate, std::size_t good, std::size_t samples, const GrowthSettings& settings);

}  // namespace solspace
