#pragma once
// Options of the solution-box optimiser and of the worst-case search, as
// plain structs with IsValid() (in the manner of Ceres); algorithms are enums
// with string names (in the manner of NLopt). docs/solution-boxes.md explains
// every option. Validate() is the one check of the options: it names the key
// that is wrong (in its TOML spelling, box/options_file.hpp), so that the
// problem file's reader and the CLI report it at the key or the flag.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "solspace/sampling/sampling.hpp"

namespace solspace {

struct Problem;

// An invalid option: its key as a problem file spells it ("target_purity",
// "fix", "worst_case.tolerance"; the field's name where no file sets it) and
// what is wrong ("must lie strictly between 0 and 1, not 1.5").
struct OptionError {
  std::string key;
  std::string message;

  std::string text() const { return key + ": " + message; }
};

enum class BoxMode {
  certified,      // "certified": after the purity statement, a worst-case search finds no bad design in the box
  probabilistic,  // "probabilistic": stops after the purity statement
  frugal,         // "frugal": for expensive models; a GP decides where the true model is evaluated, and the
                  // certified mode's two statements are then made on the true model (frugal/frugal_box.hpp)
};
std::string_view to_string(BoxMode m);
// The modes whose box a worst-case search certifies (certified and frugal).
inline bool certifies(BoxMode m) { return m != BoxMode::probabilistic; }
std::optional<BoxMode> box_mode_from_string(std::string_view name);
std::vector<std::string> box_mode_names();

enum class TrimMethod {
  best,          // "best": the best result of greedy, centre-first and classic (most good kept, then most volume)
  greedy,        // "greedy": repeatedly the cut losing the fewest good samples per bad sample it excludes
  centre_first,  // "centre-first": each bad sample in turn, nearest the box centre first, by its cheapest cut
  classic,       // "classic": each bad sample in turn, in sample order, by its cheapest cut (Zimmermann & von Hoessle 2013)
};
std::string_view to_string(TrimMethod m);
std::optional<TrimMethod> trim_method_from_string(std::string_view name);

enum class LocalOptimizer {
  bobyqa,       // "bobyqa": NLopt LN_BOBYQA (quadratic models, bound constraints)
  cobyla,       // "cobyla": NLopt LN_COBYLA (linear models)
  nelder_mead,  // "nelder-mead": NLopt LN_NELDERMEAD
  sbplx,        // "sbplx": NLopt LN_SBPLX (Nelder-Mead on subspaces)
};
std::string_view to_string(LocalOptimizer m);
std::optional<LocalOptimizer> local_optimizer_from_string(std::string_view name);

// The search for the worst design in a box: the smallest worst normalised
// requirement margin. All seeds are evaluated in batches (in parallel); then
// corner descent and local searches refine the most critical ones.
struct WorstCaseOptions {
  // Every corner when the box has at most this many; otherwise this many
  // chosen corners (pointed to by the margins' slopes, by the worst known
  // designs, and at random), followed by a corner descent that flips one
  // variable at a time while that makes the margin worse.
  std::size_t max_corners = 256;
  std::size_t local_starts = 4;          // local searches from the most critical distinct seeds
  std::size_t local_evaluations = 0;     // per local search; 0: 20 (d + 1)
  LocalOptimizer local_optimizer = LocalOptimizer::bobyqa;
  double tolerance = 1e-7;               // relative to the box width, for the local search
  std::uint64_t seed = 1;                // the random corners
  // Also report this many of the most critical designs examined (the lowest
  // margins, one per pattern of faces they lie on), for the refinement.
  std::size_t critical_designs = 0;

  // Keys are prefixed "worst_case.".
  std::optional<OptionError> Validate() const;
  bool IsValid(std::string* why = nullptr) const;
};

// The frugal mode (BoxMode::frugal): Gaussian processes of the requirement
// margins, fitted to the true evaluations, stand in for the model while the
// box grows and is trimmed; true evaluations go where they decide something.
// docs/solution-boxes.md ("Frugal mode") explains every option.
struct FrugalOptions {
  std::size_t initial_designs = 0;  // the first true sample; 0: 4 (d + 1)
  // True evaluations per round; 0: d + 1. Set it to the number of workers
  // (threads or MPI ranks) an evaluation round can keep busy; the default does
  // not depend on them, so that the box does not either.
  std::size_t batch = 0;
  std::size_t max_rounds = 60;
  // The GPs' box is certified on the pessimistic margin mean - kappa x sd.
  double kappa = 1.0;
  // The rounds end when the box's geometric-mean edge has changed by less than
  // this (relative) for stable_rounds rounds in a row, every true evaluation
  // inside the box of those rounds being good.
  double stable_change = 0.003;
  std::size_t stable_rounds = 3;
  // Training points of the GPs: the true evaluations nearest the box (0: 400).
  std::size_t gp_points = 0;

