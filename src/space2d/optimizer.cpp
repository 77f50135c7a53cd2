#include "solspace/space2d/optimizer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include <fmt/format.h>

#include "../box/local_search.hpp"
#include "solspace/box/archive.hpp"
#include "solspace/box/outputs.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/json.hpp"

namespace solspace {
namespace {

constexpr std::uint64_t kExploreStream = 101;
constexpr std::uint64_t kConsolidateStream = 102;
constexpr std::uint64_t kSearchStream = 103;
constexpr std::uint64_t kStatementStream = 104;
constexpr double kCutGap = 1e-9;            // in unit coordinates: a cut leaves the bad point just outside
constexpr double kSlopeOvershoot = 0.1;     // a slope cut aims at a linearised margin of 0.1 x |violation| above zero
constexpr std::size_t kGreedyCandidates = 64;  // bad points whose cuts a greedy trim step compares
constexpr std::size_t kCleanBatches = 3;    // certified consolidation: clean batches in a row
constexpr std::size_t kMaxIdleSearches = 3;  // certification: violating searches in a row that evaluated nothing
constexpr double kRefineStep = 0.01;        // the refinement's first move (unit coordinates)

// The design space's unit cube and back: polygons and intervals are grown and
// cut there, so that directions do not depend on the variables' units.
struct UnitMap {
  Box space;
  double to_unit(std::size_t i, double x) const { return space.width(i) > 0 ? (x - space.lower(i)) / space.width(i) : 0.0; }
  double from_unit(std::size_t i, double u) const { return space.lower(i) + u * space.width(i); }
  ProductSpace to_unit(const ProductSpace& s) const {
    ProductSpace u = s;
    for (std::size_t i = 0; i < s.dims(); ++i) u.box.set(i, to_unit(i, s.box.lower(i)), to_unit(i, s.box.upper(i)));
    for (auto& g : u.groups)
      for (Point2& v : g.polygon) v = {to_unit(g.x, v.x), to_unit(g.y, v.y)};
    return u;
  }
  ProductSpace from_unit(const ProductSpace& s) const {
    ProductSpace p = s;
    for (std::size_t i = 0; i < s.dims(); ++i) p.box.set(i, from_unit(i, s.box.lower(i)), from_unit(i, s.box.upper(i)));
    for (auto& g : p.groups)
      for (Point2& v : g.polygon) v = {from_unit(g.x, v.x), from_unit(g.y, v.y)};
    return p;
  }
  Matrix from_unit(const Matrix& u) const {
    Matrix x = u;
    for (Eigen::Index r = 0; r < x.rows(); ++r)
      for (Eigen::Index c = 0; c < x.cols(); ++c) x(r, c) = from_unit(static_cast<std::size_t>(c), u(r, c));
    return x;
  }
};

using Point = std::vector<double>;

// The size of a space in unit coordinates: interval widths times polygon areas (free variables only).
double unit_volume(const ProductSpace& s, const std::vector<bool>& free_interval) {
  double v = 1.0;
  for (const auto& g : s.groups) v *= polygon_area(g.polygon);
  for (std::size_t i = 0; i < s.dims(); ++i)
    if (free_interval[i]) v *= s.box.width(i);
  return v;
}

// One way to exclude a point: an interval end, or a half-plane across a
// polygon. A non-convex polygon's cuts carry the polygon they leave (`shape`,
// empty when the cut is not valid), and it has two more: a notch from an
// edge, and a vertex pulled inward.
struct Cut {
  bool interval = true;
  std::size_t index = 0;  // variable (interval) or group
  bool upper = false;     // interval: the upper end moves
  double value = 0.0;     // interval: the new end; polygon: the offset of n . x <= offset
  Point2 normal;
  bool simple = false;  // non-convex: `shape` is the polygon left
  Polygon shape{};
  bool by_shape = false;  // what `shape` does not hold is removed too (pieces of a half-plane, a pulled vertex)
  bool notch = false;     // the triangle `cutout` (edge a-b, apex c) is removed
  Triangle2 cutout{};
  bool removes(std::span<const double> u, const ProductSpace& s) const {
    if (interval) return upper ? u[index] > value : u[index] < value;
    const auto& g = s.groups[index];
    const Point2 q{u[g.x], u[g.y]};
    if (notch) return in_cutout(q);
    if (normal.x * q.x + normal.y * q.y > value) return true;
    return by_shape && !polygon_contains(shape, q);
  }
  // Inside the notch's triangle or on its edge (which the notch leaves outside).
  bool in_cutout(Point2 q) const {
    const double base = std::hypot(cutout.b.x - cutout.a.x, cutout.b.y - cutout.a.y);  // q on the edge may round to its far side
    return cross(cutout.a, cutout.b, q) >= -kCutGap * base && cross(cutout.b, cutout.c, q) > 0 && cross(cutout.c, cutout.a, q) > 0;
  }
};

class Trimmer {
 public:
  Trimmer(std::vector<bool> free_interval, std::size_t max_vertices, bool convex)
      : free_(std::move(free_interval)), max_vertices_(max_vertices), convex_(convex) {}

