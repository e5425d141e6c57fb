#pragma once

// The one call the `sphlab validate` command makes once its cases have run.
#include <filesystem>
#include <string>

#include "validate/report/compare.hpp"
#include "validate/report/report.hpp"

namespace sphlab::report {

struct ReportOptions {
  std::filesystem::path compare_with;  // an earlier report.json; empty: no comparison
  std::string python;                  // the charts' interpreter (see draw_charts); empty: search
};

struct ReportOutcome {
  Totals totals;
  ReportComparison comparison;     // regressions against compare_with, or why there are none
  std::string charts_unavailable;  // empty when every chart was drawn
  std::filesystem::path json, junit, html;

  // Something to act on: a failed check, or a metric worse than in the compared report. (A
  // comparison that could not be made is in comparison.error, for the caller to judge.)
  bool has_failures() const { return totals.failed > 0; }
  bool has_regressions() const { return !comparison.regressions.empty(); }
};

// Writes report.json, junit.xml and report.html into `folder` (created if needed), each through a
// hidden ".NAME.<pid>.partial" file renamed when complete. The earlier report is read before
// anything is written, so it may be the folder's own report.json. Throws std::runtime_error only
// when a file cannot be written.
ReportOutcome write_report(const Report& report, const std::filesystem::path& folder,
                           const ReportOptions& options = {});

}  // namespace sphlab::report
