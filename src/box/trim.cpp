#include "solspace/box/trim.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace solspace {
namespace {

// A bad design needs a cut while it lies in the interior of the box (in the
// variables of zero width: exactly on their value).
bool in_interior(const Box& box, std::span<const double> x) {
  for (std::size_t i = 0; i < box.dims(); ++i) {
    if (box.width(i) > 0.0) {
      if (!(x[i] > box.lower(i) && x[i] < box.upper(i))) return false;
    } else if (x[i] != box.lower(i)) {
      return false;
    }
  }
  return true;
}

struct Cut {
  std::size_t dim = 0;
  bool upper = false;  // true: the upper face moves down to `at`
  double at = 0.0;
  std::size_t lost = std::numeric_limits<std::size_t>::max();
  double size_change = -std::numeric_limits<double>::infinity();  // weighted log of the kept width share
  bool valid() const { return lost != std::numeric_limits<std::size_t>::max(); }
  // Fewer good designs lost first, then more volume kept.
  bool better_than(const Cut& o) const {
    if (lost != o.lost) return lost < o.lost;
    return size_change > o.size_change;
  }
};

// The good designs still in the box, with their coordinates sorted per
// variable, so that the designs a cut loses are counted by binary search.
class GoodIndex {
 public:
  GoodIndex(const Matrix& good, const Box& box) : good_(good) {
    for (Eigen::Index r = 0; r < good.rows(); ++r)
      if (box.contains(row_span(good, r))) rows_.push_back(r);
    sorted_.resize(box.dims());
    rebuild();
  }
  std::size_t size() const { return rows_.size(); }
  std::size_t above(std::size_t dim, double v) const {  // coordinate > v
    const auto& s = sorted_[dim];
    return static_cast<std::size_t>(s.end() - std::upper_bound(s.begin(), s.end(), v));
  }
  std::size_t below(std::size_t dim, double v) const {  // coordinate < v
    const auto& s = sorted_[dim];
    return static_cast<std::size_t>(std::lower_bound(s.begin(), s.end(), v) - s.begin());
  }
  void restrict_to(const Box& box) {
    const auto before = rows_.size();
    std::erase_if(rows_, [&](Eigen::Index r) { return !box.contains(row_span(good_, r)); });
    if (rows_.size() != before) rebuild();
  }

 private:
  void rebuild() {
    for (std::size_t j = 0; j < sorted_.size(); ++j) {
      auto& s = sorted_[j];
      s.resize(rows_.size());
      for (std::size_t k = 0; k < rows_.size(); ++k) s[k] = good_(rows_[k], static_cast<Eigen::Index>(j));
      std::sort(s.begin(), s.end());
    }
  }
  const Matrix& good_;
  std::vector<Eigen::Index> rows_;
  std::vector<std::vector<double>> sorted_;
};

// The cheapest allowed cut that excludes bad design x from `box` (in variable
// `only` when given).
Cut best_cut(const Box& box, std::span<const double> x, const GoodIndex& good, const TrimSettings& s,
             std::size_t only = std::numeric_limits<std::size_t>::max()) {
  Cut best;
  const bool one = only != std::numeric_limits<std::size_t>::max();
  for (std::size_t i = one ? only : 0; i < (one ? only + 1 : box.dims()); ++i) {
    const double w = box.width(i);
    if (s.is_frozen(i) || !(w > 0.0)) continue;
    const double keep_upper_cut = x[i] - box.lower(i);  // width left when the upper face moves to x
    if (keep_upper_cut >= s.min_width(i)) {
      Cut c{i, true, x[i], good.above(i, x[i]), s.weight(i) * std::log(keep_upper_cut / w)};
      if (c.better_than(best)) best = c;
    }
    const double keep_lower_cut = box.upper(i) - x[i];
    if (keep_lower_cut >= s.min_width(i)) {
      Cut c{i, false, x[i], good.below(i, x[i]), s.weight(i) * std::log(keep_lower_cut / w)};
      if (c.better_than(best)) best = c;
    }
  }
  return best;
}

void apply(Box& box, const Cut& c) {
  if (c.upper) box.set_upper(c.dim, c.at);
  else box.set_lower(c.dim, c.at);
}

}  // namespace

