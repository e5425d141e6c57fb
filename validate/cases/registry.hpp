#pragma once

// The table of validation cases that `sphlab validate` runs, in order, and the run itself.
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "validate/cases/context.hpp"
#include "validate/report/report.hpp"

namespace sphlab::validation {

struct CaseEntry {
  std::string_view name;  // the report's case name, and the word --only takes
  // false: a study of the full run only (speed against accuracy, where methods fail); --quick
  // leaves it out unless --only names it.
  bool in_quick = true;
  std::function<report::Case(Context&)> run;
};

// Every case, in the order they run. The conservation case is not in it: it reports the runs of
// the others and always comes last.
const std::vector<CaseEntry>& case_registry();

// The names --only accepts: the registry's and "conservation".
std::vector<std::string> case_names();

struct RunRequest {
  Options options;
  std::vector<std::string> only;  // case names; empty: every case of the tier
};

// Called after each case with its place in the run, the count and the finished case.
using Progress = std::function<void(std::size_t index, std::size_t count, const report::Case&,
                                    double seconds)>;

// Runs the requested cases and returns the report (run info, cases, seconds). Throws
// std::invalid_argument for a name in `only` that is not a case.
report::Report run_validation(const RunRequest& request, const Progress& progress = {});

}  // namespace sphlab::validation
