// The worst-case search in a product space (space2d/optimizer.hpp).
#include <algorithm>
#include <cmath>
#include <array>
#include <optional>
#include <random>

#include "../box/local_search.hpp"
#include "solspace/box/archive.hpp"
#include "solspace/space2d/optimizer.hpp"

namespace solspace {
namespace {

// The violating designs a search reports (in `critical`), for the trim that follows.
constexpr std::size_t kMaxViolating = 1024;
constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

// Parameters in the unit cube: per free interval its share t, per convex
// polygon its perimeter share s and radial share rho (0: the centroid, 1: the
// boundary). The segment from the centroid does not reach every point of a
// non-convex polygon, so a local search places a non-convex polygon's point
// in one triangle of its triangulation, the one holding the seed's point:
// (u, v) in the unit square, u from the triangle's apex to the far side, v
// along it. Corners and edge midpoints are designs as for a convex polygon.
class SpaceSearch {
 public:
  SpaceSearch(const Problem& problem, Evaluator& evaluator, const ProductSpace& space, std::size_t budget, SearchMemo* memo)
      : problem_(problem), ev_(evaluator), space_(space), budget_(budget), own_(problem.dims(), problem.requirements.size()),
        memo_(memo), archive_(memo ? memo->archive : own_) {
    std::vector<bool> grouped(space.dims(), false);
    for (const auto& g : space.groups) {
      grouped[g.x] = grouped[g.y] = true;
      convex_.push_back(is_convex(g.polygon));
      // The centroid can lie outside a non-convex polygon.
      centres_.push_back(convex_.back() ? polygon_centroid(g.polygon) : interior_point(g.polygon));
      triangles_.push_back(convex_.back() ? std::vector<Triangle2>{} : triangulate(g.polygon));
      local_.emplace_back();
      std::vector<double> shares{0.0};
      double perimeter = 0;
      for (std::size_t i = 0; i < g.polygon.size(); ++i) {
        const Point2 a = g.polygon[i], b = g.polygon[(i + 1) % g.polygon.size()];
        perimeter += std::hypot(b.x - a.x, b.y - a.y);
        shares.push_back(perimeter);
      }
      shares.pop_back();
      for (double& s : shares) s = perimeter > 0 ? s / perimeter : 0.0;
      vertex_shares_.push_back(shares);
    }
    for (std::size_t i = 0; i < space.dims(); ++i)
      if (!grouped[i] && space.box.width(i) > 0) intervals_.push_back(i);
    result_.searched = true;
  }

  std::size_t params() const { return intervals_.size() + 2 * space_.groups.size(); }
  std::size_t remaining() const { return budget_ - std::min(budget_, used_); }
  std::size_t used() const { return used_; }

  std::vector<double> design(const std::vector<double>& z) const {
    std::vector<double> x = space_.box.center();
    for (std::size_t k = 0; k < intervals_.size(); ++k) {
      const std::size_t i = intervals_[k];
      x[i] = space_.box.lower(i) + std::clamp(z[k], 0.0, 1.0) * space_.box.width(i);
    }
    for (std::size_t g = 0; g < space_.groups.size(); ++g) {
      const auto& grp = space_.groups[g];
      const double s = z[intervals_.size() + 2 * g], rho = std::clamp(z[intervals_.size() + 2 * g + 1], 0.0, 1.0);
      Point2 q = centres_[g];  // a non-convex polygon outside a local search: the centre seed
      if (convex_[g]) {
        const Point2 b = boundary_point(grp.polygon, s), c = centres_[g];
        q = {c.x + rho * (b.x - c.x), c.y + rho * (b.y - c.y)};
      } else if (local_[g]) {
        const Triangle2& t = *local_[g];
        const double u = std::clamp(s, 0.0, 1.0), v = rho;
        q = {t.a.x + u * ((1 - v) * (t.b.x - t.a.x) + v * (t.c.x - t.a.x)), t.a.y + u * ((1 - v) * (t.b.y - t.a.y) + v * (t.c.y - t.a.y))};
      }
      x[grp.x] = q.x;
      x[grp.y] = q.y;
    }
    return x;
  }

