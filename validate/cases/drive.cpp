#include "validate/cases/drive.hpp"

#include <chrono>
#include <cmath>
#include <limits>

namespace sphlab::validation {

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

bool finite(const Diagnostics& d) {
  return std::isfinite(d.conserved_energy()) && d.momentum.allFinite();
}

}  // namespace

Stopwatch::Stopwatch() : start_(now()) {}
double Stopwatch::seconds() const { return now() - start_; }

RunResult advance(Simulation& sim, double end_time, double interval,
                  const std::function<bool(const Simulation&)>& sample) {
  const Stopwatch clock;
  RunResult result;
  const long steps_before = sim.steps();
  result.first = result.last = sim.diagnostics();
  bool go_on = sample(sim);
  const double t0 = sim.time();
  for (int k = 1; go_on; ++k) {
    const double target = std::min(t0 + k * interval, end_time);
    while (sim.time() < target - 1e-12 * interval) {
      sim.step(target - sim.time());
      if (!finite(sim.diagnostics())) {
        result.finite = false;
        break;
      }
    }
    if (!result.finite) break;
    result.last = sim.diagnostics();
    go_on = sample(sim);
    if (!go_on) result.stopped_early = target < end_time;
    if (target >= end_time) break;
  }
  result.steps = sim.steps() - steps_before;
  result.seconds = clock.seconds();
  return result;
}

}  // namespace sphlab::validation
