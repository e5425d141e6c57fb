#pragma once

#include <functional>
#include <string>

#include "sim/run/diagnostics_csv.hpp"
#include "sim/run/simulation.hpp"
#include "sim/run/step_log.hpp"

namespace sphlab {

struct RunPlan {
  double end_time = 0;          // s
  double output_interval = 0;   // s
  double max_energy_error = 0.1;  // |E_tot - E_0| / (|E_kin| + |E_int| + |E_pot|)_0
  // A step this many times smaller than the first is a collapse of the time step.
  double dt_collapse_factor = 1e-6;
};

struct Progress {
  double time = 0, end_time = 0;  // s
  long steps = 0;
  std::size_t particles = 0;
  double wall_seconds = 0;
  double eta_seconds = -1;  // < 0: not known yet
  int outputs = 0;
  bool finished = false;    // the last report of the run
};

struct RunOutcome {
  bool stable = true;
  std::string diagnosis;  // why the run stopped early
  long steps = 0;
  int outputs = 0;
  double wall_seconds = 0;
  double particle_steps = 0;  // sum over steps of the particles whose forces were evaluated
  Diagnostics first, last;    // at the first and the last good output
};

// Steps the simulation to the end time, landing exactly on every output time, where it writes a
// diagnostics row and calls `on_output`; every step (sub-step with block steps) gets a line in
// `step_log`. Stops early, with a diagnosis, if the state goes non-finite, the time step
// collapses or the total energy jumps beyond the plan's bound; the outputs written so far are
// kept. With block steps the state is checked where the particles are synchronised.
RunOutcome run_to_end(Simulation& sim, const RunPlan& plan, DiagnosticsCsv& csv, StepLog& step_log,
                      const std::function<void(const Simulation&, int output_index)>& on_output,
                      const std::function<void(const Progress&)>& on_progress);

}  // namespace sphlab
