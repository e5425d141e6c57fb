#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <set>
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

  const toml::table* table_;
  std::string path_;
  std::shared_ptr<const Source> source_;
  std::set<std::string, std::less<>> known_;
};

// Parses a scene file, reporting syntax errors with their line.
toml::table parse_scene_file(const std::filesystem::path& file);

// Applies one --set key.path=value: the value is read as TOML (a number, boolean, array or
// quoted string), or as a bare string when it is not valid TOML ("fmm").
void apply_override(toml::table& root, const std::string& assignment,
                    const std::filesystem::path& file);

}  // namespace sphlab
