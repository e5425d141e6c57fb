#include "sim/run/runner.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>

namespace sphlab {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Why this state cannot be trusted, or an empty string.
std::string check_health(const Diagnostics& d, const Diagnostics& first, double energy_scale,
                         double max_energy_error) {
  if (!std::isfinite(d.conserved_energy()) || !d.momentum.allFinite())
    return fmt::format("the state is no longer finite at t = {:.6e} s (NaN or infinity in the "
                       "energies or momenta)", d.time);
  const double drift = std::abs(d.conserved_energy() - first.conserved_energy()) / energy_scale;
  if (drift > max_energy_error)
    return fmt::format("total energy jumped by {:.3g} of its scale at t = {:.6e} s (bound {:.3g}: "
                       "integration unstable, time step too large for the forces)",
                       drift, d.time, max_energy_error);
  return {};
}

}  // namespace

RunOutcome run_to_end(Simulation& sim, const RunPlan& plan, DiagnosticsCsv& csv, StepLog& step_log,
                      const std::function<void(const Simulation&, int)>& on_output,
                      const std::function<void(const Progress&)>& on_progress) {
  const auto start = std::chrono::steady_clock::now();
  RunOutcome outcome;
  outcome.first = outcome.last = sim.diagnostics();
  const Diagnostics& first = outcome.first;
  double energy_scale =
      std::abs(first.kinetic_energy) + std::abs(first.internal_energy) + std::abs(first.potential_energy);
  if (!(energy_scale > 0)) energy_scale = 1;

  csv.write(first, sim.steps(), sim.gas().size());
  on_output(sim, 0);
  outcome.outputs = 1;

  const double t0 = sim.time();
  const double first_dt = sim.smallest_step();
  double last_report = -1;
  for (int k = 1;; ++k) {
    const double target = t0 + k * plan.output_interval;
    if (target > plan.end_time * (1 + 1e-12) + 1e-300) break;
    while (sim.time() < target - 1e-9 * plan.output_interval) {
      const double smallest = sim.smallest_step();
      if (!(smallest > 0) || !std::isfinite(smallest) ||
          smallest < plan.dt_collapse_factor * first_dt) {
        outcome.stable = false;
        outcome.diagnosis = fmt::format(
            "time step collapsed to {:.3e} s at t = {:.6e} s (the first step was {:.3e} s): "
            "particles are too close or too fast for the limiters", smallest, sim.time(), first_dt);
        break;
      }
      // Equal (global) steps or block cycles that land exactly on the output time; inside a
      // block cycle the simulation keeps to the cycle it began.
      double cap = std::numeric_limits<double>::infinity();
      if (sim.synchronised()) {
        const double remaining = target - sim.time();
        cap = remaining / std::ceil(remaining / sim.allowed_dt() * (1 - 1e-12));
      }
      const auto step_start = std::chrono::steady_clock::now();
      const double dt = sim.step(cap);
      step_log.write(sim.steps(), sim.time(), dt, sim.last_active(), sim.occupied_bins(),
                     seconds_since(step_start));
      outcome.particle_steps += static_cast<double>(sim.last_active());
      if (sim.synchronised())
        if (std::string problem =
                check_health(sim.diagnostics(), first, energy_scale, plan.max_energy_error);
            !problem.empty()) {
          outcome.stable = false;
          outcome.diagnosis = std::move(problem);
          break;
        }
      const double wall = seconds_since(start);
      if (wall - last_report >= 0.25) {
        last_report = wall;
        Progress progress{sim.time(), plan.end_time, sim.steps(), sim.gas().size(), wall, -1,
                          outcome.outputs};
        const double done = (sim.time() - t0) / (plan.end_time - t0);
        if (done > 0.01) progress.eta_seconds = wall * (1 - done) / done;
        on_progress(progress);
      }
    }
    if (!outcome.stable) break;
    outcome.last = sim.diagnostics();
    csv.write(outcome.last, sim.steps(), sim.gas().size());
    on_output(sim, k);
    ++outcome.outputs;
  }
  outcome.steps = sim.steps();
  outcome.wall_seconds = seconds_since(start);
  on_progress({sim.time(), plan.end_time, sim.steps(), sim.gas().size(), outcome.wall_seconds, 0,
               outcome.outputs, true});
  return outcome;
}

}  // namespace sphlab