  std::optional<OptionError> Validate() const;  // keys are prefixed "frugal."
};

struct BoxIteration;

struct BoxOptions {
  BoxMode mode = BoxMode::certified;
  std::uint64_t seed = 1;

  // Designs sampled per iteration; 0: max(100, 10 d).
  std::size_t samples_per_iteration = 0;
  // The evaluation budget of the whole run (start search, phases, certification); 0: 3000 + 1000 d
  // (frugal mode: 1000 + 100 d true evaluations).
  std::size_t max_evaluations = 0;
  // Exploration ends when it has used this share of the budget at the latest.
  double exploration_share = 0.6;

  // Growth: each face moves out by rate x the variable's design-space width.
  double initial_growth_rate = 0.05;
  double min_growth_rate = 1e-3;
  double max_growth_rate = 0.5;
  // The rate adapts so that this fraction of the samples in the grown box is good.
  double target_good_fraction = 0.8;
  // An exploration iteration whose good fraction falls below this share of
  // the target is undone (the box before it is kept, the rate drops): too few
  // good samples cannot trim the grown box reliably.
  double overshoot_fraction = 0.5;
  // Exploration ends when the box has not grown by more than stall_growth (as
  // a relative geometric-mean edge) for stall_iterations iterations.
  std::size_t stall_iterations = 6;
  double stall_growth = 0.002;
  std::size_t max_iterations = 500;  // exploration and consolidation iterations together

  // Consolidation samples on while the statement looks provable within this
  // many times the all-good sample size more samples (estimated from the bad
  // fraction so far); otherwise it trims. 0 trims at every bad sample.
  double proof_effort = 2.0;
  // Certified mode: consolidation ends at the first batch without a bad
  // sample, or after this many iterations: the worst-case search then decides
  // the box, and a fresh sample gives the statement. 0: consolidate until the
  // statement holds, as in probabilistic mode.
  std::size_t certified_consolidation = 3;

  // The purity statement: P(good fraction >= target_purity) >= confidence.
  double target_purity = 0.99;
  double confidence = 0.95;

  // Per variable (by name): fixed at a value (width zero), a minimum width (in
  // the variable's unit), a weight in the size measure sum_i w_i log(width_i /
  // range_i) (default 1; 0 means "width does not matter").
  std::map<std::string, double> fixed;
  std::map<std::string, double> min_widths;
  std::map<std::string, double> weights;

  TrimMethod trim = TrimMethod::best;
  // Known bad samples stay excluded in later iterations (otherwise only the
  // current iteration's samples shape the box, as in the 2013 algorithm).
  bool remember_bad_samples = true;
  SamplingMethod exploration_sampling = SamplingMethod::sobol;

  // Certified mode: shrink against a found violation with the margin's slope
  // at the violation (all faces of that point at once, as little volume lost
  // as possible) rather than by one cut.
  bool slope_trim = true;
  // Certified mode: after a trim, search quickly (64 corners, one short local
  // search) for the next violation; a full search still certifies.
  bool quick_searches = true;
  // Certified mode: afterwards, push each face outward while the worst-case
  // search on the added slab finds no violation.
  bool refine = true;
  double refine_share = 0.5;  // of the budget left after certification (less the statement's sample), at most
  // Certify (and grow, trim, state purity) against the requirements tightened
  // by this many normalised margin units (with_margin_reserve()), so that the
  // box keeps that margin for a model whose QoIs are reproducible only to
  // that level; verification checks the requirements themselves. Not with
  // the frugal mode. Key "margin_reserve".
  double margin_reserve = 0.0;
  WorstCaseOptions worst_case;
  FrugalOptions frugal;

  // Called after every iteration (for progress output); may be empty.
  std::function<void(const BoxIteration&)> on_iteration;

  // The options on their own; with the problem also the variables they name
  // (known, fixed values and minimum widths within the design space).
  std::optional<OptionError> Validate() const;
  std::optional<OptionError> Validate(const Problem& problem) const;
  // Validate() as "key: message".
  bool IsValid(std::string* why = nullptr) const;
  // The resolved automatic values for a problem of d variables.
  std::size_t samples_for(std::size_t d) const;
  std::size_t budget_for(std::size_t d) const;
};

// An algorithm named in a file or on the command line: an error at "mode" or
// "trim" that lists the choices for a name that is none of them.
std::optional<OptionError> parse_box_mode(std::string_view name, BoxMode& mode);
std::optional<OptionError> parse_trim_method(std::string_view name, TrimMethod& trim);

// `fix` given as variable names (`fix = ["F1"]`, `--fix F1`): each variable
// held at its reference value. An error at the key "fix" for a name the
// problem lacks.
std::optional<OptionError> fix_at_reference(const Problem& problem, const std::vector<std::string>& names,
                                            std::map<std::string, double>& fixed);

}  // namespace solspace
