#pragma once

// What a scene's readers accept: a number's range, and the schema of keys they record as they
// read (light, without TOML, so that scene.hpp and the tests can name it).
#include <limits>
#include <string>
#include <vector>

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

// One key a reader asks for, as it asks: the scene schema. The readers record it while they read
// (TableReader::Source::schema), so the list of keys, their types and ranges is the readers' own
// and cannot drift from them; tests/robustness generates its hostile inputs from it.
struct SchemaKey {
  enum class Type { number, integer, boolean, text, choice, vector3, numbers };
  std::string path;  // dotted, e.g. "bodies.moon.radius"
  Type type = Type::number;
  Range range;                       // number, numbers; integer: [lo, hi]
  std::vector<std::string> choices;  // choice
};

}  // namespace sphlab
