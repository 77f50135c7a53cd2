#include "solspace/box/rebalance.hpp"

#include <algorithm>
#include <cmath>
#include <exception>

#include <nlopt.hpp>

namespace solspace {
namespace {

// The subproblem in relative moves: a_k moves the lower face of free variable
// k inward by a_k W_k, b_k moves its upper face outward by b_k W_k.
struct Subproblem {
  std::vector<std::size_t> free;  // variable of each k
  std::vector<double> width, weight;
  // Linear constraints sum_j coef[j] v[j] + constant >= 0 (v = [a, b]).
  std::vector<std::vector<double>> coef;
  std::vector<double> constant;
};

double objective(unsigned n, const double* v, double* grad, void* data) {
  const auto* sp = static_cast<const Subproblem*>(data);
  const std::size_t nf = n / 2;
  double f = 0.0;
  for (std::size_t k = 0; k < nf; ++k) {
    const double rel = std::max(1.0 - v[k] + v[nf + k], 1e-12);
    f -= sp->weight[k] * std::log(rel);
    if (grad) {
      grad[k] = sp->weight[k] / rel;
      grad[nf + k] = -sp->weight[k] / rel;
    }
  }
  return f;
}

// NLopt wants c(v) <= 0: c = -(coef . v + constant).
void constraints(unsigned m, double* result, unsigned n, const double* v, double* grad, void* data) {
  const auto* sp = static_cast<const Subproblem*>(data);
  for (unsigned i = 0; i < m; ++i) {
    double c = sp->constant[i];
    for (unsigned j = 0; j < n; ++j) c += sp->coef[i][j] * v[j];
    result[i] = -c;
    if (grad)
      for (unsigned j = 0; j < n; ++j) grad[i * n + j] = -sp->coef[i][j];
  }
}

}  // namespace

std::vector<FaceSide> face_sides(const Box& box, const std::vector<double>& x) {
  std::vector<FaceSide> s(box.dims(), FaceSide::inside);
  for (std::size_t i = 0; i < box.dims(); ++i) {
    const double w = box.width(i);
    if (!(w > 0.0)) continue;
    if (std::fabs(x[i] - box.upper(i)) <= kOnFaceTolerance * w) s[i] = FaceSide::upper;
    else if (std::fabs(x[i] - box.lower(i)) <= kOnFaceTolerance * w) s[i] = FaceSide::lower;
  }
  return s;
}

double linearised_margin(const CriticalPoint& p, const Box& c) {
  double m = p.margin;
  for (std::size_t i = 0; i < p.design.size(); ++i) {
    if (p.sides[i] == FaceSide::lower) m += p.slope[i] * (c.lower(i) - p.design[i]);
    else if (p.sides[i] == FaceSide::upper) m += p.slope[i] * (c.upper(i) - p.design[i]);
  }
  return m;
}

std::optional<Box> rebalance_box(const Box& box, const Box& space, const std::vector<CriticalPoint>& points,
                                 const TrimSettings& s, double trust, double min_gain) {
  trust = std::clamp(trust, 0.0, 0.45);  // widths stay above 10 % of the current ones
  Subproblem sp;
  std::vector<std::size_t> index_of(box.dims(), box.dims());
  for (std::size_t i = 0; i < box.dims(); ++i) {
    if (s.is_frozen(i) || !(box.width(i) > 0.0)) continue;
    index_of[i] = sp.free.size();
    sp.free.push_back(i);
    sp.width.push_back(box.width(i));
    sp.weight.push_back(s.weight(i));
  }
  const std::size_t nf = sp.free.size();
  if (nf == 0 || trust <= 0.0) return std::nullopt;
  for (const auto& p : points) {
    // A point the box has left in a variable where it does not follow a face
    // no longer constrains it; a point on no free face is a constant.
    bool relevant = false, inside = true;
    for (std::size_t i = 0; i < box.dims(); ++i) {
      if (p.sides[i] == FaceSide::inside) {
        if (p.design[i] < box.lower(i) || p.design[i] > box.upper(i)) inside = false;
      } else if (index_of[i] < box.dims()) {
        relevant = true;
      }
    }
    if (!relevant || !inside) continue;
    std::vector<double> coef(2 * nf, 0.0);
    double constant = p.margin;
    for (std::size_t i = 0; i < box.dims(); ++i) {
      if (p.sides[i] == FaceSide::inside) continue;
      const bool lower = p.sides[i] == FaceSide::lower;
      constant += p.slope[i] * ((lower ? box.lower(i) : box.upper(i)) - p.design[i]);
      if (index_of[i] < box.dims()) coef[(lower ? 0 : nf) + index_of[i]] = p.slope[i] * box.width(i);
    }
    sp.coef.push_back(std::move(coef));
    sp.constant.push_back(constant);
  }
  for (std::size_t k = 0; k < nf; ++k) {
    const double rel_min = s.min_width(sp.free[k]) / sp.width[k];
    if (rel_min <= 1.0 - 2.0 * trust) continue;
    std::vector<double> coef(2 * nf, 0.0);
    coef[k] = -1.0;  // 1 - a + b - rel_min >= 0
    coef[nf + k] = 1.0;
    sp.coef.push_back(std::move(coef));
    sp.constant.push_back(1.0 - rel_min);
  }

  std::vector<double> lo(2 * nf), hi(2 * nf);
  for (std::size_t k = 0; k < nf; ++k) {
    const std::size_t i = sp.free[k];
    lo[k] = std::max(-trust, -(box.lower(i) - space.lower(i)) / sp.width[k]);
    hi[k] = trust;
    lo[nf + k] = -trust;
    hi[nf + k] = std::min(trust, (space.upper(i) - box.upper(i)) / sp.width[k]);
    lo[k] = std::min(lo[k], 0.0);
    hi[nf + k] = std::max(hi[nf + k], 0.0);
  }
  nlopt::opt opt(nlopt::LD_SLSQP, static_cast<unsigned>(2 * nf));
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_min_objective(objective, &sp);
  if (!sp.coef.empty())
    opt.add_inequality_mconstraint(constraints, &sp, std::vector<double>(sp.coef.size(), 1e-10));
  opt.set_xtol_abs(1e-10);
  opt.set_ftol_abs(1e-12);
  opt.set_maxeval(2000);
  std::vector<double> v(2 * nf, 0.0);
  double f = 0.0;
  try {
    opt.optimize(v, f);
  } catch (const std::exception&) {
    return std::nullopt;  // no solution: keep the box
  }
  for (std::size_t c = 0; c < sp.coef.size(); ++c) {
    double val = sp.constant[c];
    for (std::size_t j = 0; j < 2 * nf; ++j) val += sp.coef[c][j] * v[j];
    if (val < -1e-8) return std::nullopt;  // the model's constraints are not met
  }
  double weight_sum = 0.0;
  for (double w : sp.weight) weight_sum += w;
  if (!(-f >= min_gain * std::max(weight_sum, 1.0))) return std::nullopt;
  Box out = box;
  for (std::size_t k = 0; k < nf; ++k) {
    const std::size_t i = sp.free[k];
    out.set(i, std::max(space.lower(i), box.lower(i) + v[k] * sp.width[k]),
            std::min(space.upper(i), box.upper(i) + v[nf + k] * sp.width[k]));
  }
  return out;
}

}  // namespace solspace
