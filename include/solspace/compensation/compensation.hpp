#pragma once
// Solution-compensation spaces (Vogt, Duddeck, Wahle, Zimmermann 2019): one
// variable is decided late (tuned on the prototype). An early design is good
// when some value of the late variable in its range makes the design good;
// the box optimiser then runs, unchanged, on the early variables, and the
// late variable's choice is a rule (the admissible late values of each early
// design), not an interval.
//
// This is a model transformation: CompensatedModel wraps any model and
// evaluates an early design by a bounded one-dimensional search over the late
// range on the wrapped model. Existence is decided up to the search's
// resolution (LateSearchOptions); every evaluation of the wrapped model is
// counted. docs/solution-compensation.md describes the algorithm.
#include <atomic>
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solspace/box/optimizer.hpp"
#include "solspace/box/options.hpp"
#include "solspace/core/box.hpp"
#include "solspace/core/problem.hpp"
#include "solspace/core/toml_reader.hpp"
#include "solspace/models/evaluator.hpp"
#include "solspace/models/model.hpp"

namespace solspace {

// When the late search stops on the grid (LateSearchOptions::stop).
enum class LateStop {
  first_good,  // "first-good": the grid one value at a time (both ends, then halving), up to the first good one
  best,        // "best": the whole grid in one batch, and the best of it (the largest worst margin)
};
std::string_view to_string(LateStop s);
std::optional<LateStop> late_stop_from_string(std::string_view name);
// The stop named in a file or on the command line; an error at "late_stop"
// for a name that is none.
std::optional<OptionError> parse_late_stop(std::string_view name, LateStop& stop);

struct LateSearchOptions {
  // Late values evaluated evenly over the late range, both ends included.
  std::size_t grid = 9;
  // Existence needs one good value, so by default the grid stops at the first;
  // "best" costs the whole grid per early design and reports the best value.
  LateStop stop = LateStop::first_good;
  // Refinement and interval edges stop when the bracket is narrower than
  // this share of the late range.
  double tolerance = 1e-3;
  // Late values of the grid behind admissible_late_intervals().
  std::size_t interval_grid = 33;

  // Keys as in a file: "late_grid", "late_stop", "late_tolerance", "late_interval_grid".
  std::optional<OptionError> Validate() const;
};

// What the late search found for one early design.
struct LateChoice {
  bool good = false;    // some late value makes the design good
  bool failed = false;  // every late value evaluated failed; `error` says why
  // The good late value (the first or the best, LateStop), or the best found.
  // With first-good, worst_margin and values are those at the first good
  // value: a lower bound of the best margin, the same class.
  double late = 0.0;
  double worst_margin = -std::numeric_limits<double>::infinity();
  std::vector<double> values;  // the wrapped model's QoIs at `late`
  std::string error;
  std::size_t evaluations = 0;  // of the wrapped model
};

// The search on one wrapped model. Not thread-safe for a ThreadSafety::basic
// model: give each thread its own (CompensatedModel's copies do).
class LateSearch {
 public:
  // `late`: the late variable's index in `problem`, whose variables are the
  // model's inputs in order.
  LateSearch(const Problem& problem, Model model, std::size_t late, LateSearchOptions options = {});
  LateSearch(LateSearch&&) = default;

  // `early` has one value per early variable (the problem's order, late left out).
  LateChoice choose(std::span<const double> early) const;
  // The late values for which `early` is good, as disjoint intervals in
  // increasing order (empty: none found): a grid of options.interval_grid
  // points (and the choose() value), each good/bad edge bisected to the
  // tolerance; each interval's ends are good late values. Adds the wrapped
  // model's evaluations to `*evaluations` when given.
  std::vector<Interval> admissible(std::span<const double> early, std::size_t* evaluations = nullptr) const;

  const Model& model() const { return evaluator_->model(); }
  std::size_t late() const { return late_; }
  const LateSearchOptions& options() const { return options_; }
  Interval range() const { return range_; }
  // An independent search on a clone of the wrapped model.
  LateSearch clone() const;

 private:
  LateSearch(const LateSearch& other, Model model);  // other's settings on `model`
  std::vector<double> full_design(std::span<const double> early, double late) const;
  // Evaluates the designs `early` x each late value on the wrapped model;
  // a design whose evaluation throws (or gives non-finite values) fails.
  EvaluationBatch evaluate(std::span<const double> early, const std::vector<double>& lates) const;
  double worst_margin(const EvaluationBatch& b, std::size_t i) const;
  // Between a good late value and a bad one, the good value closest to the edge.
  double bisect(std::span<const double> early, double good, double bad, std::size_t& evaluations) const;

