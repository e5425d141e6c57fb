#pragma once

// DIR/sweep.json: what a sweep is (its scene, --set and --vary arguments) and where each member
// stands: its folder, overrides, command, state (pending, running, done, failed), and when done
// its outcomes, conservation errors and wall time. The one record every process of a sweep
// shares (the sweep command, each member's task under GNU parallel or Slurm, the collection),
// so each change is a read-modify-write under a lock, written through a temporary and renamed.
#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

namespace sphlab::app::sweep {

inline constexpr const char* manifest_format = "sphlab-sweep";
inline constexpr int manifest_version = 1;

std::filesystem::path manifest_path(const std::filesystem::path& sweep_folder);

// Reads DIR/sweep.json; throws std::runtime_error naming the file if it is missing, not JSON or
// not a sweep manifest of this version.
nlohmann::json read_manifest(const std::filesystem::path& sweep_folder);
// Writes it whole (temporary file, renamed).
void write_manifest(const std::filesystem::path& sweep_folder, const nlohmann::json& manifest);
// Reads, changes and writes the manifest holding an exclusive flock on DIR/.sweep.json.lock, so
// that members finishing at once do not lose each other's states. Returns the manifest written.
nlohmann::json update_manifest(const std::filesystem::path& sweep_folder,
                               const std::function<void(nlohmann::json&)>& change);

// Counts and an estimate of the wall time left, from the manifest's states: the members not yet
// run take the mean wall time of those done, the running ones that mean less what they have
// run, shared among `jobs`. Negative when nothing is done yet to estimate from.
struct SweepProgress {
  int pending = 0, running = 0, done = 0, failed = 0;
  double eta_seconds = -1;
};
SweepProgress progress_of(const nlohmann::json& manifest, double now_epoch_seconds);

// "sweep: member 2/6 (collision.speed=16 collision.angle=0) done in 21.3 s — 3 done, 0 failed,
// 2 running, 1 pending; about 40 s left": the line printed at each state change.
std::string progress_line(const nlohmann::json& manifest, std::size_t index,
                          double now_epoch_seconds);

}  // namespace sphlab::app::sweep
