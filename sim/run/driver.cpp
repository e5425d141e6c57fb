#include "sim/run/driver.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "common/stopwatch.hpp"

namespace sphlab {

namespace {

// A target counts as reached within this fraction of the output interval: landing adds the
// pieces of the interval one by one, which leaves round-off, never more.
constexpr double landing_tolerance = 1e-9;
// Relative round-off allowed in comparing times and step counts.
constexpr double relative_round_off = 1e-12;

// The cap for the next step towards `target`: the time left split into equal steps no longer
// than the simulation allows, so that the last step before an output is no sliver (Beeman's
// predictor amplifies the change of the acceleration by the ratio of successive steps).
double landing_cap(const Simulation& sim, double target) {
  const double left = target - sim.time();
  if (!std::isfinite(left)) return std::numeric_limits<double>::infinity();
  const double allowed = sim.allowed_dt();
  if (!(allowed > 0) || !std::isfinite(allowed)) return left;
  const double pieces = std::ceil(left / allowed * (1 - relative_round_off));
  return pieces > 1 ? left / pieces : left;
}

std::string unhealthy(const Diagnostics& now, const Diagnostics& first, bool synchronised,
                      const HealthLimits& limits) {
  if (!now.finite())
    return fmt::format("the state is no longer finite at t = {:.6e} s (NaN or infinity in the "
                       "energies or momenta)", now.time);
  if (!synchronised) return {};  // the energy is exact only where every particle has been kicked
  const double drift = conservation_errors(first, now).energy;
  if (drift > limits.max_energy_error)
    return fmt::format("total energy jumped by {:.3g} of its scale at t = {:.6e} s (bound {:.3g}: "
                       "integration unstable, time step too large for the forces)",
                       drift, now.time, limits.max_energy_error);
  return {};
}

}  // namespace

DriveOutcome drive(Simulation& sim, const Schedule& schedule, const HealthLimits& limits,
                   const Observer& observer, const DriveResume* resume) {
  const Stopwatch clock;
  DriveOutcome outcome;
  outcome.first = resume ? resume->first : sim.diagnostics();
  outcome.last = resume ? resume->last : outcome.first;
  const long steps_before = sim.steps();
  const double first_dt = resume ? resume->first_step : sim.smallest_step();
  auto output = [&](int k, const Diagnostics& d) {
    ++outcome.outputs;
    return observer.on_output ? observer.on_output(sim, k, d) : Verdict::go_on;
  };
  auto finish = [&](DriveOutcome::Status status, std::string diagnosis = {}) {
    outcome.status = status;
    outcome.diagnosis = std::move(diagnosis);
    outcome.steps = sim.steps() - steps_before;
    outcome.wall_seconds = clock.seconds();
    return outcome;
  };
  if (resume)
    outcome.outputs = resume->output + 1;
  else if (output(0, outcome.first) == Verdict::stop)
    return finish(DriveOutcome::Status::stopped_by_observer);

  const bool landing = schedule.landing != Schedule::Landing::none;
  const bool has_outputs = landing && schedule.interval > 0;
  const double reach = schedule.interval > 0 ? landing_tolerance * schedule.interval : 0;
  for (int k = resume ? resume->output + 1 : 1;; ++k) {
    double target = has_outputs ? schedule.output_time(k) : schedule.end;
    bool last = !has_outputs;
    if (schedule.landing == Schedule::Landing::outputs_and_end && target >= schedule.end) {
      target = schedule.end;
      last = true;
    } else if (schedule.landing == Schedule::Landing::outputs &&
               target > schedule.end * (1 + relative_round_off) + 1e-300) {
      break;
    }
    while (sim.time() < target - reach) {
      const double smallest = sim.smallest_step();
      if (!(smallest > 0) || !std::isfinite(smallest) ||
          smallest < limits.dt_collapse_factor * first_dt)
        return finish(DriveOutcome::Status::unstable,
                      fmt::format("time step collapsed to {:.3e} s at t = {:.6e} s (the first "
                                  "step was {:.3e} s): particles are too close or too fast for "
                                  "the limiters",
                                  smallest, sim.time(), first_dt));
      const double cap = landing && sim.synchronised() ? landing_cap(sim, target)
                                                       : std::numeric_limits<double>::infinity();
      const Stopwatch step_clock;
      StepRecord record;
      record.dt = sim.step(cap);
      record.wall_seconds = step_clock.seconds();
      record.step = sim.steps();
      record.time = sim.time();
      record.active = sim.last_active();
      record.bins = sim.occupied_bins();
      record.synchronised = sim.synchronised();
      outcome.particle_steps += static_cast<double>(record.active);
      const Diagnostics now = sim.diagnostics();
      if (!landing) outcome.last = now;
      // The observer sees the failing step too (it is the last line of a run's steps.log).
      const Verdict verdict = observer.on_step ? observer.on_step(sim, record) : Verdict::go_on;
      if (std::string problem = unhealthy(now, outcome.first, record.synchronised, limits);
          !problem.empty())
        return finish(DriveOutcome::Status::unstable, std::move(problem));
      if (verdict == Verdict::stop) return finish(DriveOutcome::Status::stopped_by_observer);
    }
    if (landing) {
      outcome.last = sim.diagnostics();
      if (output(k, outcome.last) == Verdict::stop)
        return finish(DriveOutcome::Status::stopped_by_observer);
    }
    if (last) break;
  }
  return finish(DriveOutcome::Status::finished);
}

}  // namespace sphlab
