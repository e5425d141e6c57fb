#include "sim/app/sweep_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>

namespace sphlab::app::sweep {

Parameter parse_vary(std::string_view text) {
  const std::size_t equals = text.find('=');
  if (equals == std::string_view::npos || equals == 0)
    throw PlanError(fmt::format("--vary {}: expected KEY=V1,V2,... (e.g. collision.speed=7,10,16)",
                                text));
  Parameter p;
  p.key = std::string(text.substr(0, equals));
  const std::string_view list = text.substr(equals + 1);
  int depth = 0;
  char quote = 0;
  std::string current;
  auto close_value = [&] {
    if (current.empty())
      throw PlanError(fmt::format("--vary {}: an empty value in the list", text));
    p.values.push_back(current);
    current.clear();
  };
  for (const char c : list) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' && depth == 0) {
      close_value();
      continue;
    }
    current += c;
  }
  if (quote || depth != 0)
    throw PlanError(fmt::format("--vary {}: unbalanced brackets or quotes", text));
  close_value();
  return p;
}

std::string folder_part(std::string_view value) {
  std::string out;
  for (const char c : value) {
    if (c == '[' || c == ']' || c == '{' || c == '}' || c == '"' || c == '\'' || c == ' ') continue;
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       c == '.' || c == '+' || c == '-';
    out += plain ? c : '_';
  }
  return out;
}

std::vector<std::string> Member::overrides(const std::vector<std::string>& sweep_sets) const {
  std::vector<std::string> all = sweep_sets;
  for (const auto& [key, value] : values) all.push_back(key + "=" + value);
  return all;
}

std::string Member::label() const {
  std::string text;
  for (const auto& [key, value] : values) text += (text.empty() ? "" : " ") + key + "=" + value;
  return text;
}

std::vector<Member> expand(const std::vector<Parameter>& parameters, bool zip) {
  if (parameters.empty()) throw PlanError("a sweep needs at least one --vary KEY=V1,V2,...");
  std::set<std::string> keys;
  for (const Parameter& p : parameters)
    if (!keys.insert(p.key).second)
      throw PlanError(fmt::format("--vary {}: the key is varied twice", p.key));
  std::size_t count = 1;
  if (zip) {
    count = parameters.front().values.size();
    for (const Parameter& p : parameters)
      if (p.values.size() != count)
        throw PlanError(fmt::format(
            "--zip pairs the lists value by value, but --vary {} has {} values and --vary {} "
            "has {}", parameters.front().key, count, p.key, p.values.size()));
  } else {
    for (const Parameter& p : parameters) count *= p.values.size();
  }
  // Zero-padded indices, so that the folders list in member order.
  const std::size_t width = fmt::format("{}", count - 1).size();
  std::vector<Member> members(count);
  for (std::size_t m = 0; m < count; ++m) {
    Member& member = members[m];
    member.index = m;
    std::size_t rest = m;
    member.values.resize(parameters.size());
    for (std::size_t k = parameters.size(); k-- > 0;) {
      const Parameter& p = parameters[k];
      const std::size_t pick = zip ? m : rest % p.values.size();
      if (!zip) rest /= p.values.size();
      member.values[k] = {p.key, p.values[pick]};
    }
    member.folder = fmt::format("runs/{:0{}}", m, width);
    for (const auto& [key, value] : member.values)
      member.folder += "_" + key + "=" + folder_part(value);
  }
  return members;
}

}  // namespace sphlab::app::sweep
