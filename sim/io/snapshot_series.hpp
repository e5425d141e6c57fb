#pragma once

#include <cstdint>
#include <filesystem>

#include "sim/io/snapshot.hpp"

namespace sphlab {
struct Scene;
class Simulation;
}  // namespace sphlab

namespace sphlab::io {

// The snapshots of one run: DIR/snapshots/snapshot_NNNN.hdf5 (and .xmf), numbered from 0000,
// at the first output, then at the first output at least [output] snapshot_interval after the
// previous snapshot, and at the end of the run; none with [output] snapshots = false.
class SnapshotSeries {
 public:
  // `sim` as it starts: its gas ids fix where the point masses' ids begin.
  SnapshotSeries(const Scene& scene, const Simulation& sim, const std::filesystem::path& run_folder);

  // At output `output` of the run (0: the start): writes a snapshot when one is due, or with
  // `last` (the run's final state) when this output has none yet.
  void on_output(const Simulation& sim, int output, bool last = false);

  // Where the series stands: what a checkpoint keeps, so that a resumed run numbers and times
  // its snapshots as the uninterrupted run would.
  struct Progress {
    double next_due = 0;  // s
    int last_output = -1;
    int written = 0;
    std::uintmax_t bytes = 0;
    double seconds = 0;
    std::uint64_t point_id_base = 0;  // fixed by the gas of the run's start (SnapshotRun)
  };
  Progress progress() const {
    return {next_due_, last_output_, written_, bytes_, seconds_, run_.point_id_base};
  }
  void resume(const Progress& p);

  const std::filesystem::path& folder() const { return folder_; }
  int written() const { return written_; }
  std::uintmax_t bytes() const { return bytes_; }    // of the HDF5 files
  double seconds() const { return seconds_; }        // wall time spent writing them

 private:
  bool enabled_;
  double start_, interval_;  // s
  double next_due_;          // s
  std::filesystem::path folder_;
  SnapshotRun run_;
  int last_output_ = -1;
  int written_ = 0;
  std::uintmax_t bytes_ = 0;
  double seconds_ = 0;
};

}  // namespace sphlab::io
