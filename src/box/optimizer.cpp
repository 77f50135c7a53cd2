#include "solspace/box/optimizer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <boost/math/special_functions/erf.hpp>
#include <fmt/format.h>

#include "solspace/box/growth.hpp"
#include "solspace/box/rebalance.hpp"
#include "solspace/box/run_base.hpp"
#include "solspace/box/trim.hpp"
#include "solspace/core/clock.hpp"
#include "solspace/core/error.hpp"
#include "solspace/sampling/sampling.hpp"

namespace solspace {

std::string_view to_string(BoxPhase p) {
  switch (p) {
    case BoxPhase::explore: return "explore";
    case BoxPhase::consolidate: return "consolidate";
    case BoxPhase::certify: return "certify";
    case BoxPhase::refine: return "refine";
  }
  return "?";
}

namespace {

using Clock = std::chrono::steady_clock;

// Seed streams, so that every random step draws from its own sequence.
constexpr std::uint64_t kStartStream = 1;
constexpr std::uint64_t kExploreStream = 1000;
constexpr std::uint64_t kConsolidateStream = 1'000'000;
constexpr std::uint64_t kStatementStream = 2'000'000;
constexpr std::uint64_t kSearchStream = 3'000'000;

// One run of the optimiser: the state shared by its phases.
class Run : BoxRunBase {
 public:
  Run(const Problem& problem, Evaluator& evaluator, const BoxOptions& options) : BoxRunBase(problem, evaluator, options) {
    batch_ = options.samples_for(dims_);
    budget_ = options.budget_for(dims_);
    result_.mode = options.mode;
    result_.seed = options.seed;
  }

  BoxResult run(const std::optional<Box>& start_box);

 private:
  // Evaluations the current phase may still use; `held_back_` keeps the
  // refinement's searches from eating the final statement's sample.
  std::size_t left() const { return budget_ > used() + held_back_ ? budget_ - used() - held_back_ : 0; }
  // Of the space the box may span: fixed variables (zero width) do not count.
  double volume_fraction(const Box& b) const { return b.volume_fraction(space_); }
  // The geometric-mean edge relative to the design space, over the weighted free variables.
  double mean_log_edge(const Box& b) const {
    double s = 0.0, w = 0.0;
    for (std::size_t i = 0; i < dims_; ++i) {
      if (trim_settings_.is_frozen(i) || trim_settings_.weight(i) == 0.0) continue;
      const double range = problem_.variables[i].upper - problem_.variables[i].lower;
      s += trim_settings_.weight(i) * std::log(std::max(b.width(i), 1e-300) / (range > 0.0 ? range : 1.0));
      w += trim_settings_.weight(i);
    }
    return w > 0.0 ? s / w : 0.0;
  }
  void record(BoxPhase phase, std::size_t samples, std::size_t good, double growth) {
    BoxIteration it;
    it.iteration = result_.history.size() + 1;
    it.phase = phase;
    it.volume_fraction = volume_fraction(box_);
    it.good_fraction = samples ? static_cast<double>(good) / static_cast<double>(samples) : 0.0;
    it.growth_rate = growth;
    it.samples = samples;
    it.evaluations = used();
    result_.history.push_back(it);
    if (options_.on_iteration) options_.on_iteration(it);
  }
  std::size_t count_good(std::size_t first, std::size_t last) const {
    std::size_t m = 0;
    for (std::size_t i = first; i < last; ++i) m += archive_.good(i) ? 1 : 0;
    return m;
  }
  // Rows [first, last) of the archive, split by class (failed counts as bad).
  void split(std::size_t first, std::size_t last, std::vector<std::size_t>& good, std::vector<std::size_t>& bad) const {
    for (std::size_t i = first; i < last; ++i) (archive_.good(i) ? good : bad).push_back(i);
  }
  // The bad designs a trim of `box` must exclude: every known one inside it
  // (archive rows before `end`), or only those from `first_current` on.
  std::vector<std::size_t> bad_to_exclude(const Box& box, std::size_t first_current,
                                          std::size_t end = std::numeric_limits<std::size_t>::max()) const {
    std::vector<std::size_t> bad;
    for (auto i : archive_.inside(box, options_.remember_bad_samples ? 0 : first_current))
      if (i < end && !archive_.good(i)) bad.push_back(i);
    return bad;
  }
  PurityStatement pool_purity(std::size_t boxes_tested) const {
    std::size_t good = 0;
    for (auto i : purity_pool_) good += archive_.good(i) ? 1 : 0;
    return purity_statement(good, purity_pool_.size(), options_.target_purity, options_.confidence, boxes_tested);
  }
  bool hopeless(const PurityStatement& st) const;
  // `quick`: while the box still holds violations they are easy to find, so
  // fewer corners and one short local search suffice to find the next one;
  // only a full search may certify.
  WorstCaseOptions search_options(bool quick = false) {
    WorstCaseOptions w = options_.worst_case;
    if (quick) {
      w.max_corners = std::min<std::size_t>(w.max_corners, 64);
      w.local_starts = std::min<std::size_t>(w.local_starts, 1);
      w.local_evaluations = std::max<std::size_t>(1, (w.local_evaluations ? w.local_evaluations : 20 * (free_dims_ + 1)) / 2);
    }
    w.seed = derive_seed(options_.seed, kSearchStream + result_.searches);
    if (options_.refine) w.critical_designs = std::min<std::size_t>(dims_, 8);
    ++result_.searches;
    return w;
  }

