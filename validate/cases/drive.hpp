#pragma once

// Stepping a simulation through a validation run, sampling it at fixed times.
#include <functional>

#include "common/stopwatch.hpp"
#include "sim/run/driver.hpp"

namespace sphlab::validation {

// Steps `sim` through the driver to `end_time`, landing exactly on t0 + k * interval and on
// `end_time`, where `sample` is called (at the start too); stops early when `sample` returns
// false. The cases measure their own failures (a blow-up is what some of them look for), so no
// energy bound applies: only a state gone non-finite or a collapsed time step stop a run.
DriveOutcome advance(Simulation& sim, double end_time, double interval,
                     const std::function<bool(const Simulation&)>& sample);

// The health limits of validation runs: no energy bound.
HealthLimits validation_limits();

}  // namespace sphlab::validation
