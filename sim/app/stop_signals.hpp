#pragma once

// SIGINT (Ctrl-C) and SIGTERM (what `kill`, Slurm at a time limit and shutdown send) ask a run
// to stop, not to die: it then writes a checkpoint at its next synchronised step, finishes a
// playable movie of the frames so far and its diagnostics, and exits with 128 + the signal.
// A second signal while it does so ends the process at once, as the signal would have.
namespace sphlab::app {

class StopSignals {
 public:
  // Installs the handlers; the destructor restores the ones before.
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // The first signal received since installation, or 0.
  int received() const;
  // 128 + received(): the exit status of a run stopped by it, as a shell reports a process
  // killed by the signal (130 for SIGINT, 143 for SIGTERM).
  int exit_status() const { return 128 + received(); }
};

// Under timeout(1), whose purpose is to bound a run, a run whose timeout process is killed
// (kill -9, which timeout cannot pass on) would go on unbounded, holding its folder; so the run
// asks the kernel to kill it too when that parent ends (prctl PR_SET_PDEATHSIG). Under any other
// parent (a shell, nohup, GNU parallel, Slurm) nothing changes.
void end_with_supervising_timeout();

// Thrown by a long phase that checks for a stop (the relaxation's progress calls) to abandon it.
struct StopRequested {
  int signal = 0;
};

}  // namespace sphlab::app
