#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace sphlab::app {

struct ValidateOptions {
  bool quick = false;
  std::filesystem::path out = "output/validate";
  std::vector<std::string> only;  // case names
  std::filesystem::path compare;  // an earlier report.json
  // Let OpenMP lower the thread count to the cores the machine's load leaves free (the cases'
  // small particle sets lose far more to threads waiting on a busy machine than they gain);
  // false when --threads names a count.
  bool adapt_threads = true;
};

// `sphlab validate`: runs the validation cases (validate/cases/registry.hpp) with a progress
// line per case and writes DIR/report.json, junit.xml and report.html. Exit 0 when every check
// passed, 1 when one failed, 2 on bad input (an unknown case name, a --compare file that is not a
// report of this format and version: checked before any case runs).
int validate_command(const ValidateOptions& options);

}  // namespace sphlab::app
