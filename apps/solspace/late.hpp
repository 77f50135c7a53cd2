#pragma once
// The late variable of box, verify and evaluate (docs/solution-compensation.md):
// `--late VAR`, else the problem file's `late = true`, none with `--plain`.
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "solspace/compensation/compensation.hpp"
#include "solspace/core/problem.hpp"

namespace solspace::cli {

struct LateCliOptions {
  std::string late;   // --late VAR
  bool plain = false; // --plain: ignore the file's late variable
  LateSearchOptions search;
  bool grid_given = false, tolerance_given = false;  // --late-grid, --late-tolerance on the command line
  std::string stop_name;                             // --late-stop, checked by resolve_late()
  bool stop_given = false;
};

void add_late_options(CLI::App& sub, LateCliOptions& o);
// Makes `problem` hold the command's late variable (or none) and returns its index.
std::optional<std::size_t> resolve_late(Problem& problem, LateCliOptions& o);
// verify: a box file's "late" field (a compensation box) names the late
// variable and the search settings it was computed with (flags given on the
// command line win). Without one, a box that gives the late variable an
// interval is plain, one that leaves it out is an early box. --plain on a
// compensation box, or --late naming another variable or one the box gives
// an interval, is an InputError naming the file and field.
void late_from_box_file(const std::string& path, const Problem& problem, LateCliOptions& o);
// "[-0.6, 0.6] and [0.7, 1]", or "none found".
std::string intervals_text(const std::vector<Interval>& intervals, const std::string& unit);

}  // namespace solspace::cli
