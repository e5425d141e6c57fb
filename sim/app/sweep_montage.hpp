#pragma once

// A sweep's montage: DIR/sweep.mp4, every member's movie tiled in one grid and re-drawn from its
// frame data at the tile's size (so nothing is scaled down from a finished movie), all with the
// first member's colour scale so that colours compare between tiles, each tile titled with its
// parameter values and the first with the time; and DIR/sweep.png, one frame of it for a slide.
// A member that failed keeps its last stored frame, or an empty tile, titled with its diagnosis.
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

namespace sphlab::app {

struct MontageResult {
  int frames = 0;
  int width = 0, height = 0;
  int columns = 0, rows = 0;
  double seconds = 0;
};

// `still_time` in the scene's time units (default: the last frame). Throws std::runtime_error
// (or the frame-data reader's error) naming what is missing when no member has frame data.
MontageResult write_montage(const std::filesystem::path& sweep_folder, const nlohmann::json& manifest,
                            std::optional<double> still_time);

}  // namespace sphlab::app
