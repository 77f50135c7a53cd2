#pragma once
// Rebalancing a certified box: the trims leave every critical face tight, but
// not necessarily in the best proportion (a face may be tight only because
// another one sits too far out). The critical points the worst-case searches
// found, each with the slope of its margin, give a linear model of how the
// margins change when faces move; the box that maximises the size measure
// under that model, within a trust region, is the next candidate. The caller
// certifies the candidate (and keeps it only when it is larger), so the model
// needs to point the way, not to be exact.
#include <cstddef>
#include <optional>
#include <vector>

#include "solspace/box/trim.hpp"
#include "solspace/core/box.hpp"

namespace solspace {

// Where a critical point sits in each variable: on a face (it moves with the
// face) or inside (it stays where it is).
enum class FaceSide : char { inside = 0, lower = 1, upper = 2 };

struct CriticalPoint {
  std::vector<double> design;
  std::vector<FaceSide> sides;  // per variable
  double margin = 0.0;          // of its worst requirement
  std::vector<double> slope;    // of that margin, per variable
};

// The sides of `design` on `box` (on a face within kOnFaceTolerance of the width).
std::vector<FaceSide> face_sides(const Box& box, const std::vector<double>& design);

// The linearised margin of `point` when the box becomes `candidate`: the point
// moves with the faces it lies on.
double linearised_margin(const CriticalPoint& point, const Box& candidate);

// Maximises the weighted log size over the 2d bounds of `box` subject to the
// linearised margins of `points` >= 0, each face moving at most `trust` x its
// width, inside `space`, respecting minimum widths and frozen variables
// (NLopt SLSQP). nullopt when the predicted gain in the size measure is below
// `min_gain` (per unit weight) or the subproblem has no solution.
std::optional<Box> rebalance_box(const Box& box, const Box& space, const std::vector<CriticalPoint>& points,
                                 const TrimSettings& settings, double trust, double min_gain = 1e-4);

}  // namespace solspace
