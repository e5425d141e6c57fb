#include "sim/app/sweep_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "common/partial_file.hpp"

namespace sphlab::app::sweep {

namespace fs = std::filesystem;

namespace {

std::string csv_cell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  quoted += '"';
  return quoted;
}

std::string html_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Six significant digits: what the tables print, and so what two backends are compared to.
std::string number_text(const nlohmann::json& value) {
  if (value.is_number_integer()) return fmt::format("{}", value.get<long long>());
  if (value.is_number()) return fmt::format("{:.6g}", value.get<double>());
  return "";
}

// A member's cells, empty where it has no such value (not done, or not measured).
std::string outcome_text(const nlohmann::json& m, const std::string& name) {
  return m.contains("outcomes") && m["outcomes"].contains(name) ? number_text(m["outcomes"][name])
                                                                : std::string();
}
std::string error_text(const nlohmann::json& m, const char* name) {
  return m.contains("errors") ? number_text(m["errors"][name]) : std::string();
}
std::string wall_text(const nlohmann::json& m) {
  return m.contains("wall_seconds") ? fmt::format("{:.1f}", m["wall_seconds"].get<double>())
                                    : std::string();
}

std::vector<std::string> outcome_names(const nlohmann::json& manifest) {
  std::vector<std::string> names;
  for (const auto& member : manifest["members"])
    if (member.contains("outcomes"))
      for (const auto& [name, value] : member["outcomes"].items())
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  return names;
}

std::vector<std::string> keys_of(const nlohmann::json& manifest) {
  std::vector<std::string> keys;
  for (const auto& p : manifest["vary"]) keys.push_back(p["key"]);
  return keys;
}

const char* const error_names[] = {"energy", "momentum", "angular_momentum"};

void write_text(const fs::path& file, const std::string& text) {
  PartialFile partial(file);
  {
    std::ofstream out(partial.path());
    out << text;
    if (!out.flush()) throw std::runtime_error(fmt::format("{}: cannot be written", file.string()));
  }
  partial.publish();
}

}  // namespace

std::string sweep_csv(const nlohmann::json& manifest) {
  const std::vector<std::string> keys = keys_of(manifest);
  const std::vector<std::string> names = outcome_names(manifest);
  std::string text = "index,folder,state";
  for (const auto& key : keys) text += fmt::format(",{}", csv_cell(key));
  for (const auto& name : names) text += fmt::format(",{}", name);
  text += ",energy_error,momentum_error,angular_momentum_error,wall_seconds,message\n";
  for (const auto& m : manifest["members"]) {
    text += fmt::format("{},{},{}", m["index"].get<int>(), csv_cell(m["folder"]),
                        m.value("state", "pending"));
    for (const auto& key : keys) text += fmt::format(",{}", csv_cell(m["values"][key]));
    for (const auto& name : names) text += fmt::format(",{}", outcome_text(m, name));
    for (const char* e : error_names) text += fmt::format(",{}", error_text(m, e));
    text += fmt::format(",{},{}\n", wall_text(m), csv_cell(m.value("message", "")));
  }
  return text;
}

std::string write_report(const fs::path& folder, const nlohmann::json& manifest) {
  write_text(folder / "sweep.csv", sweep_csv(manifest));

  // A missing matplotlib costs only the pictures: the table says everything they show.
  const fs::path script = fs::path(SPHLAB_SOURCE_DIR) / "sim" / "app" / "sweep_charts.py";
  const std::string command = fmt::format("/usr/bin/python3 '{}' '{}' >/dev/null 2>&1",
                                          script.string(), folder.string());
  std::string unavailable;
  if (std::system(command.c_str()) != 0)
    unavailable = fmt::format("no charts: {} failed (it needs /usr/bin/python3 with matplotlib, "
                              "Debian's python3-matplotlib)", command);

  const std::vector<std::string> keys = keys_of(manifest);
  const std::vector<std::string> names = outcome_names(manifest);
  std::string html = fmt::format(
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>sweep of {0}</title>\n"
      "<style>body{{font-family:sans-serif;margin:2em}}table{{border-collapse:collapse}}"
      "td,th{{border:1px solid #ccc;padding:3px 8px;text-align:right}}"
      ".failed{{background:#fdd}}</style></head><body>\n<h1>Sweep of {0}</h1>\n"
      "<p>Members: {1}; --set: {2}. Outcomes are measured on each member's final snapshot "
      "(sim/analysis/outcomes.hpp: bound mass by iterative unbinding with kinetic and potential "
      "energy, internal energy left out); errors are the conservation errors of sphlab run.</p>\n",
      html_escape(manifest.value("scene", "")), manifest["members"].size(),
      html_escape(manifest["sets"].dump()));
  html += "<table><tr><th>#</th><th>state</th>";
  for (const auto& key : keys) html += fmt::format("<th>{}</th>", html_escape(key));
  for (const auto& name : names) html += fmt::format("<th>{}</th>", html_escape(name));
  html += "<th>energy error</th><th>momentum error</th><th>angular momentum error</th>"
          "<th>wall s</th><th>message</th></tr>\n";
  for (const auto& m : manifest["members"]) {
    const std::string state = m.value("state", "pending");
    html += fmt::format("<tr class=\"{}\"><td><a href=\"{}\">{}</a></td><td>{}</td>", state,
                        html_escape(m["folder"]), m["index"].get<int>(), state);
    for (const auto& key : keys) html += fmt::format("<td>{}</td>", html_escape(m["values"][key]));
    for (const auto& name : names) html += fmt::format("<td>{}</td>", outcome_text(m, name));
    for (const char* e : error_names) html += fmt::format("<td>{}</td>", error_text(m, e));
    html += fmt::format("<td>{}</td><td style=\"text-align:left\">{}</td></tr>\n", wall_text(m),
                        html_escape(m.value("message", "")));
  }
  html += "</table>\n";
  if (!unavailable.empty()) {
    html += fmt::format("<p><b>{}</b></p>\n", html_escape(unavailable));
  } else {
    for (const auto& name : names)
      html += fmt::format("<h2>{0}</h2>\n<p>{0} of each member that finished, against {1}.</p>\n"
                          "<img src=\"charts/{0}.png\" alt=\"{0}\">\n",
                          html_escape(name), html_escape(keys.front()));
  }
  html += "</body></html>\n";
  write_text(folder / "sweep.html", html);
  return unavailable;
}

}  // namespace sphlab::app::sweep
