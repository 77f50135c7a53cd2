#include "solspace/compensation/compensation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "solspace/core/error.hpp"
#include "solspace/frugal/frugal_box.hpp"

namespace solspace {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// n values evenly over [range.lower, range.upper], both ends included.
std::vector<double> grid_values(const Interval& range, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i)
    v[i] = i + 1 == n ? range.upper : range.lower + range.width() * static_cast<double>(i) / static_cast<double>(n - 1);
  return v;
}

std::size_t argmax(const std::vector<double>& v) {
  return static_cast<std::size_t>(std::max_element(v.begin(), v.end()) - v.begin());  // the first of ties
}

// The grid's indices coarse to fine: both ends (upper first), then the
// midpoints of the gaps left, breadth first (9 values: 8 0 4 2 6 1 3 5 7). A
// fixed order, so that the choice does not depend on what ran before.
std::vector<std::size_t> coarse_to_fine(std::size_t n) {
  std::vector<std::size_t> order = {n - 1, 0};
  std::vector<std::pair<std::size_t, std::size_t>> gaps = {{0, n - 1}};
  for (std::size_t k = 0; k < gaps.size(); ++k) {
    const auto [lo, hi] = gaps[k];
    if (hi - lo < 2) continue;
    const std::size_t mid = lo + (hi - lo) / 2;
    order.push_back(mid);
    gaps.push_back({lo, mid});
    gaps.push_back({mid, hi});
  }
  return order;
}

}  // namespace

std::string_view to_string(LateStop s) { return s == LateStop::best ? "best" : "first-good"; }

std::optional<LateStop> late_stop_from_string(std::string_view name) {
  if (name == "first-good") return LateStop::first_good;
  if (name == "best") return LateStop::best;
  return std::nullopt;
}

std::optional<OptionError> parse_late_stop(std::string_view name, LateStop& stop) {
  const auto s = late_stop_from_string(name);
  if (!s) return OptionError{"late_stop", fmt::format("must be \"first-good\" or \"best\"; found \"{}\"", name)};
  stop = *s;
  return std::nullopt;
}

std::optional<OptionError> LateSearchOptions::Validate() const {
  if (grid < 2) return OptionError{"late_grid", "must be at least 2 (both ends of the late range)"};
  if (interval_grid < 2) return OptionError{"late_interval_grid", "must be at least 2 (both ends of the late range)"};
  if (!(tolerance > 0.0 && tolerance < 1.0))
    return OptionError{"late_tolerance", fmt::format("must lie in (0, 1) (a share of the late range); found {}", tolerance)};
  return std::nullopt;
}

LateSearch::LateSearch(const Problem& problem, Model model, std::size_t late, LateSearchOptions options)
    : requirements_(problem.requirements), late_(late), dims_(problem.dims()), options_(options) {
  if (late >= problem.dims()) throw std::invalid_argument("LateSearch: the late variable's index is out of range");
  if (const auto e = options.Validate()) throw InputError(e->text());
  range_ = problem.design_space().interval(late);
  EvaluatorOptions eo;
  eo.threads = 1;  // the outer evaluator runs early designs in parallel
  evaluator_ = std::make_unique<Evaluator>(std::move(model), eo);
}

LateSearch::LateSearch(const LateSearch& other, Model model)
    : requirements_(other.requirements_), late_(other.late_), dims_(other.dims_), range_(other.range_), options_(other.options_) {
  EvaluatorOptions eo;
  eo.threads = 1;
  evaluator_ = std::make_unique<Evaluator>(std::move(model), eo);
}

LateSearch LateSearch::clone() const { return LateSearch(*this, evaluator_->model().clone()); }

std::vector<double> LateSearch::full_design(std::span<const double> early, double late) const {
  return with_late_value(early, late_, late);
}

EvaluationBatch LateSearch::evaluate(std::span<const double> early, const std::vector<double>& lates) const {
  if (early.size() + 1 != dims_)
    throw std::invalid_argument(fmt::format("LateSearch: an early design has {} values, expected {}", early.size(), dims_ - 1));
  Matrix x(static_cast<Eigen::Index>(lates.size()), static_cast<Eigen::Index>(dims_));
  for (std::size_t i = 0; i < lates.size(); ++i) {
    const auto d = full_design(early, lates[i]);
    for (std::size_t j = 0; j < dims_; ++j) x(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = d[j];
  }
  return evaluator_->evaluate(x);
}

double LateSearch::worst_margin(const EvaluationBatch& b, std::size_t i) const {
  if (!b.ok(i)) return -kInf;
  double w = kInf;
  for (const auto& r : requirements_) w = std::min(w, r.margin(b.values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(r.qoi_index))));
  return w;
}

