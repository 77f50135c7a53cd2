#include "solspace/box/growth.hpp"

#include <algorithm>
#include <cmath>

namespace solspace {

Box grow_box(const Box& box, const Box& space, double rate, const std::vector<bool>& frozen) {
  Box grown = box;
  for (std::size_t i = 0; i < box.dims(); ++i) {
    if (!frozen.empty() && frozen[i]) continue;
    const double step = rate * space.width(i);
    grown.set(i, std::max(space.lower(i), box.lower(i) - step), std::min(space.upper(i), box.upper(i) + step));
  }
  return grown;
}

double adapt_growth_rate(double rate, std::size_t good, std::size_t samples, const GrowthSettings& s) {
  if (samples == 0) return rate;
  const double n = static_cast<double>(samples);
  const double observed_bad = (static_cast<double>(samples - good) + 0.5) / (n + 1.0);
  const double target_bad = 1.0 - s.target_good_fraction;
  const double factor = std::clamp(std::sqrt(target_bad / observed_bad), 0.5, 2.0);
  return std::clamp(rate * factor, s.min_rate, s.max_rate);
}

}  // namespace solspace
