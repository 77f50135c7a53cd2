// solspace verify PROBLEM.toml --box BOX.json [-n N] [--seed S] [--json]
#include <fmt/format.h>

#include "command.hpp"
#include "common.hpp"
#include "late.hpp"
#include "solspace/box/outputs.hpp"
#include "solspace/box/verify.hpp"
#include "solspace/core/box_file.hpp"
#include "solspace/core/error.hpp"
#include "solspace/space2d/space.hpp"
#include "solspace/space2d/verify.hpp"

namespace solspace::cli {
namespace {

constexpr int kExitViolates = 3;

// The command estimates the retained solution space unless told not to.
VerifyOptions defaults() {
  VerifyOptions o;
  o.space_samples = kDefaultSpaceSamples;
  return o;
}

struct VerifyCliOptions {
  std::string problem;
  std::string box;
  std::string store;
  VerifyOptions verify = defaults();  // the flags' defaults
  std::string method = std::string(to_string(verify.method));
  bool no_search = !verify.worst_case_search;
  unsigned threads = 0;
  bool json = false;
  LateCliOptions late;
};

// The flags as verify options, validated: an error names its flag.
VerifyOptions verify_options(const VerifyCliOptions& o) {
  VerifyOptions vo = o.verify;
  vo.worst_case_search = !o.no_search;
  auto e = parse_verify_method(o.method, vo.method);
  if (!e) e = vo.Validate();
  if (e) throw InputError(flag_for_key(e->key, {{"samples", "-n"}}) + ": " + e->message);
  return vo;
}

std::string design_text(const Problem& p, const std::vector<double>& x) {
  std::string s;
  for (std::size_t i = 0; i < x.size(); ++i) s += fmt::format("{}{} = {}", i ? ", " : "", p.variables[i].name, fmt_num(x[i], 7));
  return s;
}

// Where the violating samples of one requirement lie: the variables whose
// range among them is clearly narrower than the box.
std::string where_text(const Problem& p, const Box& box, const Box& region) {
  std::string s;
  for (std::size_t i = 0; i < box.dims(); ++i) {
    if (!(box.width(i) > 0.0) || region.width(i) > 0.9 * box.width(i)) continue;
    s += fmt::format("{}{} in [{}, {}]", s.empty() ? "" : ", ", p.variables[i].name, fmt_num(region.lower(i), 5),
                     fmt_num(region.upper(i), 5));
  }
  return s.empty() ? "throughout the box" : s;
}

int run_verify(const VerifyCliOptions& o) {
  LoadedProblem lp = load(o.problem, o.json);
  const VerifyOptions vo = verify_options(o);  // flags first, before any file is read
  // With a late variable the box holds the early variables, and each sampled
  // early design is good when the late search finds a good late value on the
  // model. The box file says whether it is such a box, and with which search.
  LateCliOptions late_options = o.late;
  late_from_box_file(o.box, lp.problem, late_options);
  const std::optional<std::size_t> late = resolve_late(lp.problem, late_options);
  std::optional<CompensatedModel> compensated;
  if (late) compensated.emplace(lp.problem, lp.model, *late, late_options.search);
  const Problem p = late ? early_problem(lp.problem, *late) : lp.problem;
  // A space file's polygons (2-D solution spaces) are verified as polygons; a box file is a box.
  const ProductSpace space = read_space_file(p, o.box);
  const Box& box = space.box;
  EvaluatorOptions eo = command_evaluator_options(lp, o.threads, late ? "" : o.store, o.json ? ProgressCallback() : progress_printer("verify"));
  Evaluator ev(late ? Model(*compensated) : lp.model, eo);
  const Verification v = verify_space(p, ev, space, vo);
  end_progress();
  if (late && !o.json)
    fmt::print("late variable {}: each early design searched over its range ({} grid values, resolution {:g}); {} model evaluations\n",
               lp.problem.variables[*late].name, late_options.search.grid, late_options.search.tolerance, compensated->model_evaluations());
  const int code = v.violates ? kExitViolates : 0;
  if (o.json) {
    auto j = verification_json(p, v);
    if (late)
      j["late"] = {{"variable", lp.problem.variables[*late].name}, {"grid", late_options.search.grid},
                   {"tolerance", late_options.search.tolerance}, {"model_evaluations", compensated->model_evaluations()}};
    fmt::print("{}\n", j.dump(2));
    return code;
  }

  fmt::print("{} {} in problem '{}': {} designs ({}, seed {})\n", space.groups.empty() ? "box" : "2-D space", o.box, p.name,
             v.samples, to_string(vo.method), vo.seed);
  for (const auto& g : space.groups)
    fmt::print("  polygon ({}, {}): {} vertices\n", p.variables[g.x].name, p.variables[g.y].name, g.polygon.size());
  fmt::print("good: {} of {} ({:.4f} %); bad: {}; failed evaluations: {}\n", v.good, v.samples, 100.0 * v.good_fraction(), v.bad,
             v.failed);
  fmt::print("good fraction a >= {:.5f} at {:g} % confidence (one-sided, Beta posterior); P(a >= {:g}) = {:.4f}\n",
             v.statement.lower_bound, 100.0 * v.statement.confidence, v.statement.target, v.statement.probability);
  if (v.failed) fmt::print("first failed evaluation: {}\n", v.first_error);
  if (!v.failures.empty()) {
    std::vector<std::vector<std::string>> rows;
    for (const auto& f : v.failures) {
      const auto& req = p.requirements[f.requirement];
      rows.push_back({req.id, req.describe(), std::to_string(f.count),
                      fmt::format("{:.4f}", 100.0 * static_cast<double>(f.count) / static_cast<double>(v.samples)),
                      fmt_num(f.worst_margin, 4), where_text(p, box, f.region)});
    }
    fmt::print("\nrequirements that fail in the sample:\n{}",
               text_table({"requirement", "condition", "samples", "% of samples", "worst margin", "where"}, rows));
  }
  const WorstCaseResult& w = v.worst_case;
  fmt::print("\n{}:\n", w.searched ? "worst-case search" : "worst sampled design (no search)");
  if (w.found()) {
    if (w.searched)
      fmt::print("  {} evaluations: {} seeds ({} corners{}), {} local searches\n", w.evaluations, w.seeds, w.corners,
                 w.all_corners ? ", all of them" : "", w.local_searches);
    fmt::print("  worst design: {}\n", design_text(p, w.design));
    if (w.failed) {
      fmt::print("  its evaluation FAILED: {}\n", w.error);
    } else {
      std::vector<std::vector<std::string>> rows;
      for (std::size_t k = 0; k < p.requirements.size(); ++k)
        rows.push_back({p.requirements[k].id, p.requirements[k].describe(), fmt_num(w.margins[k], 5),
                        w.margins[k] >= 0.0 ? "pass" : "FAIL"});
      fmt::print("{}", text_table({"requirement", "condition", "margin", "result"}, rows));
    }
  }
  if (v.retained) {
    if (std::isnan(v.retained->share))
      fmt::print("\nretained solution space: not estimated (no good design among {} design-space samples)\n", v.retained->space_samples);
    else
      fmt::print("\nretained solution space: {:.3g} % of the good designs in the design space lie in the box ({} good of {} design-space samples)\n",
                 100.0 * v.retained->share, v.retained->space_good, v.retained->space_samples);
  }
  fmt::print("\n{} ({} evaluations, {:.3g} s)\n",
             v.violates ? (w.violates && w.searched && v.bad == 0 && v.failed == 0
                               ? "RESULT: VIOLATES: the worst-case search found a bad design in the box"
                               : "RESULT: VIOLATES: the box holds bad designs")
                        : "RESULT: OK: no bad design found in the sample or by the worst-case search",
             v.evaluations, v.seconds);
  return code;
}

SOLSPACE_COMMAND({"verify", "Verify a box independently: fresh sample, purity bound, failing requirements, worst case", 50,
                  [](CLI::App& sub) {
  auto o = std::make_shared<VerifyCliOptions>();
  sub.add_option("PROBLEM", o->problem, "problem file (TOML)")->required();
  sub.add_option("--box", o->box, "box JSON file (from solspace box, or any file with \"variables\")")->required();
  add_count_option(sub, "-n", o->verify.samples, "designs to sample in the box", 1)->default_str(fmt::format("{}", o->verify.samples));
  sub.add_option("--method", o->method, "sampling method: sobol|mc|lhs|sobol-shift|sobol-plain")->default_str(o->method);
  sub.add_option("--seed", o->verify.seed, "random seed")->default_str(fmt::format("{}", o->verify.seed));
  sub.add_option("--confidence", o->verify.confidence, "confidence of the one-sided lower bound")
      ->default_str(fmt::format("{}", o->verify.confidence));
  sub.add_option("--target-purity", o->verify.target_purity, "report P(good fraction >= this)")
      ->default_str(fmt::format("{}", o->verify.target_purity));
  sub.add_flag("--no-search", o->no_search, "skip the worst-case search (sample only)");
  add_max_corners_option(sub, o->verify.worst_case.max_corners);
  add_count_option(sub, "--space-samples", o->verify.space_samples, "design-space samples for the retained solution space (0: skip)", 0)
      ->default_str(fmt::format("{}", o->verify.space_samples));
  add_late_options(sub, o->late);
  add_threads_option(sub, o->threads);
  add_store_option(sub, o->store);
  sub.add_flag("--json", o->json, "print one JSON object instead of text");
  sub.footer("Exit status: 0 when no bad design is found, 3 when the box holds a bad design (sample or worst case).\n"
             "Example: solspace verify examples/crash2d/problem.toml --box out/crash-box.json -n 100000");
  return [o] { return run_verify(*o); };
}});

}  // namespace
}  // namespace solspace::cli
