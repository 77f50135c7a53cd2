#include "solspace/component/optimize.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <deque>
#include <map>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "solspace/core/classification.hpp"
#include "solspace/core/csv.hpp"
#include "solspace/core/enum_names.hpp"
#include "solspace/core/error.hpp"

namespace solspace::component {
namespace {

struct AlgorithmEntry {
  Algorithm value;
  std::string_view name;
  nlopt::algorithm nl;
  bool constraints;
};
constexpr AlgorithmEntry kAlgorithms[] = {
    {Algorithm::cobyla, "cobyla", nlopt::LN_COBYLA, true},
    {Algorithm::slsqp, "slsqp", nlopt::LD_SLSQP, true},
    {Algorithm::bobyqa, "bobyqa", nlopt::LN_BOBYQA, false},
    {Algorithm::neldermead, "neldermead", nlopt::LN_NELDERMEAD, false},
    {Algorithm::sbplx, "sbplx", nlopt::LN_SBPLX, false},
};
const AlgorithmEntry& info(Algorithm a) { return entry_of(kAlgorithms, a); }
constexpr EnumName<Objective> kObjectives[] = {
    {Objective::centre, "centre"}, {Objective::margin, "margin"}, {Objective::centre, "center"}};

constexpr double kFailedObjective = 1e6;
constexpr double kPenalty = 100.0;

// Evaluations in normalised coordinates u in [0,1]^d, cached so that the
// objective and the constraints at one point cost one model evaluation.
class Evaluation {
 public:
  Evaluation(const Problem& p, Evaluator& ev, const OptimizeOptions& o) : p_(p), ev_(ev), o_(o), space_(p.design_space()) {}

  struct Point {
    std::vector<double> x, q, margins;
    bool ok = false;
    double objective = kFailedObjective, worst = -std::numeric_limits<double>::infinity();
  };

  const Point& at(const double* u) {
    std::vector<double> key(u, u + p_.dims());
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;
    Point pt;
    pt.x.resize(p_.dims());
    for (std::size_t i = 0; i < p_.dims(); ++i) pt.x[i] = space_.lower(i) + std::clamp(u[i], 0.0, 1.0) * space_.width(i);
    const EvaluationBatch r = ev_.evaluate_one(pt.x);
    const ClassifiedBatch c = classify(p_, r);
    pt.ok = r.ok(0);
    if (pt.ok) {
      pt.q.assign(r.values.data(), r.values.data() + r.values.cols());
      pt.margins.assign(c.margins.data(), c.margins.data() + c.margins.cols());
      pt.worst = c.worst_margin[0];
      pt.objective = o_.objective == Objective::centre ? centre_objective(p_, pt.q) : -pt.worst;
    }
    record(pt);
    return cache_.emplace(std::move(key), std::move(pt)).first->second;
  }

  double objective(const double* u, bool penalised) {
    const Point& pt = at(u);
    if (!pt.ok || !penalised) return pt.objective;
    double penalty = 0.0;
    for (double m : pt.margins) penalty += std::max(0.0, -m);
    return pt.objective + kPenalty * penalty;
  }

  std::vector<OptimizeIteration> history;
  const Point* best() const { return best_; }
  std::size_t evaluations() const { return history.size(); }

