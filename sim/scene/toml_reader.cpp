#include "sim/scene/toml_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "common/text.hpp"

namespace sphlab {

namespace {

// A value, key or --set the user gave, as a message repeats it: cut to a readable length, with
// its control bytes written as escapes.
std::string shown(std::string_view text) { return one_line(elide(text, 100)); }

std::string describe_node(const toml::node& node) {
  if (node.is_table()) return "a table";
  std::ostringstream value;
  node.visit([&](auto&& v) { value << v; });
  return std::string(node.is_string() ? "the string " : node.is_array() ? "the array " : "") +
         shown(value.str());
}

std::string join(const std::set<std::string, std::less<>>& names) {
  std::string out;
  for (const auto& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

std::string Range::describe() const {
  const bool lo_inf = std::isinf(lo), hi_inf = std::isinf(hi);
  if (lo_inf && hi_inf) return "a number";
  if (hi_inf) return fmt::format("a number {} {}", lo_open ? ">" : ">=", lo);
  if (lo_inf) return fmt::format("a number {} {}", hi_open ? "<" : "<=", hi);
  return fmt::format("a number in {}{}, {}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
}

TableReader::TableReader(const toml::table* table, std::string path,
                         std::shared_ptr<const Source> source)
    : table_(table), path_(std::move(path)), source_(std::move(source)) {}

std::string TableReader::key_path(std::string_view key) const {
  if (key.empty()) return path_;
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void TableReader::fail(std::string_view key, const std::string& problem) const {
  const std::string full = key_path(key);
  // Name the --set that put the value there, if one did.
  for (const auto& assignment : source_->overrides)
    if (assignment.substr(0, assignment.find('=')) == full)
      throw SceneError(fmt::format("{}: --set {}: {}: {}", source_->file.string(),
                                   shown(assignment), shown(full), problem));
  std::string where;
  if (table_ != nullptr)
    if (const toml::node* node = table_->get(key); node && node->source().begin.line > 0)
      where = fmt::format(":{}", node->source().begin.line);
  throw SceneError(
      fmt::format("{}{}: {}: {}", source_->file.string(), where, shown(full), problem));
}

bool TableReader::has(std::string_view key) const {
  return table_ != nullptr && table_->contains(key);
}

void TableReader::note(std::string_view key, SchemaKey::Type type, Range range,
                       std::span<const std::string_view> choices) {
  if (source_->schema == nullptr) return;
  std::vector<SchemaKey>& schema = *source_->schema;
  const std::string path = key_path(key);
  auto found = std::find_if(schema.begin(), schema.end(),
                            [&](const SchemaKey& k) { return k.path == path; });
  if (found == schema.end()) {
    SchemaKey added;
    added.path = path;
    found = schema.insert(schema.end(), std::move(added));
  }
  found->type = type;
  found->range = range;
  found->choices.assign(choices.begin(), choices.end());
}

const toml::node* TableReader::get(std::string_view key) {
  known_.emplace(key);
  return table_ ? table_->get(key) : nullptr;
}

double TableReader::number(std::string_view key, double fallback, Range range) {
  note(key, SchemaKey::Type::number, range);
  const toml::node* node = get(key);
  if (node == nullptr) return fallback;
  if (!node->is_number()) fail(key, "expected " + range.describe() + ", got " + describe_node(*node));
  const double value = node->value<double>().value();
  if (!range.contains(value))
    fail(key, fmt::format("expected {}, got {}", range.describe(), value));
  return value;
}

double TableReader::required_number(std::string_view key, Range range) {
  if (!has(key)) {
    get(key);
    fail(key, "missing; expected " + range.describe());
  }
  return number(key, 0, range);
}

std::int64_t TableReader::integer(std::string_view key, std::int64_t fallback, std::int64_t min,
                                  std::int64_t max) {
  note(key, SchemaKey::Type::integer, Range::between(double(min), double(max)));
  const toml::node* node = get(key);
  if (node == nullptr) return fallback;
  const std::string expected = fmt::format("an integer in [{}, {}]", min, max);
  if (!node->is_integer()) fail(key, "expected " + expected + ", got " + describe_node(*node));
  const std::int64_t value = node->value<std::int64_t>().value();
  if (value < min || value > max) fail(key, fmt::format("expected {}, got {}", expected, value));
  return value;
}

bool TableReader::boolean(std::string_view key, bool fallback) {
  note(key, SchemaKey::Type::boolean);
  const toml::node* node = get(key);
  if (node == nullptr) return fallback;
  if (!node->is_boolean()) fail(key, "expected true or false, got " + describe_node(*node));
  return node->value<bool>().value();
}

std::string TableReader::text(std::string_view key, std::string fallback) {
  note(key, SchemaKey::Type::text);
  const toml::node* node = get(key);
  if (node == nullptr) return fallback;
  if (!node->is_string()) fail(key, "expected a string, got " + describe_node(*node));
  return node->value<std::string>().value();
}

std::size_t TableReader::choice_index(std::string_view key, std::string fallback,
                                      std::span<const std::string_view> names) {
  const std::string value = text(key, std::move(fallback));
  note(key, SchemaKey::Type::choice, {}, names);
  const auto found = std::find(names.begin(), names.end(), value);
  if (found != names.end()) return static_cast<std::size_t>(found - names.begin());
  std::string options;
  for (const auto& option : names) options += (options.empty() ? "\"" : ", \"") + std::string(option) + "\"";
  fail(key, fmt::format("expected one of {}, got \"{}\"", options, shown(value)));
}

std::string TableReader::choice(std::string_view key, std::string fallback,
                                std::initializer_list<std::string_view> allowed) {
  const std::size_t k = choice_index(key, std::move(fallback), {allowed.begin(), allowed.size()});
  return std::string(allowed.begin()[k]);
}

Vec3 TableReader::vector3(std::string_view key, Vec3 fallback) {
  note(key, SchemaKey::Type::vector3);
  const toml::node* node = get(key);
  if (node == nullptr) return fallback;
  const toml::array* array = node->as_array();
  if (array == nullptr || array->size() != 3 ||
      !std::all_of(array->begin(), array->end(), [](const toml::node& e) { return e.is_number(); }))
    fail(key, "expected an array of three numbers, got " + describe_node(*node));
  Vec3 value;
  for (int k = 0; k < 3; ++k) value[k] = (*array)[k].value<double>().value();
  if (!value.allFinite()) fail(key, "expected finite numbers");
  return value;
}

std::vector<double> TableReader::numbers(std::string_view key, Range range) {
  note(key, SchemaKey::Type::numbers, range);
  const toml::node* node = get(key);
  if (node == nullptr) return {};
  const toml::array* array = node->as_array();
  if (array == nullptr ||
      !std::all_of(array->begin(), array->end(), [](const toml::node& e) { return e.is_number(); }))
    fail(key, "expected an array of numbers, got " + describe_node(*node));
  std::vector<double> values;
  for (const toml::node& e : *array) {
    const double v = e.value<double>().value();
    if (!range.contains(v)) fail(key, fmt::format("expected each value {}, got {}", range.describe(), v));
    values.push_back(v);
  }
  return values;
}

TableReader TableReader::table(std::string_view key) {
  const toml::node* node = get(key);
  if (node != nullptr && !node->is_table())
    fail(key, "expected a table, got " + describe_node(*node));
  return TableReader(node ? node->as_table() : nullptr, key_path(key), source_);
}

std::vector<std::string> TableReader::table_names() {
  std::vector<std::pair<std::size_t, std::string>> found;
  if (table_ != nullptr)
    for (auto&& [key, node] : *table_) {
      if (!node.is_table()) fail(key.str(), "expected a table, got " + describe_node(node));
      found.emplace_back(node.source().begin.line, std::string(key.str()));
    }
  std::stable_sort(found.begin(), found.end());
  std::vector<std::string> names;
  for (auto& [line, name] : found) names.push_back(std::move(name));
  return names;
}

void TableReader::finish() const {
  if (table_ == nullptr) return;
  for (auto&& [key, node] : *table_) {
    if (known_.contains(key.str())) continue;
    const std::string full = key_path(key.str());
    const std::string known = join(known_);
    for (const auto& assignment : source_->overrides) {
      const std::string set_key = assignment.substr(0, assignment.find('='));
      if (set_key == full || set_key.starts_with(full + "."))
        throw SceneError(fmt::format("{}: --set {}: unknown key '{}' (known keys {}: {})",
                                     source_->file.string(), shown(assignment), shown(set_key),
                                     path_.empty() ? "at the top level" : "in [" + path_ + "]",
                                     known));
    }
    throw SceneError(fmt::format("{}:{}: unknown key '{}' (known keys {}: {})",
                                 source_->file.string(), node.source().begin.line, shown(full),
                                 path_.empty() ? "at the top level" : "in [" + path_ + "]",
                                 known));
  }
}

toml::table parse_scene_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw SceneError(fmt::format("{}: no such scene file", file.string()));
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw SceneError(fmt::format("{}: cannot read the scene file", file.string()));
  return parse_scene_text(file, text.str());
}

toml::table parse_scene_text(const std::filesystem::path& file, std::string_view text) {
  try {
    return toml::parse(text, file.string());
  } catch (const toml::parse_error& error) {
    throw SceneError(fmt::format("{}:{}:{}: TOML syntax error: {}", file.string(),
                                 error.source().begin.line, error.source().begin.column,
                                 shown(error.description())));
  }
}

void apply_override(toml::table& root, const std::string& assignment,
                    const std::filesystem::path& file) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0)
    throw SceneError(
        fmt::format("{}: --set {}: expected key.path=value", file.string(), shown(assignment)));
  const std::string path = assignment.substr(0, equals);
  const std::string text = assignment.substr(equals + 1);

  toml::table* table = &root;
  std::size_t start = 0;
  for (std::size_t dot; (dot = path.find('.', start)) != std::string::npos; start = dot + 1) {
    const std::string part = path.substr(start, dot - start);
    toml::node* next = table->get(part);
    if (next == nullptr) next = &table->insert_or_assign(part, toml::table{}).first->second;
    if (!next->is_table())
      throw SceneError(fmt::format("{}: --set {}: '{}' is not a table", file.string(),
                                   shown(assignment), shown(path.substr(0, dot))));
    table = next->as_table();
  }
  const std::string leaf = path.substr(start);
  if (leaf.empty())
    throw SceneError(
        fmt::format("{}: --set {}: expected key.path=value", file.string(), shown(assignment)));
  try {
    toml::table parsed = toml::parse("value = " + text);
    parsed.get("value")->visit([&](auto&& value) { table->insert_or_assign(leaf, value); });
  } catch (const toml::parse_error&) {
    table->insert_or_assign(leaf, text);  // not TOML: take it as a bare string
  }
}

}  // namespace sphlab
