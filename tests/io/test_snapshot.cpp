// Snapshots hold the state exactly, place it in the box SWIFT's readers expect, come out
// byte-identical for equal states, and are refused with the file named when they are not
// snapshots; the run's series takes them at the scene's cadence.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <map>
#include <set>
#include <thread>

#include <fmt/format.h>

#include "sim/io/export.hpp"
#include "sim/io/hdf5.hpp"
#include "sim/io/snapshot.hpp"
#include "sim/io/snapshot_series.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/scene_error.hpp"
#include "small_run.hpp"

namespace sphlab::io {
namespace {

namespace fs = std::filesystem;
using namespace testing;

SnapshotRun example_run() {
  return {.run_name = "test run", .scene_file = "scenes/none.toml",
          .scene_toml = "title = \"test run\"\n[time]\nend = 1\n", .point_id_base = 1000};
}

Snapshot example_snapshot(bool block_steps = false) {
  Simulation sim = small_simulation(300, block_steps);
  sim.step(1e9);  // a step, so that the state is not the initial one
  return take_snapshot(sim, example_run());
}

template <class T>
void expect_same(const std::vector<T>& read, const std::vector<T>& written, int field) {
  ASSERT_EQ(read.size(), written.size()) << "field " << field;
  for (std::size_t i = 0; i < read.size(); ++i)
    ASSERT_TRUE(read[i] == written[i]) << "field " << field << " [" << i << "] differs";
}

// Every listed array of `read` equals the one of `written`, element for element.
template <class Group, class... Members>
void expect_same_arrays(const Group& read, const Group& written, Members... members) {
  int field = 0;
  (expect_same(read.*members, written.*members, field++), ...);
}

std::vector<SchemeEntry> sorted(std::vector<SchemeEntry> entries) {
  std::sort(entries.begin(), entries.end(),
            [](const SchemeEntry& a, const SchemeEntry& b) { return a.name < b.name; });
  return entries;
}

TEST(Snapshot, ReadsBackExactlyWhatWasWritten) {
  ScratchFolder folder;
  for (bool block : {false, true}) {
    const Snapshot s = example_snapshot(block);
    const fs::path file = folder / "snapshot_0000.hdf5";
    write_snapshot(file, s);
    const Snapshot r = read_snapshot(file);
    EXPECT_EQ(r.time, s.time);
    EXPECT_EQ(r.box_size, s.box_size);
    EXPECT_EQ(r.shift, s.shift);
    EXPECT_EQ(r.run_name, s.run_name);
    EXPECT_EQ(r.scene_file, s.scene_file);
    EXPECT_EQ(r.scene_toml, s.scene_toml);
    EXPECT_EQ(r.code, s.code);
    EXPECT_EQ(sorted(r.hydro_scheme), sorted(s.hydro_scheme));
    EXPECT_EQ(sorted(r.gravity_scheme), sorted(s.gravity_scheme));
    expect_same_arrays(r.gas, s.gas, &GasSnapshot::position, &GasSnapshot::velocity,
                       &GasSnapshot::mass, &GasSnapshot::smoothing_length, &GasSnapshot::density,
                       &GasSnapshot::internal_energy, &GasSnapshot::pressure, &GasSnapshot::id,
                       &GasSnapshot::body, &GasSnapshot::time_bin);
    EXPECT_EQ(s.gas.time_bin.empty(), !block) << "time bins are written with block steps only";
    ASSERT_EQ(r.points.size(), 1u);
    expect_same_arrays(r.points, s.points, &PointSnapshot::position, &PointSnapshot::velocity,
                       &PointSnapshot::spin, &PointSnapshot::mass, &PointSnapshot::radius,
                       &PointSnapshot::accretion_radius, &PointSnapshot::softening,
                       &PointSnapshot::id, &PointSnapshot::body, &PointSnapshot::sink,
                       &PointSnapshot::fixed);
    EXPECT_TRUE(fs::exists(xdmf_path_for(file)));
  }
}

// HDF5 keeps small attributes in the object header, which holds at most 64 KiB; the scene text
// and its title have no such bound and must survive whole.
TEST(Snapshot, KeepsSceneTextsLongerThanAnObjectHeader) {
  ScratchFolder folder;
  Snapshot s = example_snapshot();
  s.run_name = std::string(200'000, 't');
  s.scene_toml = fmt::format("title = \"{}\"\n[time]\nend = 1\n", s.run_name);
  const fs::path file = folder / "snapshot_0000.hdf5";
  write_snapshot(file, s);
  const Snapshot r = read_snapshot(file);
  EXPECT_EQ(r.run_name, s.run_name);
  EXPECT_EQ(r.scene_toml, s.scene_toml);
}

TEST(Snapshot, HoldsTheSimulationStateInsideItsBox) {
  Simulation sim = small_simulation(300, false);
  sim.step(1e9);
  const Snapshot s = take_snapshot(sim, example_run());
  const Particles& gas = sim.gas();
  ASSERT_EQ(s.gas.size(), gas.size());
  for (std::size_t i = 0; i < gas.size(); ++i) {
    // Shifting by a power of two moves each coordinate by at most half an ulp of the box.
    const Vec3 back = s.gas.position[i] - s.shift;
    EXPECT_LE((back - gas.position[i]).cwiseAbs().maxCoeff(), 1e-16 * s.box_size.maxCoeff());
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(s.gas.position[i][k] - gas.smoothing_length[i], 0.0);
      EXPECT_LE(s.gas.position[i][k] + gas.smoothing_length[i], s.box_size[k]);
    }
    EXPECT_EQ(s.gas.id[i], gas.id[i]);
    EXPECT_EQ(s.gas.density[i], gas.density[i]);
  }
  const double h = s.box_size.x() / 2;
  EXPECT_EQ(std::ldexp(1.0, std::ilogb(h)), h) << "the half box is a power of two";
  EXPECT_EQ(s.points.id[0], 1000u) << "point ids start at the run's base";
  EXPECT_EQ(s.time, sim.time());
}

TEST(Snapshot, APeriodicRunRecordsItsBox) {
  // A sphere drifting in a periodic box (no gravity, as a periodic domain must be): the
  // snapshot's box is the domain's, Shift moves its lowest corner to 0, every coordinate lies
  // in [0, BoxSize], and /RuntimePars says periodic, as SWIFT's readers look for it.
  ic::SphereSpec sphere;
  sphere.particles = 300;
  sphere.mass = 1e20;
  sphere.radius = 1e6;
  Particles gas = ic::lattice_sphere(sphere);
  for (auto& v : gas.velocity) v = Vec3(3e3, 0, 0);
  PhysicsConfig physics;
  physics.gravity.enabled = false;
  physics.eos = eos::Isothermal{300};
  physics.domain = {
      .periodic = true, .origin = Vec3(-1.1e6, -2e6, -1.5e6), .box = Vec3(2.5e6, 4e6, 3e6)};
  Simulation sim(physics, std::move(gas), {});
  sim.initialise();
  while (sim.time() < 400.0) sim.step(400.0 - sim.time());  // 1.2e6 m to +x: across 1.4e6 m
  std::size_t wrapped = 0;  // came back in at the -x face: the sphere spanned [-1e6, 1e6]
  for (const Vec3& x : sim.gas().position) wrapped += x.x() < -0.3e6;
  EXPECT_GT(wrapped, 10u);
  const Snapshot s = take_snapshot(sim, example_run());
  EXPECT_TRUE(s.periodic);
  EXPECT_EQ(s.box_size, physics.domain.box);
  EXPECT_EQ(s.shift, -physics.domain.origin);
  for (const Vec3& x : s.gas.position)
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(x[k], 0.0);
      ASSERT_LE(x[k], s.box_size[k] * (1 + 1e-15));
    }
  ScratchFolder folder;
  write_snapshot(folder / "periodic.hdf5", s);
  write_snapshot(folder / "open.hdf5", example_snapshot());
  const hdf5::Reader periodic(folder / "periodic.hdf5"), open(folder / "open.hdf5");
  EXPECT_EQ(periodic.scalar_attribute<std::int32_t>("/RuntimePars", "PeriodicBoundariesOn"), 1);
  EXPECT_EQ(open.scalar_attribute<std::int32_t>("/RuntimePars", "PeriodicBoundariesOn"), 0);
  EXPECT_EQ(periodic.attribute<double>("/Header", "BoxSize", 3),
            (std::vector<double>{2.5e6, 4e6, 3e6}));
}

TEST(Snapshot, EqualStatesGiveByteIdenticalFiles) {
  ScratchFolder folder;
  const Snapshot s = example_snapshot(true);
  write_snapshot(folder / "a.hdf5", s);
  // HDF5 records modification times to the second; a file written a second later would differ
  // if they were kept.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  write_snapshot(folder / "b.hdf5", s);
  EXPECT_TRUE(read_file(folder / "a.hdf5") == read_file(folder / "b.hdf5"));
}

// Ids are the particles' own: the tree reorders the arrays every step and accretion removes
// particles, and each id still names the same particle (its body and mass unchanged), once.
TEST(Snapshot, ParticleIdsSurviveReorderingAndAccretion) {
  Simulation sim = small_simulation(400, false, true);
  std::map<std::uint32_t, std::pair<std::uint16_t, double>> identity;
  for (std::size_t i = 0; i < sim.gas().size(); ++i)
    identity[sim.gas().id[i]] = {sim.gas().body[i], sim.gas().mass[i]};
  const std::size_t before = sim.gas().size();
  for (int step = 0; step < 3; ++step) sim.step(1e9);
  ASSERT_GT(sim.accreted_particles(), 0u) << "the planet should have absorbed the moon's core";
  const Snapshot s = take_snapshot(sim, example_run());
  EXPECT_EQ(s.gas.size(), before - sim.accreted_particles());
  std::set<std::uint64_t> seen;
  for (std::size_t i = 0; i < s.gas.size(); ++i) {
    ASSERT_TRUE(seen.insert(s.gas.id[i]).second) << "id " << s.gas.id[i] << " twice";
    const auto found = identity.find(static_cast<std::uint32_t>(s.gas.id[i]));
    ASSERT_NE(found, identity.end()) << "id " << s.gas.id[i] << " did not exist at the start";
    EXPECT_EQ(found->second.first, s.gas.body[i]);
    EXPECT_EQ(found->second.second, s.gas.mass[i]);
  }
}

class Refused : public ::testing::Test {
 protected:
  // Expects read_snapshot to throw a SnapshotError naming the file and saying `what`.
  void expect_refused(const fs::path& file, const std::string& what) {
    try {
      read_snapshot(file);
      ADD_FAILURE() << file << " was read";
    } catch (const SnapshotError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(file.string()), std::string::npos) << message;
      EXPECT_NE(message.find(what), std::string::npos) << message;
    }
  }
  fs::path written() {
    const fs::path file = folder_ / "snapshot_0000.hdf5";
    write_snapshot(file, example_snapshot());
    return file;
  }
  ScratchFolder folder_;
};

