#pragma once

#include <CLI/CLI.hpp>

namespace sphlab::app {

// `sphlab bench step`: where a scene's step spends its time, phase by phase.
void add_step_bench(CLI::App& bench);

}  // namespace sphlab::app
