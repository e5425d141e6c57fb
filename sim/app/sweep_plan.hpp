#pragma once

// A sweep's members: the Cartesian product (or, zipped, the pairing) of the --vary lists, each
// with the --set overrides that make it, a folder name that says its values, and the checks
// that refuse a bad member before anything runs.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace sphlab::app::sweep {

// A --vary argument that cannot be read, or lists of unequal length under --zip: bad input.
class PlanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Parameter {
  std::string key;                  // a scene key's dotted path
  std::vector<std::string> values;  // TOML values, as --set takes them
};

// "KEY=V1,V2,..." -> the key and its values. Commas inside [...], {...} or quotes belong to a
// value ("bodies.moon.position=[11000,0,0],[22000,0,0]" has two). Throws PlanError.
Parameter parse_vary(std::string_view text);

struct Member {
  std::size_t index = 0;
  std::vector<std::pair<std::string, std::string>> values;  // key, value: one per parameter
  std::string folder;  // "runs/<index>_<key=value>_..." relative to the sweep's folder
  // The --set arguments that make it: the sweep's own first, then its values.
  std::vector<std::string> overrides(const std::vector<std::string>& sweep_sets) const;
  std::string label() const;  // "collision.speed=7 collision.angle=0"
};

// The members in order: the last parameter varies fastest (as nested loops in the order given);
// with `zip`, member k takes the k-th value of every list. Throws PlanError for no parameters,
// a key given twice, or (zip) lists of different lengths.
std::vector<Member> expand(const std::vector<Parameter>& parameters, bool zip);

// A folder name part for a value: letters, digits and . + - kept, brackets, quotes and spaces
// dropped, anything else (commas, slashes) a '_': safe in a shell and on every file system.
std::string folder_part(std::string_view value);

}  // namespace sphlab::app::sweep