  // One thread's evaluator: it isolates a design whose evaluation throws and
  // fails non-finite values, as the outer one does.
  std::unique_ptr<Evaluator> evaluator_;
  std::vector<Requirement> requirements_;
  std::size_t late_ = 0;
  std::size_t dims_ = 0;
  Interval range_;
  LateSearchOptions options_;
};

// The model of the early variables: an early design's QoIs are the wrapped
// model's at the late value LateSearch::choose() found (good when one is
// good), followed by that late value (the output "<late>_late"). It fails
// only when every late value evaluated failed. Copies evaluate on their own
// clone of the wrapped model and share the evaluation count.
class CompensatedModel {
 public:
  CompensatedModel(const Problem& problem, const Model& model, std::size_t late, LateSearchOptions options = {});
  CompensatedModel(const CompensatedModel& other);
  CompensatedModel& operator=(const CompensatedModel&) = delete;

  std::vector<std::string> input_names() const;
  std::vector<std::string> output_names() const;
  void evaluate(const Matrix& designs, EvaluationBatch& out) const;
  ThreadSafety thread_safety() const;
  std::string name() const { return "compensated " + search_.model().name(); }
  std::size_t preferred_batch_size() const { return 16; }
  bool expensive() const { return search_.model().expensive(); }

  // Evaluations of the wrapped model so far, by this model and its copies.
  std::size_t model_evaluations() const { return evaluations_->load(); }
  const LateSearch& search() const { return search_; }

 private:
  LateSearch search_;
  std::vector<std::string> inputs_;
  std::shared_ptr<std::atomic<std::size_t>> evaluations_;
};

// The index of the problem's late variable, if it has one.
std::optional<std::size_t> late_variable(const Problem& problem);
// The problem with `name` as its only late variable (`--late`, a step's
// `late`); InputError naming `context` for an unknown name or when it is the
// only variable.
Problem with_late_variable(const Problem& problem, const std::string& name, const std::string& context);
// The problem the box optimiser sees: the early variables, the QoIs followed
// by "<late>_late", the same requirements; named designs and boxes lose
// their late component.
Problem early_problem(const Problem& problem, std::size_t late);
// `early` with the late value inserted at its index.
std::vector<double> with_late_value(std::span<const double> early, std::size_t late, double value);

struct CompensationResult {
  std::size_t late = 0;  // the late variable's index in the full problem
  Problem early;         // early_problem()
  BoxResult box;         // on `early`; its evaluations count early designs
  std::size_t model_evaluations = 0;  // of the wrapped model by the box run
  std::vector<double> centre;         // the box's centre (early variables)
  std::vector<Interval> centre_intervals;  // its admissible late values (on the requirements, without the reserve)
  std::size_t interval_evaluations = 0;    // of the wrapped model for centre_intervals
  double margin_reserve = 0.0;             // the box options' (BoxOptions::margin_reserve)
};

// The compensated box: compute_box() (any mode) on the early problem with a
// CompensatedModel. `options` name early variables only (an InputError names
// a late variable that is fixed, given a minimum width or a weight).
// Evaluations run through an Evaluator with `evaluator_options` (no store:
// the early designs' values depend on the search options).
CompensationResult compensated_box(const Problem& problem, const Model& model, const BoxOptions& options,
                                   const LateSearchOptions& late_options, EvaluatorOptions evaluator_options = {},
                                   const std::optional<Box>& start_box = std::nullopt);

// The box file's "late" field: variable, unit, range, grid, tolerance,
// interval_grid, early_designs, model_evaluations, centre {var: value},
// centre_intervals [[lower, upper]...], interval_evaluations.
nlohmann::ordered_json compensation_json(const Problem& problem, const CompensationResult& result,
                                         const LateSearchOptions& late_options);
nlohmann::ordered_json intervals_json(const std::vector<Interval>& intervals);

// A plain box without the late variable's interval: a compensation box, since
// every early design in it has the plain box's late interval.
Box early_box(const Box& plain_box, std::size_t late);

// The plain box (all variables, of `problem`) projected onto the early
// variables: its volume fraction there, that is its volume fraction with the
// late variable's width share divided out; the measure to compare a
// compensated box's volume fraction against.
double projected_volume_fraction(const Problem& problem, std::size_t late, const Box& plain_box);

// The late search's keys of a step or file: late_grid, late_tolerance,
// late_interval_grid (an error names the key).
const std::vector<std::string>& late_search_keys();
LateSearchOptions read_late_search_options(const TomlReader& table);

}  // namespace solspace
