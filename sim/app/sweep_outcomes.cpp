#include "sim/app/sweep_outcomes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/analysis/outcomes.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/run/diagnostics.hpp"
#include "sim/scene/scene.hpp"

namespace sphlab::app::sweep {

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> snapshots_of(const fs::path& run_folder) {
  std::vector<fs::path> files;
  std::error_code ignored;
  for (const auto& entry : fs::directory_iterator(run_folder / "snapshots", ignored))
    if (entry.path().extension() == ".hdf5" &&
        entry.path().stem().string().starts_with("snapshot_"))
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

// A diagnostics.csv row as Diagnostics (the columns sim/run/diagnostics_csv.cpp writes).
Diagnostics diagnostics_row(const std::string& line) {
  std::vector<double> v;
  std::stringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) v.push_back(std::stod(cell));
  if (v.size() < 15) throw std::runtime_error("a diagnostics.csv row has too few columns");
  Diagnostics d;
  d.time = v[0];
  d.kinetic_energy = v[4];
  d.internal_energy = v[5];
  d.potential_energy = v[6];
  d.momentum = Vec3(v[8], v[9], v[10]);
  d.angular_momentum = Vec3(v[11], v[12], v[13]);
  d.accreted_energy = v[14];
  return d;
}

analysis::State state_of(const io::Snapshot& s) {
  analysis::State state;
  state.position = s.gas.position;
  state.velocity = s.gas.velocity;
  state.mass = s.gas.mass;
  state.density = s.gas.density;
  state.body = s.gas.body;
  state.point_position = s.points.position;
  state.point_velocity = s.points.velocity;
  state.point_mass = s.points.mass;
  state.point_is_sink = s.points.sink;
  for (const io::SchemeEntry& entry : s.gravity_scheme)
    if (entry.name == "Softening length (m)")
      if (const double* value = std::get_if<double>(&entry.value)) state.softening = *value;
  return state;
}

}  // namespace

nlohmann::json measure_member(const fs::path& run_folder) {
  const std::vector<fs::path> snapshots = snapshots_of(run_folder);
  if (snapshots.empty())
    throw std::runtime_error(fmt::format("{} holds no snapshots (keep output.snapshots = true)",
                                         (run_folder / "snapshots").string()));
  const io::Snapshot first = io::read_snapshot(snapshots.front());
  const io::Snapshot last = io::read_snapshot(snapshots.back());
  const Scene scene = load_scene_text(last.scene_file, last.scene_toml, {});
  const analysis::State state = state_of(last);

  nlohmann::json result;
  nlohmann::json& outcomes = result["outcomes"];
  outcomes = nlohmann::json::object();
  const OutcomeSpec& want = scene.outcomes;
  // Each body's self-bound set is an O(N^2) unbinding: measured once, for the merger check and
  // the orbiting mass alike.
  std::map<std::uint16_t, analysis::Planet> planets;
  const auto planet = [&](std::uint16_t body) -> const analysis::Planet& {
    auto found = planets.find(body);
    if (found == planets.end())
      found = planets.emplace(body, analysis::planet_of(state, body)).first;
    return found->second;
  };
  if (!want.bound_body.empty()) {
    const auto body = std::find_if(scene.bodies.begin(), scene.bodies.end(),
                                   [&](const BodySpec& b) { return b.name == want.bound_body; });
    const auto index = static_cast<std::uint16_t>(body - scene.bodies.begin());
    const analysis::BoundMass bound = analysis::bound_mass(state, index);
    // A remnant whose centre lies inside another body has merged into it (a head-on impactor
    // sits inside the planet, self-bound still): it is reported as merged mass, not as a
    // remnant of its own.
    double merged = 0;
    bool other_bodies = false;
    for (std::size_t other = 0; other < scene.bodies.size(); ++other) {
      const auto other_index = static_cast<std::uint16_t>(other);
      if (other_index == index ||
          std::find(state.body.begin(), state.body.end(), other_index) == state.body.end())
        continue;
      other_bodies = true;
      if (merged == 0 && analysis::merged_into(bound, planet(other_index))) merged = bound.mass;
    }
    outcomes["bound_fraction"] = (bound.mass - merged) / body->mass;
    outcomes["bound_mass"] = bound.mass - merged;
    if (other_bodies) outcomes["merged_mass"] = merged;
  }
  if (!want.orbited_body.empty()) {
    const auto body = std::find_if(scene.bodies.begin(), scene.bodies.end(),
                                   [&](const BodySpec& b) { return b.name == want.orbited_body; });
    const auto index = static_cast<std::uint16_t>(body - scene.bodies.begin());
    const analysis::OrbitingMass orbiting = analysis::orbiting_mass(state, planet(index));
    outcomes["orbiting_mass"] = orbiting.mass;
    outcomes["roche_limit"] = orbiting.roche_limit;
  }
  if (want.escaping_mass) outcomes["escaping_mass"] = analysis::escaping_mass(state);
  if (want.sink_mass) {
    const analysis::SinkMass sinks = analysis::sink_mass(state);
    outcomes["sink_mass"] = sinks.mass;
    outcomes["sinks"] = sinks.count;
  }
  if (want.central_density) outcomes["central_density"] = analysis::central_density(state);
  result["time"] = last.time / scene.units.time;

  std::ifstream csv(run_folder / "diagnostics.csv");
  std::string header, line, first_row, last_row;
  std::getline(csv, header);
  while (std::getline(csv, line))
    if (!line.empty()) (first_row.empty() ? first_row : last_row) = line;
  if (first_row.empty())
    throw std::runtime_error(
        fmt::format("{} has no rows", (run_folder / "diagnostics.csv").string()));
  if (last_row.empty()) last_row = first_row;
  Diagnostics start = diagnostics_row(first_row);
  const Diagnostics end = diagnostics_row(last_row);
  // The moving matter's mass and moment about the origin, as Simulation::diagnostics() sums
  // them: every gas particle and the point masses that are not fixed (snapshot positions are
  // shifted into the box; the moment is about the scene's origin).
  for (std::size_t i = 0; i < first.gas.size(); ++i) {
    start.mass += first.gas.mass[i];
    start.mass_moment += first.gas.mass[i] * (first.gas.position[i] - first.shift).squaredNorm();
  }
  for (std::size_t p = 0; p < first.points.size(); ++p) {
    if (first.points.fixed[p]) continue;
    start.mass += first.points.mass[p];
    start.mass_moment +=
        first.points.mass[p] * (first.points.position[p] - first.shift).squaredNorm();
  }
  const ConservationErrors errors = conservation_errors(start, end);
  result["errors"] = {{"energy", errors.energy},
                      {"momentum", errors.momentum},
                      {"angular_momentum", errors.angular_momentum}};
  return result;
}

}  // namespace sphlab::app::sweep
