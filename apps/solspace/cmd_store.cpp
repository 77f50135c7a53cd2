// solspace store info STORE | export STORE [-o CSV] [--model ID] [--problem PROBLEM]
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "command.hpp"
#include "common.hpp"
#include "solspace/core/csv.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/files.hpp"
#include "solspace/core/samples.hpp"
#include "solspace/store/store.hpp"

namespace solspace::cli {
namespace {

struct StoreCli {
  std::string store;
  std::string output;
  long long model = 0;  // 0: the only one
  std::string problem;
};

int run_store_info(const StoreCli& o) {
  const auto store = EvaluationStore::open(o.store, StoreAccess::read_only);
  const auto models = store->models();
  fmt::print("{}: {} model{}\n", o.store, models.size(), models.size() == 1 ? "" : "s");
  std::vector<std::vector<std::string>> rows;
  for (const auto& m : models)
    rows.push_back({std::to_string(m.id), m.description, std::to_string(m.evaluations), std::to_string(m.failed),
                    fmt_num(m.seconds, 4), fmt::format("{}", fmt::join(m.inputs, ",")), fmt::format("{}", fmt::join(m.outputs, ",")),
                    m.identity});
  if (!rows.empty())
    fmt::print("{}", text_table({"model", "name", "evaluations", "failed", "seconds", "inputs", "outputs", "identity"}, rows));
  return 0;
}

const StoredModel& chosen_model(const std::vector<StoredModel>& models, const StoreCli& o) {
  if (models.empty()) throw InputError(fmt::format("{}: the store holds no model", o.store));
  if (o.model == 0) {
    if (models.size() > 1)
      throw InputError(fmt::format("{}: the store holds {} models; choose one with --model (solspace store info lists them)",
                                   o.store, models.size()));
    return models.front();
  }
  for (const auto& m : models)
    if (m.id == o.model) return m;
  throw InputError(fmt::format("--model: the store {} has no model {} (solspace store info lists them)", o.store, o.model));
}

// Without a problem: id, the inputs, the outputs, status, error, seconds.
std::string plain_csv(const StoredModel& m, const StoredEvaluations& e) {
  std::vector<std::string> header = {"id"};
  header.insert(header.end(), m.inputs.begin(), m.inputs.end());
  header.insert(header.end(), m.outputs.begin(), m.outputs.end());
  header.insert(header.end(), {"status", "error", "seconds"});
  CsvWriter w(header);
  for (std::size_t i = 0; i < e.results.size(); ++i) {
    w.field(static_cast<long long>(i));
    for (Eigen::Index j = 0; j < e.designs.cols(); ++j) w.field(e.designs(static_cast<Eigen::Index>(i), j));
    for (Eigen::Index j = 0; j < e.results.values.cols(); ++j) {
      if (e.results.ok(i)) w.field(e.results.values(static_cast<Eigen::Index>(i), j));
      else w.field("");
    }
    w.field(e.results.ok(i) ? "ok" : "failed").field(e.results.errors[i]).field(e.seconds[i]);
    w.end_row();
  }
  return w.str();
}

int run_store_export(const StoreCli& o) {
  const auto store = EvaluationStore::open(o.store, StoreAccess::read_only);
  const std::vector<StoredModel> models = store->models();
  const StoredModel& m = chosen_model(models, o);
  const StoredEvaluations e = store->evaluations(m.id);
  std::string csv;
  if (o.problem.empty()) {
    csv = plain_csv(m, e);
  } else {
    // With the problem: the columns of solspace sample, classified against its requirements.
    const LoadedProblem lp = load(o.problem, true);
    std::vector<std::string> variables, qois;
    for (const auto& v : lp.problem.variables) variables.push_back(v.name);
    for (const auto& q : lp.problem.qois) qois.push_back(q.name);
    if (variables != m.inputs || qois != m.outputs)
      throw InputError(fmt::format("--problem: {} has the variables ({}) and QoIs ({}), but model {} of the store has ({}) and ({})",
                                   o.problem, fmt::join(variables, ", "), fmt::join(qois, ", "), m.id, fmt::join(m.inputs, ", "),
                                   fmt::join(m.outputs, ", ")));
    csv = samples_csv(lp.problem, e.designs, e.results, classify(lp.problem, e.results));
  }
  if (o.output.empty()) fmt::print("{}", csv);
  else {
    write_file_atomically(o.output, csv);
    fmt::print(stderr, "{} evaluations of model {} ({}) -> {}\n", e.results.size(), m.id, m.description, o.output);
  }
  return 0;
}

SOLSPACE_COMMAND({"store", "Show or export an evaluation store (the SQLite file of an expensive model's evaluations)", 75,
                  [](CLI::App& sub) {
  sub.require_subcommand(1);
  auto which = std::make_shared<int>(0);
  auto o = std::make_shared<StoreCli>();
  CLI::App* info = sub.add_subcommand("info", "List the models of a store, their evaluations and failures");
  info->add_option("STORE", o->store, "store file (e.g. out/NAME/evaluations.sqlite)")->required();
  info->footer("Example: solspace store info out/simulator/evaluations.sqlite");
  info->callback([which] { *which = 1; });
  CLI::App* exp = sub.add_subcommand("export", "Write a model's evaluations as CSV");
  exp->add_option("STORE", o->store, "store file")->required();
  exp->add_option("-o,--output", o->output, "CSV to write (default: standard output)");
  exp->add_option("--model", o->model, "the model's number in `store info` (needed when the store holds several)");
  exp->add_option("--problem", o->problem,
                  "problem file: classify against its requirements and write the columns of solspace sample");
  exp->footer("Example: solspace store export out/simulator/evaluations.sqlite --problem problem.toml -o evaluations.csv");
  exp->callback([which] { *which = 2; });
  return [which, o] { return *which == 1 ? run_store_info(*o) : run_store_export(*o); };
}});

}  // namespace
}  // namespace solspace::cli
