#include "solspace/box/worst_case.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include <Eigen/QR>

#include "local_search.hpp"

namespace solspace {
namespace {

constexpr std::size_t npos = std::numeric_limits<std::size_t>::max();

// The search state: the box in unit coordinates over its free variables, the
// best design so far, and the evaluation budget.
class Search {
 public:
  Search(const Problem& p, Evaluator& ev, const Box& box, DesignArchive* record, std::size_t budget)
      : problem_(p), evaluator_(ev), box_(box), record_(record), budget_(budget) {
    for (std::size_t i = 0; i < box.dims(); ++i)
      if (box.width(i) > 0.0) free_.push_back(i);
  }

  std::size_t free_dims() const { return free_.size(); }
  const std::vector<std::size_t>& free() const { return free_; }
  WorstCaseResult& result() { return result_; }
  std::size_t remaining() const { return budget_ - result_.evaluations; }

  std::vector<double> to_design(const std::vector<double>& z) const {
    std::vector<double> x = box_.lower();
    for (std::size_t k = 0; k < free_.size(); ++k) {
      const std::size_t i = free_[k];
      x[i] = z[k] >= 1.0 ? box_.upper(i) : box_.lower(i) + z[k] * box_.width(i);
    }
    return x;
  }
  std::vector<double> to_unit(std::span<const double> x) const {
    std::vector<double> z(free_.size());
    for (std::size_t k = 0; k < free_.size(); ++k) {
      const std::size_t i = free_[k];
      z[k] = std::clamp((x[i] - box_.lower(i)) / box_.width(i), 0.0, 1.0);
    }
    return z;
  }

  void consider(std::span<const double> x, std::span<const double> margins, double worst, bool failed,
                const std::string& error) {
    if (keep_examined_ && !failed && std::isfinite(worst))
      examined_.push_back({std::vector<double>(x.begin(), x.end()), std::vector<double>(margins.begin(), margins.end()), worst});
    if (result_.found() && !(worst < result_.worst_margin)) return;
    result_.design.assign(x.begin(), x.end());
    result_.margins.assign(margins.begin(), margins.end());
    result_.worst_margin = worst;
    result_.failed = failed;
    result_.error = error;
    result_.requirement = npos;
    if (!failed && !margins.empty())
      result_.requirement = static_cast<std::size_t>(std::min_element(margins.begin(), margins.end()) - margins.begin());
    result_.violates = failed || worst < 0.0;
  }

  // Evaluates unit points (as many as the budget allows); returns their worst margins.
  std::vector<double> evaluate(const std::vector<std::vector<double>>& zs) {
    std::size_t n = std::min(zs.size(), remaining());
    if (n < zs.size()) result_.budget_exhausted = true;
    std::vector<double> worst;
    if (n == 0) return worst;
    Matrix x(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(box_.dims()));
    for (std::size_t r = 0; r < n; ++r) {
      const auto d = to_design(zs[r]);
      std::copy(d.begin(), d.end(), x.data() + static_cast<std::ptrdiff_t>(r * box_.dims()));
    }
    const EvaluationBatch res = evaluator_.evaluate(x);
    const ClassifiedBatch c = classify(problem_, res);
    result_.evaluations += n;
    if (record_) record_->add(x, res, c);
    worst.resize(n);
    for (std::size_t r = 0; r < n; ++r) {
      const auto row = static_cast<Eigen::Index>(r);
      std::vector<double> m(c.margins.row(row).begin(), c.margins.row(row).end());
      worst[r] = c.worst_margin[r];
      consider(row_span(x, row), m, worst[r], !res.ok(r), res.errors[r]);
    }
    return worst;
  }

 private:
  const Problem& problem_;
  Evaluator& evaluator_;
  const Box& box_;
  DesignArchive* record_;
  std::size_t budget_;
  std::vector<std::size_t> free_;
  WorstCaseResult result_;

