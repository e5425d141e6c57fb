#include "validate/cases/drive.hpp"

#include <limits>

namespace sphlab::validation {

HealthLimits validation_limits() {
  return {.max_energy_error = std::numeric_limits<double>::infinity()};
}

DriveOutcome advance(Simulation& sim, double end_time, double interval,
                     const std::function<bool(const Simulation&)>& sample) {
  Observer observer;
  observer.on_output = [&](Simulation& s, int, const Diagnostics&) {
    return sample(s) ? Verdict::go_on : Verdict::stop;
  };
  return drive(sim,
               {.start = sim.time(),
                .interval = interval,
                .end = end_time,
                .landing = Schedule::Landing::outputs_and_end},
               validation_limits(), observer);
}

}  // namespace sphlab::validation
