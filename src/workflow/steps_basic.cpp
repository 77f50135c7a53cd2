// The workflow steps that only evaluate designs: named designs, a sample of
// the design space, one-variable sweeps, and the validation table.
#include <fmt/format.h>

#include "solspace/core/box_file.hpp"
#include "solspace/core/toml_reader.hpp"
#include "solspace/core/csv.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/files.hpp"
#include "solspace/core/samples.hpp"
#include "solspace/sampling/sampling.hpp"
#include "solspace/workflow/step.hpp"

namespace solspace::workflow {

std::vector<std::string> design_names(const TomlReader& settings, std::string_view key, const Problem& problem,
                                      const std::vector<std::string>& extra) {
  std::vector<std::string> names = settings.string_list(key);
  for (const auto& n : names) {
    if (problem.find_design(n) || std::find(extra.begin(), extra.end(), n) != extra.end()) continue;
    std::vector<std::string> known;
    for (const auto& d : problem.designs) known.push_back(d.name);
    known.insert(known.end(), extra.begin(), extra.end());
    const std::string list = join_names(known);
    settings.fail(key, fmt::format("no design named '{}'; known: {}", n, list));
  }
  return names;
}

std::vector<double> resolve_design(const StepContext& ctx, const std::string& name) {
  if (const NamedDesign* d = ctx.problem.find_design(name)) return d->values;
  if (name == "box-centre") return read_box_file(ctx.problem, (ctx.latest("box").dir / "box.json").string()).center();
  if (name == "assembled") {
    const Json j = read_json_file(ctx.latest("assemble").dir / "design.json");
    std::vector<std::pair<std::string, double>> values;
    for (const auto& [k, v] : j.at("values").items()) values.emplace_back(k, v.get<double>());
    return apply_assignments(ctx.problem, ctx.problem.reference(), values, "assembled design");
  }
  throw RuntimeError(fmt::format("no design named '{}'", name));
}

std::vector<std::size_t> qoi_indices(const TomlReader& settings, std::string_view key, const Problem& problem) {
  std::vector<std::size_t> idx;
  const auto names = settings.string_list(key);
  for (const auto& n : names) {
    auto q = problem.qoi_index(n);
    if (!q) {
      std::vector<std::string> known;
      for (const auto& x : problem.qois) known.push_back(x.name);
      const auto hint = did_you_mean(n, known);
      settings.fail(key, fmt::format("unknown QoI '{}'{}", n, hint));
    }
    idx.push_back(*q);
  }
  if (names.empty())
    for (std::size_t q = 0; q < problem.qois.size(); ++q) idx.push_back(q);
  return idx;
}

void require_earlier(const TomlReader& settings, const std::vector<std::string>& earlier, const std::string& kind,
                     const std::string& why) {
  if (std::find(earlier.begin(), earlier.end(), kind) == earlier.end())
    settings.fail("kind", fmt::format("needs an earlier '{}' step ({})", kind, why));
}

namespace {

// designs.csv: the samples columns with the design's name first.
std::string named_designs_csv(const Problem& p, const std::vector<std::string>& names, const Matrix& x,
                              const EvaluationBatch& r, const ClassifiedBatch& c) {
  const CsvTable t = parse_csv(samples_csv(p, x, r, c), "designs");
  std::vector<std::string> header = {"design"};
  header.insert(header.end(), t.header.begin() + 1, t.header.end());
  CsvWriter w(header);
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    w.field(names[i]);
    for (std::size_t k = 1; k < t.rows[i].size(); ++k) w.field(std::string_view(t.rows[i][k]));
    w.end_row();
  }
  return w.str();
}

Matrix rows_of(const std::vector<std::vector<double>>& designs, std::size_t dims) {
  Matrix x(static_cast<Eigen::Index>(designs.size()), static_cast<Eigen::Index>(dims));
  for (std::size_t i = 0; i < designs.size(); ++i)
    for (std::size_t j = 0; j < dims; ++j) x(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = designs[i][j];
  return x;
}

// Evaluates named designs and writes CSV + JSON under `stem`.
Json evaluate_named(StepContext& ctx, const std::vector<std::string>& names, const std::string& stem,
                    StepResult& result) {
  const Problem& p = ctx.problem;
  std::vector<std::vector<double>> designs;
  for (const auto& n : names) designs.push_back(resolve_design(ctx, n));
  const Matrix x = rows_of(designs, p.dims());
  const EvaluationBatch r = ctx.evaluator.evaluate(x);
  const ClassifiedBatch c = classify(p, r);
  write_file_atomically(ctx.path(stem + ".csv"), named_designs_csv(p, names, x, r, c));
  Json list = Json::array();
  for (std::size_t i = 0; i < names.size(); ++i) {
    Json j = {{"name", names[i]}};
    j.update(evaluated_design_json(p, designs[i], r, c, i));
    list.push_back(std::move(j));
  }
  write_json_file(ctx.path(stem + ".json"), list);
  result.files.push_back(stem + ".csv");
  result.files.push_back(stem + ".json");
  return list;
}

// The named designs evaluated into `stem`.csv/.json, each summarised by its
// name, class and status.
StepResult evaluate_designs_step(StepContext& ctx, const std::vector<std::string>& names, const std::string& stem) {
  StepResult result;
  const Json list = evaluate_named(ctx, names, stem, result);
  Json brief = Json::array();
  for (const auto& d : list) brief.push_back({{"name", d["name"]}, {"good", d["good"]}, {"status", d["status"]}});
  result.summary["designs"] = brief;
  return result;
}

StepResult run_evaluate(StepContext& ctx) {
  std::vector<std::string> names = ctx.settings.string_list("designs");
  if (names.empty())
    for (const auto& d : ctx.problem.designs) names.push_back(d.name);
  return evaluate_designs_step(ctx, names, "designs");
}

StepResult run_sample(StepContext& ctx) {
  const Problem& p = ctx.problem;
  const auto n = ctx.settings.count("n", 1000, 1, kMaxDesignCount);
  const auto method = *sampling_method_from_string(ctx.settings.string_or("method", "sobol"));
  const Matrix x = sample_box(method, p.design_space(), n, ctx.seed);
  const auto t0 = std::chrono::steady_clock::now();
  const EvaluationBatch r = ctx.evaluator.evaluate(x);
  const double eval_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const ClassifiedBatch c = classify(p, r);
  write_file_atomically(ctx.path("samples.csv"), samples_csv(p, x, r, c));
  StepResult result;
  result.files = {"samples.csv"};
  Json violations = Json::object();
  for (std::size_t k = 0; k < p.requirements.size(); ++k) {
    std::size_t count = 0;
    for (std::size_t i = 0; i < c.size(); ++i)
      count += c.classes[i] == DesignClass::bad && c.margins(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) < 0;
    violations[p.requirements[k].id] = count;
  }
  result.summary = {{"n", n},
                    {"method", std::string(to_string(method))},
                    {"seed", ctx.seed},
                    {"good", c.count(DesignClass::good)},
                    {"bad", c.count(DesignClass::bad)},
                    {"failed", c.count(DesignClass::failed)},
                    {"violations", violations}};
  // The data file holds results only; the rate (a timing) goes to run.json alone.
  write_json_file(ctx.path("summary.json"), result.summary);
  result.files.push_back("summary.json");
  result.summary["evaluations_per_s"] = static_cast<double>(n) / std::max(eval_s, 1e-9);
  return result;
}

StepResult run_sweep(StepContext& ctx) {
  const Problem& p = ctx.problem;
  const std::string var = ctx.settings.string("variable");
  const std::size_t vi = *p.variable_index(var);
  double lo = p.variables[vi].lower, hi = p.variables[vi].upper;
  if (const toml::array* range = ctx.settings.optional_array("range")) {
    lo = (*range)[0].value<double>().value();
    hi = (*range)[1].value<double>().value();
  }
  const auto points = ctx.settings.count("points", 21, 2, kMaxSweepPoints);
  std::vector<std::string> names = ctx.settings.string_list("designs");
  if (names.empty()) names = {"reference"};
  const auto qois = qoi_indices(ctx.settings, "qois", p);

  std::vector<std::vector<double>> designs;
  std::vector<std::string> labels;
  for (const auto& n : names) {
    const auto base = resolve_design(ctx, n);
    for (std::size_t k = 0; k < points; ++k) {
      auto d = base;
      d[vi] = points == 1 ? lo : lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(points - 1);
      designs.push_back(std::move(d));
      labels.push_back(n);
    }
  }
  const Matrix x = rows_of(designs, p.dims());
  const EvaluationBatch r = ctx.evaluator.evaluate(x);
  const ClassifiedBatch c = classify(p, r);
  std::vector<std::string> header = {"design", var};
  for (auto q : qois) header.push_back(p.qois[q].name);
  for (const char* h : {"good", "status", "error"}) header.emplace_back(h);
  CsvWriter w(header);
  for (std::size_t i = 0; i < designs.size(); ++i) {
    w.field(labels[i]).field(designs[i][vi]);
    for (auto q : qois) {
      if (r.ok(i)) w.field(r.values(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(q)));
      else w.field(std::string_view(""));
    }
    w.field(static_cast<long long>(c.good(i))).field(std::string_view(r.ok(i) ? "ok" : "failed")).field(r.errors[i]);
    w.end_row();
  }
  write_file_atomically(ctx.path("sweep.csv"), w.str());
  StepResult result;
  result.files = {"sweep.csv"};
  Json qn = Json::array();
  for (auto q : qois) qn.push_back(p.qois[q].name);
  result.summary = {{"variable", var}, {"range", {lo, hi}}, {"points", points}, {"designs", names}, {"qois", qn},
                    {"failed", c.count(DesignClass::failed)}};
  return result;
}

StepResult run_validate(StepContext& ctx) {
  std::vector<std::string> names = ctx.settings.string_list("designs");
  if (names.empty()) names = {"reference"};
  return evaluate_designs_step(ctx, names, "validation");
}

void check_designs(const TomlReader& s, const LoadedProblem& lp, const std::vector<std::string>& earlier) {
  auto names = design_names(s, "designs", lp.problem, {"box-centre", "assembled"});
  auto has = [&](const char* kind) { return std::find(earlier.begin(), earlier.end(), kind) != earlier.end(); };
  auto uses = [&](const char* name) { return std::find(names.begin(), names.end(), name) != names.end(); };
  if (uses("box-centre") && !has("box")) s.fail("designs", "'box-centre' needs an earlier 'box' step");
  if (uses("assembled") && !has("assemble")) s.fail("designs", "'assembled' needs an earlier 'assemble' step");
}

}  // namespace

StepKind evaluate_step() {
  return {"evaluate", "evaluate the named designs", {"designs"}, check_designs, run_evaluate};
}

StepKind sample_step() {
  return {"sample",
          "sample the design space and classify the designs",
          {"n", "method"},
          [](const TomlReader& s, const LoadedProblem&, const std::vector<std::string>&) {
            s.count("n", 1000, 1, kMaxDesignCount);
            const auto m = s.string_or("method", "sobol");
            if (!sampling_method_from_string(m)) {
              const std::string list = join_names(sampling_method_names());
              s.fail("method", fmt::format("unknown sampling method '{}'; choose one of: {}", m, list));
            }
          },
          run_sample};
}

StepKind sweep_step() {
  return {"sweep",
          "sweep one variable over its range at named designs",
          {"variable", "designs", "points", "qois", "range"},
          [](const TomlReader& s, const LoadedProblem& lp, const std::vector<std::string>& earlier) {
            const auto var = s.string("variable");
            if (!lp.problem.variable_index(var)) s.fail("variable", fmt::format("unknown variable '{}'", var));
            s.count("points", 21, 2, kMaxSweepPoints);
            if (const toml::array* r = s.optional_array("range")) {
              if (r->size() != 2 || !(*r)[0].is_number() || !(*r)[1].is_number() ||
                  !((*r)[0].value<double>().value() < (*r)[1].value<double>().value()))
                s.fail("range", "expected [lower, upper] with lower < upper");
            }
            check_designs(s, lp, earlier);
            qoi_indices(s, "qois", lp.problem);
          },
          run_sweep};
}

StepKind validate_step() {
  return {"validate", "validate chosen designs against the requirements", {"designs"}, check_designs, run_validate};
}

}  // namespace solspace::workflow
