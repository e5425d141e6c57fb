#include "validate/cases/drive.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <variant>

namespace sphlab::validation {

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

bool finite(const Diagnostics& d) {
  return std::isfinite(d.conserved_energy()) && d.momentum.allFinite();
}

// Beeman's variable-step predictor extrapolates the acceleration with weights that grow with
// r = dt / dt_previous ((3 + r) a - r a_old, integrators/beeman.cpp): a step many times the one
// before it amplifies the noise in a - a_old by r. Landing on a sample time used to leave a
// sliver of a step (1.4e-3 after 2.1e-2 in a 4,000-particle Jeans collapse) and the full step
// after it had r = 15: the core exploded (energy error 1e20). So steps may grow by at most this
// factor from one to the next.
constexpr double beeman_growth = 2.0;

// The cap for the next step towards `target`: the time left split into equal steps no longer
// than the simulation allows, so the last one before a sample time is no sliver.
double next_cap(const Simulation& sim, double target) {
  const double left = target - sim.time();
  double allowed = sim.allowed_dt();
  const bool beeman = std::holds_alternative<BeemanIntegrator>(sim.config().integrator);
  if (beeman && sim.last_dt() > 0) allowed = std::min(allowed, beeman_growth * sim.last_dt());
  if (!(allowed > 0) || !std::isfinite(allowed)) return left;
  const double pieces = std::ceil(left / allowed * (1 - 1e-12));
  return pieces > 1 ? left / pieces : left;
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
      sim.step(next_cap(sim, target));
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
