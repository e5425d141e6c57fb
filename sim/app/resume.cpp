#include "sim/app/resume.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <map>
#include <set>
#include <sstream>

#include "common/text.hpp"

namespace sphlab::app {

namespace {

const std::set<std::string, std::less<>> may_differ = {"output.checkpoint_minutes"};

// Every leaf of the table as "dotted.key" -> its TOML text (arrays whole).
void flatten(const toml::table& table, const std::string& prefix,
             std::map<std::string, std::string>& out) {
  for (const auto& [key, node] : table) {
    const std::string path = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (const toml::table* inner = node.as_table()) {
      flatten(*inner, path, out);
    } else {
      std::ostringstream text;
      node.visit([&](const auto& value) { text << value; });
      out[path] = text.str();
    }
  }
}

std::map<std::string, std::string> leaves(std::string_view text) {
  std::map<std::string, std::string> out;
  try {
    flatten(toml::parse(text), "", out);
  } catch (const toml::parse_error&) {
    out["(the whole scene)"] = "unreadable";
  }
  return out;
}

}  // namespace

std::vector<std::string> scene_differences(std::string_view checkpoint_scene,
                                           std::string_view scene) {
  const auto before = leaves(checkpoint_scene), now = leaves(scene);
  std::set<std::string> keys;
  for (const auto& [key, value] : before) keys.insert(key);
  for (const auto& [key, value] : now) keys.insert(key);
  std::vector<std::string> differences;
  for (const std::string& key : keys) {
    if (may_differ.contains(key)) continue;
    const auto a = before.find(key), b = now.find(key);
    const std::string was = a == before.end() ? "absent" : a->second;
    const std::string is = b == now.end() ? "absent" : b->second;
    if (was != is)
      differences.push_back(fmt::format("{} (checkpoint: {}, now: {})", key, elide(was, 60), elide(is, 60)));
  }
  return differences;
}

}  // namespace sphlab::app