 public:
  bool keep_examined_ = false;
  std::vector<ExaminedDesign> examined_;

  // The most critical examined designs, one per pattern of faces.
  void pick_critical(std::size_t k) {
    std::stable_sort(examined_.begin(), examined_.end(), [](const ExaminedDesign& a, const ExaminedDesign& b) {
      return a.worst_margin < b.worst_margin;
    });
    std::set<std::vector<char>> patterns;
    for (auto& e : examined_) {
      if (result_.critical.size() >= k) break;
      std::vector<char> pattern(box_.dims(), 0);
      for (std::size_t i = 0; i < box_.dims(); ++i) {
        const double w = box_.width(i);
        if (!(w > 0.0)) continue;
        if (std::fabs(e.design[i] - box_.upper(i)) <= 1e-6 * w) pattern[i] = 2;
        else if (std::fabs(e.design[i] - box_.lower(i)) <= 1e-6 * w) pattern[i] = 1;
      }
      if (patterns.insert(pattern).second) result_.critical.push_back(std::move(e));
    }
    examined_.clear();
  }
};

using Corner = std::vector<char>;  // one bit per free variable: 1 = upper face

std::vector<double> corner_point(const Corner& c) {
  std::vector<double> z(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) z[k] = c[k] ? 1.0 : 0.0;
  return z;
}

// Corners a linear fit of each margin over the known designs points to: the
// corner where the fitted margin is smallest.
void slope_corners(const DesignArchive& known, const std::vector<std::size_t>& inside, Search& s, std::set<Corner>& out) {
  const std::size_t nf = s.free_dims();
  std::vector<std::size_t> rows;
  for (auto i : inside)
    if (std::isfinite(known.worst_margin(i))) rows.push_back(i);
  constexpr std::size_t max_rows = 4000;  // the most recent ones
  if (rows.size() > max_rows) rows.erase(rows.begin(), rows.end() - static_cast<std::ptrdiff_t>(max_rows));
  if (rows.size() < nf + 2) return;
  Eigen::MatrixXd a(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(nf + 1));
  const std::size_t nr = known.margins(rows[0]).size();
  Eigen::MatrixXd b(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(nr + 1));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto z = s.to_unit(known.design(rows[r]));
    const auto R = static_cast<Eigen::Index>(r);
    a(R, 0) = 1.0;
    for (std::size_t k = 0; k < nf; ++k) a(R, static_cast<Eigen::Index>(k + 1)) = z[k] - 0.5;
    const auto m = known.margins(rows[r]);
    for (std::size_t k = 0; k < nr; ++k) b(R, static_cast<Eigen::Index>(k)) = m[k];
    b(R, static_cast<Eigen::Index>(nr)) = known.worst_margin(rows[r]);
  }
  const Eigen::MatrixXd beta = a.colPivHouseholderQr().solve(b);
  for (Eigen::Index col = 0; col < beta.cols(); ++col) {
    Corner c(nf);
    for (std::size_t k = 0; k < nf; ++k) c[k] = beta(static_cast<Eigen::Index>(k + 1), col) < 0.0 ? 1 : 0;
    out.insert(c);
  }
}

// Flips one free variable at a time (and all improving flips together) while
// that makes the worst margin smaller. Exact for margins that are monotone or
// separable along each variable.
void corner_descent(Search& s, Corner current, double value, std::map<Corner, double>& seen) {
  const std::size_t nf = s.free_dims();
  for (std::size_t round = 0; round < nf && s.remaining() > 0; ++round) {
    std::vector<Corner> flips;
    for (std::size_t k = 0; k < nf; ++k) {
      Corner c = current;
      c[k] ^= 1;
      if (!seen.count(c)) flips.push_back(c);
    }
    std::vector<std::vector<double>> zs;
    for (const auto& c : flips) zs.push_back(corner_point(c));
    const auto w = s.evaluate(zs);
    s.result().corners += w.size();
    for (std::size_t k = 0; k < w.size(); ++k) seen[flips[k]] = w[k];
    // The best single flip, and the corner with every improving flip.
    Corner best = current, all = current;
    double best_value = value;
    std::size_t improving = 0;
    for (std::size_t k = 0; k < nf; ++k) {
      Corner c = current;
      c[k] ^= 1;
      const auto it = seen.find(c);
      if (it == seen.end() || !(it->second < value)) continue;
      ++improving;
      all[k] ^= 1;
      if (it->second < best_value) {
        best_value = it->second;
        best = c;
      }
    }
    if (improving == 0) return;
    if (improving > 1 && !seen.count(all) && s.remaining() > 0) {
      const auto v = s.evaluate({corner_point(all)});
      s.result().corners += v.size();
      if (!v.empty()) {
        seen[all] = v[0];
        if (v[0] < best_value) {
          best_value = v[0];
          best = all;
        }
      }
    }
    current = best;
    value = best_value;
    if (std::isinf(value) && value < 0) return;  // a failed design: nothing is worse
  }
}

}  // namespace