 private:
  void record(const Point& pt) {
    OptimizeIteration it;
    it.evaluation = history.size() + 1;
    it.objective = pt.objective;
    it.worst_margin = pt.worst;
    it.feasible = pt.ok && pt.worst >= 0.0;
    it.failed = !pt.ok;
    history.push_back(it);
    best_candidates_.push_back(pt);
    const Point& cand = best_candidates_.back();
    auto better = [](const Point& a, const Point& b) {
      const bool fa = a.ok && a.worst >= 0, fb = b.ok && b.worst >= 0;
      if (fa != fb) return fa;
      if (fa) return a.objective < b.objective;
      return a.worst > b.worst;
    };
    if (!best_ || better(cand, *best_)) best_ = &cand;
  }
  const Problem& p_;
  Evaluator& ev_;
  const OptimizeOptions& o_;
  Box space_;
  std::map<std::vector<double>, Point> cache_;
  std::deque<Point> best_candidates_;
  const Point* best_ = nullptr;
};

struct Data {
  Evaluation* eval;
  const OptimizeOptions* options;
  const Problem* problem;
  std::size_t constraint = 0;
  bool penalised = false;
};

// Central differences in u for SLSQP; each probe is a cached model evaluation.
template <typename F>
void gradient(F f, const std::vector<double>& u, std::vector<double>& grad, double h) {
  std::vector<double> v = u;
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double lo = std::max(0.0, u[i] - h), hi = std::min(1.0, u[i] + h);
    v[i] = hi;
    const double fh = f(v.data());
    v[i] = lo;
    const double fl = f(v.data());
    v[i] = u[i];
    grad[i] = hi > lo ? (fh - fl) / (hi - lo) : 0.0;
  }
}

double objective_fn(const std::vector<double>& u, std::vector<double>& grad, void* raw) {
  auto* d = static_cast<Data*>(raw);
  auto f = [d](const double* x) { return d->eval->objective(x, d->penalised); };
  if (!grad.empty()) gradient(f, u, grad, d->options->fd_step);
  return f(u.data());
}

double constraint_fn(const std::vector<double>& u, std::vector<double>& grad, void* raw) {
  auto* d = static_cast<Data*>(raw);
  auto f = [d](const double* x) {
    const auto& pt = d->eval->at(x);
    return pt.ok ? -pt.margins[d->constraint] : 1.0;  // <= 0 when the requirement holds
  };
  if (!grad.empty()) gradient(f, u, grad, d->options->fd_step);
  return f(u.data());
}

std::string result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "objective target reached";
    case nlopt::FTOL_REACHED: return "objective tolerance reached";
    case nlopt::XTOL_REACHED: return "variable tolerance reached";
    case nlopt::MAXEVAL_REACHED: return "evaluation budget reached";
    case nlopt::MAXTIME_REACHED: return "time limit reached";
    case nlopt::ROUNDOFF_LIMITED: return "round-off limited";
    case nlopt::FORCED_STOP: return "forced stop";
    default: return fmt::format("nlopt result {}", static_cast<int>(r));
  }
}

}  // namespace

std::string_view to_string(Objective o) { return name_of(kObjectives, o); }
std::optional<Objective> objective_from_string(std::string_view s) { return value_of(kObjectives, s); }
std::string_view to_string(Algorithm a) { return name_of(kAlgorithms, a); }
std::optional<Algorithm> algorithm_from_string(std::string_view s) { return value_of(kAlgorithms, s); }
std::vector<std::string> algorithm_names() { return enum_names(kAlgorithms); }

bool OptimizeOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (max_evaluations < 2) return fail("max_evaluations must be at least 2");
  if (!(xtol_rel > 0)) return fail("xtol_rel must be positive");
  if (!(initial_step > 0 && initial_step <= 1)) return fail("initial_step must be in (0, 1]");
  if (!(fd_step > 0 && fd_step < 0.5)) return fail("fd_step must be in (0, 0.5)");
  return true;
}

double centre_objective(const Problem& p, std::span<const double> q) {
  double worst = -std::numeric_limits<double>::infinity();
  bool any = false;
  for (const auto& r : p.requirements) {
    const double v = q[r.qoi_index];
    if (r.min && r.max) {
      const double mid = 0.5 * (*r.min + *r.max), half = 0.5 * (*r.max - *r.min);
      worst = std::max(worst, std::abs(v - mid) / half);
      any = true;
    }
  }
  // Only one-sided requirements: no middle to aim for; the worst margin decides.
  if (!any) {
    worst = std::numeric_limits<double>::infinity();
    for (const auto& r : p.requirements) worst = std::min(worst, r.margin(q[r.qoi_index]));
    return -worst;
  }
  return worst;
}