  // The parameters of a local search from seed (z, design x): each non-convex
  // polygon's point in the triangle that holds it, with the apex the triangle's
  // vertex farthest from it (so that u > 0).
  std::vector<double> start_at(std::vector<double> z, const std::vector<double>& x) {
    for (std::size_t g = 0; g < space_.groups.size(); ++g) {
      if (convex_[g] || triangles_[g].empty()) continue;
      const Point2 q{x[space_.groups[g].x], x[space_.groups[g].y]};
      double inside = -std::numeric_limits<double>::infinity();
      std::array<double, 3> w{};
      for (const Triangle2& t : triangles_[g]) {
        const double a2 = cross(t.a, t.b, t.c);
        const std::array<double, 3> l{cross(q, t.b, t.c) / a2, cross(t.a, q, t.c) / a2, cross(t.a, t.b, q) / a2};
        const double m = std::min({l[0], l[1], l[2]});
        if (m > inside) inside = m, w = l, local_[g] = t;
      }
      // Rotate (a, b, c) so that the apex is the vertex with the least weight.
      Triangle2& t = *local_[g];
      const std::size_t apex = static_cast<std::size_t>(std::min_element(w.begin(), w.end()) - w.begin());
      for (std::size_t r = 0; r < apex; ++r) t = {t.b, t.c, t.a}, w = {w[1], w[2], w[0]};
      const double u = std::clamp(w[1] + w[2], 0.0, 1.0);
      z[intervals_.size() + 2 * g] = u;
      z[intervals_.size() + 2 * g + 1] = u > 0 ? std::clamp(w[2] / (w[1] + w[2]), 0.0, 1.0) : 0.5;
    }
    return z;
  }
  // Each triangle's centroid of the non-convex polygons, the other coordinates at their centres.
  std::vector<std::vector<double>> triangle_designs(const std::vector<double>& centre) const {
    std::vector<std::vector<double>> xs;
    for (std::size_t g = 0; g < space_.groups.size(); ++g)
      for (const Triangle2& t : triangles_[g]) {
        xs.push_back(centre);
        xs.back()[space_.groups[g].x] = (t.a.x + t.b.x + t.c.x) / 3.0;
        xs.back()[space_.groups[g].y] = (t.a.y + t.b.y + t.c.y) / 3.0;
      }
    return xs;
  }

  // Evaluates parameter points (as many as the budget allows); returns their worst margins.
  std::vector<double> evaluate(const std::vector<std::vector<double>>& zs) {
    std::vector<std::vector<double>> xs;
    for (const auto& z : zs) xs.push_back(design(z));
    return evaluate_designs(xs);
  }

  // Evaluates designs, those the memo holds at no cost; returns their worst margins.
  std::vector<double> evaluate_designs(const std::vector<std::vector<double>>& xs) {
    std::vector<std::size_t> rows(xs.size(), kNone), fresh;
    for (std::size_t r = 0; r < xs.size(); ++r) {
      if (memo_) {
        const auto it = memo_->index.find(xs[r]);
        if (it != memo_->index.end()) {
          rows[r] = it->second;
          continue;
        }
      }
      fresh.push_back(r);
    }
    const std::size_t n = std::min(fresh.size(), remaining());
    if (n < fresh.size()) result_.budget_exhausted = true;
    if (n > 0) {
      Matrix x(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(problem_.dims()));
      for (std::size_t k = 0; k < n; ++k)
        for (std::size_t c = 0; c < problem_.dims(); ++c) x(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(c)) = xs[fresh[k]][c];
      const std::size_t first = evaluate_into(problem_, ev_, x, archive_);
      used_ += n;
      for (std::size_t k = 0; k < n; ++k) {
        rows[fresh[k]] = first + k;
        if (memo_) memo_->index.emplace(xs[fresh[k]], first + k);
      }
    }
    std::vector<double> worst;
    for (std::size_t r = 0; r < xs.size() && rows[r] != kNone; ++r) {
      const std::size_t i = rows[r];
      const double m = archive_.design_class(i) == DesignClass::failed ? -std::numeric_limits<double>::infinity() : archive_.worst_margin(i);
      worst.push_back(m);
      if (!result_.found() || m < result_.worst_margin) take(i, m);
      if (m < 0.0 && result_.critical.size() < kMaxViolating) {
        const auto d = archive_.design(i), mg = archive_.margins(i);
        result_.critical.push_back({{d.begin(), d.end()}, {mg.begin(), mg.end()}, m});
      }
    }
    return worst;
  }

