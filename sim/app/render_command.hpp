#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sphlab::app {

struct RenderOptions {
  std::filesystem::path run;                 // a run's folder, holding frame_data/
  std::vector<std::string> overrides;        // --set, presentation keys only
  std::optional<std::filesystem::path> out;  // default: <run>/rerender/
  std::optional<double> still;               // --still TIME, in the scene's time units
  std::optional<std::filesystem::path> png;  // --png FILE, with --still
};

// `sphlab render`: films a run again from its frame data, without simulating, with the run's
// scene and the --set overrides of render.*, camera.* and the other presentation keys; a key
// that would change the simulation is refused. Writes <out>/<scene>.mp4, or with --still one
// PNG of the stored frame nearest that time. Exit 0 on success, 2 on bad input (a refused key,
// a folder without frame data, a damaged frame-data file, named), 1 if an output cannot be
// written or the encoder fails.
int render_command(const RenderOptions& options);

}  // namespace sphlab::app
