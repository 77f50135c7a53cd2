#pragma once
// Helpers shared by the subcommands: loading a problem with its warnings,
// choosing a design, plain-text tables and progress lines.
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "solspace/core/evaluation.hpp"
#include "solspace/core/classification.hpp"
#include "solspace/core/toml_reader.hpp"
#include "solspace/models/evaluator.hpp"
#include "solspace/problem/load.hpp"

namespace solspace::cli {

// Loads a problem; prints its warnings to stderr unless `quiet`.
LoadedProblem load(const std::string& path, bool quiet = false);

// --design NAME and --set VAR=VALUE ... -> one design.
std::vector<double> select_design(const Problem& problem, const std::string& design_name,
                                  const std::vector<std::string>& assignments);

// "VAR=VALUE" -> (VAR, VALUE); InputError naming `option` when malformed.
std::pair<std::string, double> parse_assignment(const std::string& option, const std::string& text);

// The flag of a library option whose key a problem file spells
// "target_purity": "--target-purity", unless `renamed` names another flag.
// Errors the library reports at a key are reported at the flag this way.
std::string flag_for_key(const std::string& key, const std::map<std::string, std::string>& renamed = {});

// A plain-text table with aligned columns; numbers are right-aligned.
std::string text_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);
std::string fmt_num(double v, int significant = 6);

// A count option (designs, evaluations, iterations): an integer from min to
// max, else a usage error (exit 2) naming the option. Parsed as a signed
// integer first, so that "-1" is an error and not 2^64 - 1.
CLI::Option* add_count_option(CLI::App& sub, const std::string& name, std::size_t& target, const std::string& help,
                      std::size_t min, std::size_t max = kMaxDesignCount);
CLI::Option* add_count_option(CLI::App& sub, const std::string& name, int& target, const std::string& help, int min, int max);
// --max-corners (the worst-case search's corner limit) and --margin-reserve,
// the same on every command that certifies or verifies.
CLI::Option* add_max_corners_option(CLI::App& sub, std::size_t& target);
CLI::Option* add_margin_reserve_option(CLI::App& sub, double& target);
// --threads: 0 (all hardware threads) to 4 times the hardware threads.
CLI::Option* add_threads_option(CLI::App& sub, unsigned& target);

// The other MPI ranks, when solspace runs under mpirun (docs/cluster.md);
// nullptr on a plain run. main() sets it.
void set_evaluation_cluster(std::shared_ptr<EvaluationCluster> cluster);
const std::shared_ptr<EvaluationCluster>& evaluation_cluster();
// The processes of this run: 1, or the MPI ranks.
std::size_t ranks();
// Evaluator options that hand the model's evaluations to the other ranks,
// when there are any.
void use_cluster(EvaluatorOptions& options, const Problem& problem);

// --store FILE: the evaluation store to look designs up in and add them to.
CLI::Option* add_store_option(CLI::App& sub, std::string& target);
// The Evaluator of a command: `threads`, `progress`, the store (--store
// FILE, or the problem's [store] file for an expensive model), and the other
// MPI ranks.
EvaluatorOptions command_evaluator_options(const LoadedProblem& loaded, unsigned threads, const std::string& store,
                                           ProgressCallback progress = {});
// " (N of them found in the store FILE)" after an evaluation; "" without a store.
std::string store_note(const Evaluator& evaluator);

// A progress callback that prints "done/total, ETA" to stderr on long runs.
ProgressCallback progress_printer(std::string label);
void end_progress();

}  // namespace solspace::cli
