#pragma once

// A finished member's results, from its folder: the outcomes its scene's [outcomes] table asks
// for, measured on the final snapshot (sim/analysis), and its conservation errors.
#include <filesystem>

#include <nlohmann/json.hpp>

namespace sphlab::app::sweep {

// {"outcomes": {name: value, ...}, "errors": {"energy", "momentum", "angular_momentum"},
//  "time": t of the final snapshot in the scene's time unit}. Names: bound_fraction (of the
// body's mass in the scene) and bound_mass (kg) for [outcomes] bound_mass, escaping_mass (kg),
// sink_mass (kg) and sinks, central_density (kg/m^3). The errors are sim/run/diagnostics.hpp's,
// from the first and last rows of diagnostics.csv with the moving mass and its moment from the
// first snapshot (the run's start state). Throws std::runtime_error naming what is missing.
nlohmann::json measure_member(const std::filesystem::path& run_folder);

}  // namespace sphlab::app::sweep