TEST_F(Refused, MissingFile) { expect_refused(folder_ / "none.hdf5", "no such file"); }

TEST_F(Refused, Garbage) {
  const fs::path file = folder_ / "garbage.hdf5";
  std::ofstream(file) << std::string(5000, 'x');
  expect_refused(file, "not an HDF5 file");
}

TEST_F(Refused, TruncatedFile) {
  const fs::path file = written();
  fs::resize_file(file, fs::file_size(file) / 2);
  expect_refused(file, "truncated or damaged");
}

// Where the first chunk of a dataset lies in the file, and its size in bytes.
std::pair<haddr_t, hsize_t> first_chunk(const fs::path& file, const char* dataset) {
  const hdf5::Handle f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  const hdf5::Handle d(H5Dopen2(f.get(), dataset, H5P_DEFAULT), H5Dclose);
  const hdf5::Handle space(H5Dget_space(d.get()), H5Sclose);
  hsize_t offset[2] = {0, 0}, size = 0;
  unsigned filters = 0;
  haddr_t address = 0;
  EXPECT_GE(H5Dget_chunk_info(d.get(), space.get(), 0, offset, &filters, &address, &size), 0);
  return {address, size};
}

TEST_F(Refused, DamagedData) {
  const fs::path file = written();
  const auto [address, size] = first_chunk(file, "/PartType0/Density");
  ASSERT_GT(size, 16u);
  std::string bytes = read_file(file);
  // Eight bytes inside the compressed densities: the chunk's checksum no longer matches.
  for (std::size_t k = address + size / 2; k < address + size / 2 + 8; ++k) bytes[k] ^= 0x5a;
  std::ofstream(file, std::ios::binary) << bytes;
  expect_refused(file, "/PartType0/Density cannot be read: the file is damaged");
}