  // The cuts that exclude `p` (unit coordinates): each free interval's lower
  // or upper end, and per polygon half-planes normal to the direction from the
  // centroid and to each edge; they pass `push` (a share of the width, or of
  // the distance beyond the centroid) inside p.
  std::vector<Cut> cuts_through(const ProductSpace& s, std::span<const double> p, double push) const {
    std::vector<Cut> cuts;
    for (std::size_t i = 0; i < s.dims(); ++i) {
      if (!free_[i]) continue;
      const double lo = s.box.lower(i), hi = s.box.upper(i), gap = std::max(push * (hi - lo), kCutGap);
      if (p[i] + gap < hi) cuts.push_back({true, i, false, std::max(p[i] + gap, lo), {}});
      if (p[i] - gap > lo) cuts.push_back({true, i, true, std::min(p[i] - gap, hi), {}});
    }
    for (std::size_t k = 0; k < s.groups.size(); ++k) {
      const Polygon& poly = s.groups[k].polygon;
      const Point2 q{p[s.groups[k].x], p[s.groups[k].y]}, c = polygon_centroid(poly);
      std::vector<Point2> normals;
      const double r = std::hypot(q.x - c.x, q.y - c.y);
      if (r > 0) normals.push_back({(q.x - c.x) / r, (q.y - c.y) / r});
      for (std::size_t e = 0; e < poly.size(); ++e) normals.push_back(edge_normal(poly, e));
      for (const Point2& n : normals) {
        const double depth = n.x * (q.x - c.x) + n.y * (q.y - c.y);  // how far q lies beyond the centroid along n
        if (!(depth > 0)) continue;
        cuts.push_back({false, k, false, n.x * q.x + n.y * q.y - std::max(push * depth, kCutGap), n});
      }
      if (!convex_) {
        // Inward: along the vertex's bisector when q is a vertex, else away from the nearest edge.
        const double gap = std::max(push * r, kCutGap);
        const std::size_t v = vertex_at(poly, q, kCutGap);
        const Point2 n = v < poly.size() ? vertex_normal(poly, v) : edge_normal(poly, nearest_edge(poly, q));
        add_local_cut(cuts, poly, k, q, {q.x - gap * n.x, q.y - gap * n.y});
      }
    }
    if (convex_) return cuts;
    return simple_cuts(s, std::move(cuts));
  }

  // The cuts against a violation at `p` (unit coordinates) with normalised
  // margin `margin` < 0 and slope `gradient` (per unit coordinate): the line
  // (or interval end) where the linearised margin reaches -margin x overshoot,
  // across one polygon or interval. For a concave margin (a ball) the cut is
  // a tangent and leaves the good region whole.
  std::vector<Cut> slope_cuts(const ProductSpace& s, std::span<const double> p, double margin, std::span<const double> gradient,
                              double overshoot) const {
    const double need = -margin * (1.0 + overshoot);
    std::vector<Cut> cuts;
    for (std::size_t i = 0; i < s.dims(); ++i) {
      if (!free_[i] || gradient[i] == 0.0) continue;
      const double d = need / std::fabs(gradient[i]);
      if (gradient[i] > 0 && p[i] + d > s.box.lower(i) && p[i] + d < s.box.upper(i)) cuts.push_back({true, i, false, p[i] + d, {}});
      if (gradient[i] < 0 && p[i] - d < s.box.upper(i) && p[i] - d > s.box.lower(i)) cuts.push_back({true, i, true, p[i] - d, {}});
    }
    for (std::size_t k = 0; k < s.groups.size(); ++k) {
      const auto& g = s.groups[k];
      const double gx = gradient[g.x], gy = gradient[g.y], l = std::hypot(gx, gy);
      if (!(l > 0)) continue;
      const Point2 n{-gx / l, -gy / l};
      cuts.push_back({false, k, false, n.x * p[g.x] + n.y * p[g.y] - need / l, n});
      if (!convex_) {  // the same target point, reached by a notch or a pulled vertex
        const Point2 q{p[g.x], p[g.y]};
        add_local_cut(cuts, g.polygon, k, q, {q.x - need / l * n.x, q.y - need / l * n.y});
      }
    }
    if (convex_) return cuts;
    return simple_cuts(s, std::move(cuts));
  }

