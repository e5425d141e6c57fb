#pragma once

// What `sphlab run --resume` and `sphlab resume` check before continuing a run from its
// checkpoint.
#include <string>
#include <string_view>
#include <vector>

namespace sphlab::app {

// The keys whose values differ between the scene a checkpoint was written from and the scene
// given now (both resolved: every default and --set in place), as "key (checkpoint: a, now: b)",
// sorted. Keys that only say when to write checkpoints may differ; every other key shapes what
// the run computes or writes, so a resumed run with another value would not be the same run.
std::vector<std::string> scene_differences(std::string_view checkpoint_scene,
                                           std::string_view scene);

}  // namespace sphlab::app