TEST_F(Refused, ForeignHdf5) {
  const fs::path file = folder_ / "other.hdf5";
  hdf5::Writer other(file);
  other.string_attribute(other.group("/Header"), "Code", "SWIFT");
  other.close();
  expect_refused(file, "not a sphlab snapshot");
}

// The cadence: the first output, the first output at least an interval after the last
// snapshot, and the end; nothing when turned off.
TEST(SnapshotSeries, TakesSnapshotsAtTheScenesCadence) {
  ScratchFolder folder;
  Simulation sim = small_simulation(100, false);
  Scene scene;
  scene.title = "cadence";
  scene.start_time = 0;
  scene.output_interval = 3.0;
  scene.snapshot_interval = 10 * scene.output_interval;
  SnapshotSeries series(scene, sim, folder.path());
  for (int output = 0; output <= 25; ++output) {
    sim.set_time(output * scene.output_interval);
    series.on_output(sim, output);
  }
  EXPECT_EQ(series.written(), 3);  // outputs 0, 10, 20
  series.on_output(sim, 25, true);
  series.on_output(sim, 25, true);  // the same output twice: one snapshot
  EXPECT_EQ(series.written(), 4);
  for (int k = 0; k < 4; ++k)
    EXPECT_TRUE(fs::exists(folder / fmt::format("snapshots/snapshot_{:04d}.hdf5", k))) << k;
  EXPECT_EQ(read_snapshot(folder / "snapshots/snapshot_0002.hdf5").time, 60.0);
  EXPECT_EQ(read_snapshot(folder / "snapshots/snapshot_0003.hdf5").time, 75.0);
  EXPECT_GT(series.bytes(), 0u);

  scene.snapshots = false;
  ScratchFolder off;
  SnapshotSeries none(scene, sim, off.path());
  none.on_output(sim, 0);
  none.on_output(sim, 1, true);
  EXPECT_EQ(none.written(), 0);
  EXPECT_FALSE(fs::exists(off / "snapshots"));
}