  // Applies the cut that loses the fewest of `good` per point of `bad` it
  // excludes (then keeps the most volume), and drops the points it removes
  // from both; false when no cut leaves a space. A cut that excludes none of
  // `bad` counts as excluding one (its own point).
  bool take_best(ProductSpace& s, const std::vector<Cut>& cuts, std::vector<Point>& good, std::vector<Point>& bad) const {
    std::size_t best = cuts.size();
    double best_score = 0.0, best_volume = -1.0;
    ProductSpace best_space;
    for (std::size_t c = 0; c < cuts.size(); ++c) {
      std::size_t lost = 0, excluded = 0;
      for (const Point& g : good) lost += cuts[c].removes(g, s) ? 1 : 0;
      for (const Point& b : bad) excluded += cuts[c].removes(b, s) ? 1 : 0;
      const double score = static_cast<double>(lost) / static_cast<double>(std::max<std::size_t>(excluded, 1));
      if (best < cuts.size() && score > best_score) continue;
      ProductSpace t = apply(s, cuts[c]);
      const double v = unit_volume(t, free_);
      if (!(v > 0)) continue;
      if (best == cuts.size() || score < best_score || v > best_volume)
        best = c, best_score = score, best_volume = v, best_space = std::move(t);
    }
    if (best == cuts.size()) return false;
    s = std::move(best_space);
    std::erase_if(good, [&](const Point& g) { return !s.contains(g); });
    std::erase_if(bad, [&](const Point& b) { return !s.contains(b); });
    return true;
  }

  // Greedy trimming: while bad points lie inside, the cut through one of them
  // that loses the fewest good points per bad point excluded. Returns the cuts made.
  std::size_t trim_greedy(ProductSpace& s, std::vector<Point>& good, std::vector<Point>& bad) const {
    std::size_t made = 0;
    while (!bad.empty()) {
      std::vector<Cut> cuts;
      const std::size_t step = std::max<std::size_t>(1, bad.size() / kGreedyCandidates);
      for (std::size_t i = 0; i < bad.size(); i += step) {
        auto c = cuts_through(s, bad[i], 0.0);
        cuts.insert(cuts.end(), c.begin(), c.end());
      }
      const std::size_t before = bad.size();
      if (!take_best(s, cuts, good, bad)) break;
      ++made;
      if (bad.size() == before) break;  // no progress: cannot happen for a cut through a bad point, but never loop
    }
    return made;
  }

  ProductSpace apply(const ProductSpace& s, const Cut& c) const {
    ProductSpace t = s;
    if (c.interval) {
      if (c.upper) t.box.set_upper(c.index, c.value);
      else t.box.set_lower(c.index, c.value);
      return t;
    }
    auto& g = t.groups[c.index];
    g.polygon = c.simple ? limit_vertices_simple(c.shape, max_vertices_)
                         : limit_vertices(clip_half_plane(g.polygon, c.normal, c.value), max_vertices_);
    t.update_bounds();
    return t;
  }

  const std::vector<bool>& free_intervals() const { return free_; }

 private:
  // A cut of a non-convex polygon that leaves its far parts alone: when q is
  // a vertex, the vertex pulled to `to`; otherwise a notch from the edge
  // nearest to q to the apex `to`. Added when the polygon stays simple and q
  // falls outside it.
  static void add_local_cut(std::vector<Cut>& cuts, const Polygon& poly, std::size_t k, Point2 q, Point2 to) {
    Cut c{false, k, false, 0.0, {}};
    c.simple = true;
    if (const std::size_t v = vertex_at(poly, q, kCutGap); v < poly.size()) {
      c.by_shape = true;
      c.shape = pull_vertex(poly, v, to);
      if (c.shape.empty() || polygon_contains(c.shape, q)) return;
    } else {
      c.notch = true;
      const std::size_t e = nearest_edge(poly, q);
      c.cutout = {poly[e], poly[(e + 1) % poly.size()], to};
      if (!c.in_cutout(q)) return;
      c.shape = notch(poly, e, to);
      if (c.shape.empty()) return;
    }
    cuts.push_back(std::move(c));
  }

  // The half-plane cuts of a non-convex polygon as simple polygons: the
  // largest connected piece when Sutherland-Hodgman would join several.
  static std::vector<Cut> simple_cuts(const ProductSpace& s, std::vector<Cut> cuts) {
    for (Cut& c : cuts) {
      if (c.interval || c.simple) continue;
      c.simple = true;
      std::vector<Polygon> pieces = clip_half_plane_pieces(s.groups[c.index].polygon, c.normal, c.value);
      c.by_shape = pieces.size() > 1;
      for (Polygon& p : pieces)
        if (polygon_area(p) > polygon_area(c.shape)) c.shape = std::move(p);
    }
    return cuts;
  }

