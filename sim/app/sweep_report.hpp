#pragma once

// A sweep's tables: DIR/sweep.csv (one row per member: its parameters, outcomes, conservation
// errors, wall time, state and message) and DIR/sweep.html (the same table and a chart of each
// outcome against the varied parameters, drawn by sweep_charts.py with matplotlib; the page is
// written without them, saying so, when matplotlib is missing).
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace sphlab::app::sweep {

// Writes both files; returns why charts are missing (empty when they were drawn).
std::string write_report(const std::filesystem::path& sweep_folder, const nlohmann::json& manifest);

// The CSV text alone (what the cluster test compares between backends).
std::string sweep_csv(const nlohmann::json& manifest);

}  // namespace sphlab::app::sweep