std::vector<double> margin_slope(const Problem& problem, Evaluator& evaluator, const Box& box,
                                 std::span<const double> point, std::span<const double> margins,
                                 std::size_t requirement, DesignArchive* record, double step) {
  const std::size_t d = box.dims();
  std::vector<double> slope(d, 0.0);
  std::vector<std::size_t> dims;
  std::vector<double> h;
  for (std::size_t i = 0; i < d; ++i) {
    const double w = box.width(i);
    if (!(w > 0.0)) continue;
    const double up = step * w;
    dims.push_back(i);
    h.push_back(point[i] + up <= box.upper(i) ? up : -up);  // stay inside the box
  }
  if (dims.empty() || requirement >= margins.size()) return slope;
  Matrix x(static_cast<Eigen::Index>(dims.size()), static_cast<Eigen::Index>(d));
  for (std::size_t k = 0; k < dims.size(); ++k) {
    for (std::size_t j = 0; j < d; ++j) x(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)) = point[j];
    x(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(dims[k])) += h[k];
  }
  const EvaluationBatch res = evaluator.evaluate(x);
  const ClassifiedBatch c = classify(problem, res);
  if (record) record->add(x, res, c);
  for (std::size_t k = 0; k < dims.size(); ++k) {
    const double m = c.margins(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(requirement));
    const double g = (m - margins[requirement]) / h[k];
    slope[dims[k]] = std::isfinite(g) ? g : 0.0;
  }
  return slope;
}

WorstCaseResult worst_known_design(const DesignArchive& archive, const std::vector<std::size_t>& indices) {
  WorstCaseResult r;
  for (auto i : indices) {
    if (r.found() && !(archive.worst_margin(i) < r.worst_margin)) continue;
    const auto x = archive.design(i), m = archive.margins(i);
    r.design.assign(x.begin(), x.end());
    r.margins.assign(m.begin(), m.end());
    r.worst_margin = archive.worst_margin(i);
    r.failed = archive.design_class(i) == DesignClass::failed;
    r.error = archive.error(i);
    r.requirement = (!r.failed && !m.empty()) ? static_cast<std::size_t>(std::min_element(m.begin(), m.end()) - m.begin()) : npos;
    r.violates = r.failed || r.worst_margin < 0.0;
  }
  r.searched = false;
  return r;
}