  std::vector<bool> free_;
  std::size_t max_vertices_;
  bool convex_;
};

// A convex polygon clipped to the unit square, with at most max_vertices vertices.
Polygon inside_unit_square(Polygon h, std::size_t max_vertices) {
  h = clip_half_plane(h, {-1, 0}, 0.0);
  h = clip_half_plane(h, {1, 0}, 1.0);
  h = clip_half_plane(h, {0, -1}, 0.0);
  h = clip_half_plane(h, {0, 1}, 1.0);
  return limit_vertices(h, max_vertices);
}

// Vertex v of `p` moved `step` outward along its bisector (unit coordinates).
Point2 moved_out(const Polygon& p, std::size_t v, double step) {
  const Point2 b = vertex_normal(p, v);
  return {p[v].x + step * b.x, p[v].y + step * b.y};
}

// A simple polygon's vertices moved `step` outward along their bisectors (as
// given by `p`), one after the other, inside the unit square, without the
// convex hull: a move that would make the polygon cross itself is halved or
// refused (polygon.hpp, move_vertices_simple()).
Polygon move_simple(const Polygon& p, const std::vector<std::size_t>& vertices, double step, std::size_t max_vertices) {
  std::vector<Point2> targets = p;
  for (std::size_t i : vertices) targets[i] = moved_out(p, i, step);
  return limit_vertices_simple(move_vertices_simple(p, targets, {0, 0}, {1, 1}), max_vertices);
}

// Grows every free interval by `rate` on both sides and moves every polygon
// vertex `rate` outward along its bisector, inside the unit cube.
ProductSpace grow(const ProductSpace& s, double rate, const std::vector<bool>& free_interval, std::size_t max_vertices, bool convex) {
  ProductSpace t = s;
  for (std::size_t i = 0; i < s.dims(); ++i)
    if (free_interval[i]) t.box.set(i, std::max(0.0, s.box.lower(i) - rate), std::min(1.0, s.box.upper(i) + rate));
  for (auto& g : t.groups) {
    const Polygon p = subdivide_to(g.polygon, max_vertices);
    if (!convex) {
      std::vector<std::size_t> all(p.size());
      for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
      g.polygon = move_simple(p, all, rate, max_vertices);
      continue;
    }
    std::vector<Point2> moved;
    for (std::size_t i = 0; i < p.size(); ++i) moved.push_back(moved_out(p, i, rate));
    g.polygon = inside_unit_square(convex_hull(moved), max_vertices);
  }
  t.update_bounds();
  return t;
}

// Vertex v of a convex polygon moved `step` outward along its bisector; the
// convex hull, inside the unit square, with at most max_vertices vertices.
// Non-convex: the polygon with the vertex moved, while it stays simple.
Polygon move_vertex(const Polygon& p, std::size_t v, double step, std::size_t max_vertices, bool convex) {
  if (!convex) return move_simple(p, {v}, step, max_vertices);
  Polygon q = p;
  q[v] = moved_out(p, v, step);
  return inside_unit_square(convex_hull(q), max_vertices);
}

class Run {
 public:
  Run(const Problem& problem, Evaluator& evaluator, const SpaceGroupSettings& groups, const Space2dOptions& o, const Box& start)
      : problem_(problem), ev_(evaluator), o_(o), map_{problem.design_space()},
        archive_(problem.dims(), problem.requirements.size()), trimmer_(free_intervals(problem, groups, start, o), o.max_vertices, o.convex) {
    r_.mode = o.box.mode;
    r_.start_box = start.clipped_to(problem.design_space());
    r_.budget = o.box.budget_for(problem.dims());
    n_ = o.box.samples_for(problem.dims());
    space_ = map_.to_unit(space_from_box(r_.start_box, groups.pairs));
    for (auto& g : space_.groups) g.polygon = subdivide_to(g.polygon, o.max_vertices);
  }

  Space2dResult run() {
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t e0 = ev_.evaluations();
    if (o_.explore) {
      explore();
      consolidate();
    }
    if (certifies(o_.box.mode)) certify_and_state();
    else state_from_consolidation();
    r_.space = map_.from_unit(space_);
    r_.volume_fraction = r_.space.volume_fraction(problem_.design_space());
    r_.start_volume_fraction = space_from_box(r_.start_box, {}).volume_fraction(problem_.design_space());
    r_.evaluations = ev_.evaluations() - e0;
    r_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return std::move(r_);
  }

