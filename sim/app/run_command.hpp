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
};

// `sphlab run`: checks the scene and that its particles fit in memory, and takes the output
// folder for itself (exit 2 on bad input or a folder another run holds, before anything is
// written), builds the initial conditions, simulates, renders and encodes. Exit 0 on success, 3
// if the run went unstable (its outputs up to the last good one are kept), 1 on other errors; a
// folder the run created is removed again if nothing was written into it.
int run_command(const RunOptions& options);

}  // namespace sphlab::app
