#include <set>
#include <sstream>

#include <fmt/format.h>

#include "solspace/core/error.hpp"
#include "solspace/core/toml_reader.hpp"
#include "solspace/report/report.hpp"
#include "solspace/workflow/step.hpp"

namespace solspace::workflow {

bool has_workflow(const Problem& problem) {
  return problem.document && problem.document->root.contains("workflow");
}

std::vector<std::pair<std::string, std::string>> step_kinds() {
  std::vector<std::pair<std::string, std::string>> v;
  for (const auto& k : step_registry()) v.emplace_back(k.kind, k.description);
  return v;
}

const StepKind* find_step_kind(const std::string& kind) {
  for (const auto& k : step_registry())
    if (k.kind == kind) return &k;
  return nullptr;
}

std::string default_workflow_toml(const Problem& problem) {
  std::string t = "[workflow]\nseed = 1\n";
  if (!problem.designs.empty()) t += "\n[[workflow.step]]\nkind = \"evaluate\"\n";
  t += "\n[[workflow.step]]\nkind = \"sample\"\nn = 1000\n"
       "\n[[workflow.step]]\nkind = \"box\"\nmode = \"certified\"\n"
       "\n[[workflow.step]]\nkind = \"verify\"\nsamples = 3000\n";
  return t;
}

std::string default_workflow_note(const WorkflowSpec& spec) {
  std::vector<std::string> kinds;
  for (const auto& s : spec.steps) kinds.push_back(s.kind);
  return fmt::format("no [workflow] in the problem file: running the default method ({}; docs/workflow.md)",
                     join_names(kinds));
}

namespace {

constexpr const char* kDefaultWorkflowFile = "the default workflow (docs/workflow.md)";

WorkflowSpec parse_workflow_table(const LoadedProblem& loaded, const toml::node* wn, const std::string& file) {
  const Problem& p = loaded.problem;
  if (!wn->is_table()) throw InputError(fmt::format("{}: [workflow] must be a table", toml_where(file, *wn)));
  TomlReader w(*wn->as_table(), file, "[workflow]");
  w.reject_unknown_keys({"seed", "step", "report", "description"});
  WorkflowSpec spec;
  spec.file = file;
  const auto seed = w.integer_or("seed", 1);
  if (seed < 0) w.fail("seed", "must be a non-negative integer");
  spec.seed = static_cast<std::uint64_t>(seed);
  spec.report = w.optional_table("report");
  if (spec.report) report::check_report_settings(*spec.report, file, p);
  const toml::node* steps = w.node("step");
  if (!steps || !steps->is_array_of_tables() || steps->as_array()->empty())
    w.fail("step", "list the steps as [[workflow.step]] tables, each with a `kind`");

  std::vector<std::string> known;
  for (const auto& k : step_registry()) known.push_back(k.kind);
  std::set<std::string> names;
  std::vector<std::string> earlier;
  std::size_t index = 0;
  for (const auto& node : *steps->as_array()) {
    ++index;
    const auto& table = *node.as_table();
    TomlReader r0(table, file, fmt::format("[[workflow.step]] #{}", index));
    StepSpec s;
    s.kind = r0.string("kind");
    const StepKind* kind = find_step_kind(s.kind);
    if (!kind) {
      const std::string list = join_names(known);
      const auto hint = did_you_mean(s.kind, known);
      r0.fail("kind", fmt::format("unknown step kind '{}'{}; known kinds: {}", s.kind,
                                  hint, list));
    }
    s.name = r0.string_or("name", s.kind);
    if (names.count(s.name)) {
      if (r0.has("name")) r0.fail("name", fmt::format("duplicate step name '{}'", s.name));
      int k = 2;
      while (names.count(fmt::format("{}-{}", s.kind, k))) ++k;
      s.name = fmt::format("{}-{}", s.kind, k);
    }
    names.insert(s.name);
    TomlReader r(table, file, fmt::format("[[workflow.step]] '{}'", s.name));
    std::vector<std::string> allowed = {"kind", "name"};
    allowed.insert(allowed.end(), kind->keys.begin(), kind->keys.end());
    r.reject_unknown_keys(allowed);
    if (kind->check) kind->check(r, loaded, earlier);
    s.settings = &table;
    std::ostringstream text;
    text << table;
    s.settings_text = text.str();
    earlier.push_back(s.kind);
    spec.steps.push_back(std::move(s));
  }
  return spec;
}

}  // namespace

WorkflowSpec parse_workflow(const LoadedProblem& loaded) {
  const Problem& p = loaded.problem;
  if (has_workflow(p)) return parse_workflow_table(loaded, p.document->root.get("workflow"), p.document->file);
  auto owned = std::make_shared<const toml::table>(parse_toml_string(default_workflow_toml(p), kDefaultWorkflowFile));
  WorkflowSpec spec = parse_workflow_table(loaded, owned->get("workflow"), kDefaultWorkflowFile);
  spec.is_default = true;
  spec.owned = std::move(owned);
  return spec;
}

}  // namespace solspace::workflow