LateChoice LateSearch::choose(std::span<const double> early) const {
  LateChoice c;
  const std::vector<double> lates = grid_values(range_, options_.grid);
  auto keep = [&c](double late, double margin, const EvaluationBatch& b, std::size_t i) {
    c.late = late;
    c.worst_margin = margin;
    const auto row = b.values.row(static_cast<Eigen::Index>(i));
    c.values.assign(row.begin(), row.end());
  };
  // Each grid value's evaluation: one batch for LateStop::best, else one
  // value at a time, coarse to fine, up to the first good one.
  std::vector<EvaluationBatch> batches;
  std::vector<std::pair<std::size_t, std::size_t>> at(lates.size());  // grid index -> (batch, row)
  std::vector<double> margins(lates.size(), -kInf);
  if (options_.stop == LateStop::best) {
    batches.push_back(evaluate(early, lates));
    c.evaluations = lates.size();
    for (std::size_t i = 0; i < lates.size(); ++i) at[i] = {0, i}, margins[i] = worst_margin(batches[0], i);
  } else {
    for (const std::size_t i : coarse_to_fine(lates.size())) {
      batches.push_back(evaluate(early, {lates[i]}));
      ++c.evaluations;
      at[i] = {batches.size() - 1, 0};
      margins[i] = worst_margin(batches.back(), 0);
      if (margins[i] >= 0.0) break;
    }
  }
  const std::size_t k = argmax(margins);
  if (margins[k] == -kInf) {
    c.failed = true;
    c.error = fmt::format("every late value evaluated failed ({} values of {}); the first evaluated: {}", lates.size(),
                          evaluator_->model().input_names()[late_], batches[0].errors[0]);
    return c;
  }
  keep(lates[k], margins[k], batches[at[k].first], at[k].second);

  // No good grid value: refine the best one's bracket by golden section on
  // the worst margin (a local search; it stops at the first good value).
  if (margins[k] < 0.0) {
    const double width_tol = options_.tolerance * range_.width();
    auto f = [&](double late) {
      const EvaluationBatch b = evaluate(early, {late});
      ++c.evaluations;
      const double m = worst_margin(b, 0);
      if (m > c.worst_margin) keep(late, m, b, 0);
      return m;
    };
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    double a = lates[k == 0 ? 0 : k - 1], b = lates[std::min(k + 1, lates.size() - 1)];
    double x1 = b - r * (b - a), x2 = a + r * (b - a);
    double f1 = f(x1), f2 = c.worst_margin < 0.0 ? f(x2) : 0.0;
    while (c.worst_margin < 0.0 && b - a > width_tol) {
      if (f1 >= f2) {
        b = x2, x2 = x1, f2 = f1;
        x1 = b - r * (b - a);
        f1 = f(x1);
      } else {
        a = x1, x1 = x2, f1 = f2;
        x2 = a + r * (b - a);
        f2 = f(x2);
      }
    }
  }
  c.good = c.worst_margin >= 0.0;
  return c;
}

double LateSearch::bisect(std::span<const double> early, double good, double bad, std::size_t& evaluations) const {
  const double width_tol = options_.tolerance * range_.width();
  while (std::abs(good - bad) > width_tol) {
    const double mid = 0.5 * (good + bad);
    const EvaluationBatch b = evaluate(early, {mid});
    ++evaluations;
    (worst_margin(b, 0) >= 0.0 ? good : bad) = mid;
  }
  return good;
}

std::vector<Interval> LateSearch::admissible(std::span<const double> early, std::size_t* evaluations) const {
  const LateChoice c = choose(early);
  std::size_t count = c.evaluations;
  std::vector<double> lates = grid_values(range_, options_.interval_grid);
  if (c.good && std::find(lates.begin(), lates.end(), c.late) == lates.end()) {
    lates.push_back(c.late);  // a good value the search found between the grid's points
    std::sort(lates.begin(), lates.end());
  }
  const EvaluationBatch b = evaluate(early, lates);
  count += lates.size();
  std::vector<bool> good(lates.size());
  for (std::size_t i = 0; i < lates.size(); ++i) good[i] = worst_margin(b, i) >= 0.0;

  std::vector<Interval> intervals;
  for (std::size_t i = 0; i < lates.size(); ++i) {
    if (!good[i]) continue;
    std::size_t j = i;
    while (j + 1 < lates.size() && good[j + 1]) ++j;
    const double lower = i > 0 ? bisect(early, lates[i], lates[i - 1], count) : lates[i];
    const double upper = j + 1 < lates.size() ? bisect(early, lates[j], lates[j + 1], count) : lates[j];
    intervals.push_back({lower, upper});
    i = j;
  }
  if (evaluations) *evaluations += count;
  return intervals;
}

