#include "sim/app/validate_command.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <omp.h>

#include <algorithm>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "common/text.hpp"
#include "validate/cases/registry.hpp"
#include "validate/report/json_io.hpp"
#include "validate/report/write_report.hpp"

namespace sphlab::app {

namespace {

void print_progress(std::size_t index, std::size_t count, const report::Case& c,
                    double seconds) {
  const report::Totals t = report::totals(c);
  std::string outcome = t.failed > 0 ? fmt::format("{} FAILED", t.failed) : "all passed";
  if (t.not_run > 0) outcome += fmt::format(", {} not run", t.not_run);
  fmt::print("[{}/{}] {}: {} checks, {} ({:.1f} s)\n", index + 1, count, c.name, t.checks,
             outcome, seconds);
  for (const report::Check& check : c.checks)
    if (check.run && !check.passed)
      fmt::print("    failed {}: {} = {:.4g}, tolerance {} {:.4g}\n", check.name, check.metric,
                 check.value, report::symbol(check.comparison), check.tolerance);
  std::fflush(stdout);
}

}  // namespace

int validate_command(const ValidateOptions& options) {
  validation::RunRequest request;
  request.options.tier = options.quick ? validation::Tier::quick : validation::Tier::full;
  request.only = options.only;
  const std::vector<std::string> known = validation::case_names();
  for (const std::string& name : options.only)
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      fmt::print(stderr, "sphlab validate: --only: no case named '{}'; the cases are: {}\n",
                 elide(name),
                 fmt::join(known, ", "));
      return 2;
    }
  // The earlier report is checked before any case runs: a file that cannot be compared with is
  // bad input, better refused now than after the whole validation.
  if (!options.compare.empty()) {
    try {
      report::read_report(options.compare);
    } catch (const std::runtime_error& error) {
      fmt::print(stderr, "sphlab validate: --compare: {}\n", error.what());
      return 2;
    }
  }

  if (options.adapt_threads) omp_set_dynamic(1);
  fmt::print("sphlab validate{}: writing to {}\n", options.quick ? " --quick" : "",
             options.out.string());
  const report::Report result = validation::run_validation(request, print_progress);
  report::ReportOptions report_options;
  report_options.compare_with = options.compare;
  const report::ReportOutcome outcome = report::write_report(result, options.out, report_options);

  const report::Totals& t = outcome.totals;
  fmt::print("{} checks: {} passed, {} failed, {} not run, in {:.1f} s\n", t.checks, t.passed,
             t.failed, t.not_run, result.run.seconds);
  if (!outcome.charts_unavailable.empty())
    fmt::print("charts not drawn: {}\n", outcome.charts_unavailable);
  if (!options.compare.empty()) {
    if (!outcome.comparison.error.empty()) {
      fmt::print(stderr, "sphlab validate: --compare: {}\n", outcome.comparison.error);
      return 2;
    }
    fmt::print("against {}: {} metric(s) worse beyond their noise\n", options.compare.string(),
               outcome.comparison.regressions.size());
    for (const report::Regression& r : outcome.comparison.regressions)
      fmt::print("    worse {}.{}: {:.4g} -> {:.4g}{}\n", r.case_name, r.check_name, r.before,
                 r.now, r.newly_failing ? " (now failing)" : "");
  }
  fmt::print("report: {}\n", outcome.html.string());
  return outcome.has_failures() ? 1 : 0;
}

}  // namespace sphlab::app
