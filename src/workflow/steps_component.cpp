// Component design steps (steps 3 and 4 of the method): cascade the latest
// solution box to the components, find component designs by optimisation or
// DoE, and assemble the new system design from them.
#include <filesystem>

#include <fmt/format.h>

#include "solspace/component/cascade.hpp"
#include "solspace/core/toml_reader.hpp"
#include "solspace/component/doe.hpp"
#include "solspace/component/optimize.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/files.hpp"
#include "solspace/core/samples.hpp"
#include "solspace/problem/store.hpp"
#include "solspace/workflow/step.hpp"

namespace solspace::workflow {
namespace fs = std::filesystem;

namespace {

fs::path component_path(const Problem& system, const std::string& file) {
  const fs::path f(file);
  if (f.is_absolute()) return f;
  return system.folder() / f;
}

// A file name for a component's outputs: its file stem ("rubber-mount").
std::string stem_of(const std::string& file) { return fs::path(file).stem().string(); }

struct LoadedComponent {
  LoadedProblem loaded;
  component::CascadeSpec spec;
  Problem problem;  // with the cascaded requirements
  component::CascadeResult cascade;
};

LoadedComponent load_component(const StepContext& ctx, const std::string& file) {
  LoadedComponent c{load_problem(component_path(ctx.problem, file)), {}, {}, {}};
  c.spec = component::read_cascade_spec(c.loaded.problem);
  const fs::path box = ctx.latest("box").dir / "box.json";
  c.cascade = component::cascade(component::read_system_box(box.string()), c.loaded.problem, c.spec);
  c.problem = component::with_requirements(c.loaded.problem, c.cascade);
  return c;
}

Evaluator component_evaluator(const StepContext& ctx, const LoadedComponent& c) {
  EvaluatorOptions eo;
  eo.threads = ctx.evaluator.threads();
  eo.cluster = ctx.evaluator.cluster();  // the component's model on the same ranks
  if (eo.cluster) eo.source = model_source(c.loaded.problem);
  return Evaluator(c.loaded.model, eo);
}

// Checks at parse time that a component file loads and has a [cascade] map.
void check_component_file(const TomlReader& s, std::string_view key, const LoadedProblem& system, const std::string& file) {
  const fs::path p = component_path(system.problem, file);
  if (!fs::exists(p)) s.fail(key, fmt::format("component problem file {} does not exist", p.string()));
  const LoadedProblem c = load_problem(p);
  if (component::read_cascade_spec(c.problem).mappings.empty())
    s.fail(key, fmt::format("{} has no [cascade] section mapping its QoIs to the system's variables", p.string()));
  for (const auto& m : component::read_cascade_spec(c.problem).mappings)
    if (!system.problem.variable_index(m.variable))
      s.fail(key, fmt::format("{}: [[cascade.map]] for '{}' names '{}', which is not a variable of the system problem",
                              p.string(), m.qoi, m.variable));
}

StepResult run_cascade(StepContext& ctx) {
  StepResult result;
  Json list = Json::array();
  for (const auto& file : ctx.settings.string_list("components")) {
    const LoadedComponent c = load_component(ctx, file);
    const std::string stem = stem_of(file);
    write_json_file(ctx.path(stem + ".requirements.json"), c.cascade.to_json());
    write_file_atomically(ctx.path(stem + ".requirements.csv"), c.cascade.to_csv());
    result.files.push_back(stem + ".requirements.json");
    result.files.push_back(stem + ".requirements.csv");
    ctx.log(c.cascade.table());
    Json j = c.cascade.to_json();
    j["file"] = file;
    list.push_back(std::move(j));
  }
  result.summary["components"] = list;
  return result;
}

StepResult run_optimize(StepContext& ctx) {
  const std::string file = ctx.settings.string("component");
  const LoadedComponent c = load_component(ctx, file);
  component::OptimizeOptions o;
  o.objective = *component::objective_from_string(ctx.settings.string_or("objective", "centre"));
  o.algorithm = *component::algorithm_from_string(ctx.settings.string_or("algorithm", "cobyla"));
  o.max_evaluations = ctx.settings.count("max_evaluations", 300, 2, kMaxDesignCount);
  if (auto start = ctx.settings.optional_string("start")) {
    const NamedDesign* d = c.problem.find_design(*start);
    if (!d) throw InputError(fmt::format("{}: component '{}' has no design named '{}'", ctx.settings.where("start"), file, *start));
    o.start = d->values;
  }
  Evaluator ev = component_evaluator(ctx, c);
  const component::OptimizeResult r = component::optimize_design(c.problem, ev, o);
  ctx.log(r.BriefReport(c.problem));
  StepResult result;
  Json j = r.to_json(c.problem, o);
  j["component_file"] = file;
  j["cascade"] = c.cascade.to_json();
  write_json_file(ctx.path("result.json"), j);
  write_file_atomically(ctx.path("history.csv"), r.history_csv());
  result.files = {"result.json", "history.csv"};
  result.other_evaluations = r.evaluations;
  result.summary = {{"component", c.problem.name}, {"component_file", file}, {"feasible", r.feasible},
                    {"evaluations", r.evaluations}, {"objective_value", r.objective}, {"qoi", j["qoi"]}, {"design", j["design"]}};
  return result;
}

StepResult run_doe(StepContext& ctx) {
  const std::string file = ctx.settings.string("component");
  const LoadedComponent c = load_component(ctx, file);
  component::DoeOptions o;
  o.samples = ctx.settings.count("n", 200, 1, kMaxDesignCount);
  o.method = *sampling_method_from_string(ctx.settings.string_or("method", "lhs"));
  o.seed = ctx.seed;
  Evaluator ev = component_evaluator(ctx, c);
  const component::DoeResult r = component::run_doe(c.problem, ev, o);
  ctx.log(r.admissible_table(c.problem, 10));
  StepResult result;
  write_file_atomically(ctx.path("doe.csv"), samples_csv(c.problem, r.designs, r.results, r.classes));
  Json j = r.to_json(c.problem, o);
  j["component_file"] = file;
  j["cascade"] = c.cascade.to_json();
  j["problem"] = problem_json(c.problem);
  write_json_file(ctx.path("admissible.json"), j);
  result.files = {"doe.csv", "admissible.json"};
  result.other_evaluations = o.samples;
  result.summary = {{"component", c.problem.name}, {"component_file", file}, {"samples", o.samples},
                    {"admissible", r.admissible.size()}, {"failed", r.classes.count(DesignClass::failed)}};
  return result;
}

// The new system design: the base design, with each variable that a component
// result covers (through its cascade map) set from that component's QoI.
StepResult run_assemble(StepContext& ctx) {
  const Problem& p = ctx.problem;
  std::vector<double> x = resolve_design(ctx, ctx.settings.string_or("base", "box-centre"));
  Json sources = Json::object();
  for (const auto& from : ctx.settings.string_list("from")) {
    const FinishedStep* s = nullptr;
    for (const auto& e : ctx.earlier)
      if (e.name == from) s = &e;
    if (!s) throw RuntimeError(fmt::format("assemble: no finished step named '{}'", from));
    const Json r = read_json_file(s->dir / "result.json");
    const fs::path cfile = component_path(p, r.at("component_file").get<std::string>());
    const auto spec = component::read_cascade_spec(load_problem(cfile).problem);
    for (const auto& m : spec.mappings) {
      const auto vi = p.variable_index(m.variable);
      if (!vi) continue;
      x[*vi] = r.at("qoi").at(m.qoi).get<double>() / m.factor;
      sources[m.variable] = fmt::format("{} of {} (step {})", m.qoi, r.value("problem", ""), from);
    }
  }
  const std::string name = ctx.settings.string_or("design", "assembled");
  Json j = {{"name", name}, {"values", design_values_json(p, x)}, {"sources", sources},
            {"base", ctx.settings.string_or("base", "box-centre")}};
  write_json_file(ctx.path("design.json"), j);
  StepResult result;
  result.files = {"design.json"};
  result.summary = j;
  return result;
}

void check_optimize(const TomlReader& s, const LoadedProblem& lp, const std::vector<std::string>& earlier) {
  require_earlier(s, earlier, "box", "its requirements come from the latest solution box");
  check_component_file(s, "component", lp, s.string("component"));
  if (!component::objective_from_string(s.string_or("objective", "centre")))
    s.fail("objective", "expected \"centre\" or \"margin\"");
  if (!component::algorithm_from_string(s.string_or("algorithm", "cobyla"))) {
    const std::string list = join_names(component::algorithm_names());
    s.fail("algorithm", fmt::format("unknown algorithm; choose one of: {}", list));
  }
  s.count("max_evaluations", 300, 2, kMaxDesignCount);
}

}  // namespace

StepKind cascade_step() {
  return {"cascade", "cascade the solution box to component requirements", {"components"},
          [](const TomlReader& s, const LoadedProblem& lp, const std::vector<std::string>& earlier) {
            require_earlier(s, earlier, "box", "it cascades the latest solution box");
            const auto files = s.string_list("components");
            if (files.empty()) s.fail("components", "list the component problem files");
            for (const auto& f : files) check_component_file(s, "components", lp, f);
          },
          run_cascade};
}

StepKind component_optimize_step() {
  return {"component-optimize", "find a component design by optimisation",
          {"component", "objective", "algorithm", "start", "max_evaluations"}, check_optimize, run_optimize};
}

StepKind component_doe_step() {
  return {"component-doe", "find component designs by design of experiments", {"component", "n", "method"},
          [](const TomlReader& s, const LoadedProblem& lp, const std::vector<std::string>& earlier) {
            require_earlier(s, earlier, "box", "its requirements come from the latest solution box");
            check_component_file(s, "component", lp, s.string("component"));
            s.count("n", 200, 1, kMaxDesignCount);
            if (!sampling_method_from_string(s.string_or("method", "lhs"))) s.fail("method", "unknown sampling method");
          },
          run_doe};
}

StepKind assemble_step() {
  return {"assemble", "assemble the new system design from the component designs", {"from", "base", "design"},
          [](const TomlReader& s, const LoadedProblem& lp, const std::vector<std::string>& earlier) {
            if (s.string_list("from").empty()) s.fail("from", "list the component-optimize steps to take designs from");
            const auto base = s.string_or("base", "box-centre");
            if (base == "box-centre") require_earlier(s, earlier, "box", "the base design is the box centre");
            else if (!lp.problem.find_design(base)) s.fail("base", fmt::format("no design named '{}'", base));
          },
          run_assemble};
}

}  // namespace solspace::workflow
