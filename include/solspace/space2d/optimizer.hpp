#pragma once
// The two-dimensional solution-space optimiser: from a solution box, polygons
// for the grouped pairs and intervals for the other variables grow and are
// trimmed together, with the box optimiser's phases and statements:
//
//   explore      grow every interval and move every polygon vertex outward,
//                sample the grown space, trim it against the bad samples (for
//                each, the cut that loses the fewest good samples: an interval
//                end, or a half-plane through the point across a polygon)
//   consolidate  no growth: sample and trim until a batch is clean (certified)
//                or the purity statement holds (probabilistic)
//   certify      (certified mode) search the space for its worst design; cut
//                it off and search again until none is found
//   statement    a fresh uniform sample of the final space: the Beta purity statement
//
// Polygons are convex (or simple, with convex = false), with at most max_vertices vertices, and are handled in
// the unit square of their pair's design-space ranges, so that "outward" and
// "cut" do not depend on the variables' units. docs/solution-spaces-2d.md.
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <map>

#include "solspace/box/archive.hpp"
#include "solspace/box/optimizer.hpp"
#include "solspace/box/options.hpp"
#include "solspace/box/purity.hpp"
#include "solspace/box/worst_case.hpp"
#include "solspace/core/box.hpp"
#include "solspace/core/problem.hpp"
#include "solspace/models/evaluator.hpp"
#include "solspace/space2d/space.hpp"

namespace solspace {

struct Space2dOptions {
  // Mode (certified or probabilistic), seed, budget (0: 3000 + 1000 d), samples
  // per iteration, growth rates, target good fraction, purity statement and
  // worst-case settings; fixed variables keep their start interval.
  BoxOptions box;
  std::size_t max_vertices = 16;
  // false: the polygons may become simple non-convex ones (growth without the
  // convex hull, notches and half-plane pieces in trimming, ear removal for
  // the vertex limit); docs/solution-spaces-2d.md.
  bool convex = true;
  // The first growth step (unit coordinates): smaller than the box optimiser's,
  // since the space starts from a box that is already as large as a box gets.
  double initial_growth_rate = 0.01;
  // false: no exploration and consolidation; the start box (certified) is
  // certified again as a space and only refined, so every accepted move
  // keeps the space free of violations the quick search finds.
  bool explore = true;
  // Certified mode: a violation found by the search is cut off this share of
  // its distance to the polygon's centroid (or of the interval's width) inward.
  double violation_push = 0.02;
};

struct Space2dResult {
  ProductSpace space;
  Box start_box;
  double volume_fraction = 0.0;        // of the space, over the design space
  double start_volume_fraction = 0.0;  // of the start box
  PurityStatement purity;
  WorstCaseResult worst_case;  // certified: the last search; probabilistic: the worst design of the statement's sample
  BoxMode mode = BoxMode::certified;
  bool certified = false;
  bool converged = false;
  std::string message;
  std::vector<BoxIteration> history;
  std::size_t sample_trims = 0, violation_trims = 0, rollbacks = 0, searches = 0;
  std::size_t evaluations = 0, budget = 0;
  double seconds = 0.0;
};

// `start_box`: the box optimiser's result (or any good box). Throws InputError
// for frugal mode, a pair naming a fixed variable, or invalid options.
Space2dResult optimize_space2d(const Problem& problem, Evaluator& evaluator, const SpaceGroupSettings& groups,
                               const Space2dOptions& options, const Box& start_box);

// The worst-case search in a product space: the corners of the product (each
// polygon's vertices times the intervals' ends; all of them up to
// options.max_corners, otherwise random ones followed by a descent that
// changes one vertex or end at a time), each edge's midpoint, the centre, then
// local searches over (perimeter share, radial share) per polygon and the
// intervals. A non-convex polygon (not is_convex()) is searched in the
// triangle of its ear-clipping triangulation that holds the seed's point,
// with every triangle's centroid a seed, since the segment from its centroid
// may leave it. For a convex space and margins that are concave (linear,
// distances to a ball's centre) the worst design is a corner; otherwise the
// local searches look inside. Deterministic for a given seed. `critical`
// holds the violating designs examined (at most 1024), in the order found.
// Designs a sequence of searches has evaluated: a search on a slightly
// changed space (the refinement's trial moves) evaluates only the corners
// and edge midpoints that moved. Keyed by the exact design.
struct SearchMemo {
  explicit SearchMemo(const Problem& problem) : archive(problem.dims(), problem.requirements.size()) {}
  DesignArchive archive;
  std::map<std::vector<double>, std::size_t> index;
};

// A part of the space that moved (a refinement's trial): the corners searched
// all contain it. Each listed variable is held at the corner value nearest
// its value here: an interval at its nearer end, a polygon (both of its
// variables listed) at its nearest vertex. The other corner choices are
// enumerated or drawn as usual, and the descent leaves the held ones alone.
using CornerFocus = std::vector<std::pair<std::size_t, double>>;

WorstCaseResult find_worst_in_space(const Problem& problem, Evaluator& evaluator, const ProductSpace& space,
                                    const WorstCaseOptions& options,
                                    std::size_t budget = std::numeric_limits<std::size_t>::max(), SearchMemo* memo = nullptr,
                                    const CornerFocus& focus = {});

// The result as a space file: the box file's main fields plus "groups".
nlohmann::ordered_json space2d_json(const Problem& problem, const Space2dResult& result, const Space2dOptions& options);

}  // namespace solspace