 private:
  static std::vector<bool> free_intervals(const Problem& p, const SpaceGroupSettings& groups, const Box& start, const Space2dOptions& o) {
    if (o.box.mode == BoxMode::frugal) throw InputError("mode: the 2-D solution space supports certified and probabilistic, not frugal");
    std::vector<bool> f(p.dims(), true);
    const Box space = p.design_space();
    for (std::size_t i = 0; i < p.dims(); ++i)
      f[i] = space.width(i) > 0 && start.width(i) > 0 && !o.box.fixed.count(p.variables[i].name);
    for (const auto& [a, b] : groups.pairs) {
      for (std::size_t i : {a, b}) {
        if (o.box.fixed.count(p.variables[i].name) || !(start.width(i) > 0))
          throw InputError(fmt::format("space.group: variable '{}' is fixed or has a zero-width start range; a group needs two free variables",
                                       p.variables[i].name));
        f[i] = false;
      }
    }
    return f;
  }

  std::size_t left() const { return r_.budget > ev_.evaluations() - e_start_ ? r_.budget - (ev_.evaluations() - e_start_) : 0; }

  // Samples the space, records good and bad points (unit coordinates); returns
  // the good fraction. Exploration may use a low-discrepancy sequence; the
  // samples behind a purity statement are independent uniform draws (Monte
  // Carlo), as the Beta posterior assumes and as the box optimiser draws them.
  double sample(const ProductSpace& s, std::size_t n, std::uint64_t seed, std::vector<Point>& bad_now,
                SamplingMethod method = SamplingMethod::monte_carlo) {
    const Matrix u = s.sample(method, n, seed);
    const std::size_t first = evaluate_into(problem_, ev_, map_.from_unit(u), archive_);
    std::size_t good = 0;
    for (Eigen::Index r = 0; r < u.rows(); ++r) {
      Point p(u.row(r).data(), u.row(r).data() + u.cols());
      if (archive_.good(first + static_cast<std::size_t>(r))) {
        ++good;
        good_.push_back(std::move(p));
      } else {
        bad_now.push_back(p);
        bad_.push_back(std::move(p));
      }
    }
    return n ? static_cast<double>(good) / static_cast<double>(n) : 0.0;
  }

  static std::vector<Point> inside(const ProductSpace& s, const std::vector<Point>& points) {
    std::vector<Point> in;
    for (const Point& q : points)
      if (s.contains(q)) in.push_back(q);
    return in;
  }

  // Trims against every remembered bad point still inside (greedy).
  std::size_t trim(ProductSpace& s) {
    std::vector<Point> good = inside(s, good_), bad = inside(s, bad_);
    const std::size_t cuts = trimmer_.trim_greedy(s, good, bad);
    r_.sample_trims += cuts;
    return cuts;
  }

  void record(BoxPhase phase, double good_fraction, double rate, std::size_t samples) {
    BoxIteration it;
    it.iteration = r_.history.size();
    it.phase = phase;
    it.volume_fraction = map_.from_unit(space_).volume_fraction(problem_.design_space());
    it.good_fraction = good_fraction;
    it.growth_rate = rate;
    it.samples = samples;
    it.evaluations = ev_.evaluations() - e_start_;
    r_.history.push_back(it);
    if (o_.box.on_iteration) o_.box.on_iteration(it);
  }

  void explore() {
    const auto& b = o_.box;
    const auto explore_budget = static_cast<std::size_t>(b.exploration_share * static_cast<double>(r_.budget));
    double rate = o_.initial_growth_rate;
    std::size_t stall = 0;
    double best_volume = unit_volume(space_, trimmer_.free_intervals());
    for (std::size_t it = 0; it < b.max_iterations && ev_.evaluations() - e_start_ + n_ <= explore_budget; ++it) {
      ProductSpace grown = grow(space_, rate, trimmer_.free_intervals(), o_.max_vertices, o_.convex);
      std::vector<Point> bad_now;
      const double gf = sample(grown, n_, derive_seed(b.seed, kExploreStream + 1000 * it), bad_now, b.exploration_sampling);
      if (gf < b.overshoot_fraction * b.target_good_fraction) {
        ++r_.rollbacks;
        rate = std::max(b.min_growth_rate, 0.5 * rate);
        record(BoxPhase::explore, gf, rate, n_);
        if (++stall >= b.stall_iterations && rate <= b.min_growth_rate) break;
        continue;
      }
      trim(grown);
      space_ = std::move(grown);
      rate = std::clamp(rate * (gf > b.target_good_fraction ? 1.5 : 0.7), b.min_growth_rate, b.max_growth_rate);
      record(BoxPhase::explore, gf, rate, n_);
      // Stalled: the space has not grown beyond the largest so far for stall_iterations iterations.
      const double d = static_cast<double>(problem_.dims()), v = unit_volume(space_, trimmer_.free_intervals());
      const double growth = std::pow(v / best_volume, 1.0 / d) - 1.0;
      best_volume = std::max(best_volume, v);
      stall = growth > b.stall_growth ? 0 : stall + 1;
      if (stall >= b.stall_iterations) break;
    }
  }

