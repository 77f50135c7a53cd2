#pragma once
// Helpers shared by the subcommands: loading a problem with its warnings,
// choosing a design, plain-text tables and progress lines.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solspace/core/evaluation.hpp"
#include "solspace/core/classification.hpp"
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

// A plain-text table with aligned columns; numbers are right-aligned.
std::string text_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);
std::string fmt_num(double v, int significant = 6);

// A progress callback that prints "done/total, ETA" to stderr on long runs.
ProgressCallback progress_printer(std::string label);
void end_progress();

}  // namespace solspace::cli
