#pragma once

#include <filesystem>

#include "common/partial_file.hpp"

namespace sphlab {

// steps.log: one line per step (with block time steps, per sub-step), after SWIFT's timesteps
// file: the step number, the time reached and the step taken (s), the gas particles whose forces
// the step evaluated, the time bins holding particles, and the step's wall-clock time (ms).
// Columns separated by spaces under a header line. Written to a temporary name and renamed by
// commit(), like diagnostics.csv; without commit() the temporary is removed.
class StepLog {
 public:
  explicit StepLog(std::filesystem::path path);

  void write(long step, double time, double dt, std::size_t active, int bins, double wall_seconds);
  void commit() { file_.commit(); }

 private:
  PartialTextFile file_;
};

}  // namespace sphlab
