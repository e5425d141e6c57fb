#pragma once

// Small helpers the cases build their checks with.
#include <string>
#include <vector>

#include "validate/report/report.hpp"

namespace sphlab::validation {

// Cases fill it by designated initialisers; what they leave out keeps these defaults.
struct CheckSpec {
  std::string name = {}, metric = {}, unit = {};
  double value = report::not_a_number;
  report::Comparison comparison = report::Comparison::at_most;
  double tolerance = report::not_a_number;
  double expected = 0;
  std::string reason = {};   // why this tolerance
  std::string verdict = {};  // empty: judge() writes one
  double seconds = 0;
  double noise = 0.05;
};

// A judged check.
report::Check make_check(CheckSpec spec);

// A series of points or a line for a chart.
report::Series points(std::string label, std::vector<double> x, std::vector<double> y);
report::Series line(std::string label, std::vector<double> x, std::vector<double> y);

}  // namespace sphlab::validation
