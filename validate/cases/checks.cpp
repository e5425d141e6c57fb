#include "validate/cases/checks.hpp"

#include <utility>

namespace sphlab::validation {

report::Check make_check(CheckSpec spec) {
  report::Check check;
  check.name = std::move(spec.name);
  check.metric = std::move(spec.metric);
  check.unit = std::move(spec.unit);
  check.value = spec.value;
  check.comparison = spec.comparison;
  check.tolerance = spec.tolerance;
  check.expected = spec.expected;
  check.reason_for_tolerance = std::move(spec.reason);
  check.verdict = std::move(spec.verdict);
  check.seconds = spec.seconds;
  check.noise = spec.noise;
  report::judge(check);
  return check;
}

report::Series points(std::string label, std::vector<double> x, std::vector<double> y) {
  return {std::move(label), std::move(x), std::move(y), report::Series::Style::points};
}

report::Series line(std::string label, std::vector<double> x, std::vector<double> y) {
  return {std::move(label), std::move(x), std::move(y), report::Series::Style::line};
}

}  // namespace sphlab::validation
