#include "validate/report/json_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "common/text.hpp"

namespace sphlab::report {

namespace {

// Written in the order fields are set, so that report.json reads top-down like the report.
using ordered = nlohmann::ordered_json;
using nlohmann::json;

constexpr const char* format_name = "sphlab-validation-report";
constexpr int format_version = 1;
// A full report with its plot data is a few megabytes; a file far beyond that is not one, and is
// refused before it is read into memory.
constexpr off_t max_report_bytes = off_t{1} << 30;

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

// Reading: a report is held to what report_json writes, so that a file of another schema, another
// version or a damaged one is refused, naming the place of its first problem, instead of being
// compared as "nothing got worse". What the comparison reads (case and check names, values,
// comparisons, tolerances, verdicts) must be there; texts, timings and charts may be absent.
// Non-finite numbers were written as null and are read back as NaN where the writer puts them.

// What a JSON value is, for a message; long strings are cut.
std::string describe(const json& value) {
  switch (value.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::string:
      return "the string \"" + elide(value.get_ref<const std::string&>(), 60) + "\"";
    case json::value_t::array:
      return "an array";
    case json::value_t::object:
      return "an object";
    default:
      return elide(value.dump(), 60);
  }
}

[[noreturn]] void refuse(const std::string& where, const std::string& expected, const json* got) {
  // A string from the file may hold control bytes (a "\u001b" escape is an ESC once parsed).
  throw std::runtime_error(one_line(where + ": expected " + expected + ", got " +
                                    (got ? describe(*got) : std::string("nothing (missing)"))));
}

std::string place(const std::string& where, const char* key) {
  return where.empty() ? std::string(key) : where + "." + key;
}

const json* member(const json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

// The members of one JSON object, read with the place they are at ("cases[2].checks[0]").
class Fields {
 public:
  Fields(const json& object, std::string where) : object_(object), where_(std::move(where)) {
    if (!object.is_object()) refuse(where_.empty() ? "the report" : where_, "an object", &object);
  }

  std::string text(const char* key, bool required = false) const {
    const json* v = member(object_, key);
    if (!v && !required) return "";
    if (!v || !v->is_string()) refuse(at(key), "a string", v);
    return v->get<std::string>();
  }
  bool flag(const char* key, bool fallback, bool required = false) const {
    const json* v = member(object_, key);
    if (!v && !required) return fallback;
    if (!v || !v->is_boolean()) refuse(at(key), "true or false", v);
    return v->get<bool>();
  }
  // A number, or null (NaN) where `null_allowed`; `fallback` when absent and not required.
  double number(const char* key, bool required, bool null_allowed, double fallback = 0) const {
    const json* v = member(object_, key);
    if (!v && !required) return fallback;
    if (v && v->is_number()) return v->get<double>();
    if (v && v->is_null() && null_allowed) return not_a_number;
    refuse(at(key), null_allowed ? "a number or null" : "a number", v);
  }
  // The array under `key` (empty when absent and not required).
  const json& array(const char* key, bool required = false) const {
    static const json empty = json::array();
    const json* v = member(object_, key);
    if (!v && !required) return empty;
    if (!v || !v->is_array()) refuse(at(key), "an array", v);
    return *v;
  }
  const json& object() const { return object_; }
  std::string at(const char* key) const { return place(where_, key); }
  std::string at(const char* key, std::size_t index) const {
    return at(key) + "[" + std::to_string(index) + "]";
  }

 private:
  const json& object_;
  std::string where_;
};

std::vector<double> read_numbers(const Fields& fields, const char* key) {
  std::vector<double> out;
  const json& values = fields.array(key);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (values[i].is_number())
      out.push_back(values[i].get<double>());
    else if (values[i].is_null())
      out.push_back(not_a_number);
    else
      refuse(fields.at(key, i), "a number or null", &values[i]);
  }
  return out;
}

std::vector<Series> read_series(const Fields& owner, const char* key) {
  std::vector<Series> out;
  const json& all = owner.array(key);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const Fields s(all[i], owner.at(key, i));
    const std::string style = s.text("style");
    if (!style.empty() && style != "line" && style != "points")
      refuse(s.at("style"), "\"line\" or \"points\"", member(s.object(), "style"));
    out.push_back({s.text("label"), read_numbers(s, "x"), read_numbers(s, "y"),
                   style == "points" ? Series::Style::points : Series::Style::line});
  }
  return out;
}

Check read_check(const Fields& j) {
  Check check;
  check.name = j.text("name", true);
  check.metric = j.text("metric");
  check.unit = j.text("unit");
  check.run = j.flag("run", true, true);
  check.passed = j.flag("passed", false, true);
  if (check.passed && !check.run)
    refuse(j.at("passed"), "false for a check not run", member(j.object(), "passed"));
  // A value is null only where the writer puts null: a check not run, or one whose result was
  // not a number (which never passes).
  check.value = j.number("value", true, !check.passed);
  const std::string comparison = j.text("comparison", true);
  if (comparison == ">=")
    check.comparison = Comparison::at_least;
  else if (comparison == "within")
    check.comparison = Comparison::within;
  else if (comparison == "<=")
    check.comparison = Comparison::at_most;
  else
    refuse(j.at("comparison"), "\"<=\", \">=\" or \"within\"", member(j.object(), "comparison"));
  check.tolerance = j.number("tolerance", true, !check.passed);
  check.expected = j.number("expected", check.comparison == Comparison::within, !check.passed);
  check.reason_for_tolerance = j.text("reason_for_tolerance");
  check.verdict = j.text("verdict");
  check.seconds = j.number("seconds", false, true);
  check.noise = j.number("noise", false, false, 0.05);
  check.plot_data = read_series(j, "plot_data");
  return check;
}

Chart read_chart(const Fields& j) {
  return {j.text("title"),        j.text("x_label"),       j.text("y_label"),
          j.flag("log_x", false), j.flag("log_y", false), read_series(j, "series"),
          j.text("caption")};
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
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw std::runtime_error("empty file, not a report");
  json document;
  try {
    document = json::parse(text);
  } catch (const json::exception& error) {
    // nlohmann's message quotes the token it was reading, which may be the rest of the file
    // (an unclosed string) and holds its DEL and high bytes raw.
    throw std::runtime_error("not JSON: " + one_line(elide(error.what(), 300)));
  }
  if (!document.is_object() || !document.contains("format") ||
      document["format"] != format_name)
    throw std::runtime_error("not a sphlab validation report (no \"format\": \"" +
                             std::string(format_name) + "\")");
  const Fields top(document, "");
  if (const json* version = member(document, "version");
      !version || !version->is_number_integer() || version->get<long long>() != format_version)
    refuse("version", std::to_string(format_version) + " (the version this program reads)",
           version);
  Report report;
  report.run.date = top.text("date");
  report.run.git_commit = top.text("git_commit");
  if (const json* machine_json = member(document, "machine")) {
    const Fields machine(*machine_json, "machine");
    report.run.hostname = machine.text("hostname");
    report.run.system = machine.text("system");
    report.run.cpu = machine.text("cpu");
    const double cores = machine.number("logical_cores", false, false);
    if (cores < 0 || cores != std::floor(cores) || cores > 1e9)
      refuse("machine.logical_cores", "a count", member(machine.object(), "logical_cores"));
    report.run.logical_cores = static_cast<unsigned>(cores);
  }
  report.run.quick = top.flag("quick", false);
  report.run.seconds = top.number("seconds", false, true);
  const json& cases = top.array("cases", true);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Fields c(cases[i], top.at("cases", i));
    Case one{c.text("name", true), c.text("description"), {}, {}};
    const json& checks = c.array("checks", true);
    for (std::size_t k = 0; k < checks.size(); ++k)
      one.checks.push_back(read_check(Fields(checks[k], c.at("checks", k))));
    const json& charts = c.array("charts");
    for (std::size_t k = 0; k < charts.size(); ++k)
      one.charts.push_back(read_chart(Fields(charts[k], c.at("charts", k))));
    report.cases.push_back(std::move(one));
  }
  return report;
}

Report read_report(const std::filesystem::path& path) {
  // Opened without blocking and read only if a regular file: a FIFO or a device named by mistake
  // would otherwise hang the command or read without end.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0)
    throw std::runtime_error("cannot read " + path.string() + ": " + std::strerror(errno));
  std::string text;
  struct stat info {};
  const char* problem = nullptr;
  if (::fstat(fd, &info) != 0)
    problem = std::strerror(errno);
  else if (!S_ISREG(info.st_mode))
    problem = S_ISDIR(info.st_mode) ? "a folder, not a report" : "not a regular file";
  else if (info.st_size > max_report_bytes)
    problem = "far larger than any report";
  else {
    text.resize(static_cast<std::size_t>(info.st_size));
    std::size_t got = 0;
    while (got < text.size()) {
      const ssize_t n = ::read(fd, text.data() + got, text.size() - got);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      got += static_cast<std::size_t>(n);
    }
    if (got < text.size()) problem = "could not be read whole";
  }
  ::close(fd);
  if (problem) throw std::runtime_error("cannot read " + path.string() + ": " + problem);
  try {
    return report_from_json(text);
  } catch (const std::runtime_error& error) {
    throw std::runtime_error(path.string() + ": " + error.what());
  }
}

}  // namespace sphlab::report
