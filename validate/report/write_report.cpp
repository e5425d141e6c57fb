#include "validate/report/write_report.hpp"

#include <fstream>
#include <stdexcept>
#include <system_error>

#include "common/partial_file.hpp"
#include "validate/report/charts.hpp"
#include "validate/report/html.hpp"
#include "validate/report/json_io.hpp"
#include "validate/report/junit.hpp"

namespace sphlab::report {

namespace {

namespace fs = std::filesystem;

fs::path write_atomically(const fs::path& folder, const std::string& name,
                          const std::string& text) {
  const fs::path final_path = folder / name;
  write_file_atomically(final_path, text);
  return final_path;
}

ReportComparison compare_with_file(const Report& report, const fs::path& earlier) {
  ReportComparison comparison;
  if (earlier.empty()) return comparison;
  comparison.against = earlier.string();
  try {
    comparison.regressions = compare_reports(read_report(earlier), report);
  } catch (const std::runtime_error& error) {
    comparison.error = error.what();
  }
  return comparison;
}

}  // namespace

ReportOutcome write_report(const Report& report, const fs::path& folder,
                           const ReportOptions& options) {
  ReportOutcome outcome;
  outcome.totals = totals(report);
  outcome.comparison = compare_with_file(report, options.compare_with);
  std::error_code error;
  fs::create_directories(folder, error);
  if (error) throw std::runtime_error("cannot create " + folder.string() + ": " + error.message());

  const ChartImages images = draw_charts(report, options.python);
  outcome.charts_unavailable = images.unavailable;
  outcome.json = write_atomically(folder, "report.json", report_json(report, outcome.comparison));
  outcome.junit = write_atomically(folder, "junit.xml", junit_xml(report));
  outcome.html =
      write_atomically(folder, "report.html", report_html(report, images, outcome.comparison));
  return outcome;
}

}  // namespace sphlab::report
