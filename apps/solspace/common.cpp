#include "common.hpp"

#include <cmath>
#include <cstdio>

#include <fmt/format.h>
#include <unistd.h>

#include "solspace/core/csv.hpp"
#include "solspace/core/error.hpp"
#include "solspace/core/parallel.hpp"
#include "solspace/problem/store.hpp"

namespace solspace::cli {

LoadedProblem load(const std::string& path, bool quiet) {
  LoadedProblem lp = load_problem(path);
  if (!quiet)
    for (const auto& w : lp.warnings) fmt::print(stderr, "warning: {}: {}\n", path, w);
  return lp;
}

std::vector<double> select_design(const Problem& problem, const std::string& design_name,
                                  const std::vector<std::string>& assignments) {
  std::vector<double> x;
  const std::string name = design_name.empty() ? "reference" : design_name;
  const NamedDesign* d = problem.find_design(name);
  if (!d) {
    std::string list;
    for (const auto& nd : problem.designs) list += (list.empty() ? "" : ", ") + nd.name;
    throw InputError(fmt::format("--design: no design named '{}' in {}; named designs: {}", name, problem.origin(), list));
  }
  x = d->values;
  for (const auto& a : assignments) {
    const auto [var, value] = parse_assignment("--set", a);
    x = apply_assignments(problem, std::move(x), {{var, value}}, fmt::format("--set {}", a));
  }
  return x;
}

std::pair<std::string, double> parse_assignment(const std::string& option, const std::string& a) {
  const auto eq = a.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError(fmt::format("{} '{}': expected VAR=VALUE", option, a));
  const auto value = parse_double(a.substr(eq + 1));
  if (!value) throw InputError(fmt::format("{} '{}': '{}' is not a number", option, a, a.substr(eq + 1)));
  return {a.substr(0, eq), *value};
}

std::string flag_for_key(const std::string& key, const std::map<std::string, std::string>& renamed) {
  if (const auto it = renamed.find(key); it != renamed.end()) return it->second;
  std::string flag = "--" + key;
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

namespace {
template <typename T>
CLI::Option* add_integer_option(CLI::App& sub, const std::string& name, T& target, const std::string& help, long long min,
                        long long max) {
  return sub.add_option_function<long long>(
         name,
         [&target, name, min, max](const long long& v) {
           if (v < min || v > max)
             throw CLI::ValidationError(name, fmt::format("must be an integer from {} to {}, found {}", min, max, v));
           target = static_cast<T>(v);
         },
         help)
      ->type_name("INT");
}
}  // namespace

CLI::Option* add_count_option(CLI::App& sub, const std::string& name, std::size_t& target, const std::string& help,
                              std::size_t min, std::size_t max) {
  return add_integer_option(sub, name, target, help, static_cast<long long>(min), static_cast<long long>(max));
}

CLI::Option* add_count_option(CLI::App& sub, const std::string& name, int& target, const std::string& help, int min,
                              int max) {
  return add_integer_option(sub, name, target, help, min, max);
}

CLI::Option* add_max_corners_option(CLI::App& sub, std::size_t& target) {
  return add_count_option(sub, "--max-corners", target,
                          "worst-case search: every corner when there are at most this many, else this many and a descent (default 256)", 1);
}

CLI::Option* add_margin_reserve_option(CLI::App& sub, double& target) {
  return sub.add_option("--margin-reserve", target,
                        "certify against the requirements tightened by this many normalised margin units, room for model noise (default 0)");
}

CLI::Option* add_threads_option(CLI::App& sub, unsigned& target) {
  const long long limit = 4LL * hardware_threads();
  return add_integer_option(sub, "--threads", target,
                     fmt::format("worker threads: 0 for all hardware threads (default), at most {}", limit), 0, limit);
}

CLI::Option* add_store_option(CLI::App& sub, std::string& target) {
  return sub.add_option("--store", target,
                        "evaluation store (SQLite): designs it holds are not computed again, new ones are added "
                        "(default: the problem's [store] file, for expensive models)");
}

namespace {
std::shared_ptr<EvaluationCluster>& cluster_slot() {
  static std::shared_ptr<EvaluationCluster> cluster;
  return cluster;
}
}  // namespace

void set_evaluation_cluster(std::shared_ptr<EvaluationCluster> cluster) { cluster_slot() = std::move(cluster); }
const std::shared_ptr<EvaluationCluster>& evaluation_cluster() { return cluster_slot(); }
std::size_t ranks() { return cluster_slot() ? cluster_slot()->workers() + 1 : 1; }

void use_cluster(EvaluatorOptions& options, const Problem& problem) {
  options.cluster = evaluation_cluster();
  if (options.cluster) options.source = model_source(problem);
}

EvaluatorOptions command_evaluator_options(const LoadedProblem& loaded, unsigned threads, const std::string& store,
                                           ProgressCallback progress) {
  EvaluatorOptions eo;
  eo.threads = threads;
  eo.progress = std::move(progress);
  use_store(eo, loaded.problem, open_problem_store(loaded, store, ""));
  use_cluster(eo, loaded.problem);
  return eo;
}

std::string store_note(const Evaluator& evaluator) {
  if (!evaluator.store()) return "";
  return fmt::format(" ({} of them found in the store {})", evaluator.store_hits(), evaluator.store()->path().string());
}

std::string fmt_num(double v, int significant) {
  if (std::isnan(v)) return "nan";
  return fmt::format("{:.{}g}", v, significant);
}

std::string text_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width(header.size());
  for (std::size_t c = 0; c < header.size(); ++c) width[c] = header[c].size();
  for (const auto& r : rows)
    for (std::size_t c = 0; c < r.size() && c < width.size(); ++c) width[c] = std::max(width[c], r[c].size());
  auto numeric = [](const std::string& s) { return !s.empty() && parse_double(s).has_value(); };
  std::string out;
  auto line = [&](const std::vector<std::string>& r) {
    for (std::size_t c = 0; c < width.size(); ++c) {
      const std::string cell = c < r.size() ? r[c] : "";
      const std::size_t pad = width[c] - cell.size();
      if (c) out += "  ";
      if (numeric(cell)) out += std::string(pad, ' ') + cell;
      else out += cell + (c + 1 < width.size() ? std::string(pad, ' ') : "");
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    out += '\n';
  };
  line(header);
  std::vector<std::string> rule;
  for (auto w : width) rule.push_back(std::string(w, '-'));
  line(rule);
  for (const auto& r : rows) line(r);
  return out;
}

namespace {
bool g_progress_shown = false;
}

ProgressCallback progress_printer(std::string label) {
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  auto last = std::make_shared<double>(-1e9);
  return [label = std::move(label), tty, last](const EvaluationProgress& p) {
    // Quiet for short jobs; on a terminal redraw one line, otherwise a line every 10 s.
    if (p.elapsed_s < 2.0 || p.done == p.total) return;
    if (!tty && p.elapsed_s - *last < 10.0) return;
    *last = p.elapsed_s;
    const double left = p.remaining_s();
    fmt::print(stderr, "{}{}: {}/{} evaluations done, {} left, about {:.0f} s remaining{}", tty ? "\r" : "", label, p.done,
               p.total, p.total - p.done, left, tty ? "   " : "\n");
    g_progress_shown = tty;
  };
}

void end_progress() {
  if (g_progress_shown) fmt::print(stderr, "\n");
  g_progress_shown = false;
}

}  // namespace solspace::cli