CompensatedModel::CompensatedModel(const Problem& problem, const Model& model, std::size_t late, LateSearchOptions options)
    : search_(problem, model.clone(), late, options), evaluations_(std::make_shared<std::atomic<std::size_t>>(0)) {
  for (std::size_t i = 0; i < problem.dims(); ++i)
    if (i != late) inputs_.push_back(problem.variables[i].name);
}

CompensatedModel::CompensatedModel(const CompensatedModel& other)
    : search_(other.search_.clone()), inputs_(other.inputs_), evaluations_(other.evaluations_) {}

std::vector<std::string> CompensatedModel::input_names() const { return inputs_; }

std::vector<std::string> CompensatedModel::output_names() const {
  std::vector<std::string> names = search_.model().output_names();
  names.push_back(search_.model().input_names()[search_.late()] + "_late");
  return names;
}

ThreadSafety CompensatedModel::thread_safety() const {
  // Each copy owns its search (and its clone of the wrapped model).
  return search_.model().thread_safety() == ThreadSafety::none ? ThreadSafety::none : ThreadSafety::basic;
}

void CompensatedModel::evaluate(const Matrix& designs, EvaluationBatch& out) const {
  for (Eigen::Index i = 0; i < designs.rows(); ++i) {
    const auto row = designs.row(i);
    const std::vector<double> early(row.begin(), row.end());
    const LateChoice c = search_.choose(early);
    *evaluations_ += c.evaluations;
    const auto k = static_cast<std::size_t>(i);
    if (c.failed) {
      out.fail(k, c.error);
      continue;
    }
    for (std::size_t q = 0; q < c.values.size(); ++q) out.values(i, static_cast<Eigen::Index>(q)) = c.values[q];
    out.values(i, static_cast<Eigen::Index>(c.values.size())) = c.late;
  }
}

std::optional<std::size_t> late_variable(const Problem& problem) {
  for (std::size_t i = 0; i < problem.dims(); ++i)
    if (problem.variables[i].late) return i;
  return std::nullopt;
}

Problem with_late_variable(const Problem& problem, const std::string& name, const std::string& context) {
  const auto i = problem.variable_index(name);
  if (!i) throw InputError(fmt::format("{}: unknown variable '{}' (not in problem '{}')", context, name, problem.name));
  if (problem.dims() < 2)
    throw InputError(fmt::format("{}: '{}' is the only variable and cannot be late: a compensation space needs early variables",
                                 context, name));
  Problem q = problem;
  for (auto& v : q.variables) v.late = v.name == name;
  return q;
}

std::vector<double> with_late_value(std::span<const double> early, std::size_t late, double value) {
  std::vector<double> x(early.begin(), early.end());
  x.insert(x.begin() + static_cast<std::ptrdiff_t>(late), value);
  return x;
}

Problem early_problem(const Problem& problem, std::size_t late) {
  Problem q = problem;
  const Variable& v = problem.variables.at(late);
  q.variables.erase(q.variables.begin() + static_cast<std::ptrdiff_t>(late));
  const std::string output = v.name + "_late";
  if (problem.qoi_index(output))
    throw InputError(fmt::format("{}: the QoI '{}' clashes with the output that reports the late value of '{}'; rename it",
                                 problem.origin(), output, v.name));
  q.qois.push_back(Qoi{output, v.unit, fmt::format("the value of the late variable {} the late search chose", v.name)});
  auto drop = [late](std::vector<double> x) {
    x.erase(x.begin() + static_cast<std::ptrdiff_t>(late));
    return x;
  };
  for (auto& d : q.designs) d.values = drop(std::move(d.values));
  for (auto& b : q.boxes) b.box = Box(drop(b.box.lower()), drop(b.box.upper()));
  return q;
}