namespace {

// The corners to try first: all of them in few dimensions; otherwise those the
// known designs' slopes and worst designs point to, then random ones.
std::set<Corner> select_corners(Search& s, const WorstCaseOptions& options, const DesignArchive* known,
                                const std::vector<std::size_t>& inside, bool enumerate) {
  const std::size_t nf = s.free_dims();
  std::set<Corner> corners;
  if (enumerate) {
    for (std::uint64_t mask = 0; mask < (std::uint64_t{1} << nf); ++mask) {
      Corner c(nf);
      for (std::size_t k = 0; k < nf; ++k) c[k] = static_cast<char>((mask >> k) & 1U);
      corners.insert(c);
    }
    return corners;
  }
  if (known) slope_corners(*known, inside, s, corners);
  // Corners on the side of the worst known designs.
  std::vector<std::size_t> order = inside;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return known->worst_margin(a) < known->worst_margin(b); });
  for (std::size_t k = 0; k < order.size() && corners.size() < options.max_corners / 2; ++k) {
    const auto z = s.to_unit(known->design(order[k]));
    Corner c(nf);
    for (std::size_t j = 0; j < nf; ++j) c[j] = z[j] > 0.5 ? 1 : 0;
    corners.insert(c);
  }
  std::mt19937_64 rng(options.seed);
  for (std::size_t tries = 0; corners.size() < options.max_corners && tries < 4 * options.max_corners; ++tries) {
    Corner c(nf);
    for (auto& bit : c) bit = static_cast<char>(rng() & 1U);
    corners.insert(c);
  }
  return corners;
}

// The seed points in the unit cube of the free variables: the corners (first,
// in their order), the face centres, the centre, and the edge midpoints when
// every corner is tried and the edges fit the budget of corners.
std::vector<std::vector<double>> seed_points(const std::vector<Corner>& corner_list, std::size_t nf, bool enumerate,
                                             const WorstCaseOptions& options) {
  if (nf == 0) return {{}};
  std::vector<std::vector<double>> seeds;
  for (const auto& c : corner_list) seeds.push_back(corner_point(c));
  for (std::size_t k = 0; k < nf; ++k)
    for (double v : {0.0, 1.0}) {
      std::vector<double> z(nf, 0.5);
      z[k] = v;
      seeds.push_back(z);
    }
  seeds.emplace_back(nf, 0.5);
  if (enumerate && nf >= 2 && nf * (std::size_t{1} << (nf - 1)) <= options.max_corners) {
    for (std::size_t k = 0; k < nf; ++k)
      for (const auto& c : corner_list) {
        if (c[k]) continue;  // each edge once: from its lower end along k
        auto z = corner_point(c);
        z[k] = 0.5;
        seeds.push_back(z);
      }
  }
  return seeds;
}

// The most critical distinct starting points of the local searches: seeds,
// known designs and the worst design so far, no two within 0.05 (unit cube,
// max norm) of each other.
std::vector<std::vector<double>> local_search_starts(Search& s, const WorstCaseOptions& options,
                                                     const std::vector<std::vector<double>>& seeds,
                                                     const std::vector<double>& seed_values, const DesignArchive* known,
                                                     const std::vector<std::size_t>& inside) {
  const std::size_t nf = s.free_dims();
  struct Start {
    std::vector<double> z;
    double value;
  };
  std::vector<Start> candidates;
  for (std::size_t k = 0; k < seed_values.size(); ++k) candidates.push_back({seeds[k], seed_values[k]});
  for (auto i : inside) candidates.push_back({s.to_unit(known->design(i)), known->worst_margin(i)});
  if (s.result().found()) candidates.push_back({s.to_unit(s.result().design), s.result().worst_margin});
  std::stable_sort(candidates.begin(), candidates.end(), [](const Start& a, const Start& b) { return a.value < b.value; });
  std::vector<std::vector<double>> starts;
  for (const auto& c : candidates) {
    if (starts.size() >= options.local_starts) break;
    const bool distinct = std::all_of(starts.begin(), starts.end(), [&](const std::vector<double>& z) {
      double dist = 0.0;
      for (std::size_t k = 0; k < nf; ++k) dist = std::max(dist, std::fabs(z[k] - c.z[k]));
      return dist > 0.05;
    });
    if (distinct) starts.push_back(c.z);
  }
  return starts;
}

