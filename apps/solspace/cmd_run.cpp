// solspace run PROBLEM.toml [-o OUTDIR] [--seed S] [--resume] [--threads T]
// solspace report OUTDIR --problem PROBLEM.toml
#include <fmt/format.h>

#include "command.hpp"
#include "common.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/files.hpp"
#include "solspace/report/report.hpp"
#include "solspace/workflow/workflow.hpp"

namespace solspace::cli {
namespace {

struct RunCliOptions {
  std::string problem;
  std::string outdir;
  std::optional<std::uint64_t> seed;
  bool resume = false;
  unsigned threads = 0;
  std::string store;
};

int run_run(const RunCliOptions& o) {
  const LoadedProblem lp = load(o.problem);
  workflow::RunOptions ro;
  ro.outdir = o.outdir.empty() ? std::filesystem::path("out") / std::filesystem::path(o.problem).parent_path().filename()
                               : std::filesystem::path(o.outdir);
  ro.seed = o.seed;
  ro.resume = o.resume;
  ro.threads = o.threads;
  ro.store = o.store;
  ro.cluster = evaluation_cluster();
  ro.progress = progress_printer("  progress");
  ro.log = [](const std::string& line) {
    end_progress();
    fmt::print(stderr, "{}\n", line);
  };
  const auto summary = workflow::run_workflow(lp, ro);
  end_progress();
  std::size_t evals = 0;
  for (const auto& s : summary.steps) evals += s.evaluations;
  fmt::print("{} steps done ({} reused), {} evaluations, {:.1f} s\nresults: {}\nreport:  {}\n", summary.steps.size(),
             std::count_if(summary.steps.begin(), summary.steps.end(), [](const auto& s) { return s.status == "reused"; }),
             evals, summary.wall_s, ro.outdir.string(), summary.report.string());
  return 0;
}

SOLSPACE_COMMAND({"run", "Run the steps of the problem file's [workflow] and write the report", 5, [](CLI::App& sub) {
  auto o = std::make_shared<RunCliOptions>();
  sub.add_option("PROBLEM", o->problem, "problem file (TOML) with a [workflow] section")->required();
  sub.add_option("-o,--output", o->outdir, "output folder (default: out/<problem folder>)");
  sub.add_option("--seed", o->seed, "overrides the [workflow] seed");
  sub.add_flag("--resume", o->resume, "reuse the finished steps of an earlier run in the same folder");
  add_threads_option(sub, o->threads);
  sub.add_option("--store", o->store,
                 "evaluation store (SQLite) to look designs up in and add them to (default: the problem's [store] file, "
                 "or OUTDIR/evaluations.sqlite for expensive models)");
  std::string kinds;
  for (const auto& [k, d] : workflow::step_kinds()) kinds += fmt::format("\n  {:<14} {}", k, d);
  sub.footer("Example: solspace run examples/rammer/problem.toml -o out/rammer\nStep kinds:" + kinds);
  return [o] { return run_run(*o); };
}});

struct ReportCliOptions {
  std::string outdir;
  std::string problem;
};

int run_report(const ReportCliOptions& o) {
  const LoadedProblem lp = load(o.problem, true);
  const FolderLock lock(o.outdir, "the output folder");
  report::ReportOptions ro;
  if (lp.problem.document) {
    if (const toml::node* w = lp.problem.document->root.get("workflow"); w && w->is_table())
      ro.settings = (*w->as_table())["report"].as_table();
    ro.settings_file = lp.problem.document->file;
  }
  const auto path = report::write_report(lp, o.outdir, ro);
  fmt::print("{}\n", path.string());
  return 0;
}

SOLSPACE_COMMAND({"report", "Write OUTDIR/report.html again from the data of a run", 6, [](CLI::App& sub) {
  auto o = std::make_shared<ReportCliOptions>();
  sub.add_option("OUTDIR", o->outdir, "output folder of `solspace run`")->required();
  sub.add_option("--problem", o->problem, "the problem file of the run")->required();
  sub.footer("Example: solspace report out/rammer --problem examples/rammer/problem.toml");
  return [o] { return run_report(*o); };
}});

}  // namespace
}  // namespace solspace::cli