double weighted_log_size(const Box& box, const TrimSettings& s) {
  double v = 0.0;
  for (std::size_t i = 0; i < box.dims(); ++i) {
    if (s.is_frozen(i) || s.weight(i) == 0.0) continue;
    v += s.weight(i) * std::log(std::max(box.width(i), std::numeric_limits<double>::min()));
  }
  return v;
}

namespace {

// Each bad design in the given order, by its own cheapest cut (the 2013
// algorithm's trim).
void trim_in_order(const Matrix& bad, const std::vector<Eigen::Index>& order, GoodIndex& index, const TrimSettings& s,
                   TrimResult& result) {
  for (Eigen::Index r : order) {
    const auto x = row_span(bad, r);
    if (!in_interior(result.box, x)) continue;
    const Cut c = best_cut(result.box, x, index, s);
    if (!c.valid()) {
      ++result.bad_remaining;
      continue;
    }
    apply(result.box, c);
    ++result.cuts;
    if (c.lost) index.restrict_to(result.box);
  }
}

// Repeatedly the cut that loses the fewest good designs per bad design it
// excludes, (lost + 1/2) / excluded, over all pending bad designs; ties go to
// the cut that keeps more volume. A cut that excludes several bad designs at
// once is worth more than the cheapest cut for any one of them.
void trim_greedy(const Matrix& bad, std::vector<Eigen::Index> pending, GoodIndex& index, const TrimSettings& s,
                 TrimResult& result) {
  const std::size_t d = result.box.dims();
  std::vector<std::vector<double>> coords(d);
  while (!pending.empty()) {
    for (std::size_t j = 0; j < d; ++j) {
      coords[j].clear();
      for (Eigen::Index r : pending) coords[j].push_back(bad(r, static_cast<Eigen::Index>(j)));
      std::sort(coords[j].begin(), coords[j].end());
    }
    Cut best;
    double best_score = std::numeric_limits<double>::infinity();
    for (Eigen::Index r : pending) {
      const auto x = row_span(bad, r);
      for (std::size_t i = 0; i < d; ++i) {
        const double w = result.box.width(i);
        if (s.is_frozen(i) || !(w > 0.0)) continue;
        const auto& c = coords[i];
        for (bool upper : {true, false}) {
          const double keep = upper ? x[i] - result.box.lower(i) : result.box.upper(i) - x[i];
          if (keep < s.min_width(i)) continue;
          const std::size_t lost = upper ? index.above(i, x[i]) : index.below(i, x[i]);
          const auto excluded = static_cast<double>(upper ? c.end() - std::lower_bound(c.begin(), c.end(), x[i])
                                                          : std::upper_bound(c.begin(), c.end(), x[i]) - c.begin());
          const double score = (static_cast<double>(lost) + 0.5) / excluded;
          const double size = s.weight(i) * std::log(keep / w);
          if (score < best_score || (score == best_score && size > best.size_change)) {
            best_score = score;
            best = Cut{i, upper, x[i], lost, size};
          }
        }
      }
    }
    if (!best.valid()) break;  // what is left, no allowed cut can exclude
    apply(result.box, best);
    ++result.cuts;
    if (best.lost) index.restrict_to(result.box);
    std::erase_if(pending, [&](Eigen::Index r) { return !in_interior(result.box, row_span(bad, r)); });
  }
}

TrimResult trim_with(TrimMethod method, const Box& box, const Matrix& good, const Matrix& bad, const TrimSettings& s) {
  TrimResult result;
  result.box = box;
  GoodIndex index(good, box);
  const std::size_t good_before = index.size();
  std::vector<Eigen::Index> pending;  // bad designs in the interior
  for (Eigen::Index r = 0; r < bad.rows(); ++r)
    if (in_interior(box, row_span(bad, r))) pending.push_back(r);
  switch (method) {
    case TrimMethod::classic:
      trim_in_order(bad, pending, index, s, result);
      break;
    case TrimMethod::centre_first: {
      // The bad designs nearest the centre force the costliest cuts; deciding
      // them first often excludes the others on the way.
      const auto c = box.center();
      std::vector<double> dist(static_cast<std::size_t>(bad.rows()), 0.0);
      for (Eigen::Index r : pending)
        for (std::size_t j = 0; j < box.dims(); ++j)
          if (box.width(j) > 0.0) {
            const double z = (bad(r, static_cast<Eigen::Index>(j)) - c[j]) / box.width(j);
            dist[static_cast<std::size_t>(r)] += z * z;
          }
      std::stable_sort(pending.begin(), pending.end(),
                       [&](Eigen::Index a, Eigen::Index b) { return dist[static_cast<std::size_t>(a)] < dist[static_cast<std::size_t>(b)]; });
      trim_in_order(bad, pending, index, s, result);
      break;
    }
    case TrimMethod::greedy:
    case TrimMethod::best:
      trim_greedy(bad, pending, index, s, result);
      break;
  }
  std::size_t remaining = 0;
  for (Eigen::Index r = 0; r < bad.rows(); ++r) remaining += in_interior(result.box, row_span(bad, r)) ? 1 : 0;
  result.bad_remaining = remaining;
  result.bad_excluded = pending.size() - remaining;
  result.good_kept = index.size();
  result.good_lost = good_before - index.size();
  return result;
}

}  // namespace