  // The design of a corner: vertex choice[m + g] of polygon g and end choice[k] of interval k.
  std::vector<double> corner_design(const std::vector<std::size_t>& choice) const {
    std::vector<double> x = space_.box.center();
    for (std::size_t k = 0; k < intervals_.size(); ++k)
      x[intervals_[k]] = choice[k] ? space_.box.upper(intervals_[k]) : space_.box.lower(intervals_[k]);
    for (std::size_t g = 0; g < space_.groups.size(); ++g) {
      const Point2 v = space_.groups[g].polygon[choice[intervals_.size() + g]];
      x[space_.groups[g].x] = v.x;
      x[space_.groups[g].y] = v.y;
    }
    return x;
  }
  // The midpoint of polygon g's edge e, the other coordinates at their centres.
  std::vector<double> edge_design(std::size_t g, std::size_t e) const {
    std::vector<double> x = space_.box.center();
    for (std::size_t h = 0; h < space_.groups.size(); ++h) {
      x[space_.groups[h].x] = centres_[h].x;
      x[space_.groups[h].y] = centres_[h].y;
    }
    const Polygon& p = space_.groups[g].polygon;
    const Point2 a = p[e], b = p[(e + 1) % p.size()];
    x[space_.groups[g].x] = 0.5 * (a.x + b.x);
    x[space_.groups[g].y] = 0.5 * (a.y + b.y);
    return x;
  }
  std::vector<double> edge_params(std::size_t g, std::size_t e) const {
    std::vector<double> z(params(), 0.5);
    for (std::size_t h = 0; h < space_.groups.size(); ++h) z[intervals_.size() + 2 * h + 1] = 0.0;
    const auto& sh = vertex_shares_[g];
    z[intervals_.size() + 2 * g] = 0.5 * (sh[e] + (e + 1 < sh.size() ? sh[e + 1] : 1.0));
    z[intervals_.size() + 2 * g + 1] = 1.0;
    return z;
  }

  // The parameters of a corner: vertex `v[g]` of each polygon and end `e[k]` of each interval.
  std::vector<double> corner(const std::vector<std::size_t>& choice) const {
    std::vector<double> z(params());
    for (std::size_t k = 0; k < intervals_.size(); ++k) z[k] = static_cast<double>(choice[k]);
    for (std::size_t g = 0; g < space_.groups.size(); ++g) {
      z[intervals_.size() + 2 * g] = vertex_shares_[g][choice[intervals_.size() + g]];
      z[intervals_.size() + 2 * g + 1] = 1.0;
    }
    return z;
  }
  std::size_t choices(std::size_t c) const { return c < intervals_.size() ? 2 : vertex_shares_[c - intervals_.size()].size(); }
  // The choice each corner coordinate is held at by `focus`, kNone where free.
  std::vector<std::size_t> pinned(const CornerFocus& focus) const {
    std::vector<std::size_t> pin(choice_count(), kNone);
    auto value = [&focus](std::size_t i) -> std::optional<double> {
      for (const auto& [v, x] : focus)
        if (v == i) return x;
      return std::nullopt;
    };
    for (std::size_t k = 0; k < intervals_.size(); ++k) {
      const std::size_t i = intervals_[k];
      if (const auto x = value(i)) pin[k] = std::abs(*x - space_.box.upper(i)) < std::abs(*x - space_.box.lower(i)) ? 1 : 0;
    }
    for (std::size_t g = 0; g < space_.groups.size(); ++g) {
      const auto& grp = space_.groups[g];
      const auto x = value(grp.x), y = value(grp.y);
      if (!x || !y) continue;
      double best = std::numeric_limits<double>::infinity();
      // In units of the polygon's extent, so that the pair's units do not matter.
      const double wx = std::max(space_.box.width(grp.x), 1e-300), wy = std::max(space_.box.width(grp.y), 1e-300);
      for (std::size_t v = 0; v < grp.polygon.size(); ++v) {
        const double d = std::hypot((grp.polygon[v].x - *x) / wx, (grp.polygon[v].y - *y) / wy);
        if (d < best) best = d, pin[intervals_.size() + g] = v;
      }
    }
    return pin;
  }
  std::size_t choice_count() const { return intervals_.size() + space_.groups.size(); }

