// solspace box PROBLEM.toml [--mode certified|probabilistic|frugal] [--seed S] [--budget EVALS]
//              [--samples-per-iteration N] [--target-purity P] [--confidence C] -o BOX.json
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "command.hpp"
#include "common.hpp"
#include "late.hpp"
#include "solspace/box/optimizer.hpp"
#include "solspace/box/outputs.hpp"
#include "solspace/box/retained.hpp"
#include "solspace/frugal/frugal_box.hpp"
#include "solspace/core/box_file.hpp"
#include "solspace/core/error.hpp"

namespace solspace::cli {
namespace {

struct BoxCliOptions {
  std::string problem;
  std::string store;
  BoxOptions box;  // its defaults are the flags' defaults
  std::string mode = std::string(to_string(box.mode));
  std::string trim = std::string(to_string(box.trim));
  std::vector<std::string> fix;
  std::vector<std::string> min_width;
  std::vector<std::string> weight;
  std::string start_box;
  std::size_t space_samples = kDefaultSpaceSamples;
  bool space_samples_given = false;
  std::string frugal_flag;  // the first --frugal-* flag given, if any
  unsigned threads = 0;
  std::string table;
  std::string output;
  bool quiet = false;
  LateCliOptions late;
};

std::string pct(double v) { return fmt::format("{:.1f}", v); }

// The component-requirements table (in the manner of the paper's Table 6).
std::string requirements_text(const Problem& p, const Box& box) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& r : component_requirements(p, box))
    rows.push_back({std::to_string(r.number), r.variable, r.description, r.unit, fmt_num(r.lower, 6), fmt_num(r.upper, 6),
                    pct(r.width_percent)});
  return text_table({"#", "variable", "name", "unit", "lower limit", "upper limit", "width % of range"}, rows);
}

std::string default_table_path(const std::string& output) {
  std::filesystem::path p(output);
  const std::string stem = p.extension() == ".json" ? p.stem().string() : p.filename().string();
  return (p.parent_path() / (stem + "-requirements.csv")).string();
}

// The flags as box options, validated: an error names its flag.
BoxOptions box_options(const BoxCliOptions& o, const Problem& p) {
  BoxOptions bo = o.box;
  auto check = [](const std::optional<OptionError>& e) {
    static const std::map<std::string, std::string> renamed = {
        {"frugal.batch", "--frugal-batch"}, {"frugal.initial_designs", "--frugal-initial"}, {"frugal.kappa", "--frugal-kappa"}};
    if (e) throw InputError(flag_for_key(e->key, renamed) + ": " + e->message);
  };
  check(parse_box_mode(o.mode, bo.mode));
  if (!o.frugal_flag.empty() && bo.mode != BoxMode::frugal)
    throw InputError(fmt::format("{}: applies only with --mode frugal (the mode here is {})", o.frugal_flag, to_string(bo.mode)));
  check(parse_trim_method(o.trim, bo.trim));
  std::vector<std::string> at_reference;
  for (const auto& f : o.fix) {
    if (f.find('=') == std::string::npos) at_reference.push_back(f);
    else bo.fixed.insert(parse_assignment("--fix", f));
  }
  check(fix_at_reference(p, at_reference, bo.fixed));
  for (const auto& m : o.min_width) bo.min_widths.insert(parse_assignment("--min-width", m));
  for (const auto& w : o.weight) bo.weights.insert(parse_assignment("--weight", w));
  check(bo.Validate(p));
  return bo;
}