  // Certified mode: until kCleanBatches batches in a row hold no bad design
  // (a polygon's cut leaves more bad volume behind than a box face's, so one
  // clean batch, as the box optimiser asks, is too little), or a quarter of the
  // budget is spent. Probabilistic: until the statement holds on the batches
  // since the last trim.
  void consolidate() {
    const auto& b = o_.box;
    const std::size_t stop_at = ev_.evaluations() - e_start_ + r_.budget / 4;
    std::size_t clean = 0, good = 0, total = 0, tested = 1;
    for (std::size_t it = 0; it < b.max_iterations && left() >= n_; ++it) {
      std::vector<Point> bad_now;
      const double gf = sample(space_, n_, derive_seed(b.seed, kConsolidateStream + 1000 * it), bad_now);
      if (!bad_now.empty()) trim(space_);
      record(BoxPhase::consolidate, gf, 0.0, n_);
      if (!bad_now.empty()) {
        clean = good = total = 0;
        ++tested;
      } else {
        ++clean;
        good += n_;
        total += n_;
      }
      if (certifies(b.mode)) {
        if (clean >= kCleanBatches || ev_.evaluations() - e_start_ >= stop_at) return;
      } else {
        r_.purity = purity_statement(good, total, b.target_purity, b.confidence, tested);
        if (r_.purity.holds()) return;
      }
    }
  }

  void state_from_consolidation() {
    r_.converged = r_.purity.holds();
    if (!r_.converged) r_.message = "the purity statement does not hold within the budget";
  }

  void certify_and_state() {
    const auto& b = o_.box;
    for (std::size_t round = 0; round < 50; ++round) {
      // The k-th space tested must meet a higher level (purity.hpp, required_probability()).
      const std::size_t statement_n = samples_for_statement(b.target_purity, required_probability(b.confidence, round + 1));
      bool clean = certify(round, statement_n);
      if (clean && b.refine && !refined_) {
        refined_ = true;
        refine(statement_n);
        clean = certify(round, statement_n);  // the full search on the refined space
      }
      if (!clean) {
        r_.message = "the worst-case search did not end without a violation within the budget";
        return;
      }
      if (left() < statement_n) {
        r_.message = "no budget left for the purity statement's sample";
        return;
      }
      std::vector<Point> bad_now;
      const double gf = sample(space_, statement_n, derive_seed(b.seed, kStatementStream + round), bad_now);
      const auto good = static_cast<std::size_t>(std::lround(gf * static_cast<double>(statement_n)));
      r_.purity = purity_statement(good, statement_n, b.target_purity, b.confidence, round + 1);
      if (bad_now.empty() && r_.purity.holds()) {
        r_.certified = r_.converged = true;
        return;
      }
      trim(space_);  // the statement's sample found bad designs: cut them off, certify again
    }
    r_.message = "the purity statement did not hold after repeated certification";
  }

  // Searches and trims until a full search finds no violation; false when the budget ends first.
  bool certify(std::size_t round, std::size_t statement_n) {
    const auto& b = o_.box;
    bool clean = false;
    std::size_t idle = 0;  // violating searches in a row that evaluated nothing new (all from the memo)
    while (left() > statement_n) {
      WorstCaseOptions w = b.worst_case;
      w.seed = derive_seed(b.seed, kSearchStream + round * 7919 + r_.searches);
      ++r_.searches;
      r_.worst_case = find_worst_in_space(problem_, ev_, map_.from_unit(space_), w, left() - statement_n, &memo_);
      record(BoxPhase::certify, r_.worst_case.violates ? 0.0 : 1.0, 0.0, r_.worst_case.evaluations);
      if (!r_.worst_case.violates) {
        clean = !r_.worst_case.budget_exhausted;
        break;
      }
      // With the memo a search can cost nothing; the budget alone would not end a loop.
      idle = r_.worst_case.evaluations == 0 ? idle + 1 : 0;
      if (idle > kMaxIdleSearches) {
        r_.message = "the worst-case search kept finding violations the cuts did not remove";
        break;
      }
      Point p(problem_.dims());
      for (std::size_t i = 0; i < p.size(); ++i) p[i] = map_.to_unit(i, r_.worst_case.design[i]);
      std::vector<Point> good = inside(space_, good_);
      if (!exclude_violation(p, good)) break;
      ++r_.violation_trims;
      // A slope cut too thin to move the space in floating point leaves the
      // violation inside, and the next (memoised, free) search meets it
      // again: cut through the point itself instead.
      std::vector<Point> still{p};
      if (space_.contains(p) &&
          (!trimmer_.take_best(space_, trimmer_.cuts_through(space_, p, o_.violation_push), good, still) || space_.contains(p)))
        break;
    }
    return clean;
  }

