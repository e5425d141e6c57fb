#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "common/partial_file.hpp"
#include "sim/run/driver.hpp"

namespace sphlab {

// steps.log: one line per step (with block time steps, per sub-step), after SWIFT's timesteps
// file: the step number, the time reached and the step taken (s), the gas particles whose forces
// the step evaluated, how many time bins hold particles (a count, not a bin's number: 1 with
// global steps), and the step's wall-clock time (ms).
// Columns separated by spaces under a header line. Written to a temporary name and renamed by
// commit(), like diagnostics.csv; without commit() the temporary is removed.
class StepLog {
 public:
  explicit StepLog(std::filesystem::path path);
  // A resumed run's file: what the interrupted run had written (its checkpoint's copy).
  StepLog(std::filesystem::path path, std::string_view written_before);

  void write(const StepRecord& step);
  void commit() { file_.commit(); }
  std::string text_so_far() { return file_.text_so_far(); }

 private:
  PartialTextFile file_;
};

}  // namespace sphlab