  bool start(const std::optional<Box>& start_box);
  void explore();
  void consolidate();
  bool certify(BoxPhase phase);
  void refine();
  bool fresh_statement();
  // A critical point for the refinement: where it lies on the box's faces,
  // its worst margin and that margin's slope (d evaluations unless given).
  void add_critical(const std::vector<double>& x, const std::vector<double>& margins, double worst,
                    std::vector<double> slope = {}) {
    if (margins.empty()) return;
    const auto req = static_cast<std::size_t>(std::min_element(margins.begin(), margins.end()) - margins.begin());
    if (slope.empty()) slope = margin_slope(problem_, evaluator_, box_, x, margins, req, &archive_);
    critical_.push_back({x, face_sides(box_, x), worst, std::move(slope)});
  }
  bool precheck(Box& candidate);
  void pool_statement();
  BoxResult finish();

  std::size_t batch_ = 0;        // designs sampled per iteration
  std::size_t budget_ = 0;       // evaluations the run may use
  Box box_;                      // the current box
  // The purity pool: archive rows drawn uniformly in box_ that did not shape
  // it (empty when the box changed since).
  std::vector<std::size_t> purity_pool_;
  // The boxes whose purity was tested in turn, counting the current one: in
  // consolidation, and (certified mode, separately) after certification.
  std::size_t boxes_tested_ = 1;
  std::size_t certified_tested_ = 0;
  std::size_t held_back_ = 0;  // see left()
  // Points the worst-case searches found, with their margins' slopes: the
  // linear model the refinement rebalances the box with.
  std::vector<CriticalPoint> critical_;
  BoxResult result_;  // filled as the phases go; finish() completes it
};


bool Run::start(const std::optional<Box>& start_box) {
  const auto t = Clock::now();
  if (start_box) {
    box_ = clip_start_box(*start_box);
    result_.start.design = box_.center();
    result_.start.found = true;
    result_.start.method = "start box";
    result_.start.detail = "exploration starts from the given box";
  } else {
    StartOptions so;
    so.seed = derive_seed(options_.seed, kStartStream);
    so.local_optimizer = options_.worst_case.local_optimizer;
    result_.start = find_start_design(problem_, evaluator_, space_, problem_.reference(), so, archive_, std::max<std::size_t>(1, budget_ / 4));
    box_ = Box(result_.start.design, result_.start.design);
  }
  result_.phases.start = {1, used(), seconds_since(t)};
  if (!result_.start.found) {
    result_.message = "no good design was found to start from: " + result_.start.detail;
    return false;
  }
  return true;
}

void Run::explore() {
  const auto t = Clock::now();
  const std::size_t e0 = used();
  const GrowthSettings gs{options_.min_growth_rate, options_.max_growth_rate, options_.target_good_fraction};
  const auto explore_budget = static_cast<std::size_t>(options_.exploration_share * static_cast<double>(budget_));
  double rate = options_.initial_growth_rate;
  double best_edge = -std::numeric_limits<double>::infinity();
  std::size_t stall = 0, iterations = 0;
  while (used() < explore_budget && result_.history.size() < options_.max_iterations) {
    const std::size_t n = std::min(batch_, left());
    if (n == 0) break;
    const Box grown = grow_box(box_, space_, rate, trim_settings_.frozen);
    const Matrix x = sample_box(options_.exploration_sampling, grown, n, derive_seed(options_.seed, kExploreStream + iterations));
    const std::size_t first = evaluate_into(problem_, evaluator_, x, archive_);
    ++iterations;
    std::vector<std::size_t> good, bad;
    split(first, archive_.size(), good, bad);
    // An overshoot (far fewer good samples than aimed at) leaves too few
    // samples to trim the large grown box reliably: keep the previous box and
    // grow less (the bad samples are remembered). At the smallest rate, or
    // when the trim keeps no good sample, there is nothing better to do.
    const double good_fraction = static_cast<double>(good.size()) / static_cast<double>(n);
    const bool overshoot = good_fraction < options_.overshoot_fraction * options_.target_good_fraction && rate > options_.min_growth_rate;
    if (!overshoot) {
      const TrimResult trimmed =
          trim_box(grown, archive_.designs(good), archive_.designs(bad_to_exclude(grown, first)), trim_settings_);
      if (trimmed.cuts) ++result_.sample_trims;
      if (trimmed.good_kept > 0) box_ = trimmed.box;
    } else {
      ++result_.rollbacks;
    }
    rate = adapt_growth_rate(rate, good.size(), n, gs);
    record(BoxPhase::explore, n, good.size(), rate);
    const double edge = mean_log_edge(box_);
    if (edge > best_edge + std::log1p(options_.stall_growth)) {
      best_edge = edge;
      stall = 0;
    } else if (++stall >= options_.stall_iterations) {
      break;
    }
  }
  result_.phases.explore = {iterations, used() - e0, seconds_since(t)};
}

// Whether proving the statement on the current box would take more samples
// than it is worth: the normal approximation of the posterior, with the
// posterior mean bad fraction b, needs about z^2 b (1 - b) / (1 - target -
// b)^2 samples; beyond the pool plus `proof_effort` x the all-good sample
// size, a trim (which removes the bad samples' regions and makes the box
// purer) is cheaper than more evidence.
bool Run::hopeless(const PurityStatement& st) const {
  const double n = static_cast<double>(st.samples);
  const double b = (static_cast<double>(st.samples - st.good) + 1.0) / (n + 2.0);
  const double gap = (1.0 - options_.target_purity) - b;
  if (!(gap > 0.0)) return true;
  const double z = std::sqrt(2.0) * boost::math::erf_inv(2.0 * st.required - 1.0);
  const double needed = z * z * b * (1.0 - b) / (gap * gap);
  return needed - n > options_.proof_effort * static_cast<double>(samples_for_statement(options_.target_purity, st.required));
}

void Run::consolidate() {
  const auto t = Clock::now();
  const std::size_t e0 = used();
  std::size_t iterations = 0;
  purity_pool_.clear();
  // Two stages alternate. Purging trims at every bad sample and tests
  // nothing, so it spends none of the error 1 - C; after a batch's worth of
  // consecutive good samples the box looks clean, and testing starts on
  // fresh samples. A test that turns hopeless trims and purges again.
  const std::size_t purge_run = batch_;
  bool testing = false, accepted = false;
  std::size_t clean_run = 0;
  auto trim_at = [&](std::size_t i, const std::vector<std::size_t>& shaping) {
    std::vector<std::size_t> good, bad;
    for (auto k : shaping) (archive_.good(k) ? good : bad).push_back(k);
    if (options_.remember_bad_samples) bad = bad_to_exclude(box_, 0, i + 1);
    const TrimResult trimmed = trim_box(box_, archive_.designs(good), archive_.designs(bad), trim_settings_);
    if (trimmed.cuts) ++result_.sample_trims;
    box_ = trimmed.box;
  };
  std::vector<std::size_t> purge;  // the samples read while purging the current box
  while (!accepted && left() > 0 && result_.history.size() < options_.max_iterations) {
    const std::size_t n = std::min(batch_, left());
    const Matrix x = sample_box(SamplingMethod::monte_carlo, box_, n, derive_seed(options_.seed, kConsolidateStream + iterations));
    const std::size_t first = evaluate_into(problem_, evaluator_, x, archive_);
    ++iterations;
    const std::size_t batch_good = count_good(first, archive_.size());
    // The batch is read in sample order. A trim uses only the samples read so
    // far; the later ones did not shape the new box, so those inside it are
    // fresh, uniform samples of it.
    for (std::size_t i = first; i < archive_.size() && !accepted; ++i) {
      if (!box_.contains(archive_.design(i))) continue;
      if (!testing) {
        purge.push_back(i);
        if (archive_.good(i)) {
          if (++clean_run >= purge_run && options_.mode == BoxMode::probabilistic) {
            testing = true;
            purity_pool_.clear();
          }
        } else {
          trim_at(i, purge);
          purge.clear();
          clean_run = 0;
        }
        continue;
      }
      purity_pool_.push_back(i);
      const PurityStatement st = pool_purity(boxes_tested_);
      if (st.holds()) {
        accepted = true;
      } else if (!archive_.good(i) && hopeless(st)) {
        trim_at(i, purity_pool_);
        // Every box tested spends part of the error 1 - C, also one given up
        // early: its test ran (and failed) on the way.
        ++boxes_tested_;
        purity_pool_.clear();
        purge.clear();
        testing = false;
        clean_run = 0;
      }
    }
    record(BoxPhase::consolidate, n, batch_good, 0.0);
    // In certified mode the worst-case search decides the box and a fresh
    // sample gives the statement; a clean batch is enough to hand over.
    if (options_.mode == BoxMode::certified && options_.certified_consolidation &&
        (batch_good == n || iterations >= options_.certified_consolidation))
      break;
  }
  if (!testing) purity_pool_.clear();
  result_.phases.consolidate = {iterations, used() - e0, seconds_since(t)};
}

bool Run::certify(BoxPhase phase) {
  const auto t = Clock::now();
  const std::size_t e0 = used();
  std::size_t iterations = 0;
  bool ok = false;
  // Where a margin is not smooth (a model switching between regimes), the
  // slope promises more than a trim delivers and the search finds nearly the
  // same violation again. Each trim that did not improve the worst margin by
  // a third doubles the overshoot (a line search along the trim direction);
  // one that did halves it.
  double overshoot = 0.1;
  double previous_margin = 0.0;
  bool quick = false;  // the first search is a full one: the box may be clean
  for (;;) {
    if (left() == 0) {
      result_.message = "the evaluation budget was spent before the worst-case search found no violation";
      break;
    }
    const std::size_t before = archive_.size();
    result_.worst_case = find_worst_case(problem_, evaluator_, box_, search_options(quick), &archive_, &archive_, left());
    ++iterations;
    record(phase, archive_.size() - before, count_good(before, archive_.size()), 0.0);
    const WorstCaseResult& wc = result_.worst_case;
    if (!wc.violates && quick && !wc.budget_exhausted) {
      quick = false;  // the quick search is clean: the full search decides
      continue;
    }
    if (!wc.violates) {
      if (wc.budget_exhausted) {
        result_.message = "the evaluation budget ran out during the worst-case search";
        break;
      }
      // The tightest points of a certified box tell the refinement which
      // faces cannot move freely.
      if (options_.refine)
        for (const auto& c : wc.critical)
          if (left() > dims_) add_critical(c.design, c.margins, c.worst_margin);
      ok = true;
      break;
    }
    // Shrink against the violation: with the margin's slope there, or (a
    // failed design, no usable slope) by moving the point's faces in by about
    // 1 % of their width.
    std::optional<ViolationTrim> trimmed;
    // (previous_margin is NaN after a failed design: no comparison, no escalation)
    if (iterations > 1 && !wc.failed && wc.worst_margin < previous_margin * (2.0 / 3.0))
      overshoot = std::min(2.0 * overshoot + 0.1, 12.8);
    else
      overshoot = std::max(0.1, 0.5 * overshoot);
    previous_margin = wc.failed ? std::numeric_limits<double>::quiet_NaN() : wc.worst_margin;
    if (options_.slope_trim && !wc.failed && wc.requirement < problem_.requirements.size() && left() >= dims_) {
      auto slope = margin_slope(problem_, evaluator_, box_, wc.design, wc.margins, wc.requirement, &archive_);
      trimmed = trim_against_violation(box_, wc.design, wc.worst_margin, slope, trim_settings_, overshoot);
      add_critical(wc.design, wc.margins, wc.worst_margin, std::move(slope));
    }
    if (!trimmed) {
      std::vector<double> slope(dims_, 0.0);
      std::size_t faces = 0;
      for (std::size_t i = 0; i < dims_; ++i) {
        const double w = box_.width(i);
        if (!(w > 0.0)) continue;
        if (std::fabs(wc.design[i] - box_.upper(i)) <= kInteriorTolerance * w) slope[i] = -1.0 / w, ++faces;
        else if (std::fabs(wc.design[i] - box_.lower(i)) <= kInteriorTolerance * w) slope[i] = 1.0 / w, ++faces;
      }
      trimmed = trim_against_violation(box_, wc.design, -0.01 * static_cast<double>(std::max<std::size_t>(faces, 1)),
                                       slope, trim_settings_, overshoot - 0.1);
    }
    if (!trimmed) {
      result_.message = "the worst-case search found a violation that no allowed trim can exclude (fixed variables or minimum widths)";
      break;
    }
    box_ = trimmed->box;
    quick = options_.quick_searches;
    result_.history.back().volume_fraction = volume_fraction(box_);
    ++result_.violation_trims;
    purity_pool_.clear();  // the box changed: the pool no longer applies
  }
  BoxResult::Phase& stats = phase == BoxPhase::refine ? result_.phases.refine : result_.phases.certify;
  stats.iterations += iterations;
  stats.evaluations += used() - e0;
  stats.seconds += seconds_since(t);
  return ok;
}

// Where the known critical points go when the box becomes `candidate`: a
// cheap first test of a candidate (one batch) before the full search. The
// linear model is optimistic where margins curve down, so a candidate on the
// model's boundary often violates slightly; it is then trimmed against the
// worst moved point (which becomes a critical point) and tested again.
// Returns false when the candidate had to be given up.
bool Run::precheck(Box& candidate) {
  // Every evaluation here (the batch and the slopes of new critical points) counts for the refinement.
  struct Count {
    Run& run;
    std::size_t e0;
    ~Count() { run.result_.phases.refine.evaluations += run.used() - e0; }
  } count{*this, used()};
  for (int attempt = 0; attempt < 4; ++attempt) {
    if (critical_.empty() || left() < critical_.size() + dims_) return true;
    Matrix x(static_cast<Eigen::Index>(critical_.size()), static_cast<Eigen::Index>(dims_));
    for (std::size_t k = 0; k < critical_.size(); ++k)
      for (std::size_t i = 0; i < dims_; ++i) {
        const auto& c = critical_[k];
        double v = c.design[i];
        if (c.sides[i] == FaceSide::lower) v = candidate.lower(i);
        else if (c.sides[i] == FaceSide::upper) v = candidate.upper(i);
        x(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(i)) = std::clamp(v, candidate.lower(i), candidate.upper(i));
      }
    const std::size_t first = evaluate_into(problem_, evaluator_, x, archive_);
    std::size_t worst = first;
    for (std::size_t i = first; i < archive_.size(); ++i)
      if (archive_.worst_margin(i) < archive_.worst_margin(worst)) worst = i;
    if (archive_.worst_margin(worst) >= 0.0) return true;
    if (archive_.design_class(worst) != DesignClass::bad) return false;
    const auto xd = archive_.design(worst);
    const auto m = archive_.margins(worst);
    const std::vector<double> point(xd.begin(), xd.end());
    const Box saved = box_;
    box_ = candidate;  // the point lies on the candidate's faces
    add_critical(point, std::vector<double>(m.begin(), m.end()), archive_.worst_margin(worst));
    box_ = saved;
    const auto trimmed = trim_against_violation(candidate, point, critical_.back().margin, critical_.back().slope, trim_settings_);
    if (!trimmed) return false;
    candidate = trimmed->box;
  }
  return false;
}

void Run::refine() {
  const auto t = Clock::now();
  const std::size_t e0 = used();
  const double refine_s0 = result_.phases.refine.seconds;
  // Keep enough for the fresh purity sample.
  const std::size_t reserve = samples_for_statement(options_.target_purity, required_probability(options_.confidence, certified_tested_ + 1)) + batch_;
  const std::size_t spend = left() > reserve ? static_cast<std::size_t>(options_.refine_share * static_cast<double>(left() - reserve)) : 0;
  held_back_ = std::min(reserve, left());
  double trust = 0.25;
  for (std::size_t round = 0; round < 50 && used() - e0 < spend && trust >= 1.0 / 64.0; ++round) {
    auto candidate = rebalance_box(box_, space_, critical_, trim_settings_, trust);
    if (!candidate) break;
    if (!precheck(*candidate) || !(weighted_log_size(*candidate, trim_settings_) > weighted_log_size(box_, trim_settings_))) {
      trust *= 0.5;
      continue;
    }
    const Box saved = box_;
    const WorstCaseResult saved_worst = result_.worst_case;
    const std::string saved_message = result_.message;
    box_ = *candidate;
    // Violations the model did not know are trimmed away (and join the
    // model); the certified result is kept only when it is larger.
    const bool ok = certify(BoxPhase::refine);
    if (ok && weighted_log_size(box_, trim_settings_) > weighted_log_size(saved, trim_settings_) + 1e-9) {
      purity_pool_.clear();  // a new box: the pool no longer applies
      trust = std::min(2.0 * trust, 0.45);
    } else {
      box_ = saved;
      result_.worst_case = saved_worst;
      result_.message = saved_message;
      trust *= 0.5;
      if (!ok && left() == 0) break;
    }
  }
  held_back_ = 0;
  result_.phases.refine.seconds = refine_s0 + seconds_since(t);
}

void Run::pool_statement() { result_.purity = pool_purity(options_.mode == BoxMode::certified ? certified_tested_ : boxes_tested_); }

bool Run::fresh_statement() {
  const auto t = Clock::now();
  const std::size_t e0 = used();
  ++certified_tested_;  // a new box
  const std::size_t n = std::min(
      std::max(samples_for_statement(options_.target_purity, required_probability(options_.confidence, certified_tested_)), batch_), left());
  if (n > 0) {
    const Matrix x = sample_box(SamplingMethod::monte_carlo, box_, n, derive_seed(options_.seed, kStatementStream + result_.phases.statement.iterations));
    purity_pool_.clear();
    for (std::size_t i = evaluate_into(problem_, evaluator_, x, archive_); i < archive_.size(); ++i) purity_pool_.push_back(i);
  }
  ++result_.phases.statement.iterations;
  result_.phases.statement.evaluations += used() - e0;
  result_.phases.statement.seconds += seconds_since(t);
  pool_statement();
  return result_.purity.good == result_.purity.samples;
}

BoxResult Run::run(const std::optional<Box>& start_box) {
  if (start(start_box)) {
    explore();
    consolidate();
    if (options_.mode == BoxMode::probabilistic) {
      pool_statement();
      result_.worst_case = worst_known_design(archive_, purity_pool_);
      result_.converged = result_.purity.holds();
      if (!result_.converged) result_.message = "the evaluation budget was spent before the purity statement held";
    } else {
      // Certify; then the statement from fresh samples. A bad design among
      // them means the search missed a violation: certify again (the search
      // starts from the known designs, so it finds that one).
      for (int attempt = 0; attempt < 50; ++attempt) {
        result_.certified = certify(BoxPhase::certify);
        if (!result_.certified) break;
        if (options_.refine && attempt == 0) refine();
        // The statement rests on a fresh sample drawn after certification,
        // never on the consolidation samples (they were tested in their own
        // sequence, and the search started from them).
        if (fresh_statement()) break;
        result_.certified = false;
        if (left() == 0) {
          result_.message = "the evaluation budget was spent: the fresh purity sample holds bad designs the search had missed";
          break;
        }
      }
      if (result_.certified) {
        result_.worst_case.searched = true;
        result_.converged = result_.purity.holds();
        if (!result_.converged)
          result_.message = fmt::format("the box is certified, but its fresh sample of {} designs does not meet the purity statement",
                                   result_.purity.samples);
      } else {
        pool_statement();
      }
    }
  }
  return finish();
}

BoxResult Run::finish() {
  complete(result_, box_, budget_, batch_);
  return std::move(result_);
}

}  // namespace

namespace {

// The options checked, then the problem tightened by their margin reserve.
Problem checked_problem(const Problem& problem, const BoxOptions& options) {
  if (const auto e = options.Validate(problem)) throw InputError("box options: " + e->text());
  return with_margin_reserve(problem, options.margin_reserve);
}

}  // namespace

BoxOptimizer::BoxOptimizer(const Problem& problem, Evaluator& evaluator, BoxOptions options)
    : problem_(checked_problem(problem, options)), evaluator_(evaluator), options_(std::move(options)) {
  if (options_.mode == BoxMode::frugal)
    throw std::invalid_argument("BoxOptimizer: a frugal box comes from frugal_box() or compute_box() (solspace/frugal/frugal_box.hpp)");
}

BoxResult BoxOptimizer::run(const std::optional<Box>& start_box) {
  Run run(problem_, evaluator_, options_);
  return run.run(start_box);
}

BoxResult optimize_box(const Problem& problem, Evaluator& evaluator, const BoxOptions& options,
                       const std::optional<Box>& start_box) {
  return BoxOptimizer(problem, evaluator, options).run(start_box);
}

}  // namespace solspace
