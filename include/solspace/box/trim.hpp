#pragma once
// Trimming a box: the step that removes bad designs from it.
//
// trim_box() excludes every bad sample by cuts (one face of one variable moved
// to the sample's coordinate) while keeping as many good samples, then as
// much volume, as possible. A bad sample on a face counts as excluded (the
// face is open towards it; it has measure zero).
//
// trim_against_violation() shrinks a box against one bad design found by the
// worst-case search, using the margin's slope there: the faces the design
// lies on move inward together, each as far as buys the most margin per
// volume lost, until the linearised margin at the moved point is positive.
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "solspace/box/options.hpp"
#include "solspace/core/box.hpp"
#include "solspace/core/matrix.hpp"

namespace solspace {

// Per-variable settings shared by the trims.
struct TrimSettings {
  TrimMethod method = TrimMethod::best;
  std::vector<double> weights;     // size measure weights (empty: all 1)
  std::vector<double> min_widths;  // no cut makes a width smaller (empty: 0)
  std::vector<bool> frozen;        // variables whose interval must not change (empty: none)

  double weight(std::size_t i) const { return weights.empty() ? 1.0 : weights[i]; }
  double min_width(std::size_t i) const { return min_widths.empty() ? 0.0 : min_widths[i]; }
  bool is_frozen(std::size_t i) const { return !frozen.empty() && frozen[i]; }
};

struct TrimResult {
  Box box;
  std::size_t good_kept = 0;
  std::size_t good_lost = 0;
  std::size_t bad_excluded = 0;
  std::size_t bad_remaining = 0;  // bad samples no allowed cut could exclude
  std::size_t cuts = 0;
};

// `good` and `bad` hold one design per row. Good designs outside `box` are
// ignored; bad designs outside its interior need no cut.
TrimResult trim_box(const Box& box, const Matrix& good, const Matrix& bad, const TrimSettings& settings);

// The weighted log size sum_i w_i log(width_i), up to a constant.
double weighted_log_size(const Box& box, const TrimSettings& settings);

struct ViolationTrim {
  Box box;
  bool by_slope = false;  // false: one cut through the point instead
};

// `point` violates with normalised margin `margin` < 0 and `gradient` is the
// slope of that margin at the point. The new box lies inside `box` and aims at
// a linearised margin of -margin * overshoot above zero at the moved point.
// A point inside the box in some variables can also be cut out there (one
// face moved past the point by the linearised distance to the needed margin);
// the option that keeps more volume wins. nullopt
// when no allowed move can exclude the point.
std::optional<ViolationTrim> trim_against_violation(const Box& box, std::span<const double> point, double margin,
                                                    std::span<const double> gradient, const TrimSettings& settings,
                                                    double overshoot = 0.1);

// Tolerance, relative to the width, within which a point counts as lying on a face.
inline constexpr double kOnFaceTolerance = 1e-6;
// trim_against_violation() treats a point within this share of the width
// from a face as lying on it (a cut there would exclude almost nothing).
inline constexpr double kInteriorTolerance = 0.01;

}  // namespace solspace
