#pragma once

// Conservation of energy, linear and angular momentum in every validation run, with bounds that
// depend on the methods the run used.
#include <string>

#include "sim/run/config.hpp"
#include "validate/cases/context.hpp"
#include "validate/cases/drive.hpp"
#include "validate/report/report.hpp"

namespace sphlab::validation {

// The run's errors from its first to its last state (sim/run/diagnostics.hpp's
// conservation_errors) and its method-dependent bounds (conservation.cpp says why).
ConservationRecord conservation_record(std::string case_name, std::string run,
                                       std::string description, const PhysicsConfig& physics,
                                       const DriveOutcome& result);

// A words-only description of the methods, e.g. "fmm (theta 0.34), poly6/spiky, Beeman C = 0.3".
std::string describe_methods(const PhysicsConfig& physics);

// The conservation case: three checks (energy, momentum, angular momentum) per recorded run.
report::Case conservation_case(const Context& context);

}  // namespace sphlab::validation
