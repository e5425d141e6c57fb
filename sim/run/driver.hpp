#pragma once

// The one loop that advances a Simulation: to a schedule of output times, calling an observer
// on every step and at every output, and stopping a run whose state cannot be trusted. `sphlab
// run`, the validation cases, the benchmarks and the relaxation of bodies all go through it
// (REBOUND's integrate() with its heartbeat is the model).
#include <functional>
#include <limits>
#include <string>

#include "sim/run/diagnostics.hpp"
#include "sim/run/simulation.hpp"

namespace sphlab {

// When the outputs are: start + k * interval, up to `end`.
struct Schedule {
  enum class Landing {
    // Steps are shortened to land exactly on every output time; the run ends at the last one
    // not after `end` (a movie's frames).
    outputs,
    // As `outputs`, and `end` itself is landed on too when it is not an output time.
    outputs_and_end,
    // The simulation's own steps, never shortened; no outputs but the start; the run ends with
    // the first step that reaches `end` (a relaxation, a sequence of fixed steps).
    none,
  };
  double start = 0;     // s: output 0
  double interval = 0;  // s between outputs; 0: none between start and end
  double end = std::numeric_limits<double>::infinity();  // s
  Landing landing = Landing::outputs;

  // Output k's time; k = 0 is the start.
  double output_time(int k) const { return start + k * interval; }
};

// What makes a run unstable. A limit of infinity (or 0 for the collapse factor) is off.
struct HealthLimits {
  // |E - E_0| / E_s (conservation_errors) at a synchronised state beyond which the run is
  // stopped: integration unstable.
  double max_energy_error = 0.1;
  // The smallest step any particle may take, below this factor of the first: the time step has
  // collapsed (particles too close or too fast for the limiters).
  double dt_collapse_factor = 1e-6;
};

// One step (one sub-step with block time steps) as the driver saw it.
struct StepRecord {
  long step = 0;            // the simulation's step count after it
  double time = 0, dt = 0;  // s
  std::size_t active = 0;   // gas particles whose forces were evaluated
  int bins = 1;             // occupied time bins
  double wall_seconds = 0;  // of the step itself
  bool synchronised = true;
};

enum class Verdict { go_on, stop };

// Called after every step and at every output time (index 0: the start, with the state the run
// begins from). Either may be empty. The observer may change the simulation (a relaxation
// re-imposes its thermal profile) but not its time.
struct Observer {
  std::function<Verdict(Simulation&, const StepRecord&)> on_step;
  std::function<Verdict(Simulation&, int output, const Diagnostics&)> on_output;
};

struct DriveOutcome {
  enum class Status { finished, stopped_by_observer, unstable };
  Status status = Status::finished;
  std::string diagnosis;  // unstable: what went wrong, where
  long steps = 0;         // taken by this drive
  int outputs = 0;        // output times reached (the start included)
  double wall_seconds = 0;
  double particle_steps = 0;  // sum over steps of the gas particles whose forces were evaluated
  Diagnostics first;          // at the start
  Diagnostics last;           // at the last output reached (landing none: the last step)
  bool stable() const { return status != Status::unstable; }
};

// Where a run continued from a checkpoint stands: the last output whose observer call was
// made, and what the health checks compare with (the run's first state and first step).
struct DriveResume {
  int output = 0;
  Diagnostics first;
  Diagnostics last;  // at that output
  double first_step = 0;  // s: Simulation::smallest_step() at the start of the run
};

// Advances `sim` along `schedule`. With `resume`, `sim` stands where that run was (at or after
// its output `resume->output`, synchronised) and the drive goes on from there as the
// uninterrupted drive would have: no call for outputs already made, the same references.
DriveOutcome drive(Simulation& sim, const Schedule& schedule, const HealthLimits& limits,
                   const Observer& observer, const DriveResume* resume = nullptr);

}  // namespace sphlab