// The compensation space: the box of the early variables, each early design
// with a good late value (docs/solution-compensation.md).
int run_compensated_box(const BoxCliOptions& o, const LateSearchOptions& search, const LoadedProblem& lp, std::size_t late) {
  const Problem& full = lp.problem;
  const Variable& lv = full.variables[late];
  for (const auto& f : o.fix)
    if (f == lv.name || f.rfind(lv.name + "=", 0) == 0)
      throw InputError(fmt::format("--fix: '{}' is the late variable: its value is chosen per early design", lv.name));
  const Problem early = early_problem(full, late);
  const BoxOptions bo = box_options(o, early);
  std::optional<Box> start_box;
  if (!o.start_box.empty()) start_box = read_box_file(early, o.start_box);
  const EvaluatorOptions eo = command_evaluator_options(lp, o.threads, "");
  const CompensationResult r = compensated_box(full, lp.model, bo, search, eo, start_box);

  const CompensatedModel checker(full, lp.model, late, search);
  Evaluator ev(Model(checker), eo);
  BoxOutputs out;
  out.box_file = o.output;
  out.requirements_file = o.table.empty() ? default_table_path(o.output) : o.table;
  out.space_samples = bo.mode == BoxMode::frugal && !o.space_samples_given ? 0 : o.space_samples;
  out.extra["late"] = compensation_json(full, r, search);
  const std::optional<RetainedSpace> retained = write_box_outputs(early, ev, r.box, bo, out).retained;

  fmt::print("{}\n", r.box.FullReport());
  fmt::print("late variable {}: chosen per early design by a search over [{}, {}] {} ({} grid values, resolution {:g} of the range)\n",
             lv.name, fmt_num(lv.lower), fmt_num(lv.upper), lv.unit, search.grid, search.tolerance);
  fmt::print("evaluations: {} early designs, {} of the model (the late searches)\n", r.box.evaluations, r.model_evaluations);
  fmt::print("at the box centre the admissible {}: {}\n", lv.name, intervals_text(r.centre_intervals, lv.unit));
  fmt::print("Component requirements (early variables):\n{}\n", requirements_text(early, r.box.box));
  if (retained && !std::isnan(retained->share))
    fmt::print("retained compensation space: {:.3g} % of the good early designs lie in the box ({} good of {} samples; {} model evaluations)\n",
               100.0 * retained->share, retained->space_good, retained->space_samples, checker.model_evaluations());
  if (certifies(r.box.mode) && !r.box.certified) fmt::print("WARNING: the box is NOT certified: {}\n", r.box.message);
  else if (!r.box.converged) fmt::print("WARNING: {}\n", r.box.message);
  fmt::print("wrote {} and {}\n", out.box_file, out.requirements_file);
  return 0;
}

int run_box(const BoxCliOptions& o) {
  LoadedProblem lp = load(o.problem);
  LateCliOptions late_options = o.late;
  if (const auto late = resolve_late(lp.problem, late_options)) return run_compensated_box(o, late_options.search, lp, *late);
  const Problem& p = lp.problem;
  BoxOptions bo = box_options(o, p);
  std::optional<Box> start_box;
  if (!o.start_box.empty()) start_box = read_box_file(p, o.start_box);

  Evaluator ev(lp.model, command_evaluator_options(lp, o.threads, o.store));
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const auto t0 = std::chrono::steady_clock::now();
  if (!o.quiet && tty) {
    bo.on_iteration = [t0](const BoxIteration& it) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (s < 1.0) return;
      fmt::print(stderr, "\rbox: iteration {} ({}), volume fraction {:.4g}, {} evaluations, {:.0f} s   ", it.iteration,
                 to_string(it.phase), it.volume_fraction, it.evaluations, s);
    };
  }
  const BoxResult r = compute_box(p, ev, bo, start_box);
  if (!o.quiet && tty && std::chrono::steady_clock::now() - t0 > std::chrono::seconds(1)) fmt::print(stderr, "\n");

  BoxOutputs out;
  out.box_file = o.output;
  out.requirements_file = o.table.empty() ? default_table_path(o.output) : o.table;
  // A frugal box is for an expensive model: no design-space sample unless asked for.
  out.space_samples = bo.mode == BoxMode::frugal && !o.space_samples_given ? 0 : o.space_samples;
  const std::optional<RetainedSpace> retained = write_box_outputs(p, ev, r, bo, out).retained;

  fmt::print("{}\n", r.FullReport());
  fmt::print("Component requirements:\n{}\n", requirements_text(p, r.box));
  if (retained) {
    if (std::isnan(retained->share))
      fmt::print("retained solution space: not estimated (no good design among {} design-space samples)\n", retained->space_samples);
    else
      fmt::print("retained solution space: {:.3g} % of the good designs in the design space lie in the box "
                 "({} good of {} design-space samples; {} extra evaluations)\n",
                 100.0 * retained->share, retained->space_good, retained->space_samples, retained->evaluations);
  }
  if (certifies(r.mode) && !r.certified)
    fmt::print("WARNING: the box is NOT certified: {}\n", r.message);
  else if (!r.converged)
    fmt::print("WARNING: {}\n", r.message);
  fmt::print("wrote {} and {}\n", out.box_file, out.requirements_file);
  return 0;
}

