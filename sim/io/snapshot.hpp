#pragma once

// Snapshots: the whole particle state at one time, in the HDF5 layout of SWIFT (a GADGET
// layout with units), so that h5py, yt, swiftsimio and ParaView (through the XDMF file written
// beside each snapshot) open it as they open the field's own codes' output. All values are SI;
// /Units gives the SI-to-cgs factors those tools expect.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "sim/core/vec.hpp"
#include "sim/io/hdf5.hpp"

namespace sphlab {
class Simulation;
}

namespace sphlab::io {

// One entry of a scheme description (/HydroScheme, /GravityScheme): a number or a sentence.
struct SchemeEntry {
  std::string name;
  std::variant<double, std::string> value;
  friend bool operator==(const SchemeEntry&, const SchemeEntry&) = default;
};

// The gas (SWIFT's PartType0), one array per field, in the order of the simulation's arrays.
struct GasSnapshot {
  std::vector<Vec3> position;  // m, in the box: the simulation's position + Snapshot::shift
  std::vector<Vec3> velocity;  // m/s
  std::vector<double> mass;              // kg
  std::vector<double> smoothing_length;  // m: the kernel's support radius (thesis eq. 22)
  std::vector<double> density;           // kg/m^3
  std::vector<double> internal_energy;   // J/kg
  std::vector<double> pressure;          // Pa
  std::vector<std::uint64_t> id;         // the particle's own, kept through the whole run
  std::vector<std::uint16_t> body;       // index of its [bodies.NAME] in the scene
  std::vector<std::uint8_t> time_bin;    // block time steps only (else empty)
  std::size_t size() const { return position.size(); }
};

// Point masses and sinks (SWIFT's PartType5, its black holes).
struct PointSnapshot {
  std::vector<Vec3> position;  // m, in the box, as the gas's
  std::vector<Vec3> velocity;  // m/s
  std::vector<Vec3> spin;      // kg m^2/s: angular momentum absorbed about its own centre
  std::vector<double> mass;              // kg
  std::vector<double> radius;            // m: physical radius (a planet's surface)
  std::vector<double> accretion_radius;  // m: gas inside it is absorbed; 0: none
  std::vector<double> softening;         // m: Plummer softening of its gravity
  std::vector<std::uint64_t> id;         // after every gas id, in the order the points were made
  std::vector<std::uint16_t> body;
  std::vector<std::uint8_t> sink;   // 1: formed from collapsing gas
  std::vector<std::uint8_t> fixed;  // 1: an external potential that does not move
  std::size_t size() const { return position.size(); }
};

struct Snapshot {
  double time = 0;  // s
  // The box [0, box_size] that holds every particle with its smoothing length (what SWIFT's
  // readers take as the domain: yt leaves out particles outside it), and the shift that moved
  // the simulation's positions into it.
  // In a periodic domain, the box itself, and the shift that puts its lowest corner at 0.
  Vec3 box_size = Vec3::Ones();
  Vec3 shift = Vec3::Zero();
  bool periodic = false;   // written, as SWIFT does, to /RuntimePars/PeriodicBoundariesOn
  std::string run_name;    // the scene's title
  std::string scene_file;  // as given to sphlab run
  std::string scene_toml;  // the resolved scene: every key after --set
  std::string code;        // "sphlab VERSION"
  std::vector<SchemeEntry> hydro_scheme, gravity_scheme;
  GasSnapshot gas;
  PointSnapshot points;
};

// What a snapshot records of the run beside the simulation's state.
struct SnapshotRun {
  std::string run_name, scene_file, scene_toml;
  // The first point mass's id: one past every gas particle's id at the start of the run, so
  // that ids never collide and a point's id stays its own (points are only ever appended).
  std::uint64_t point_id_base = 0;
};

// The state of `sim` now, with its box and the description of its physics.
Snapshot take_snapshot(const Simulation& sim, const SnapshotRun& run);

// Writes `file` (HDF5) and the XDMF description beside it (xdmf_path_for(file)), each under a
// temporary name renamed when complete; throws SnapshotError naming the file on failure.
void write_snapshot(const std::filesystem::path& file, const Snapshot& snapshot);

// `dir/snapshot_0001.hdf5` -> `dir/snapshot_0001.xmf`.
std::filesystem::path xdmf_path_for(const std::filesystem::path& snapshot);

// Reads a snapshot that write_snapshot wrote, checking its layout; a missing, truncated,
// damaged or foreign file throws SnapshotError naming the file and what was expected.
Snapshot read_snapshot(const std::filesystem::path& file);

}  // namespace sphlab::io
