#include "validate/report/json_io.hpp"

#include <cmath>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace sphlab::report {

namespace {

// Written in the order fields are set, so that report.json reads top-down like the report.
using ordered = nlohmann::ordered_json;
using nlohmann::json;

constexpr const char* format_name = "sphlab-validation-report";
constexpr int format_version = 1;

ordered number(double value) {
  return std::isfinite(value) ? json(value) : json(nullptr);
}

ordered numbers(const std::vector<double>& values) {
  ordered out = ordered::array();
  for (const double v : values) out.push_back(number(v));
  return out;
}

const char* style_name(Series::Style style) {
  return style == Series::Style::points ? "points" : "line";
}

ordered series_json(const std::vector<Series>& all) {
  ordered out = ordered::array();
  for (const Series& s : all)
    out.push_back({{"label", s.label},
                   {"style", style_name(s.style)},
                   {"x", numbers(s.x)},
                   {"y", numbers(s.y)}});
  return out;
}

ordered check_json(const Check& check) {
  return {{"name", check.name},
          {"metric", check.metric},
          {"unit", check.unit},
          {"value", number(check.value)},
          {"comparison", symbol(check.comparison)},
          {"tolerance", number(check.tolerance)},
          {"expected", number(check.expected)},
          {"status", status(check)},
          {"passed", check.passed},
          {"run", check.run},
          {"reason_for_tolerance", check.reason_for_tolerance},
          {"verdict", check.verdict},
          {"seconds", number(check.seconds)},
          {"noise", number(check.noise)},
          {"plot_data", series_json(check.plot_data)}};
}

ordered chart_json(const Chart& chart) {
  return {{"title", chart.title},
          {"x_label", chart.x_label},
          {"y_label", chart.y_label},
          {"log_x", chart.log_x},
          {"log_y", chart.log_y},
          {"caption", chart.caption},
          {"series", series_json(chart.series)}};
}

ordered case_json(const Case& c) {
  ordered checks = ordered::array(), charts = ordered::array();
  for (const Check& check : c.checks) checks.push_back(check_json(check));
  for (const Chart& chart : c.charts) charts.push_back(chart_json(chart));
  // The case's verdict for readers that look at cases only (dashboards, the acceptance
  // scripts): passed when no check failed and at least one ran; checks not run are counted,
  // never passed.
  int ran = 0, failed = 0, not_run = 0;
  double seconds = 0;
  for (const Check& check : c.checks) {
    seconds += check.seconds;
    if (!check.run) {
      ++not_run;
      continue;
    }
    ++ran;
    if (!check.passed) ++failed;
  }
  return {{"name", c.name},
          {"description", c.description},
          {"passed", ran > 0 && failed == 0},
          {"failed_checks", failed},
          {"checks_not_run", not_run},
          {"seconds", seconds},
          {"checks", checks},
          {"charts", charts}};
}

ordered comparison_json(const ReportComparison& comparison) {
  ordered regressions = ordered::array();
  for (const Regression& r : comparison.regressions)
    regressions.push_back({{"case", r.case_name},
                           {"check", r.check_name},
                           {"metric", r.metric},
                           {"unit", r.unit},
                           {"before", number(r.before)},
                           {"now", number(r.now)},
                           {"band", number(r.band)},
                           {"newly_failing", r.newly_failing}});
  return {
      {"against", comparison.against}, {"error", comparison.error}, {"regressions", regressions}};
}

// Puts each array of plain numbers (and nulls) on one line: an indented dump gives every number
// its own line, which makes plot data unreadable. Strings are skipped whole, so brackets in them
// are left alone; an array holding anything else (a string, an object) is left as it is.
std::string compact_number_arrays(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') {  // copy the string through its closing quote
      const std::size_t start = i;
      for (++i; i < text.size() && text[i] != '"'; ++i)
        if (text[i] == '\\') ++i;
      out.append(text, start, i - start + 1);
      continue;
    }
    const std::size_t close = c == '[' ? text.find(']', i) : std::string::npos;
    if (close == std::string::npos ||
        text.find_first_not_of("0123456789.eE+-nul, \n", i + 1) < close) {
      out += c;
      continue;
    }
    out += '[';
    for (std::size_t j = i + 1; j < close; ++j) {
      const char d = text[j];
      if (d == ',')
        out += ", ";
      else if (d != ' ' && d != '\n')
        out += d;
    }
    out += ']';
    i = close;
  }
  return out;
}

// Reading: every field optional (an older writer may lack one), null numbers as NaN.
double read_number(const json& object, const char* key, double fallback = not_a_number) {
  const auto it = object.find(key);
  if (it == object.end()) return fallback;
  return it->is_number() ? it->get<double>() : not_a_number;
}

