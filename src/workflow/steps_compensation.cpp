// The compensation step: the solution-compensation space (one variable late,
// chosen per early design; docs/solution-compensation.md): the box of the
// early variables, its centre's admissible late values, a verification on
// the true model (every sampled early design must have a good late value),
// and the comparison with the latest box step's box projected onto the
// early variables.
#include <algorithm>
#include <chrono>

#include <fmt/format.h>

#include "solspace/box/options_file.hpp"
#include "solspace/box/outputs.hpp"
#include "solspace/box/verify.hpp"
#include "solspace/compensation/compensation.hpp"
#include "solspace/core/box_file.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/files.hpp"
#include "solspace/core/json.hpp"
#include "solspace/sampling/sampling.hpp"
#include "solspace/workflow/step.hpp"

namespace solspace::workflow {
namespace {

// The verification's seed stream, apart from the optimiser's.
constexpr std::uint64_t kVerifyStream = 1;

std::vector<std::string> compensation_step_keys() {
  std::vector<std::string> keys = box_option_keys();
  const auto& late = late_search_keys();
  keys.insert(keys.end(), late.begin(), late.end());
  keys.insert(keys.end(), {"late", "verify_samples", "verify_search", "start"});
  return keys;
}

// The problem with its late variable: the step's `late`, else the file's.
Problem late_problem(const TomlReader& s, const Problem& p) {
  if (const auto name = s.optional_string("late")) {
    if (!p.variable_index(*name)) s.fail("late", fmt::format("unknown variable '{}'", *name));
    return with_late_variable(p, *name, s.where("late"));
  }
  if (!late_variable(p)) s.fail("late", "is required: the problem file marks no variable `late = true`");
  return p;
}

struct Settings {
  Problem problem;  // with its late variable
  std::size_t late = 0;
  BoxOptions box;
  LateSearchOptions search;
  std::size_t verify_samples = kStepVerifySamples;
  bool verify_search = true;
  // From the latest box step's box without the late variable (every early
  // design in it has the box's late interval, so it is a compensation box),
  // or from a start design the optimiser searches for.
  bool start_from_box = false;
};

Settings read_settings(const TomlReader& s, const Problem& p) {
  Settings st{late_problem(s, p), 0, {}, {}, kStepVerifySamples, true};
  st.late = *late_variable(st.problem);
  st.box = read_box_options(s, early_problem(st.problem, st.late));
  st.search = read_late_search_options(s);
  st.verify_samples = s.count("verify_samples", kStepVerifySamples, 0, kMaxDesignCount);
  st.verify_search = s.boolean_or("verify_search", true);
  const std::string start = s.string_or("start", "search");
  if (start != "search" && start != "box")
    s.fail("start", fmt::format("must be \"search\" (a start design) or \"box\" (the latest box step's box); found \"{}\"", start));
  st.start_from_box = start == "box";
  return st;
}

StepResult run_compensation(StepContext& ctx) {
  Settings st = read_settings(ctx.settings, ctx.problem);
  st.box.seed = ctx.seed;
  const Variable& late = st.problem.variables[st.late];
  const auto t0 = std::chrono::steady_clock::now();
  st.box.on_iteration = [&ctx, t0](const BoxIteration& it) {
    if (it.iteration % 10 != 0) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ctx.log(fmt::format("  iteration {} ({}): volume fraction {:.4g}; {} early designs, {:.0f} s", it.iteration,
                        to_string(it.phase), it.volume_fraction, it.evaluations, s));
  };
  EvaluatorOptions eo;
  eo.threads = ctx.evaluator.threads();
  std::optional<Box> start_box;
  if (st.start_from_box) {
    const FinishedStep* plain = &ctx.latest("box");  // there is one: checked with the settings
    start_box = early_box(read_box_file(ctx.problem, (plain->dir / "box.json").string()), st.late);
    ctx.log(fmt::format("  starting from box step '{}' without {}", plain->name, late.name));
  }
  const CompensationResult r = compensated_box(st.problem, ctx.loaded.model, st.box, st.search, eo, start_box);
  if (!r.box.start.found)
    throw RuntimeError(fmt::format("no compensation space: {} ({})", r.box.message, r.box.start.detail));

  // The box file, with the late search's account; no design-space sample.
  const CompensatedModel checker(st.problem, ctx.loaded.model, st.late, st.search);
  Evaluator ev(Model(checker), eo);
  BoxOutputs out;
  out.box_file = ctx.path("box.json");
  out.requirements_file = ctx.path("requirements.csv");
  out.space_samples = 0;
  out.extra["late"] = compensation_json(st.problem, r, st.search);
  const Json box = write_box_outputs(r.early, ev, r.box, st.box, out).box;

  StepResult result;
  result.files = {"box.json", "requirements.csv"};
  Json summary = {{"late", late.name},
                  {"late_range", {late.lower, late.upper}},
                  {"mode", std::string(to_string(r.box.mode))},
                  {"certified", r.box.certified},
                  {"converged", r.box.converged},
                  {"message", r.box.message},
                  {"volume_fraction", r.box.volume_fraction},
                  {"early_designs", r.box.evaluations},
                  {"model_evaluations", r.model_evaluations},
                  {"centre_intervals", intervals_json(r.centre_intervals)},
                  {"variables", box["variables"]}};
  ctx.log(fmt::format("  compensation space ({} late): volume fraction {:.4g} of the early variables' space; {} early designs, "
                      "{} model evaluations{}",
                      late.name, r.box.volume_fraction, r.box.evaluations, r.model_evaluations,
                      certifies(r.box.mode) ? (r.box.certified ? "; certified" : "; NOT certified: " + r.box.message) : ""));

  // The plain box of the latest box step, projected onto the early variables.
  if (const FinishedStep* plain = ctx.find_latest("box")) {
    const Box b = read_box_file(ctx.problem, (plain->dir / "box.json").string());
    const double projected = projected_volume_fraction(st.problem, st.late, b);
    summary["plain"] = {{"step", plain->name},
                        {"volume_fraction", plain->summary.value("volume_fraction", 0.0)},
                        {"late_width_share", b.width(st.late) / (late.upper - late.lower)},
                        {"projected_volume_fraction", projected},
                        {"ratio", projected > 0.0 ? Json(r.box.volume_fraction / projected) : Json(nullptr)}};
    ctx.log(fmt::format("  against box step '{}' projected onto the early variables ({:.4g}): {:.3g} times", plain->name,
                        projected, r.box.volume_fraction / projected));
  }

  // On the true model: every sampled early design must have a good late value.
  if (st.verify_samples) {
    VerifyOptions vo;
    vo.samples = st.verify_samples;
    vo.seed = derive_seed(ctx.seed, kVerifyStream);
    vo.worst_case_search = st.verify_search;
    vo.worst_case.max_corners = st.box.worst_case.max_corners;  // the step's `max_corners`, as in certification
    const std::size_t before = checker.model_evaluations();
    const Verification v = verify_box(r.early, ev, r.box.box, vo);
    Json vj = verification_json(r.early, v);
    vj.erase("seconds");  // a timing: run.json has the step's wall time
    vj["model_evaluations"] = checker.model_evaluations() - before;
    write_json_file(ctx.path("verify.json"), vj);
    result.files.push_back("verify.json");
    summary["verify"] = {{"samples", v.samples}, {"good", v.good}, {"failed", v.failed}, {"violates", v.violates},
                         {"lower_bound", v.statement.lower_bound},
                         {"worst_margin", v.worst_case.found() ? Json(v.worst_case.worst_margin) : Json(nullptr)},
                         {"model_evaluations", vj["model_evaluations"]}};
    ctx.log(fmt::format("  verified: {} of {} early designs have a good late value{}; {} model evaluations", v.good, v.samples,
                        v.violates ? "  VIOLATES" : "", vj["model_evaluations"].get<std::size_t>()));
  }
  result.summary = std::move(summary);
  return result;
}

}  // namespace

StepKind compensation_step() {
  return {"compensation",
          "the solution-compensation space: a box of the early variables, each early design with a good late value",
          compensation_step_keys(),
          [](const TomlReader& s, const LoadedProblem& lp, const std::vector<std::string>& earlier) {
            if (read_settings(s, lp.problem).start_from_box && std::find(earlier.begin(), earlier.end(), "box") == earlier.end())
              s.fail("start", "\"box\" needs an earlier 'box' step (the compensation space starts from its box)");
          },
          run_compensation};
}

}  // namespace solspace::workflow