OptimizeResult optimize_design(const Problem& p, Evaluator& ev, const OptimizeOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("OptimizeOptions: " + why);
  if (p.requirements.empty()) throw InputError(fmt::format("{}: optimisation needs requirements", p.origin()));
  const std::size_t d = p.dims();
  const Box space = p.design_space();
  std::vector<double> u(d);
  const std::vector<double> start = o.start.empty() ? p.reference() : o.start;
  for (std::size_t i = 0; i < d; ++i) u[i] = std::clamp((start[i] - space.lower(i)) / space.width(i), 0.0, 1.0);

  Evaluation eval(p, ev, o);
  const AlgorithmEntry& alg = info(o.algorithm);
  nlopt::opt opt(alg.nl, static_cast<unsigned>(d));
  opt.set_lower_bounds(std::vector<double>(d, 0.0));
  opt.set_upper_bounds(std::vector<double>(d, 1.0));
  opt.set_maxeval(static_cast<int>(o.max_evaluations));
  opt.set_xtol_rel(o.xtol_rel);
  opt.set_initial_step(std::vector<double>(d, o.initial_step));
  Data obj{&eval, &o, &p, 0, !alg.constraints};
  opt.set_min_objective(objective_fn, &obj);
  std::vector<Data> cons;
  if (alg.constraints) {
    cons.reserve(p.requirements.size());
    for (std::size_t k = 0; k < p.requirements.size(); ++k) cons.push_back({&eval, &o, &p, k, false});
    for (auto& c : cons) opt.add_inequality_constraint(constraint_fn, &c, 1e-9);
  }

  OptimizeResult res;
  double f = 0.0;
  try {
    res.stop_reason = result_name(opt.optimize(u, f));
  } catch (const nlopt::roundoff_limited&) {
    res.stop_reason = "round-off limited";
  } catch (const std::runtime_error& e) {
    res.stop_reason = std::string("stopped: ") + e.what();
  }
  res.history = eval.history;
  res.evaluations = eval.evaluations();
  const auto* best = eval.best();
  if (!best || !best->ok) throw RuntimeError("optimisation: every evaluation failed");
  res.design = best->x;
  res.qois = best->q;
  res.margins = best->margins;
  res.objective = best->objective;
  res.feasible = best->worst >= 0.0;
  return res;
}

Json OptimizeResult::to_json(const Problem& p, const OptimizeOptions& o) const {
  Json j;
  j["problem"] = p.name;
  j["objective"] = std::string(component::to_string(o.objective));
  j["algorithm"] = std::string(component::to_string(o.algorithm));
  j["feasible"] = feasible;
  j["objective_value"] = objective;
  j["evaluations"] = evaluations;
  j["stop_reason"] = stop_reason;
  j["design"] = design_values_json(p, design);
  j["qoi"] = Json::object();
  for (std::size_t q = 0; q < p.qois.size(); ++q) j["qoi"][p.qois[q].name] = qois[q];
  j["requirements"] = Json::array();
  for (std::size_t k = 0; k < p.requirements.size(); ++k) {
    const auto& r = p.requirements[k];
    j["requirements"].push_back({{"id", r.id}, {"qoi", r.qoi}, {"text", r.describe()}, {"value", qois[r.qoi_index]},
                                 {"margin", margins[k]}, {"holds", margins[k] >= 0}});
  }
  j["history"] = Json::array();
  for (const auto& h : history)
    j["history"].push_back({{"evaluation", h.evaluation}, {"objective", h.failed ? Json(nullptr) : Json(h.objective)},
                            {"worst_margin", h.failed ? Json(nullptr) : Json(h.worst_margin)}, {"feasible", h.feasible}});
  return j;
}

std::string OptimizeResult::history_csv() const {
  CsvWriter w({"evaluation", "objective", "worst_margin", "feasible", "failed"});
  for (const auto& h : history) {
    w.field(static_cast<long long>(h.evaluation));
    if (h.failed) w.field(std::string_view("")).field(std::string_view(""));
    else w.field(h.objective).field(h.worst_margin);
    w.field(static_cast<long long>(h.feasible)).field(static_cast<long long>(h.failed));
    w.end_row();
  }
  return w.str();
}

std::string OptimizeResult::BriefReport(const Problem& p) const {
  std::string s = fmt::format("{} after {} evaluations ({}); objective {:.6g}\n",
                              feasible ? "found a design that meets every requirement" : "NO design meeting every requirement found",
                              evaluations, stop_reason, objective);
  for (std::size_t v = 0; v < p.dims(); ++v)
    s += fmt::format("  {:<10} = {:<12.6g} {}\n", p.variables[v].name, design[v], p.variables[v].unit);
  for (std::size_t k = 0; k < p.requirements.size(); ++k) {
    const auto& r = p.requirements[k];
    s += fmt::format("  {:<10} = {:<12.6g} {:<8} {}  ({})\n", r.qoi, qois[r.qoi_index], p.qois[r.qoi_index].unit,
                     margins[k] >= 0 ? "pass" : "FAIL", r.describe());
  }
  return s;
}

}  // namespace solspace::component