TrimResult trim_box(const Box& box, const Matrix& good, const Matrix& bad, const TrimSettings& s) {
  if (good.rows() > 0 && static_cast<std::size_t>(good.cols()) != box.dims())
    throw std::invalid_argument("trim_box: good designs have the wrong number of variables");
  if (bad.rows() > 0 && static_cast<std::size_t>(bad.cols()) != box.dims())
    throw std::invalid_argument("trim_box: bad designs have the wrong number of variables");
  if (s.method != TrimMethod::best) return trim_with(s.method, box, good, bad, s);
  // The best of three: none of them wins on every sample set.
  TrimResult best = trim_with(TrimMethod::greedy, box, good, bad, s);
  for (TrimMethod m : {TrimMethod::centre_first, TrimMethod::classic}) {
    TrimResult r = trim_with(m, box, good, bad, s);
    const bool better = r.bad_remaining < best.bad_remaining ||
                        (r.bad_remaining == best.bad_remaining &&
                         (r.good_kept > best.good_kept ||
                          (r.good_kept == best.good_kept && weighted_log_size(r.box, s) > weighted_log_size(best.box, s))));
    if (better) best = std::move(r);
  }
  return best;
}

std::optional<ViolationTrim> trim_against_violation(const Box& box, std::span<const double> x, double margin,
                                                    std::span<const double> gradient, const TrimSettings& s,
                                                    double overshoot) {
  const std::size_t d = box.dims();
  if (x.size() != d || gradient.size() != d) throw std::invalid_argument("trim_against_violation: wrong dimensions");
  if (!(margin < 0.0)) throw std::invalid_argument("trim_against_violation: the point does not violate");

  // Option 1: the faces the point lies on move inward together (water-filling).
  // Moving face i in by delta_i raises the linearised margin at the moved
  // point by rate_i * delta_i. Maximising sum_i w_i log(W_i - delta_i) subject
  // to sum_i rate_i delta_i = needed gives the new width
  // clamp(w_i / (mu * rate_i), min_width_i, W_i) for one multiplier mu.
  struct Face {
    std::size_t dim;
    bool upper;
    double rate;
  };
  std::vector<Face> faces;
  Box snapped = box;  // faces near the point moved to it, so the linear model starts at the point
  for (std::size_t i = 0; i < d; ++i) {
    const double w = box.width(i);
    if (s.is_frozen(i) || !(w > s.min_width(i)) || !(w > 0.0)) continue;
    // Within kInteriorTolerance of a face counts as on it: the local search
    // stops near faces, and a cut that close would exclude nothing.
    const double tol = kInteriorTolerance * w;
    // A face that, snapped to the point, leaves no more than the minimum
    // width cannot move (and std::clamp below needs min_width <= width).
    if (std::fabs(x[i] - box.upper(i)) <= tol && -gradient[i] > 0.0) {
      if (std::max(x[i], box.lower(i)) - box.lower(i) <= s.min_width(i)) continue;
      faces.push_back({i, true, -gradient[i]});
      snapped.set_upper(i, std::max(x[i], box.lower(i)));
    } else if (std::fabs(x[i] - box.lower(i)) <= tol && gradient[i] > 0.0) {
      if (box.upper(i) - std::min(x[i], box.upper(i)) <= s.min_width(i)) continue;
      faces.push_back({i, false, gradient[i]});
      snapped.set_lower(i, std::min(x[i], box.upper(i)));
    }
  }
  const double needed = -margin * (1.0 + overshoot);
  std::optional<Box> slope_box;
  double slope_size = -std::numeric_limits<double>::infinity();
  double most = 0.0;
  for (const auto& f : faces) most += f.rate * (snapped.width(f.dim) - s.min_width(f.dim));
  if (!faces.empty() && most >= needed) {
    auto new_width = [&](const Face& f, double mu) {
      const double w = snapped.width(f.dim), weight = s.weight(f.dim);
      if (weight <= 0.0) return s.min_width(f.dim);
      return std::clamp(weight / (mu * f.rate), s.min_width(f.dim), w);
    };
    auto gain = [&](double mu) {
      double g = 0.0;
      for (const auto& f : faces) g += f.rate * (snapped.width(f.dim) - new_width(f, mu));
      return g;
    };
    // gain(mu) rises from 0 to `most` as mu grows; bisect on log(mu).
    double lo = std::log(1e-300), hi = std::log(1e300);
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (gain(std::exp(mid)) < needed) lo = mid;
      else hi = mid;
    }
    const double mu = std::exp(hi);
    Box b = snapped;
    for (const auto& f : faces) {
      const double w = new_width(f, mu);
      if (f.upper) b.set_upper(f.dim, snapped.lower(f.dim) + w);
      else b.set_lower(f.dim, snapped.upper(f.dim) - w);
    }
    slope_size = weighted_log_size(b, s);
    slope_box = b;
  }

  // Option 2: one face moved past the point, in a variable where it lies
  // inside. A cut exactly through the point would leave its neighbours on the
  // new face, as bad as the point by continuity; so the cut goes on by the
  // linearised distance to the needed margin (on the side where the margin
  // improves), or, without a slope there, by 1 % of the width times
  // overshoot / 0.1 (so that repeated cuts grow when the caller escalates).
  std::optional<Box> cut_box;
  double cut_size = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < d; ++i) {
    const double w = box.width(i);
    if (s.is_frozen(i) || !(w > 0.0)) continue;
    const double tol = kInteriorTolerance * w;
    if (!(x[i] > box.lower(i) + tol && x[i] < box.upper(i) - tol)) continue;
    for (bool upper : {true, false}) {
      // upper: keep [lower, x - delta]; the margin improves there when the slope is negative.
      const double g = upper ? -gradient[i] : gradient[i];
      if (gradient[i] != 0.0 && !(g > 0.0)) continue;
      const double delta = g > 0.0 ? needed / g : 0.01 * w * std::max(overshoot, 0.1) / 0.1;
      const double keep = (upper ? x[i] - box.lower(i) : box.upper(i) - x[i]) - delta;
      if (!(keep > 0.0) || keep < s.min_width(i)) continue;
      Box b = box;
      if (upper) b.set_upper(i, x[i] - delta);
      else b.set_lower(i, x[i] + delta);
      const double size = weighted_log_size(b, s);
      if (size > cut_size) {
        cut_size = size;
        cut_box = b;
      }
    }
  }

  if (slope_box && (!cut_box || slope_size >= cut_size)) return ViolationTrim{*slope_box, true};
  if (cut_box) return ViolationTrim{*cut_box, false};
  return std::nullopt;
}

}  // namespace solspace