// Local searches (NLopt) from each start, within the search's budget.
void local_searches(Search& s, const WorstCaseOptions& options, const std::vector<std::vector<double>>& starts) {
  const std::size_t nf = s.free_dims();
  const std::size_t per_search = options.local_evaluations ? options.local_evaluations : 20 * (nf + 1);
  detail::LocalProblem lp;
  lp.dims = nf;
  lp.objective = [&](const std::vector<double>& z, bool& stop) {
    const auto v = s.evaluate({z});
    if (v.empty()) {
      stop = true;
      return 0.0;
    }
    if (s.result().failed || s.remaining() == 0) stop = true;
    return v[0];
  };
  for (const auto& z0 : starts) {
    if (s.result().failed) break;
    // A search the budget cuts short (or skips) is not a full search: a
    // clean result then does not certify.
    if (s.remaining() < per_search) s.result().budget_exhausted = true;
    if (s.remaining() == 0) break;
    ++s.result().local_searches;
    detail::minimise_in_unit_cube(lp, z0, options.local_optimizer, std::min(per_search, s.remaining()), options.tolerance);
  }
}

}  // namespace

std::size_t worst_case_evaluation_bound(const WorstCaseOptions& options, std::size_t nf) {
  if (nf == 0) return 1;
  const bool enumerate = nf < 63 && (std::uint64_t{1} << nf) <= options.max_corners;
  std::size_t n = enumerate ? (std::size_t{1} << nf) : options.max_corners + nf * (nf + 1);  // corners (and the descent)
  n += 2 * nf + 1;                                                                          // face centres, centre
  if (enumerate && nf >= 2 && nf * (std::size_t{1} << (nf - 1)) <= options.max_corners) n += nf * (std::size_t{1} << (nf - 1));
  const std::size_t local = options.local_evaluations ? options.local_evaluations : 20 * (nf + 1);
  return n + options.local_starts * local;
}

WorstCaseResult find_worst_case(const Problem& problem, Evaluator& evaluator, const Box& box,
                                const WorstCaseOptions& options, const DesignArchive* known, DesignArchive* record,
                                std::size_t budget) {
  Search s(problem, evaluator, box, record, budget);
  s.result().searched = true;
  s.keep_examined_ = options.critical_designs > 0;
  const std::size_t nf = s.free_dims();

  // Known designs in the box: free seeds. (Indices are taken before this
  // search appends to the archive.)
  std::vector<std::size_t> inside;
  if (known) inside = known->inside(box);
  for (auto i : inside)
    s.consider(known->design(i), known->margins(i), known->worst_margin(i), known->design_class(i) == DesignClass::failed,
               known->error(i));
  s.result().seeds += inside.size();

  const bool enumerate = nf < 63 && (std::uint64_t{1} << nf) <= options.max_corners;
  s.result().all_corners = enumerate;
  const std::set<Corner> corners = select_corners(s, options, known, inside, enumerate);
  const std::vector<Corner> corner_list(corners.begin(), corners.end());
  const auto seeds = seed_points(corner_list, nf, enumerate, options);
  const auto w = s.evaluate(seeds);
  s.result().seeds += w.size();
  s.result().corners += std::min(w.size(), corner_list.size());
  auto finish = [&]() -> WorstCaseResult {
    if (s.keep_examined_) s.pick_critical(options.critical_designs);
    return std::move(s.result());
  };
  if (s.result().failed) return finish();

  // Corner descent from the worst corner of a selection.
  if (!enumerate && nf > 0) {
    std::map<Corner, double> seen;
    for (std::size_t k = 0; k < std::min(w.size(), corner_list.size()); ++k) seen[corner_list[k]] = w[k];
    if (!seen.empty()) {
      const auto worst = std::min_element(seen.begin(), seen.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
      corner_descent(s, worst->first, worst->second, seen);
    }
    if (s.result().failed) return finish();
  }

  if (nf > 0 && options.local_starts > 0) local_searches(s, options, local_search_starts(s, options, seeds, w, known, inside));
  return finish();
}

}  // namespace solspace
