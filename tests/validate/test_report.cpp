// The validation report: JSON and JUnit agree and parse, failures and skipped checks show as such
// in every format, the HTML holds every check and its charts, comparisons flag regressions only.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "validate/report/charts.hpp"
#include "validate/report/compare.hpp"
#include "validate/report/html.hpp"
#include "validate/report/json_io.hpp"
#include "validate/report/junit.hpp"
#include "validate/report/report.hpp"
#include "validate/report/run_info.hpp"
#include "validate/report/write_report.hpp"

namespace sphlab::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A python that certainly does not exist, to take the "charts unavailable" path.
const std::string no_python = "/nonexistent/python3";

class ScratchFolder {
 public:
  ScratchFolder() {
    std::string pattern = (fs::temp_directory_path() / "sphlab-test-report-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~ScratchFolder() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

Check judged(std::string name, double value, Comparison comparison, double tolerance,
             double expected = 0) {
  Check check;
  check.name = std::move(name);
  check.metric = "metric of " + check.name;
  check.unit = "m";
  check.value = value;
  check.comparison = comparison;
  check.tolerance = tolerance;
  check.expected = expected;
  check.reason_for_tolerance = "the resolution's discretisation error";
  check.seconds = 0.25;
  judge(check);
  return check;
}

// Two cases: one with a pass, a failure (a NaN in its plot data), a check not run and a chart with
// a line and points; one whose names need escaping in XML and HTML, without charts.
Report sample_report() {
  Report report;
  report.run = describe_this_run(true);
  report.run.seconds = 3.5;

  Case profile{
      "polytrope_profile", "An n = 1 polytrope relaxed and compared with sin(x)/x.", {}, {}};
  profile.checks.push_back(judged("central_density", 0.004, Comparison::at_most, 0.01));
  Check radius = judged("radius", 2.6, Comparison::within, 0.05, 2.44);
  radius.plot_data.push_back(
      {"radius", {0, 1, 2}, {2.5, std::nan(""), 2.6}, Series::Style::points});
  profile.checks.push_back(radius);
  profile.checks.push_back(not_run("energy", "energy drift", "the sim has no energy output yet"));
  profile.charts.push_back({"Density profile",
                            "r / R",
                            "rho / rho_c",
                            false,
                            true,
                            {{"analytic", {0, 0.5, 1}, {1, 0.64, 1e-9}, Series::Style::line},
                             {"SPH", {0.1, 0.5, 0.9}, {0.97, 0.6, 0.12}, Series::Style::points}},
                            "SPH densities follow the analytic profile."});

  Case tricky{"escaping <&\"'>", "Names that need escaping: a < b & c > \"d\", in [0, 1].", {}, {}};
  tricky.checks.push_back(judged("order<&>\"'", 1.98, Comparison::at_least, 1.8));
  report.cases = {profile, tricky};
  return report;
}

TEST(Judge, FollowsTheComparison) {
  EXPECT_TRUE(judged("a", 1, Comparison::at_most, 1).passed);
  EXPECT_FALSE(judged("a", 1.01, Comparison::at_most, 1).passed);
  EXPECT_TRUE(judged("a", 2, Comparison::at_least, 2).passed);
  EXPECT_FALSE(judged("a", 1.9, Comparison::at_least, 2).passed);
  EXPECT_TRUE(judged("a", 2.46, Comparison::within, 0.05, 2.44).passed);
  EXPECT_FALSE(judged("a", 2.38, Comparison::within, 0.05, 2.44).passed);
  EXPECT_FALSE(judged("a", std::nan(""), Comparison::at_most, 1).passed);  // NaN never passes
  EXPECT_FALSE(judged("a", -INFINITY, Comparison::within, 1).passed);
  EXPECT_EQ(judged("a", 0.5, Comparison::at_most, 1).verdict,
            "0.5 m meets the requirement <= 1 m.");
}

TEST(Judge, CheckNotRunNeverPasses) {
  Check check = not_run("skipped", "anything", "no data");
  check.value = 0;
  check.tolerance = 1;
  judge(check);
  EXPECT_FALSE(check.passed);
  EXPECT_STREQ(status(check), "not run");
  EXPECT_EQ(check.verdict, "no data");
  const Totals sum = totals(sample_report());
  EXPECT_EQ(sum.checks, 4);
  EXPECT_EQ(sum.passed, 2);
  EXPECT_EQ(sum.failed, 1);
  EXPECT_EQ(sum.not_run, 1);
}

TEST(ReportJson, ParsesWithEveryCheckAndItsPlotData) {
  const Report report = sample_report();
  const json document = json::parse(report_json(report));
  EXPECT_EQ(document["quick"], true);
  EXPECT_FALSE(document["date"].get<std::string>().empty());
  EXPECT_FALSE(document["git_commit"].get<std::string>().empty());
  EXPECT_EQ(document["totals"]["checks"], 4);
  EXPECT_EQ(document["totals"]["failed"], 1);
  EXPECT_EQ(document["totals"]["not_run"], 1);
  const json& checks = document["cases"][0]["checks"];
  EXPECT_EQ(checks[1]["name"], "radius");
  EXPECT_EQ(checks[1]["passed"], false);
  EXPECT_EQ(checks[1]["status"], "failed");
  EXPECT_EQ(checks[1]["comparison"], "within");
  EXPECT_TRUE(checks[1]["plot_data"][0]["y"][1].is_null());  // NaN as null
  EXPECT_EQ(checks[2]["status"], "not run");
  EXPECT_EQ(checks[2]["passed"], false);
  EXPECT_TRUE(checks[2]["value"].is_null());
  EXPECT_EQ(document["cases"][0]["charts"][0]["series"][1]["style"], "points");
  EXPECT_EQ(document["cases"][1]["checks"][0]["name"], "order<&>\"'");
}

TEST(ReportJson, RoundTripsThroughTheReader) {
  const Report report = sample_report();
  const Report back = report_from_json(report_json(report));
  ASSERT_EQ(back.cases.size(), report.cases.size());
  for (std::size_t i = 0; i < report.cases.size(); ++i) {
    ASSERT_EQ(back.cases[i].checks.size(), report.cases[i].checks.size());
    for (std::size_t j = 0; j < report.cases[i].checks.size(); ++j) {
      const Check &a = report.cases[i].checks[j], &b = back.cases[i].checks[j];
      EXPECT_EQ(a.name, b.name);
      EXPECT_EQ(a.passed, b.passed);
      EXPECT_EQ(a.run, b.run);
      EXPECT_EQ(a.comparison, b.comparison);
      if (std::isfinite(a.value))
        EXPECT_EQ(a.value, b.value);  // shortest round-trip digits
      else
        EXPECT_TRUE(std::isnan(b.value));
    }
    EXPECT_EQ(back.cases[i].charts.size(), report.cases[i].charts.size());
    EXPECT_EQ(back.cases[i].description, report.cases[i].description);  // brackets in a string
  }
  EXPECT_EQ(back.cases[0].charts[0].series[0].y, report.cases[0].charts[0].series[0].y);
  EXPECT_TRUE(std::isnan(back.cases[0].checks[1].plot_data[0].y[1]));
  EXPECT_EQ(totals(back).failed, totals(report).failed);
}

TEST(ReportJson, RejectsWhatIsNotAReport) {
  EXPECT_THROW(report_from_json("{\"cases\": []}"), std::runtime_error);
  EXPECT_THROW(report_from_json("not json"), std::runtime_error);
  EXPECT_THROW(read_report("/nonexistent/report.json"), std::runtime_error);
}

// The message report_from_json refuses `document` with, or "" when it reads it.
std::string refusal(const json& document) {
  try {
    report_from_json(document.dump());
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "";
}

TEST(ReportJson, RefusesAnotherSchemaOrVersionNamingWhere) {
  const json good = json::parse(report_json(sample_report()));
  ASSERT_EQ(refusal(good), "");
  // Each damage, and what the message must name: where, and what was found there. Without these
  // checks each was read as a report with nothing to compare, "0 metric(s) worse".
  const std::vector<std::pair<std::function<void(json&)>, std::vector<std::string>>> damages = {
      {[](json& d) { d.erase("cases"); }, {"cases", "expected an array", "missing"}},
      {[](json& d) { d["cases"] = json::object(); }, {"cases", "an object"}},
      {[](json& d) { d["cases"][0] = "a case"; }, {"cases[0]", "expected an object"}},
      {[](json& d) { d["version"] = 99; }, {"version", "expected 1", "got 99"}},
      {[](json& d) { d["version"] = "1"; }, {"version", "the string \"1\""}},
      {[](json& d) { d.erase("version"); }, {"version", "missing"}},
      {[](json& d) { d["cases"][0]["checks"][0]["value"] = "0.004"; },
       {"cases[0].checks[0].value", "expected a number", "the string \"0.004\""}},
      {[](json& d) { d["cases"][0]["checks"][0]["value"] = nullptr; },  // a passed check
       {"cases[0].checks[0].value", "expected a number, got null"}},
      {[](json& d) { d["cases"][0]["checks"][0].erase("value"); },
       {"cases[0].checks[0].value", "missing"}},
      {[](json& d) { d["cases"][0]["checks"][0]["comparison"] = "about"; },
       {"cases[0].checks[0].comparison", "\"about\""}},
      {[](json& d) { d["cases"][0]["checks"][0]["passed"] = "yes"; },
       {"cases[0].checks[0].passed", "true or false"}},
      {[](json& d) { d["cases"][0]["checks"][2]["passed"] = true; },  // not run, yet passed
       {"cases[0].checks[2].passed", "not run"}},
      {[](json& d) { d["cases"][1]["checks"][0].erase("name"); }, {"cases[1].checks[0].name"}},
      {[](json& d) { d["cases"][0]["checks"] = 5; }, {"cases[0].checks", "got 5"}},
      {[](json& d) { d["cases"][0]["checks"][1]["plot_data"][0]["y"][1] = "NaN"; },
       {"cases[0].checks[1].plot_data[0].y[1]"}},
      {[](json& d) { d["cases"][0]["checks"][0]["metric"] = std::string(1'000'000, 'm'); }, {}},
  };
  for (const auto& [damage, mentions] : damages) {
    json document = good;
    damage(document);
    const std::string message = refusal(document);
    if (mentions.empty()) {  // a long text is a text: read, not refused
      EXPECT_EQ(message, "");
      continue;
    }
    EXPECT_FALSE(message.empty()) << "read as a report: " << document.dump().substr(0, 300);
    for (const std::string& text : mentions)
      EXPECT_NE(message.find(text), std::string::npos) << "'" << text << "' not in: " << message;
  }
  json long_value = good;
  long_value["cases"][0]["checks"][0]["value"] = std::string(1'000'000, '7');
  EXPECT_LT(refusal(long_value).size(), 200u) << "the value is cut short in the message";
}

TEST(ReportJson, ReadsNullWhereTheWriterPutsIt) {
  // A check not run (value and tolerance null) and one whose result was not a number (value null,
  // failed) are what the writer writes; both read back as NaN.
  Report report = sample_report();
  report.cases[1].checks.push_back(judged("diverged", std::nan(""), Comparison::at_most, 0.1));
  ASSERT_FALSE(report.cases[1].checks.back().passed);
  const Report back = report_from_json(report_json(report));
  EXPECT_TRUE(std::isnan(back.cases[1].checks.back().value));
  EXPECT_FALSE(back.cases[0].checks[2].run);
  EXPECT_TRUE(std::isnan(back.cases[0].checks[2].value));
}

TEST(ReportJson, ReadsOnlyARegularFile) {
  const ScratchFolder folder;
  EXPECT_THROW(read_report(folder.path()), std::runtime_error);
  const fs::path fifo = folder.path() / "fifo.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(read_report(fifo), std::runtime_error) << "refused without waiting for a writer";
  const fs::path empty = folder.path() / "empty.json";
  std::ofstream(empty).close();
  try {
    read_report(empty);
    ADD_FAILURE() << "an empty file read as a report";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("empty"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find(empty.string()), std::string::npos) << error.what();
  }
}

bool have_python() {
  return std::system("python3 -c '' >/dev/null 2>&1") == 0;
}

// Parses junit.xml with Python's xml.etree (a real XML parser: rejects anything ill-formed) and
// prints "tests failures skipped" from the root, then each testcase as "name status".
std::string parse_junit_with_python(const fs::path& file, const fs::path& out) {
  const std::string script =
      "import sys, xml.etree.ElementTree as E\n"
      "r = E.parse(sys.argv[1]).getroot()\n"
      "print(r.get('tests'), r.get('failures'), r.get('skipped'))\n"
      "for c in r.iter('testcase'):\n"
      "  s = 'failed' if c.find('failure') is not None else "
      "'skipped' if c.find('skipped') is not None else 'passed'\n"
      "  print(s, c.get('name'))\n";
  const fs::path script_file = out.parent_path() / "parse_junit.py";
  std::ofstream(script_file) << script;
  const std::string command = "python3 '" + script_file.string() + "' '" + file.string() + "' > '" +
                              out.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << read_file(out);
  return read_file(out);
}

TEST(JUnit, IsWellFormedAndAgreesWithTheJson) {
  if (!have_python()) GTEST_SKIP() << "python3 is needed to parse the XML";
  const ScratchFolder folder;
  const Report report = sample_report();
  const fs::path xml = folder.path() / "junit.xml";
  std::ofstream(xml) << junit_xml(report);
  std::istringstream lines(parse_junit_with_python(xml, folder.path() / "parsed.txt"));

  const json document = json::parse(report_json(report));
  int tests = 0, failures = 0, skipped = 0;
  lines >> tests >> failures >> skipped;
  EXPECT_EQ(tests, document["totals"]["checks"]);
  EXPECT_EQ(failures, document["totals"]["failed"]);
  EXPECT_EQ(skipped, document["totals"]["not_run"]);

  std::multiset<std::string> from_xml, from_json;
  for (std::string state, name; lines >> state && std::getline(lines >> std::ws, name);)
    from_xml.insert(state + " " + name);
  for (const json& c : document["cases"])
    for (const json& check : c["checks"]) {
      const std::string state = check["status"] == "not run" ? "skipped" : check["status"];
      from_json.insert(state + " " + check["name"].get<std::string>());
    }
  EXPECT_EQ(from_xml, from_json);
  EXPECT_EQ(from_xml.count("failed radius"), 1u);
  EXPECT_EQ(from_xml.count("skipped energy"), 1u);
}

TEST(Html, ShowsEveryCheckAndSaysWhenChartsAreUnavailable) {
  const Report report = sample_report();
  const ChartImages none = draw_charts(report, no_python);
  EXPECT_FALSE(none.unavailable.empty());
  const std::string html = report_html(report, none);
  for (const std::string name : {"central_density", "radius", "energy"})
    EXPECT_GE(count(html, ">" + name + "<"), 2) << name;  // summary and case table
  EXPECT_GE(count(html, "order&lt;&amp;&gt;&quot;&#39;"), 2);
  EXPECT_EQ(count(html, "order<&"), 0);
  EXPECT_NE(html.find("Charts unavailable"), std::string::npos);
  EXPECT_NE(html.find("SPH densities follow the analytic profile."), std::string::npos);
  EXPECT_EQ(html.find("data:image/png"), std::string::npos);
  EXPECT_NE(html.find("class=\"result failed\">failed"), std::string::npos);
  EXPECT_NE(html.find("class=\"result not-run\">not run"), std::string::npos);
  EXPECT_NE(html.find("the resolution&#39;s discretisation error"), std::string::npos);
}

TEST(Html, EmbedsChartsDrawnByMatplotlib) {
  const Report report = sample_report();
  const ChartImages images = draw_charts(report);
  if (images.unavailable.find("no python3 with matplotlib") != std::string::npos)
    GTEST_SKIP() << images.unavailable;
  ASSERT_TRUE(images.unavailable.empty()) << images.unavailable;
  ASSERT_TRUE(images.drawn(0, 0));
  EXPECT_EQ(images.png[0][0].substr(1, 3), "PNG");
  const std::string html = report_html(report, images);
  // A PNG's signature, base64-encoded, begins "iVBORw0KGgo".
  EXPECT_EQ(count(html, "src=\"data:image/png;base64,iVBORw0KGgo"), 1);
  EXPECT_EQ(html.find("Charts unavailable"), std::string::npos);
}

Report one_case(std::vector<Check> checks) {
  Report report;
  report.cases.push_back({"case", "", std::move(checks), {}});
  return report;
}

TEST(Compare, FlagsWorseMetricsAndNotBetterOnes) {
  const Report before = one_case({
      judged("error_grew", 0.004, Comparison::at_most, 0.01),
      judged("error_fell", 0.004, Comparison::at_most, 0.01),
      judged("error_jitter", 0.004, Comparison::at_most, 0.01),
      judged("round_off", 1e-15, Comparison::at_most, 1e-6),
      judged("order_fell", 1.98, Comparison::at_least, 1.5),
      judged("order_rose", 1.90, Comparison::at_least, 1.5),
      judged("limit_drifted", 2.45, Comparison::within, 0.1, 2.44),
      judged("now_fails", 0.0099, Comparison::at_most, 0.01),
  });
  const Report now = one_case({
      judged("error_grew", 0.006, Comparison::at_most, 0.01),        // +50 %: worse
      judged("error_fell", 0.001, Comparison::at_most, 0.01),        // better
      judged("error_jitter", 0.0041, Comparison::at_most, 0.01),     // +2.5 %: noise
      judged("round_off", 3e-15, Comparison::at_most, 1e-6),         // far below the floor
      judged("order_fell", 1.7, Comparison::at_least, 1.5),          // worse for >=
      judged("order_rose", 2.0, Comparison::at_least, 1.5),          // better for >=
      judged("limit_drifted", 2.51, Comparison::within, 0.1, 2.44),  // distance 0.01 -> 0.07
      judged("now_fails", 0.0101, Comparison::at_most, 0.01),        // within noise, but now fails
  });
  std::set<std::string> flagged;
  for (const Regression& r : compare_reports(before, now)) flagged.insert(r.check_name);
  EXPECT_EQ(flagged,
            (std::set<std::string>{"error_grew", "order_fell", "limit_drifted", "now_fails"}));
  EXPECT_TRUE(compare_reports(now, now).empty());
}

TEST(WriteReport, WritesAllThreeFilesWithoutPartials) {
  const ScratchFolder folder;
  const Report report = sample_report();
  const ReportOutcome outcome = write_report(report, folder.path() / "out", {{}, no_python});
  EXPECT_TRUE(fs::exists(outcome.json) && fs::exists(outcome.junit) && fs::exists(outcome.html));
  for (const auto& entry : fs::directory_iterator(folder.path() / "out"))
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos);
  EXPECT_TRUE(outcome.has_failures());
  EXPECT_FALSE(outcome.has_regressions());
  EXPECT_FALSE(outcome.charts_unavailable.empty());
  // Without charts the JSON still holds their data.
  const json document = json::parse(read_file(outcome.json));
  EXPECT_EQ(document["cases"][0]["charts"][0]["series"][0]["y"][1], 0.64);
}

TEST(WriteReport, ComparesWithAnEarlierReport) {
  const ScratchFolder folder;
  Report earlier = one_case({judged("error", 0.002, Comparison::at_most, 0.01)});
  const ReportOutcome first = write_report(earlier, folder.path(), {{}, no_python});
  Report later = one_case({judged("error", 0.008, Comparison::at_most, 0.01)});
  // The folder's own report.json is the earlier one: read before it is replaced.
  const ReportOutcome second = write_report(later, folder.path(), {first.json, no_python});
  EXPECT_TRUE(second.comparison.error.empty()) << second.comparison.error;
  ASSERT_TRUE(second.has_regressions());
  EXPECT_EQ(second.comparison.regressions[0].before, 0.002);
  EXPECT_NE(read_file(second.html).find("got worse beyond their noise band"), std::string::npos);
  EXPECT_EQ(json::parse(read_file(second.json))["comparison"]["regressions"][0]["check"], "error");

  const ReportOutcome missing =
      write_report(later, folder.path(), {folder.path() / "absent.json", no_python});
  EXPECT_FALSE(missing.comparison.error.empty());
  EXPECT_FALSE(missing.has_regressions());
  EXPECT_NE(read_file(missing.html).find("could not be made"), std::string::npos);
}

}  // namespace
}  // namespace sphlab::report
