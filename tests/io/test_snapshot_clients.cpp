// The field's tools read sphlab's snapshots: h5py sees every group and array as written, yt's
// SWIFT frontend loads them with physical units and projects them, and SPLASH reads the
// GADGET export of a real run's snapshot. Each tool missing is a skip, said so.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <span>
#include <sstream>
#include <type_traits>

#include <fmt/format.h>

#include "sim/io/snapshot.hpp"
#include "small_run.hpp"

namespace sphlab::io {
namespace {

namespace fs = std::filesystem;
using namespace testing;

const fs::path here = fs::path(SPHLAB_SOURCE_DIR) / "tests" / "io";
// Debian's own Python, where python3-h5py and python3-yt are installed (a python3 earlier on
// PATH, e.g. a pyenv one, would not have them).
const std::string python = "/usr/bin/python3";

// Runs a shell command; returns its exit status and what it printed (stdout and stderr).
std::pair<int, std::string> run(const std::string& command, const fs::path& log) {
  const int status = std::system((command + " > '" + log.string() + "' 2>&1").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(log)};
}

bool python_has(const std::string& module) {
  return std::system((python + " -c 'import " + module + "' > /dev/null 2>&1").c_str()) == 0;
}

template <class T>
void dump(const fs::path& file, std::span<const T> values) {
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(values.data()),
             static_cast<std::streamsize>(values.size_bytes()));
}
template <class T>
void dump(const fs::path& file, const std::vector<T>& values) {
  if constexpr (std::is_same_v<T, Vec3>)
    dump(file, std::span<const double>(values.data()->data(), 3 * values.size()));
  else
    dump(file, std::span<const T>(values));
}

// A snapshot of the small two-body run with block steps (so TimeBin is written too).
Snapshot written_snapshot(const fs::path& file) {
  Simulation sim = small_simulation(400, true);
  sim.step(1e9);
  const Snapshot s = take_snapshot(sim, {.run_name = "clients", .scene_file = "none.toml",
                                         .scene_toml = "[time]\nend = 1\n",
                                         .point_id_base = 10000});
  write_snapshot(file, s);
  return s;
}

TEST(SnapshotClients, H5pySeesEveryArrayAsWritten) {
  if (!python_has("h5py")) GTEST_SKIP() << python << " with h5py (Debian's python3-h5py) is needed";
  ScratchFolder folder;
  const fs::path file = folder / "snapshot_0000.hdf5";
  const Snapshot s = written_snapshot(file);
  const fs::path ref = folder.path();
  dump(ref / "PartType0_Coordinates.bin", s.gas.position);
  dump(ref / "PartType0_Velocities.bin", s.gas.velocity);
  dump(ref / "PartType0_Masses.bin", s.gas.mass);
  dump(ref / "PartType0_SmoothingLength.bin", s.gas.smoothing_length);
  dump(ref / "PartType0_Density.bin", s.gas.density);
  dump(ref / "PartType0_InternalEnergy.bin", s.gas.internal_energy);
  dump(ref / "PartType0_Pressure.bin", s.gas.pressure);
  dump(ref / "PartType0_ParticleIDs.bin", s.gas.id);
  dump(ref / "PartType0_BodyIndex.bin", s.gas.body);
  dump(ref / "PartType0_TimeBin.bin", s.gas.time_bin);
  dump(ref / "PartType5_Coordinates.bin", s.points.position);
  dump(ref / "PartType5_Velocities.bin", s.points.velocity);
  dump(ref / "PartType5_Masses.bin", s.points.mass);
  dump(ref / "PartType5_ParticleIDs.bin", s.points.id);
  dump(ref / "PartType5_Radius.bin", s.points.radius);
  dump(ref / "PartType5_Spin.bin", s.points.spin);
  const auto [status, output] =
      run(python + " '" + (here / "check_h5py.py").string() + "' '" + file.string() + "' '" +
              ref.string() + "'",
          folder / "h5py.log");
  EXPECT_EQ(status, 0) << output;
  EXPECT_NE(output.find(fmt::format("h5py ok {} 1 16", s.gas.size())), std::string::npos) << output;
}

// ParaView reads a snapshot through its XDMF file: every DataItem names a dataset of the
// HDF5 file beside it with the shape it declares.
TEST(SnapshotClients, XdmfPointsAtTheDatasets) {
  if (!python_has("h5py")) GTEST_SKIP() << python << " with h5py (Debian's python3-h5py) is needed";
  ScratchFolder folder;
  const fs::path file = folder / "snapshot_0000.hdf5";
  const Snapshot s = written_snapshot(file);
  const std::string script =
      "import sys, os, h5py, xml.etree.ElementTree as E\n"
      "x = sys.argv[1]; root = E.parse(x).getroot(); n = 0\n"
      "for grid in root.iter('Grid'):\n"
      "  if grid.get('GridType') != 'Uniform': continue\n"
      "  top = grid.find('Topology'); assert top.get('TopologyType') == 'Polyvertex'\n"
      "  for item in grid.iter('DataItem'):\n"
      "    name, path = item.text.split(':')\n"
      "    d = h5py.File(os.path.join(os.path.dirname(x), name), 'r')[path]\n"
      "    assert ' '.join(map(str, d.shape)) == item.get('Dimensions'), path\n"
      "    assert d.shape[0] == int(top.get('Dimensions')), path\n"
      "    n += 1\n"
      "print('xdmf ok', n)\n";
  std::ofstream(folder / "check_xdmf.py") << script;
  const auto [status, output] = run(python + " '" + (folder / "check_xdmf.py").string() + "' '" +
                                        xdmf_path_for(file).string() + "'",
                                    folder / "xdmf.log");
  EXPECT_EQ(status, 0) << output;
  // Gas: geometry and 9 attributes (TimeBin included); the planet: geometry and 10.
  EXPECT_NE(output.find("xdmf ok 21"), std::string::npos) << output;
  EXPECT_GT(s.gas.size(), 0u);
}

TEST(SnapshotClients, YtLoadsAndProjectsIt) {
  if (!python_has("yt")) GTEST_SKIP() << python << " with yt (Debian's python3-yt) is needed";
  ScratchFolder folder;
  const fs::path file = folder / "snapshot_0000.hdf5";
  const Snapshot s = written_snapshot(file);
  const int pixels = 800;
  const auto [status, output] =
      run(python + " '" + (here / "check_yt.py").string() + "' '" + file.string() + "' " +
              std::to_string(pixels),
          folder / "yt.log");
  ASSERT_EQ(status, 0) << output;
  std::istringstream line(output.substr(output.rfind("yt ")));
  std::string tag, frontend;
  std::size_t gas = 0, points = 0;
  double position_error = 0, length_unit = 0, mass_unit = 0, density_error = 0, projected = 0;
  line >> tag >> frontend >> gas >> points >> position_error >> length_unit >> mass_unit >>
      density_error >> projected;
  ASSERT_TRUE(line) << output;
  EXPECT_EQ(frontend, "SwiftDataset");
  EXPECT_EQ(gas, s.gas.size());
  EXPECT_EQ(points, s.points.size());
  // yt converts code units (1 m, 1 kg: 100 cm and 1000 g in /Units) through cgs and back, a
  // couple of roundings of a box of 1e8 m.
  EXPECT_LE(position_error, 1e-15 * s.box_size.maxCoeff() * 4);
  EXPECT_DOUBLE_EQ(length_unit, 1.0);
  EXPECT_DOUBLE_EQ(mass_unit, 1.0);
  EXPECT_LE(density_error, 1e-14);
  // The projected column density holds the gas mass: yt samples each particle's kernel at the
  // pixel centres, and with h spanning about ten pixels here the sum is the integral to well
  // under 1% (1.00001 for the Roche moon at 800 pixels).
  double mass = 0;
  for (double m : s.gas.mass) mass += m;
  EXPECT_NEAR(projected / mass, 1.0, 0.01) << output;
}

// A real run: `sphlab run` writes its snapshots, `sphlab export` turns one into GADGET format 1,
// and SPLASH reads that with the particle count and densities of the snapshot.
TEST(SnapshotClients, SplashReadsTheGadgetExportOfARun) {
  ScratchFolder folder;
  const fs::path out = folder / "roche";
  const fs::path scene = fs::path(SPHLAB_SOURCE_DIR) / "scenes" / "roche.toml";
  const auto [ran, run_log] = run(std::string(SPHLAB_BINARY) + " run '" + scene.string() +
                                      "' --set resolution.particles=500 --set time.end=0.5 "
                                      "--out '" + out.string() + "'",
                                  folder / "run.log");
  ASSERT_EQ(ran, 0) << run_log;
  // Outputs every 0.03 h to 0.48 h; snapshots at 0, 0.3 h (every tenth frame) and the end.
  for (int k = 0; k < 3; ++k)
    EXPECT_TRUE(fs::exists(out / fmt::format("snapshots/snapshot_{:04d}.hdf5", k))) << k;
  EXPECT_FALSE(fs::exists(out / "snapshots/snapshot_0003.hdf5"));
  const fs::path snapshot = out / "snapshots/snapshot_0002.hdf5";
  const Snapshot s = read_snapshot(snapshot);
  EXPECT_NEAR(s.time, 0.48 * 3600, 1e-6);

  const fs::path gadget = folder / "g.dat";
  const auto [exported, export_log] = run(std::string(SPHLAB_BINARY) + " export '" +
                                              snapshot.string() + "' --format gadget --out '" +
                                              gadget.string() + "'",
                                          folder / "export.log");
  ASSERT_EQ(exported, 0) << export_log;

  if (std::system("command -v splash > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "splash (Debian's splash package) is needed to read the GADGET file";
  const auto [converted, splash_log] =
      run("cd '" + folder.path().string() + "' && splash to ascii -f gadget g.dat", folder / "splash.log");
  ASSERT_EQ(converted, 0) << splash_log;
  const fs::path ascii = folder / "g.dat.ascii";
  ASSERT_TRUE(fs::exists(ascii)) << splash_log;
  // Columns x y z vx vy vz mass u rho h (SPLASH's GADGET reader, no cooling flag); '#' lines
  // are its header. Gas rows come first, in the snapshot's order.
  std::istringstream table(read_file(ascii));
  std::string row;
  std::size_t rows = 0;
  double worst = 0;
  while (std::getline(table, row)) {
    if (row.empty() || row[0] == '#') continue;
    std::istringstream values(row);
    double column[10] = {};
    for (double& c : column) values >> c;
    ASSERT_TRUE(values) << row;
    if (rows < s.gas.size()) {
      worst = std::max(worst, std::abs(column[8] / s.gas.density[rows] - 1));
      // SPLASH halves GADGET's support radius to its own h.
      EXPECT_NEAR(column[9], 0.5 * s.gas.smoothing_length[rows], 1e-6 * s.gas.smoothing_length[rows]);
    }
    ++rows;
  }
  EXPECT_EQ(rows, s.gas.size() + s.points.size()) << splash_log;
  // Single precision, printed by SPLASH to about seven digits.
  EXPECT_LT(worst, 1e-6);
}

TEST(SnapshotClients, ExportRefusesABrokenSnapshot) {
  ScratchFolder folder;
  const fs::path file = folder / "snapshot_0000.hdf5";
  written_snapshot(file);
  fs::resize_file(file, fs::file_size(file) - 1000);
  const fs::path gadget = folder / "g.dat";
  const auto [status, message] = run(std::string(SPHLAB_BINARY) + " export '" + file.string() +
                                         "' --format gadget --out '" + gadget.string() + "'",
                                     folder / "export.log");
  EXPECT_EQ(status, 2) << message;
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  EXPECT_FALSE(fs::exists(gadget));
}

}  // namespace
}  // namespace sphlab::io