const fs::path roche_scene = fs::path(SPHLAB_SOURCE_DIR) / "scenes" / "roche.toml";

TEST(SnapshotScene, DefaultsToEveryTenthFrameAndKeepsTheResolvedScene) {
  const Scene scene = load_scene(roche_scene, {"resolution.particles=1234"});
  EXPECT_TRUE(scene.snapshots);
  EXPECT_DOUBLE_EQ(scene.snapshot_interval, 10 * scene.output_interval);
  EXPECT_NE(scene.resolved_toml.find("particles = 1234"), std::string::npos) << scene.resolved_toml;
  const Scene off = load_scene(roche_scene, {"output.snapshots=false", "output.snapshot_interval=0.3"});
  EXPECT_FALSE(off.snapshots);
  EXPECT_DOUBLE_EQ(off.snapshot_interval, 0.3 * off.units.time);
}

TEST(SnapshotScene, RefusesBadKeys) {
  EXPECT_THROW(load_scene(roche_scene, {"output.snapshot_interval=0.01"}), SceneError)
      << "more often than the frames";
  EXPECT_THROW(load_scene(roche_scene, {"output.snapshots=1"}), SceneError);
  EXPECT_THROW(load_scene(roche_scene, {"output.snapshot_interval=\"often\""}), SceneError);
}

// The GADGET export as SPLASH reads it: Fortran records of the right lengths, the header's
// counts, and positions back in the simulation's frame.
TEST(Export, GadgetRecordsHoldTheSnapshot) {
  const Snapshot s = example_snapshot();
  const std::string bytes = gadget_format1(s);
  const std::size_t n = s.gas.size(), total = n + s.points.size();
  std::size_t at = 0;
  std::vector<std::string> records;
  while (at < bytes.size()) {
    std::uint32_t size = 0, end = 0;
    std::memcpy(&size, bytes.data() + at, 4);
    ASSERT_LE(at + 8 + size, bytes.size());
    std::memcpy(&end, bytes.data() + at + 4 + size, 4);
    ASSERT_EQ(size, end) << "record " << records.size();
    records.push_back(bytes.substr(at + 4, size));
    at += 8 + size;
  }
  ASSERT_EQ(records.size(), 8u);  // HEAD POS VEL ID MASS U RHO HSML
  const std::vector<std::size_t> sizes{256, 12 * total, 12 * total, 4 * total, 4 * total, 4 * n,
                                       4 * n, 4 * n};
  for (std::size_t k = 0; k < sizes.size(); ++k) EXPECT_EQ(records[k].size(), sizes[k]) << k;
  std::int32_t npart[6];
  std::memcpy(npart, records[0].data(), sizeof npart);
  EXPECT_EQ(npart[0], static_cast<std::int32_t>(n));
  EXPECT_EQ(npart[5], 1);
  float x[3];
  std::memcpy(x, records[1].data(), sizeof x);
  const Vec3 expected = s.gas.position[0] - s.shift;
  for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(x[k], static_cast<float>(expected[k]));
  float rho = 0;
  std::memcpy(&rho, records[6].data() + 4 * (n - 1), 4);
  EXPECT_FLOAT_EQ(rho, static_cast<float>(s.gas.density[n - 1]));
}

TEST(Export, CsvHasOneLabelledRowPerParticle) {
  const Snapshot s = example_snapshot();
  const std::string csv = csv_table(s);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')),
            1 + s.gas.size() + s.points.size());
  EXPECT_EQ(csv.rfind("type,id,body,x [m]", 0), 0u);
  EXPECT_NE(csv.find("density [kg/m^3]"), std::string::npos);
}

}  // namespace
}  // namespace sphlab::io