  WorstCaseResult& result() { return result_; }

 private:
  void take(std::size_t i, double m) {
    const auto d = archive_.design(i);
    const auto mg = archive_.margins(i);
    result_.design.assign(d.begin(), d.end());
    result_.margins.assign(mg.begin(), mg.end());
    result_.worst_margin = m;
    result_.failed = archive_.design_class(i) == DesignClass::failed;
    result_.error = result_.failed ? archive_.error(i) : "";
    result_.violates = m < 0.0 || result_.failed;
    result_.requirement = mg.empty() ? std::numeric_limits<std::size_t>::max()
                                     : static_cast<std::size_t>(std::min_element(mg.begin(), mg.end()) - mg.begin());
  }

  const Problem& problem_;
  Evaluator& ev_;
  const ProductSpace& space_;
  std::size_t budget_;
  std::size_t used_ = 0;
  DesignArchive own_;
  SearchMemo* memo_;
  DesignArchive& archive_;
  std::vector<std::size_t> intervals_;
  std::vector<bool> convex_;
  std::vector<Point2> centres_;  // the centroid of a convex polygon, a point inside a non-convex one
  std::vector<std::vector<Triangle2>> triangles_;  // of the non-convex polygons
  std::vector<std::optional<Triangle2>> local_;    // a non-convex polygon's triangle in the current local search
  std::vector<std::vector<double>> vertex_shares_;
  WorstCaseResult result_;
};

}  // namespace

WorstCaseResult find_worst_in_space(const Problem& problem, Evaluator& evaluator, const ProductSpace& space,
                                    const WorstCaseOptions& options, std::size_t budget, SearchMemo* memo,
                                    const CornerFocus& focus) {
  SpaceSearch s(problem, evaluator, space, budget, memo);
  const std::size_t nc = s.choice_count();
  const std::vector<std::size_t> pin = s.pinned(focus);
  auto free_choice = [&pin](std::size_t c) { return pin[c] == kNone; };
  double count = 1.0;
  for (std::size_t c = 0; c < nc; ++c)
    if (free_choice(c)) count *= static_cast<double>(s.choices(c));

  // Corners (those holding the focus): all, or random ones and a descent from the worst.
  std::vector<std::vector<std::size_t>> picks;
  if (count <= static_cast<double>(options.max_corners)) {
    std::vector<std::size_t> choice(nc, 0);
    for (std::size_t c = 0; c < nc; ++c)
      if (!free_choice(c)) choice[c] = pin[c];
    for (;;) {
      picks.push_back(choice);
      std::size_t c = 0;
      for (; c < nc; ++c) {
        if (!free_choice(c)) continue;
        if (++choice[c] < s.choices(c)) break;
        choice[c] = 0;
      }
      if (c == nc) break;
    }
    s.result().all_corners = focus.empty();
  } else {
    std::mt19937_64 rng(options.seed);
    for (std::size_t k = 0; k < options.max_corners; ++k) {
      std::vector<std::size_t> choice(nc);
      for (std::size_t c = 0; c < nc; ++c)
        choice[c] = free_choice(c) ? std::uniform_int_distribution<std::size_t>(0, s.choices(c) - 1)(rng) : pin[c];
      picks.push_back(choice);
    }
  }
  std::vector<std::vector<double>> zs, xs;
  for (const auto& p : picks) zs.push_back(s.corner(p)), xs.push_back(s.corner_design(p));
  std::vector<double> m = s.evaluate_designs(xs);
  s.result().corners = m.size();
  struct Seed {
    double margin;
    std::vector<double> z, x;
  };
  std::vector<Seed> seeds;
  for (std::size_t k = 0; k < m.size(); ++k) seeds.push_back({m[k], zs[k], xs[k]});
  if (count > static_cast<double>(options.max_corners) && !m.empty()) {
    std::size_t w = static_cast<std::size_t>(std::min_element(m.begin(), m.end()) - m.begin());
    std::vector<std::size_t> best = picks[w];
    double best_m = m[w];
    for (bool improved = true; improved && s.remaining() > 0;) {
      improved = false;
      for (std::size_t c = 0; c < nc; ++c) {
        if (!free_choice(c)) continue;
        std::vector<std::vector<std::size_t>> alt;
        std::vector<std::vector<double>> az, ax;
        for (std::size_t v = 0; v < s.choices(c); ++v) {
          if (v == best[c]) continue;
          alt.push_back(best);
          alt.back()[c] = v;
          az.push_back(s.corner(alt.back()));
          ax.push_back(s.corner_design(alt.back()));
        }
        const auto am = s.evaluate_designs(ax);
        s.result().corners += am.size();
        for (std::size_t k = 0; k < am.size(); ++k) {
          seeds.push_back({am[k], az[k], ax[k]});
          if (am[k] < best_m) best_m = am[k], best = alt[k], improved = true;
        }
      }
    }
  }
  // The centre and each polygon edge's midpoint (the other coordinates at their centres).
  {
    std::vector<std::vector<double>> extra, ex;
    std::vector<double> centre(s.params(), 0.5);
    for (std::size_t g = 0; g < space.groups.size(); ++g) centre[s.params() - 2 * space.groups.size() + 2 * g + 1] = 0.0;
    extra.push_back(centre);
    ex.push_back(s.design(centre));
    for (std::size_t g = 0; g < space.groups.size(); ++g)
      for (std::size_t e = 0; e < space.groups[g].polygon.size(); ++e) extra.push_back(s.edge_params(g, e)), ex.push_back(s.edge_design(g, e));
    for (auto& x : s.triangle_designs(ex.front())) extra.push_back(centre), ex.push_back(std::move(x));
    const auto em = s.evaluate_designs(ex);
    for (std::size_t k = 0; k < em.size(); ++k) seeds.push_back({em[k], extra[k], ex[k]});
  }
  s.result().seeds = seeds.size();

  // Local searches from the most critical seeds.
  std::stable_sort(seeds.begin(), seeds.end(), [](const auto& a, const auto& b) { return a.margin < b.margin; });
  const std::size_t per = options.local_evaluations ? options.local_evaluations : 20 * (s.params() + 1);
  for (std::size_t k = 0; k < std::min(options.local_starts, seeds.size()) && s.remaining() > 0 && !s.result().violates; ++k) {
    detail::LocalProblem lp{s.params(), [&](const std::vector<double>& z, bool& stop) {
                              const auto v = s.evaluate({z});
                              stop = v.empty() || s.result().violates;
                              return v.empty() ? 0.0 : v[0];
                            }};
    detail::minimise_in_unit_cube(lp, s.start_at(seeds[k].z, seeds[k].x), options.local_optimizer, std::min(per, s.remaining()), options.tolerance, 0.05);
    ++s.result().local_searches;
  }
  s.result().evaluations = s.used();
  return s.result();
}

}  // namespace solspace
