#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "sim/core/vec.hpp"
#include "sim/scene/scene_error.hpp"

namespace sphlab {

// An allowed interval for a number, e.g. Range::positive() is (0, inf).
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static Range positive() { return {0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() { return {0, std::numeric_limits<double>::infinity()}; }
  static Range between(double lo, double hi) { return {lo, hi}; }
  bool contains(double v) const;
  std::string describe() const;
};

// Reads one TOML table with strict checking: every accessor states the key's type and range,
// and `finish()` refuses any key nobody asked for. Errors name the file and the dotted key path.
class TableReader {
 public:
  struct Source {
    std::filesystem::path file;
    std::vector<std::string> overrides;  // the --set key=value arguments, for error messages
  };

  TableReader(const toml::table* table, std::string path, std::shared_ptr<const Source> source);

  double number(std::string_view key, double fallback, Range range = {});
  double required_number(std::string_view key, Range range = {});
  bool has(std::string_view key) const;
  std::int64_t integer(std::string_view key, std::int64_t fallback, std::int64_t min,
                       std::int64_t max);
  bool boolean(std::string_view key, bool fallback);
  std::string text(std::string_view key, std::string fallback);
  std::string choice(std::string_view key, std::string fallback,
                     std::initializer_list<std::string_view> allowed);
  // A name standing for a value, e.g. {"orbit", CameraSpec::Mode::orbit}.
  template <typename T>
  struct Named {
    std::string_view name;
    T value;
  };
  // The value named by the key's string (absent: `fallback`), so that a choice is decided once,
  // here, and never compared as a string again; refused as the choice() above is.
  template <typename T>
  T choice(std::string_view key, T fallback, std::initializer_list<Named<T>> named);
  Vec3 vector3(std::string_view key, Vec3 fallback);
  // An array of numbers, each in range; absent: empty.
  std::vector<double> numbers(std::string_view key, Range range = {});
  // A sub-table; an absent one reads as empty, so every key takes its default.
  TableReader table(std::string_view key);
  // The names of the sub-tables this table holds (for [bodies.NAME]), in file order.
  std::vector<std::string> table_names();

  // Refuses every key that no accessor asked for.
  void finish() const;

  [[noreturn]] void fail(std::string_view key, const std::string& problem) const;
  std::string key_path(std::string_view key) const;

 private:
  const toml::node* get(std::string_view key);
  // The position in `names` of the key's string (absent: of `fallback`); fails naming them all.
  std::size_t choice_index(std::string_view key, std::string fallback,
                           std::span<const std::string_view> names);

  const toml::table* table_;
  std::string path_;
  std::shared_ptr<const Source> source_;
  std::set<std::string, std::less<>> known_;
};

template <typename T>
T TableReader::choice(std::string_view key, T fallback, std::initializer_list<Named<T>> named) {
  std::vector<std::string_view> names;
  std::string fallback_name;
  for (const Named<T>& option : named) {
    names.push_back(option.name);
    if (option.value == fallback) fallback_name = option.name;
  }
  return named.begin()[choice_index(key, std::move(fallback_name), names)].value;
}

// Parses a scene file, reporting syntax errors with their line.
toml::table parse_scene_file(const std::filesystem::path& file);
// The same for a scene held as text, named `file` in messages.
toml::table parse_scene_text(const std::filesystem::path& file, const std::string& text);

// Applies one --set key.path=value: the value is read as TOML (a number, boolean, array or
// quoted string), or as a bare string when it is not valid TOML ("fmm").
void apply_override(toml::table& root, const std::string& assignment,
                    const std::filesystem::path& file);

}  // namespace sphlab