  // Refinement: from the certified space, move each interval end and each
  // polygon vertex outward while a quick worst-case search on the moved space
  // finds no violation, halving the step when no move succeeds; and trade: an
  // interval's end (or both ends) moved inward, then the vertices outward,
  // kept when the volume grows. At most refine_share of the budget left.
  void refine(std::size_t statement_n) {
    const auto& b = o_.box;
    const std::size_t reserve = statement_n + b.worst_case.max_corners + 100;
    if (left() <= reserve) return;
    const std::size_t stop_left = left() - static_cast<std::size_t>(b.refine_share * static_cast<double>(left() - reserve));
    WorstCaseOptions quick = b.worst_case;
    quick.local_starts = 0;  // corners, edges and centre; the full search afterwards looks inside too
    quick.max_corners = std::min<std::size_t>(quick.max_corners, 64);
    // A trial is checked on the corners that hold the part it moved (an
    // interval's end, a polygon's vertex): random corners anywhere would
    // rarely contain it, and a growth they never see is cut back by the
    // certification afterwards, at a loss. One seed for every trial.
    auto feasible = [&](const ProductSpace& t, const CornerFocus& moved) {
      quick.seed = derive_seed(b.seed, kSearchStream + 100000);
      ++r_.searches;
      CornerFocus focus;
      for (const auto& [i, u] : moved) focus.emplace_back(i, map_.from_unit(i, u));
      const WorstCaseResult w =
          find_worst_in_space(problem_, ev_, map_.from_unit(t), quick, left() - std::min(left(), stop_left), &memo_, focus);
      return !w.violates && !w.budget_exhausted;
    };
    const auto& free = trimmer_.free_intervals();
    // `hold`: an interval that keeps its range (the one a trade moved inward).
    auto grow_all = [&](ProductSpace& s, double step, std::size_t hold) {
      bool any = false;
      for (std::size_t i = 0; i < s.dims() && left() > stop_left; ++i) {
        if (!free[i] || i == hold) continue;
        for (int end = 0; end < 2; ++end) {
          ProductSpace t = s;
          if (end == 0) t.box.set_lower(i, std::max(0.0, s.box.lower(i) - step));
          else t.box.set_upper(i, std::min(1.0, s.box.upper(i) + step));
          if (t.box == s.box || left() <= stop_left) continue;
          if (feasible(t, {{i, end == 0 ? t.box.lower(i) : t.box.upper(i)}})) s = std::move(t), any = true;
        }
      }
      for (std::size_t k = 0; k < s.groups.size(); ++k) {
        s.groups[k].polygon = subdivide_to(s.groups[k].polygon, o_.max_vertices);
        for (std::size_t v = 0; v < s.groups[k].polygon.size() && left() > stop_left; ++v) {
          ProductSpace t = s;
          const Polygon& p = s.groups[k].polygon;
          t.groups[k].polygon = move_vertex(p, v, step, o_.max_vertices, o_.convex);
          if (!(polygon_area(t.groups[k].polygon) > polygon_area(p))) continue;
          t.update_bounds();
          const Point2 to = moved_out(p, v, step);  // where move_vertex took it (its nearest vertex is held)
          const CornerFocus moved = {{s.groups[k].x, std::clamp(to.x, 0.0, 1.0)}, {s.groups[k].y, std::clamp(to.y, 0.0, 1.0)}};
          if (feasible(t, moved)) s = std::move(t), any = true;
        }
      }
      return any;
    };
    for (double step = kRefineStep; step >= kRefineStep / 8 && left() > stop_left;) {
      if (grow_all(space_, step, space_.dims())) continue;
      bool traded = false;
      for (std::size_t i = 0; i < space_.dims() && !traded && left() > stop_left && !space_.groups.empty(); ++i) {
        if (!free[i]) continue;
        for (int end = 0; end < 3 && !traded; ++end) {  // the lower end, the upper, both
          ProductSpace t = space_;
          if (end != 1) t.box.set_lower(i, space_.box.lower(i) + step);
          if (end != 0) t.box.set_upper(i, space_.box.upper(i) - step);
          if (!(t.box.width(i) > 0)) continue;
          grow_all(t, step, i);
          if (unit_volume(t, free) > unit_volume(space_, free)) space_ = std::move(t), traded = true;
        }
      }
      if (!traded) step /= 2;
      record(BoxPhase::refine, 1.0, step, 0);
    }
  }

