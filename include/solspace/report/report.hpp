#pragma once
// The run report: one self-contained HTML page (OUTDIR/report.html) that opens
// offline in a browser. It reads what the workflow steps wrote to OUTDIR
// (run.json and each step's CSV/JSON), so it can be regenerated at any time
// with `solspace report OUTDIR`.
#include <filesystem>
#include <string>

#include <toml++/toml.h>

#include "solspace/core/json.hpp"
#include "solspace/problem/load.hpp"

namespace solspace::report {

struct ReportOptions {
  const toml::table* settings = nullptr;  // [workflow.report]: pairs, time_series, max_points, title
  std::string settings_file;              // for messages
};

// Checks [workflow.report] (called when the workflow is parsed).
void check_report_settings(const toml::table& settings, const std::string& file, const Problem& problem);

// Collects everything the page shows, as one JSON object (also written to OUTDIR/report-data.json).
Json collect_report_data(const LoadedProblem& loaded, const std::filesystem::path& outdir, const ReportOptions& options);

// Writes OUTDIR/report.html (atomically) and returns its path.
std::filesystem::path write_report(const LoadedProblem& loaded, const std::filesystem::path& outdir,
                                   const ReportOptions& options);

// The page for given data: the charting library and the page's script and
// style are embedded, so it needs no network.
std::string render_html(const Json& data);

}  // namespace solspace::report
