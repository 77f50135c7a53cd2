// solspace evaluate PROBLEM.toml [--design NAME] [--set VAR=VALUE ...] [--json]
#include <fmt/format.h>

#include "command.hpp"
#include "common.hpp"
#include "solspace/core/classification.hpp"
#include "solspace/core/json.hpp"
#include "solspace/models/evaluator.hpp"

namespace solspace::cli {
namespace {

struct EvaluateOptions {
  std::string problem;
  std::string design = "reference";
  std::vector<std::string> set;
  bool json = false;
};

int run_evaluate(const EvaluateOptions& o) {
  const LoadedProblem lp = load(o.problem, o.json);
  const Problem& p = lp.problem;
  const std::vector<double> x = select_design(p, o.design, o.set);
  EvaluatorOptions eo;
  eo.threads = 1;
  Evaluator ev(lp.model, eo);
  const EvaluationBatch r = ev.evaluate_one(x);
  const ClassifiedBatch c = classify(p, r);
  if (o.json) {
    fmt::print("{}\n", evaluated_design_json(p, x, r, c, 0).dump(2));
    return 0;
  }
  fmt::print("problem: {}\ndesign: {}{}\n\n", p.name, o.design, o.set.empty() ? "" : " (modified with --set)");
  std::vector<std::vector<std::string>> rows;
  for (std::size_t v = 0; v < p.variables.size(); ++v)
    rows.push_back({p.variables[v].name, fmt_num(x[v], 8), p.variables[v].unit});
  fmt::print("{}\n", text_table({"variable", "value", "unit"}, rows));
  if (!r.ok(0)) {
    fmt::print("status: FAILED: {}\n", r.errors[0]);
    return 0;
  }
  rows.clear();
  for (std::size_t q = 0; q < p.qois.size(); ++q) rows.push_back({p.qois[q].name, fmt_num(r.values(0, static_cast<Eigen::Index>(q)), 8), p.qois[q].unit});
  fmt::print("{}\n", text_table({"QoI", "value", "unit"}, rows));
  rows.clear();
  for (std::size_t k = 0; k < p.requirements.size(); ++k) {
    const auto& req = p.requirements[k];
    const double m = c.margins(0, static_cast<Eigen::Index>(k));
    rows.push_back({req.id, req.describe(), fmt_num(m, 4), m >= 0 ? "pass" : "FAIL"});
  }
  if (!rows.empty()) fmt::print("{}\n", text_table({"requirement", "condition", "margin", "result"}, rows));
  fmt::print("design is {}\n", c.good(0) ? "GOOD: every requirement holds" : "BAD: " + c.violated_names(p, 0) + " violated");
  return 0;
}

SOLSPACE_COMMAND({"evaluate", "Evaluate one design (a named design, optionally modified) and classify it", 20, [](CLI::App& sub) {
  auto o = std::make_shared<EvaluateOptions>();
  sub.add_option("PROBLEM", o->problem, "problem file (TOML)")->required();
  sub.add_option("--design", o->design, "named design to start from")->default_str("reference");
  sub.add_option("--set", o->set, "override a variable: VAR=VALUE (repeatable)");
  sub.add_flag("--json", o->json, "print one JSON object instead of tables");
  sub.footer("Example: solspace evaluate examples/crash2d/problem.toml --design reference --set F1=5e5 --json");
  return [o] { return run_evaluate(*o); };
}});

}  // namespace
}  // namespace solspace::cli
