#pragma once

// Stepping a simulation through a validation run, sampling it at fixed times.
#include <functional>
#include <string>

#include "sim/run/simulation.hpp"

namespace sphlab::validation {

struct RunResult {
  Diagnostics first, last;
  long steps = 0;
  double seconds = 0;   // wall time of the stepping
  bool finite = true;   // false: the state went non-finite and the run stopped there
  bool stopped_early = false;  // the sampler asked to stop
};

// Steps `sim` to `end_time`, landing exactly on t0 + k * interval, where `sample` is called (at
// the start too); stops early when `sample` returns false or the state goes non-finite.
RunResult advance(Simulation& sim, double end_time, double interval,
                  const std::function<bool(const Simulation&)>& sample);

// Seconds since a start, for the checks' timings.
class Stopwatch {
 public:
  Stopwatch();
  double seconds() const;

 private:
  double start_;
};

}  // namespace sphlab::validation
