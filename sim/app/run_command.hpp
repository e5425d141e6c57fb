#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sphlab::app {

struct RunOptions {
  std::filesystem::path scene;
  std::optional<std::filesystem::path> out;  // default: output/<scene stem>/
  std::vector<std::string> overrides;        // --set key.path=value
  bool frames = false;                       // also write every frame as PNG
  // Continue the run in this folder from its checkpoint (the folder is then the output too);
  // `scene` may be empty, and the checkpoint's copy of the scene is used.
  std::optional<std::filesystem::path> resume;
};

// `sphlab run`: checks the scene and that its particles fit in memory, and takes the output
// folder for itself (exit 2 on bad input or a folder another run holds, before anything is
// written), builds the initial conditions, simulates, renders and encodes. Exit 0 on success, 3
// if the run went unstable (its outputs up to the last good one are kept), 1 on other errors; a
// folder the run created is removed again if nothing was written into it. SIGINT and SIGTERM
// stop the run at its next synchronised step with a checkpoint, the movie and diagnostics so
// far, and exit status 128 + the signal; a resumed run goes on from its folder's checkpoint as
// if it had never stopped.
int run_command(const RunOptions& options);

}  // namespace sphlab::app
