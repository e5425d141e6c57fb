#pragma once

// Checkpoints: everything a run needs to go on as if it had never stopped (Phantom's full dumps
// and SWIFT's restart files play this part). Unlike a snapshot, which holds what a reader of the
// physics wants, a checkpoint holds the whole double-precision state the next step depends on
// (rates of the previous step, time bins, limiter state), the driver's references, and the run's
// outputs so far, so that a resumed run writes the same files as the uninterrupted one.
//
// The file is sphlab's own binary layout (a run's state is not a format the field's tools
// read; the snapshots are): a header naming the format and its version, named fields each with
// its element size and count, and an FNV-1a checksum over all of it, so that a truncated,
// damaged or foreign file is refused with its name and what is wrong, never read as a state.
// No random numbers are drawn while a run steps (only its initial conditions use them), so there
// is no generator state to keep.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sim/core/particles.hpp"
#include "sim/io/snapshot_series.hpp"
#include "sim/run/driver.hpp"
#include "sim/run/simulation.hpp"

namespace sphlab::io {

// A checkpoint that cannot be read: its path and what is wrong (bad input, exit status 2).
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Checkpoint {
  // The run: its scene after --set (Scene::resolved_toml), the scene's file, and the thread
  // count it ran on (the steps are equal to the bit only at the same count).
  std::string scene_toml;
  std::string scene_file;
  int threads = 0;

  // The simulation, synchronised: arrays in the tree's order.
  Particles gas;
  std::vector<PointMass> points;
  Simulation::SteppingState stepping;

  // The driver's place and references, and the run's totals so far.
  DriveResume drive;
  double particle_steps = 0;
  double wall_seconds = 0;  // of the run before this checkpoint (its parts, if resumed before)

  // The run's outputs so far: the text files' contents, the snapshot series, the movie.
  std::string diagnostics_csv;
  std::string steps_log;
  SnapshotSeries::Progress snapshots;
  int frames = 0;  // outputs drawn into the movie
  // The camera's smoothing of a followed body (render::FollowSmoother::State), if it follows.
  bool camera_follows = false;
  std::optional<std::array<double, 3>> camera_smoothed;
  double camera_time = 0;
};

// DIR/checkpoint/checkpoint.sphlab: one per run, replaced whole by each new one.
std::filesystem::path checkpoint_path(const std::filesystem::path& run_folder);

// Writes the checkpoint through a temporary in the same folder, flushed to the disk before it
// is renamed over the previous one, which is therefore whole until the new one is. Throws
// std::runtime_error naming the file (a full disk), leaving the previous one untouched.
// Returns the bytes written.
std::uintmax_t write_checkpoint(const std::filesystem::path& file, const Checkpoint& checkpoint);

// The file's bytes around a payload of named fields: the header (format, version, byte order,
// length) and the checksum. write_checkpoint writes its fields through this; the fuzz target
// seals what it is given, so that the parser behind the checksum is what it tests.
std::string sealed_checkpoint(std::string_view payload);

// Throws CheckpointError naming the file: missing, not a checkpoint, another format version,
// truncated, damaged (checksum), or with arrays of inconsistent lengths or non-finite state.
Checkpoint read_checkpoint(const std::filesystem::path& file);

}  // namespace sphlab::io
