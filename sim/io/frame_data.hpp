#pragma once

// Frame data (Phantom's "small dumps"): at every frame of a run, exactly the FrameView the movie
// was drawn from, with what drawing it another way needs (every colour quantity, which body each
// marker stands for, each body's centre of mass for a following camera), one HDF5 file per frame
// in DIR/frame_data/, and once per run what the movie's settings were. `sphlab render` films a
// run again from them without simulating, and a resumed run re-draws its first frames from them.
//
// Files are h5py-readable: single-precision particle arrays as the FrameView holds them,
// chunked, shuffled and deflated; markers, circles, bodies and the camera in doubles.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/frame.hpp"

namespace sphlab::io {

// A frame-data file that is missing, truncated, damaged, foreign or inconsistent, or one that
// could not be written; what() names the file and what was wrong.
class FrameDataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One frame as the run filmed it, and what filming it again another way needs.
struct FrameRecord {
  render::FrameView view;  // as submitted to the movie; view.scalar is one of the three below
  // Every colour quantity a scene's colour_by can choose, per particle, as float (SI units).
  std::vector<float> density;          // kg/m^3
  std::vector<float> internal_energy;  // J/kg
  std::vector<float> speed;            // m/s
  std::string scalar_quantity = "density";  // which of them view.scalar holds
  // Per marker: the index of the scene body it was made from (a sink: its gas body's).
  std::vector<std::uint16_t> marker_body;
  // Per scene body: its centre of mass (gas and point masses) and mass; a body with no mass
  // left (all accreted) has mass 0 and its centre unset (zeros).
  std::vector<std::array<double, 3>> body_centre;  // m
  std::vector<double> body_mass;                   // kg
};

// Writes `file` under a temporary name beside it, renamed when complete; throws FrameDataError
// naming the file on failure (nothing is left behind).
void write_frame(const std::filesystem::path& file, const FrameRecord& record);

// Reads a file that write_frame wrote, checking everything: its format, every dataset's
// presence and length, finite values where the renderer needs them and body indices in range.
// Throws FrameDataError naming the file and what was wrong.
FrameRecord read_frame(const std::filesystem::path& file);

// Only the time and the bodies' centres of mass of a stored frame (for a following camera's
// smoothing up to a still), checked as read_frame checks them.
struct FrameBodies {
  double time = 0;
  std::vector<std::array<double, 3>> body_centre;
  std::vector<double> body_mass;
};
FrameBodies read_frame_bodies(const std::filesystem::path& file);

// DIR/frame_data
std::filesystem::path frame_data_folder(const std::filesystem::path& run_folder);
// DIR/frame_data/frame_NNNNN.hdf5
std::filesystem::path frame_path(const std::filesystem::path& run_folder, std::size_t index);
// The stored frames of a run, frame_00000.hdf5 onwards, in order, up to the first one missing
// (a frame past a gap belongs to no movie). Empty if there are none.
std::vector<std::filesystem::path> list_frames(const std::filesystem::path& run_folder);

// What a run stores once about its movie (DIR/frame_data/run.hdf5).
struct FrameDataRun {
  std::string scene_file;  // as given to sphlab run
  std::string scene_toml;  // the resolved scene, every --set applied (Scene::resolved_toml)
  int fps = 30;
  // The movie's settings as the run used them: its colour range was taken from its first state
  // and held, so it cannot be derived again from a later frame.
  render::RenderSettings settings;
};
std::filesystem::path run_record_path(const std::filesystem::path& run_folder);
void write_run_record(const std::filesystem::path& run_folder, const FrameDataRun& run);
// Throws FrameDataError naming the file if it is missing or not a run record of this format.
FrameDataRun read_run_record(const std::filesystem::path& run_folder);

// Removes a run folder's frame data (a new run's frames must not mix with an old one's).
void remove_frame_data(const std::filesystem::path& run_folder);

}  // namespace sphlab::io
