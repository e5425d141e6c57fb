#pragma once

#include <CLI/CLI.hpp>

namespace sphlab::app {

// `sphlab bench timesteps`: what block time steps save, and what they cost in accuracy.
void add_timestep_bench(CLI::App& bench);

}  // namespace sphlab::app