namespace {

void reject_late_key(const std::map<std::string, double>& m, const std::string& late, const char* what) {
  if (m.count(late))
    throw InputError(fmt::format("{}: '{}' is the late variable: its value is chosen per early design, so it cannot be {}",
                                 what, late, std::string_view(what) == "fix" ? "fixed" : "given a box setting"));
}

}  // namespace

CompensationResult compensated_box(const Problem& problem, const Model& model, const BoxOptions& options,
                                   const LateSearchOptions& late_options, EvaluatorOptions evaluator_options,
                                   const std::optional<Box>& start_box) {
  const auto late = late_variable(problem);
  if (!late) throw InputError(fmt::format("{}: no late variable: mark one `late = true`", problem.origin()));
  const std::string& name = problem.variables[*late].name;
  reject_late_key(options.fixed, name, "fix");
  reject_late_key(options.min_widths, name, "min_width");
  reject_late_key(options.weights, name, "weight");
  if (const auto e = late_options.Validate()) throw InputError(e->text());

  CompensationResult r;
  r.late = *late;
  r.margin_reserve = options.margin_reserve;
  r.early = early_problem(problem, *late);
  if (const auto e = options.Validate(r.early)) throw InputError(e->text());
  // The late search decides "good" on the requirements the box is certified
  // against: with the reserve (compute_box tightens the early problem's alike).
  const CompensatedModel compensated(with_margin_reserve(problem, options.margin_reserve), model, *late, late_options);
  evaluator_options.store.reset();
  Evaluator ev(Model(compensated), std::move(evaluator_options));
  r.box = compute_box(r.early, ev, options, start_box);
  r.model_evaluations = compensated.model_evaluations();
  if (r.box.start.found) {
    // The admissible late values are a statement about the requirements
    // themselves, so without the reserve.
    r.centre = r.box.box.center();
    const LateSearch truth(problem, model.clone(), *late, late_options);
    r.centre_intervals = truth.admissible(r.centre, &r.interval_evaluations);
  }
  return r;
}

nlohmann::ordered_json intervals_json(const std::vector<Interval>& intervals) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const auto& i : intervals) a.push_back({i.lower, i.upper});
  return a;
}

nlohmann::ordered_json compensation_json(const Problem& problem, const CompensationResult& result,
                                         const LateSearchOptions& late_options) {
  const Variable& v = problem.variables[result.late];
  nlohmann::ordered_json centre = nlohmann::ordered_json::object();
  for (std::size_t i = 0; i < result.centre.size(); ++i) centre[result.early.variables[i].name] = result.centre[i];
  return {{"variable", v.name},
          {"unit", v.unit},
          {"range", {v.lower, v.upper}},
          {"grid", late_options.grid},
          {"stop", to_string(late_options.stop)},
          {"tolerance", late_options.tolerance},
          {"margin_reserve", result.margin_reserve},
          {"interval_grid", late_options.interval_grid},
          {"early_designs", result.box.evaluations},
          {"model_evaluations", result.model_evaluations},
          {"centre", centre},
          {"centre_intervals", intervals_json(result.centre_intervals)},
          {"interval_evaluations", result.interval_evaluations}};
}

Box early_box(const Box& plain_box, std::size_t late) {
  std::vector<double> lo = plain_box.lower(), hi = plain_box.upper();
  lo.erase(lo.begin() + static_cast<std::ptrdiff_t>(late));
  hi.erase(hi.begin() + static_cast<std::ptrdiff_t>(late));
  return Box(lo, hi);
}

double projected_volume_fraction(const Problem& problem, std::size_t late, const Box& plain_box) {
  return early_box(plain_box, late).volume_fraction(early_problem(problem, late).design_space());
}

const std::vector<std::string>& late_search_keys() {
  static const std::vector<std::string> keys = {"late_grid", "late_stop", "late_tolerance", "late_interval_grid"};
  return keys;
}

LateSearchOptions read_late_search_options(const TomlReader& table) {
  LateSearchOptions o;
  o.grid = table.count("late_grid", o.grid, 2, 100000);
  if (table.has("late_stop"))
    if (const auto e = parse_late_stop(table.string_or("late_stop", ""), o.stop)) table.fail(e->key, e->message);
  o.interval_grid = table.count("late_interval_grid", o.interval_grid, 2, 100000);
  o.tolerance = table.number_or("late_tolerance", o.tolerance);
  if (const auto e = o.Validate()) table.fail(e->key, e->message);
  return o;
}

}  // namespace solspace
