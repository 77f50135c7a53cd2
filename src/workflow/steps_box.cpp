// The box steps:
//   box           the largest solution box, certified or probabilistic, on the
//                 model (or on the latest surrogate, then verify on the model);
//   verify        the computed box (or a named [box.NAME]) checked on the model
//                 with a fresh sample and a worst-case search;
//   verify-boxes  the same for several boxes, e.g. a box from a paper or a
//                 previous release, side by side with the computed one.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "solspace/box/optimizer.hpp"
#include "solspace/box/report.hpp"
#include "solspace/box/retained.hpp"
#include "solspace/box/verify.hpp"
#include "solspace/core/box_file.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/files.hpp"
#include "solspace/sampling/sampling.hpp"
#include "solspace/surrogate/surrogate_model.hpp"
#include "solspace/workflow/step.hpp"

namespace solspace::workflow {
namespace {

const std::vector<std::string> kBoxKeys = {"mode",   "budget",    "samples_per_iteration", "target_purity", "confidence",
                                           "trim",   "fix",       "min_width",             "weight",        "start_box",
                                           "space_samples", "on", "conservative",          "kappa"};
const std::vector<std::string> kVerifyKeys = {"box", "samples", "method", "target_purity", "confidence", "search", "space_samples"};

// A per-variable table `{ VAR = number }`; InputError at the key otherwise.
std::map<std::string, double> variable_table(const TomlReader& s, const char* key, const Problem& p) {
  std::map<std::string, double> out;
  const toml::table* t = s.optional_table(key);
  if (!t) {
    if (s.has(key)) s.fail(key, "expected a table of variable = value, e.g. { c_x = 0.05 }");
    return out;
  }
  for (const auto& [k, v] : *t) {
    const std::string name(k.str());
    if (!p.variable_index(name)) s.fail(key, fmt::format("unknown variable '{}'", name));
    if (!v.is_number()) s.fail(key, fmt::format("'{}' must be a number", name));
    out[name] = v.value<double>().value();
  }
  return out;
}

// `fix` is a list of variable names (held at their reference) or a table of values.
std::map<std::string, double> fixed_variables(const TomlReader& s, const Problem& p) {
  if (s.has("fix") && s.node("fix")->is_table()) return variable_table(s, "fix", p);
  std::map<std::string, double> out;
  if (!s.has("fix")) return out;
  for (const auto& name : s.string_list("fix")) {
    const auto i = p.variable_index(name);
    if (!i) s.fail("fix", fmt::format("unknown variable '{}'", name));
    out[name] = p.variables[*i].reference;
  }
  return out;
}

// A probability setting strictly between 0 and 1.
double unit_interval(const TomlReader& s, const char* key, double fallback) {
  const double v = s.number_or(key, fallback);
  if (!(v > 0.0 && v < 1.0)) s.fail(key, fmt::format("must lie strictly between 0 and 1, not {}", v));
  return v;
}

BoxOptions read_box_options(const TomlReader& s, const Problem& p) {
  BoxOptions o;
  const std::string mode = s.string_or("mode", "certified");
  const auto m = box_mode_from_string(mode);
  if (!m) s.fail("mode", fmt::format("unknown mode '{}'; choose certified or probabilistic", mode));
  o.mode = *m;
  const std::string trim = s.string_or("trim", "best");
  const auto t = trim_method_from_string(trim);
  if (!t) s.fail("trim", fmt::format("unknown method '{}'; choose best, greedy, centre-first or classic", trim));
  o.trim = *t;
  o.max_evaluations = s.count("budget", 0, 0, kMaxDesignCount);  // 0: the default
  o.samples_per_iteration = s.count("samples_per_iteration", 0, 0, kMaxDesignCount);
  o.target_purity = unit_interval(s, "target_purity", o.target_purity);
  o.confidence = unit_interval(s, "confidence", o.confidence);
  o.fixed = fixed_variables(s, p);
  o.min_widths = variable_table(s, "min_width", p);
  o.weights = variable_table(s, "weight", p);
  for (const auto& [name, v] : o.fixed) {
    const Variable& var = p.variables[*p.variable_index(name)];
    if (!(v >= var.lower && v <= var.upper))
      s.fail("fix", fmt::format("'{}' = {} lies outside its range [{}, {}]", name, v, var.lower, var.upper));
  }
  for (const auto& [name, v] : o.min_widths) {
    const Variable& var = p.variables[*p.variable_index(name)];
    if (!(v >= 0.0 && v <= var.upper - var.lower))
      s.fail("min_width", fmt::format("'{}' = {} must lie in [0, {}] (the width of its range)", name, v, var.upper - var.lower));
    if (o.fixed.count(name)) s.fail("min_width", fmt::format("'{}' is fixed and cannot have a minimum width", name));
  }
  for (const auto& [name, v] : o.weights)
    if (!(v >= 0.0)) s.fail("weight", fmt::format("'{}' = {} must be >= 0", name, v));
  std::string why;
  if (!o.IsValid(&why)) s.fail("mode", why);
  s.count("space_samples", 0, 0, kMaxDesignCount);  // 0: skip
  const std::string on = s.string_or("on", "model");
  if (on != "model" && on != "surrogate") s.fail("on", fmt::format("unknown value '{}'; choose model or surrogate", on));
  if (on == "model" && (s.has("conservative") || s.has("kappa")))
    s.fail(s.has("conservative") ? "conservative" : "kappa", "applies only with on = \"surrogate\"");
  if (s.has("kappa") && !s.boolean_or("conservative", false)) s.fail("kappa", "is only used with conservative = true");
  if (const auto kappa = s.optional_number("kappa"); kappa && !(*kappa > 0.0)) s.fail("kappa", "must be > 0");
  return o;
}

// A named box of the problem, "computed" (the latest box step) or, when the
// name ends in .json, a box file beside the problem file.
Box resolve_box(const StepContext& ctx, const std::string& name) {
  if (name == "computed") return read_box_file(ctx.problem, (ctx.latest("box").dir / "box.json").string());
  if (const NamedBox* b = ctx.problem.find_box(name)) return b->box;
  const std::filesystem::path f(name);
  return read_box_file(ctx.problem, (f.is_absolute() || ctx.problem.source.empty() ? f : ctx.problem.source.parent_path() / f).string());
}

void check_box_name(const TomlReader& s, const char* key, const std::string& name, const Problem& p,
                    const std::vector<std::string>& earlier) {
  if (name == "computed") {
    require_earlier(s, earlier, "box", "'computed' is the box of an earlier box step");
  } else if (!p.find_box(name) && std::filesystem::path(name).extension() == ".json") {
    const std::filesystem::path f(name);
    const auto path = f.is_absolute() || p.source.empty() ? f : p.source.parent_path() / f;
    if (!std::filesystem::exists(path)) s.fail(key, fmt::format("box file {} does not exist", path.string()));
  } else if (!p.find_box(name)) {
    std::string known;
    for (const auto& b : p.boxes) known += (known.empty() ? "" : ", ") + b.name;
    s.fail(key, fmt::format("unknown box '{}'; name a [box.NAME] of the problem ({}), 'computed' or a box file (.json)", name,
                            known.empty() ? "it has none" : known));
  }
}

VerifyOptions read_verify_options(const TomlReader& s) {
  VerifyOptions o;
  o.samples = s.count("samples", 10000, 1, kMaxDesignCount);
  const std::string method = s.string_or("method", "sobol");
  const auto m = sampling_method_from_string(method);
  if (!m) s.fail("method", fmt::format("unknown sampling method '{}'", method));
  o.method = *m;
  o.target_purity = unit_interval(s, "target_purity", o.target_purity);
  o.confidence = unit_interval(s, "confidence", o.confidence);
  o.worst_case_search = s.boolean_or("search", true);
  o.space_samples = s.count("space_samples", 0, 0, kMaxDesignCount);
  std::string why;
  if (!o.IsValid(&why)) s.fail("samples", why);
  return o;
}

std::string statement_line(const std::string& what, const Verification& v) {
  return fmt::format("  {}: {} of {} good, a >= {:.5f} at {:g} %; worst case {} ({} evaluations){}", what, v.good, v.samples,
                     v.statement.lower_bound, 100.0 * v.statement.confidence,
                     v.worst_case.found() ? fmt::format("margin {:.4g}", v.worst_case.worst_margin) : std::string("not searched"),
                     v.evaluations, v.violates ? "  VIOLATES" : "");
}

// The problem as the surrogate sees it: its QoIs are the surrogate's outputs
// (in its order, since the model defines the QoI columns), and the
// requirements on them. A requirement on a QoI the surrogate does not
// predict cannot be checked on it: an error, not a silently looser box.
Problem as_seen_by(const Problem& p, const Model& surrogate, const std::string& step) {
  Problem q = p;
  q.qois.clear();
  q.requirements.clear();
  const auto outputs = surrogate.output_names();
  for (const auto& name : outputs) {
    const auto i = p.qoi_index(name);
    q.qois.push_back(i ? p.qois[*i] : Qoi{name, "", ""});
  }
  for (const auto& r : p.requirements) {
    const auto it = std::find(outputs.begin(), outputs.end(), r.qoi);
    if (it == outputs.end())
      throw InputError(fmt::format("surrogate step '{}' does not predict '{}', which requirement {} ({}) needs; "
                                   "list it in that step's `qois`", step, r.qoi, r.id, r.describe()));
    Requirement moved = r;
    moved.qoi_index = static_cast<std::size_t>(it - outputs.begin());
    q.requirements.push_back(std::move(moved));
  }
  return q;
}

StepResult run_box(StepContext& ctx) {
  BoxOptions bo = read_box_options(ctx.settings, ctx.problem);
  bo.seed = ctx.seed;
  std::optional<Box> start;
  if (const auto name = ctx.settings.optional_string("start_box")) start = resolve_box(ctx, *name);

  // On a surrogate the box is computed on its predictions; a verify step
  // afterwards checks it on the true model (the step's evaluator).
  const bool on_surrogate = ctx.settings.string_or("on", "model") == "surrogate";
  std::optional<Evaluator> surrogate_evaluator;
  std::optional<Problem> surrogate_problem;
  std::string on = "model";
  if (on_surrogate) {
    const FinishedStep& s = ctx.latest("surrogate");
    SurrogateModelOptions so;
    so.conservative = ctx.settings.boolean_or("conservative", false);
    so.kappa = ctx.settings.number_or("kappa", so.kappa);
    Model m = surrogate_model_for(ctx.problem, s.dir / "model.json", so);
    surrogate_problem = as_seen_by(ctx.problem, m, s.name);
    m = bind_surrogate_model(std::move(m), *surrogate_problem);
    EvaluatorOptions eo;
    eo.threads = ctx.evaluator.threads();
    surrogate_evaluator.emplace(std::move(m), eo);
    on = fmt::format("surrogate '{}'{}", s.name, so.conservative ? fmt::format(" (conservative, kappa {:g})", so.kappa) : "");
  }
  const Problem& p = surrogate_problem ? *surrogate_problem : ctx.problem;
  Evaluator& ev = surrogate_evaluator ? *surrogate_evaluator : ctx.evaluator;
  // A progress line every 10 iterations: the budget is an upper bound on
  // what is left, since the run may end early (certified, converged).
  const std::size_t budget = bo.budget_for(p.dims());
  const auto t0 = std::chrono::steady_clock::now();
  bo.on_iteration = [&ctx, budget, t0](const BoxIteration& it) {
    if (it.iteration % 10 != 0) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::size_t left = budget > it.evaluations ? budget - it.evaluations : 0;
    const double eta = it.evaluations ? s / static_cast<double>(it.evaluations) * static_cast<double>(left) : 0.0;
    ctx.log(fmt::format("  iteration {} ({}): volume fraction {:.4g}; {} of at most {} evaluations, up to about {:.0f} s left",
                        it.iteration, to_string(it.phase), it.volume_fraction, it.evaluations, budget, eta));
  };
  const BoxResult r = BoxOptimizer(p, ev, bo).run(start);
  if (!r.start.found)  // no box to write: later steps would build on a zero-width box at a bad design
    throw RuntimeError(fmt::format("no solution box: {} ({})", r.message, r.start.detail));

  std::optional<RetainedSpace> retained;
  const auto space = ctx.settings.count("space_samples", 2000, 0, kMaxDesignCount);
  if (space > 0 && r.start.found)
    retained = estimate_retained_space(p, ev, r.box, r.purity.good_fraction(), space, derive_seed(ctx.seed, 77));
  Json box = box_json(p, r, bo, retained ? &*retained : nullptr);
  box["computed_on"] = on;
  write_json_file(ctx.path("box.json"), box);
  write_file_atomically(ctx.path("requirements.csv"), component_requirements_csv(p, r.box));

  StepResult result;
  result.files = {"box.json", "requirements.csv"};
  if (surrogate_evaluator) result.other_evaluations = surrogate_evaluator->evaluations();
  result.summary = {{"mode", std::string(to_string(r.mode))},
                    {"computed_on", on},
                    {"certified", r.certified},
                    {"converged", r.converged},
                    {"message", r.message},
                    {"volume_fraction", r.volume_fraction},
                    {"evaluations", r.evaluations},
                    {"purity_lower_bound", r.purity.lower_bound},
                    {"worst_margin", r.worst_case.found() ? Json(r.worst_case.worst_margin) : Json(nullptr)},
                    {"variables", box["variables"]}};
  ctx.log(fmt::format("  {} box on the {}: volume fraction {:.4g}, {} evaluations; sampled purity >= {:.4f} at {:g} %{}",
                      to_string(r.mode), on, r.volume_fraction, r.evaluations, r.purity.lower_bound,
                      100.0 * r.purity.confidence,
                      r.mode == BoxMode::certified ? (r.certified ? "; certified" : "; NOT certified: " + r.message) : ""));
  for (const auto& c : component_requirements(p, r.box))
    ctx.log(fmt::format("    {:<8} [{:.5g}, {:.5g}] {} ({:.1f} % of range)", c.variable, c.lower, c.upper, c.unit, c.width_percent));
  return result;
}

Json verify_one(StepContext& ctx, const std::string& name, const VerifyOptions& options, std::uint64_t stream) {
  VerifyOptions o = options;
  o.seed = derive_seed(ctx.seed, stream);
  const Verification v = verify_box(ctx.problem, ctx.evaluator, resolve_box(ctx, name), o);
  ctx.log(statement_line(fmt::format("box '{}'", name), v));
  Json j = {{"name", name}};
  if (name == "computed") j["box_step"] = ctx.latest("box").name;
  j.update(verification_json(ctx.problem, v));
  j.erase("seconds");  // a timing: run.json has the step's wall time; the data file stays reproducible
  return j;
}

Json verification_brief(const Json& v) {
  return {{"name", v["name"]},       {"box_step", v.value("box_step", "")}, {"samples", v["samples"]}, {"good", v["good"]},
          {"lower_bound", v["lower_bound"]}, {"violates", v["violates"]}, {"worst_margin", v["worst_case"]["worst_margin"]}};
}

StepResult run_verify(StepContext& ctx) {
  const VerifyOptions o = read_verify_options(ctx.settings);
  const Json v = verify_one(ctx, ctx.settings.string_or("box", "computed"), o, 1);
  write_json_file(ctx.path("verify.json"), v);
  StepResult result;
  result.files = {"verify.json"};
  result.summary = verification_brief(v);
  return result;
}

std::vector<std::string> boxes_to_verify(const TomlReader& s, const Problem& p) {
  std::vector<std::string> names = s.string_list("boxes");
  if (names.empty() && !s.has("boxes"))
    for (const auto& b : p.boxes) names.push_back(b.name);
  return names;
}

StepResult run_verify_boxes(StepContext& ctx) {
  const VerifyOptions o = read_verify_options(ctx.settings);
  Json list = Json::array();
  Json brief = Json::array();
  std::uint64_t stream = 1;
  for (const auto& name : boxes_to_verify(ctx.settings, ctx.problem)) {
    list.push_back(verify_one(ctx, name, o, stream++));
    brief.push_back(verification_brief(list.back()));
  }
  write_json_file(ctx.path("boxes.json"), list);
  StepResult result;
  result.files = {"boxes.json"};
  result.summary = {{"boxes", brief}};
  return result;
}

}  // namespace

StepKind box_step() {
  return {"box",
          "compute the largest solution box (certified or probabilistic) and its component requirements",
          kBoxKeys,
          [](const TomlReader& s, const LoadedProblem& lp, const std::vector<std::string>& earlier) {
            read_box_options(s, lp.problem);
            if (const auto name = s.optional_string("start_box")) check_box_name(s, "start_box", *name, lp.problem, earlier);
            if (s.string_or("on", "model") == "surrogate")
              require_earlier(s, earlier, "surrogate", "on = \"surrogate\" computes the box on its model");
          },
          run_box};
}

StepKind verify_step() {
  return {"verify",
          "verify a box on the model: fresh sample, purity bound and worst-case search",
          kVerifyKeys,
          [](const TomlReader& s, const LoadedProblem& lp, const std::vector<std::string>& earlier) {
            read_verify_options(s);
            check_box_name(s, "box", s.string_or("box", "computed"), lp.problem, earlier);
          },
          run_verify};
}

StepKind verify_boxes_step() {
  std::vector<std::string> keys = kVerifyKeys;
  keys.erase(keys.begin());  // "box"
  keys.push_back("boxes");
  return {"verify-boxes",
          "verify several boxes (default: every [box.NAME] of the problem) on the model",
          keys,
          [](const TomlReader& s, const LoadedProblem& lp, const std::vector<std::string>& earlier) {
            read_verify_options(s);
            const auto names = boxes_to_verify(s, lp.problem);
            if (names.empty())
              s.fail("boxes", s.has("boxes") ? "is empty: list the boxes to verify"
                                             : "no box to verify: the problem has no [box.NAME]; list boxes here");
            for (const auto& n : names) check_box_name(s, "boxes", n, lp.problem, earlier);
          },
          run_verify_boxes};
}

}  // namespace solspace::workflow