  // By the margin's slope at the violation when it has one, else by a cut
  // through a point pushed inward; the cut that loses the fewest good points
  // per violating design of the search it excludes wins.
  bool exclude_violation(const Point& p, std::vector<Point>& good) {
    const WorstCaseResult& w = r_.worst_case;
    std::vector<Point> violating;
    for (const auto& e : w.critical) {
      if (!(e.worst_margin < 0.0)) continue;
      Point u(e.design.size());
      for (std::size_t i = 0; i < u.size(); ++i) u[i] = map_.to_unit(i, e.design[i]);
      violating.push_back(std::move(u));
    }
    if (!w.failed && o_.box.slope_trim) {
      std::vector<double> g = margin_slope(problem_, ev_, map_.from_unit(space_).box, w.design, w.margins, w.requirement);
      for (std::size_t i = 0; i < g.size(); ++i) g[i] *= map_.space.width(i);
      if (trimmer_.take_best(space_, trimmer_.slope_cuts(space_, p, w.worst_margin, g, kSlopeOvershoot), good, violating)) return true;
    }
    return trimmer_.take_best(space_, trimmer_.cuts_through(space_, p, o_.violation_push), good, violating);
  }

  const Problem& problem_;
  Evaluator& ev_;
  const Space2dOptions& o_;
  UnitMap map_;
  DesignArchive archive_;
  Trimmer trimmer_;
  Space2dResult r_;
  ProductSpace space_;
  std::vector<Point> good_, bad_;
  // Every search's designs (a deterministic model gives the same margins
  // again): a search after a cut or a refinement move pays only for the
  // corners and edges that changed.
  SearchMemo memo_{problem_};
  std::size_t n_ = 0;
  bool refined_ = false;
  std::size_t e_start_ = ev_.evaluations();
};

}  // namespace

Space2dResult optimize_space2d(const Problem& problem, Evaluator& evaluator, const SpaceGroupSettings& groups,
                               const Space2dOptions& options, const Box& start_box) {
  if (const auto e = options.box.Validate(problem)) throw InputError(e->text());
  if (options.max_vertices < 3) throw InputError("max_vertices: must be at least 3");
  if (start_box.dims() != problem.dims()) throw InputError("space2d: the start box does not match the problem's variables");
  const Problem tightened = with_margin_reserve(problem, options.box.margin_reserve);
  return Run(tightened, evaluator, groups, options, start_box).run();
}

nlohmann::ordered_json space2d_json(const Problem& problem, const Space2dResult& r, const Space2dOptions& o) {
  Json j;
  j["problem"] = problem.name;
  j["kind"] = "space2d";
  j["mode"] = std::string(to_string(r.mode));
  j["certified"] = r.certified;
  j["converged"] = r.converged;
  j["message"] = r.message;
  j["seed"] = o.box.seed;
  j["max_vertices"] = o.max_vertices;
  j["convex"] = o.convex;
  j["margin_reserve"] = o.box.margin_reserve;  // purity and worst_case are against the requirements tightened by it
  j["variables"] = box_variables_json(problem, r.space.box);
  j["groups"] = groups_json(problem, r.space);
  j["volume_fraction"] = r.volume_fraction;
  j["start_volume_fraction"] = r.start_volume_fraction;
  j["start_box"] = box_variables_json(problem, r.start_box);
  j["purity"] = purity_json(r.purity);
  j["worst_case"] = worst_case_json(problem, r.worst_case);
  j["evaluations"] = r.evaluations;
  j["budget"] = r.budget;
  j["sample_trims"] = r.sample_trims;
  j["violation_trims"] = r.violation_trims;
  j["searches"] = r.searches;
  j["seconds"] = r.seconds;
  Json h = Json::array();
  for (const auto& it : r.history)
    h.push_back(Json{{"iteration", it.iteration}, {"phase", std::string(to_string(it.phase))}, {"volume_fraction", it.volume_fraction},
                     {"good_fraction", it.good_fraction}, {"samples", it.samples}, {"evaluations", it.evaluations}});
  j["history"] = h;
  return j;
}

}  // namespace solspace
