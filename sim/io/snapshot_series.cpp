#include "sim/io/snapshot_series.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "common/stopwatch.hpp"
#include "sim/run/simulation.hpp"
#include "sim/scene/scene.hpp"

namespace sphlab::io {

namespace {

// Output times land on start + k * interval up to round-off; a snapshot due at such a time
// must not slip to the next output for want of a few ulps.
constexpr double due_tolerance = 1e-9;

}  // namespace

SnapshotSeries::SnapshotSeries(const Scene& scene, const Simulation& sim,
                               const std::filesystem::path& run_folder)
    : enabled_(scene.snapshots),
      start_(scene.start_time),
      interval_(scene.snapshot_interval),
      next_due_(scene.start_time),
      folder_(run_folder / "snapshots") {
  run_.run_name = scene.title;
  run_.scene_file = scene.file.string();
  run_.scene_toml = scene.resolved_toml;
  const auto& ids = sim.gas().id;
  run_.point_id_base = ids.empty() ? 0 : std::uint64_t{*std::max_element(ids.begin(), ids.end())} + 1;
}

void SnapshotSeries::on_output(const Simulation& sim, int output, bool last) {
  if (!enabled_ || output == last_output_) return;
  const bool due = sim.time() >= next_due_ - due_tolerance * interval_;
  if (!due && !last) return;
  const Stopwatch clock;
  std::filesystem::create_directories(folder_);
  const std::filesystem::path file = folder_ / fmt::format("snapshot_{:04d}.hdf5", written_);
  write_snapshot(file, take_snapshot(sim, run_));
  seconds_ += clock.seconds();
  bytes_ += std::filesystem::file_size(file);
  ++written_;
  last_output_ = output;
  const double elapsed = (sim.time() - start_) / interval_;
  next_due_ = start_ + (std::floor(elapsed + due_tolerance) + 1) * interval_;
}

void SnapshotSeries::resume(const Progress& p) {
  next_due_ = p.next_due;
  last_output_ = p.last_output;
  written_ = p.written;
  bytes_ = p.bytes;
  seconds_ = p.seconds;
  run_.point_id_base = p.point_id_base;
}

}  // namespace sphlab::io