SOLSPACE_COMMAND({"box", "Compute the largest solution box (certified, probabilistic or frugal) and its component requirements", 40,
                  [](CLI::App& sub) {
  auto o = std::make_shared<BoxCliOptions>();
  sub.add_option("PROBLEM", o->problem, "problem file (TOML)")->required();
  sub.add_option("--mode", o->mode,
                 "certified (a worst-case search finds no bad design), probabilistic (purity statement only), or frugal "
                 "(for expensive models: GPs choose the true evaluations; the statements of certified mode, on the true model)")
      ->default_str(o->mode);
  const auto frugal_given = [o](const char* flag) {
    return [o, flag](const std::string&) {
      if (o->frugal_flag.empty()) o->frugal_flag = flag;
    };
  };
  add_count_option(sub, "--frugal-batch", o->box.frugal.batch,
                   "frugal mode: true evaluations per round, e.g. the workers (default: variables + 1)", 1)
      ->each(frugal_given("--frugal-batch"));
  sub.add_option("--frugal-kappa", o->box.frugal.kappa,
                 "frugal mode: the GPs' box is certified on the margins' mean - kappa x sd")
      ->default_str(fmt::format("{}", o->box.frugal.kappa))
      ->each(frugal_given("--frugal-kappa"));
  add_count_option(sub, "--frugal-initial", o->box.frugal.initial_designs,
                   "frugal mode: the first space-filling sample (default: 4 x (variables + 1))", 2)
      ->each(frugal_given("--frugal-initial"));
  sub.add_option("--seed", o->box.seed, "random seed")->default_str(fmt::format("{}", o->box.seed));
  add_margin_reserve_option(sub, o->box.margin_reserve);
  add_max_corners_option(sub, o->box.worst_case.max_corners);
  add_count_option(sub, "--budget", o->box.max_evaluations, "evaluation budget (default: 3000 + 1000 x variables; frugal: 1000 + 100 x variables)", 1);
  add_count_option(sub, "--samples-per-iteration", o->box.samples_per_iteration,
                   "designs sampled per iteration (default: max(100, 10 x variables))", 1);
  sub.add_option("--target-purity", o->box.target_purity, "target good fraction a_target of the purity statement")
      ->default_str(fmt::format("{}", o->box.target_purity));
  sub.add_option("--confidence", o->box.confidence, "confidence of the purity statement: P(a >= a_target) >= C")
      ->default_str(fmt::format("{}", o->box.confidence));
  sub.add_option("--fix", o->fix, "fix a variable: VAR (at its reference) or VAR=VALUE (repeatable)");
  sub.add_option("--min-width", o->min_width, "minimum width of a variable's range: VAR=WIDTH (repeatable)");
  sub.add_option("--weight", o->weight, "weight of a variable in the box-size measure: VAR=W (default 1; repeatable)");
  sub.add_option("--start-box", o->start_box, "start the exploration from this box (a box JSON file) instead of a design");
  add_count_option(sub, "--space-samples", o->space_samples,
                   "design-space samples for the retained solution space (0: skip; frugal mode: 0 unless given)", 0)
      ->default_str(fmt::format("{}", o->space_samples))
      ->each([o](const std::string&) { o->space_samples_given = true; });
  sub.add_option("--trim", o->trim, "trimming against bad samples: best|greedy|centre-first|classic")->default_str(o->trim);
  add_late_options(sub, o->late);
  add_threads_option(sub, o->threads);
  add_store_option(sub, o->store);
  sub.add_option("--table", o->table, "component-requirements CSV (default: BOX-requirements.csv beside the box file)");
  sub.add_flag("-q,--quiet", o->quiet, "no progress line");
  sub.add_option("-o,--output", o->output, "box JSON file to write")->required();
  sub.footer("Example: solspace box examples/crash2d/problem.toml --seed 3 -o out/crash-box.json\n"
             "The box file holds the ranges, the purity statement, the worst case and the history;\n"
             "`solspace verify PROBLEM --box BOX.json` checks it independently. See docs/solution-boxes.md.");
  return [o] { return run_box(*o); };
}});

}  // namespace
}  // namespace solspace::cli