std::vector<double> read_numbers(const json& object, const char* key) {
  std::vector<double> out;
  const auto it = object.find(key);
  if (it == object.end()) return out;
  for (const json& v : *it) out.push_back(v.is_number() ? v.get<double>() : not_a_number);
  return out;
}

std::vector<Series> read_series(const json& object, const char* key) {
  std::vector<Series> out;
  for (const json& s : object.value(key, json::array())) {
    out.push_back(
        {s.value("label", ""), read_numbers(s, "x"), read_numbers(s, "y"),
         s.value("style", "line") == "points" ? Series::Style::points : Series::Style::line});
  }
  return out;
}

Comparison read_comparison(const std::string& text) {
  if (text == ">=") return Comparison::at_least;
  if (text == "within") return Comparison::within;
  if (text == "<=") return Comparison::at_most;
  throw std::runtime_error("unknown comparison \"" + text + "\"");
}

Check read_check(const json& j) {
  Check check;
  check.name = j.value("name", "");
  check.metric = j.value("metric", "");
  check.unit = j.value("unit", "");
  check.value = read_number(j, "value");
  check.comparison = read_comparison(j.value("comparison", "<="));
  check.tolerance = read_number(j, "tolerance");
  check.expected = read_number(j, "expected", 0);
  check.passed = j.value("passed", false);
  check.run = j.value("run", true);
  check.reason_for_tolerance = j.value("reason_for_tolerance", "");
  check.verdict = j.value("verdict", "");
  check.seconds = read_number(j, "seconds", 0);
  check.noise = read_number(j, "noise", 0.05);
  check.plot_data = read_series(j, "plot_data");
  return check;
}

Chart read_chart(const json& j) {
  return {j.value("title", ""),    j.value("x_label", ""),  j.value("y_label", ""),
          j.value("log_x", false), j.value("log_y", false), read_series(j, "series"),
          j.value("caption", "")};
}

}  // namespace

std::string report_json(const Report& report, const ReportComparison& comparison) {
  const Totals sum = totals(report);
  ordered cases = ordered::array();
  for (const Case& c : report.cases) cases.push_back(case_json(c));
  ordered document = {{"format", format_name},
                      {"version", format_version},
                      {"date", report.run.date},
                      {"git_commit", report.run.git_commit},
                      {"machine",
                       {{"hostname", report.run.hostname},
                        {"system", report.run.system},
                        {"cpu", report.run.cpu},
                        {"logical_cores", report.run.logical_cores}}},
                      {"quick", report.run.quick},
                      {"seconds", number(report.run.seconds)},
                      {"totals",
                       {{"checks", sum.checks},
                        {"passed", sum.passed},
                        {"failed", sum.failed},
                        {"not_run", sum.not_run}}},
                      {"cases", cases}};
  if (!comparison.against.empty()) document["comparison"] = comparison_json(comparison);
  // Invalid UTF-8 in a message is replaced rather than thrown on: the report must be written.
  return compact_number_arrays(document.dump(2, ' ', false, ordered::error_handler_t::replace)) +
         "\n";
}

Report report_from_json(const std::string& text) {
  try {
    const json document = json::parse(text);
    if (document.value("format", "") != format_name)
      throw std::runtime_error("not a sphlab validation report (no \"format\": \"" +
                               std::string(format_name) + "\")");
    Report report;
    report.run.date = document.value("date", "");
    report.run.git_commit = document.value("git_commit", "");
    const json machine = document.value("machine", json::object());
    report.run.hostname = machine.value("hostname", "");
    report.run.system = machine.value("system", "");
    report.run.cpu = machine.value("cpu", "");
    report.run.logical_cores = machine.value("logical_cores", 0u);
    report.run.quick = document.value("quick", false);
    report.run.seconds = read_number(document, "seconds", 0);
    for (const json& c : document.value("cases", json::array())) {
      Case one{c.value("name", ""), c.value("description", ""), {}, {}};
      for (const json& check : c.value("checks", json::array()))
        one.checks.push_back(read_check(check));
      for (const json& chart : c.value("charts", json::array()))
        one.charts.push_back(read_chart(chart));
      report.cases.push_back(std::move(one));
    }
    return report;
  } catch (const json::exception& error) {
    throw std::runtime_error(std::string("malformed report JSON: ") + error.what());
  }
}

Report read_report(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    return report_from_json(text);
  } catch (const std::runtime_error& error) {
    throw std::runtime_error(path.string() + ": " + error.what());
  }
}

}  // namespace sphlab::report
