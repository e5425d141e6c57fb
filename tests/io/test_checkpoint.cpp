// Checkpoints: the state read back is the state written, bit for bit; a simulation resumed from
// it steps exactly as the uninterrupted one (Beeman, and block steps with accretion); and every
// kind of damage is refused with the file's name instead of being read as a state.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <string>

#include "sim/io/checkpoint.hpp"
#include "small_run.hpp"

namespace sphlab::io {
namespace {

using testing::ScratchFolder;
using testing::read_file;
using testing::small_simulation;

// The drive to `end`, landing on it so that the state there is synchronised.
void advance(Simulation& sim, double end) {
  const Schedule schedule{.start = sim.time(),
                          .interval = 0,
                          .end = end,
                          .landing = Schedule::Landing::outputs_and_end};
  ASSERT_TRUE(drive(sim, schedule, {}, {}).stable());
}

Checkpoint checkpoint_of(const Simulation& sim) {
  Checkpoint c;
  c.scene_toml = "title = \"a test\"\n";
  c.scene_file = "scenes/test.toml";
  c.threads = 2;
  c.gas = sim.gas();
  c.points = sim.points();
  c.stepping = sim.stepping_state();
  c.drive = {.output = 7, .first = sim.diagnostics(), .last = sim.diagnostics(), .first_step = 3.5};
  c.particle_steps = 1234;
  c.wall_seconds = 9.25;
  c.diagnostics_csv = "t,dt\n1,2\n";
  c.steps_log = "step time\n1 2\n";
  c.snapshots = {.next_due = 12, .last_output = 5, .written = 2, .bytes = 99, .seconds = 0.5,
                 .point_id_base = 4000};
  c.frames = 8;
  c.camera_follows = true;
  c.camera_smoothed = std::array<double, 3>{1, 2, 3};
  c.camera_time = 4.5;
  return c;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(static_cast<const void*>(a.data()),
                                             static_cast<const void*>(b.data()),
                                             a.size() * sizeof(T)) == 0;
}

// Every particle array equal to the bit.
void expect_same_gas(const Particles& a, const Particles& b) {
  int field = 0;
  auto expect_same = [&](auto member) {
    EXPECT_TRUE(same_bits(a.*member, b.*member)) << "particle field " << field;
    ++field;
  };
  std::apply([&](auto... member) { (expect_same(member), ...); }, particle_fields);
}

void expect_same_points(const std::vector<PointMass>& a, const std::vector<PointMass>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].name, b[k].name);
    EXPECT_EQ(a[k].position, b[k].position);
    EXPECT_EQ(a[k].velocity, b[k].velocity);
    EXPECT_EQ(a[k].acceleration, b[k].acceleration);
    EXPECT_EQ(a[k].mass, b[k].mass);
    EXPECT_EQ(a[k].spin, b[k].spin);
  }
}

TEST(Checkpoint, ReadsBackWhatWasWrittenBitForBit) {
  Simulation sim = small_simulation(600, true, true);
  advance(sim, sim.time() + 20 * sim.allowed_dt());
  const ScratchFolder scratch;
  const Checkpoint written = checkpoint_of(sim);
  const auto file = checkpoint_path(scratch.path());
  EXPECT_GT(write_checkpoint(file, written), 0u);
  const Checkpoint read = read_checkpoint(file);
  expect_same_gas(written.gas, read.gas);
  expect_same_points(written.points, read.points);
  EXPECT_EQ(read.scene_toml, written.scene_toml);
  EXPECT_EQ(read.scene_file, written.scene_file);
  EXPECT_EQ(read.threads, 2);
  EXPECT_EQ(read.stepping.time, written.stepping.time);
  EXPECT_EQ(read.stepping.steps, written.stepping.steps);
  EXPECT_EQ(read.stepping.tree_current, written.stepping.tree_current);
  EXPECT_EQ(read.drive.output, 7);
  EXPECT_EQ(read.drive.first.kinetic_energy, written.drive.first.kinetic_energy);
  EXPECT_EQ(read.drive.first_step, 3.5);
  EXPECT_EQ(read.diagnostics_csv, written.diagnostics_csv);
  EXPECT_EQ(read.steps_log, written.steps_log);
  EXPECT_EQ(read.snapshots.point_id_base, 4000u);
  EXPECT_EQ(read.frames, 8);
  ASSERT_TRUE(read.camera_smoothed.has_value());
  EXPECT_EQ((*read.camera_smoothed)[2], 3);
}

// The uninterrupted simulation against one built from its checkpoint at t1: equal to the bit
// at t2, so equal forces, steps, bins, accretion and tree all the way.
void expect_resumed_equal(bool block_steps) {
  Simulation uninterrupted = small_simulation(800, block_steps, true);
  const double dt = uninterrupted.allowed_dt();
  advance(uninterrupted, uninterrupted.time() + 15 * dt);
  ASSERT_GT(uninterrupted.accreted_particles(), 0u) << "the test needs accretion before t1";

  const ScratchFolder scratch;
  const auto file = checkpoint_path(scratch.path());
  write_checkpoint(file, checkpoint_of(uninterrupted));
  Checkpoint c = read_checkpoint(file);
  Simulation resumed(uninterrupted.config(), std::move(c.gas), std::move(c.points));
  resumed.resume(c.stepping);

  const double t2 = uninterrupted.time() + 25 * dt;
  advance(uninterrupted, t2);
  advance(resumed, t2);
  EXPECT_EQ(resumed.steps(), uninterrupted.steps());
  EXPECT_EQ(resumed.time(), uninterrupted.time());
  expect_same_gas(resumed.gas(), uninterrupted.gas());
  expect_same_points(resumed.points(), uninterrupted.points());
  EXPECT_EQ(resumed.diagnostics().potential_energy, uninterrupted.diagnostics().potential_energy);
}

TEST(Checkpoint, ResumedBeemanStepsEqualTheUninterrupted) { expect_resumed_equal(false); }
TEST(Checkpoint, ResumedBlockStepsWithAccretionEqualTheUninterrupted) { expect_resumed_equal(true); }

class DamagedCheckpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    Simulation sim = small_simulation(300, false);
    good_ = read_file([&] {
      write_checkpoint(file_, checkpoint_of(sim));
      return file_;
    }());
  }
  // `bytes` written as the checkpoint must be refused, naming the file, with `reason` in the
  // message.
  void expect_refused(const std::string& bytes, const std::string& reason, const std::string& what) {
    std::ofstream(file_, std::ios::binary | std::ios::trunc) << bytes;
    try {
      read_checkpoint(file_);
      ADD_FAILURE() << what << ": read as a state";
    } catch (const CheckpointError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(file_.string()), std::string::npos) << what << ": " << message;
      EXPECT_NE(message.find(reason), std::string::npos) << what << ": " << message;
    }
  }

  ScratchFolder scratch_;
  std::filesystem::path file_ = scratch_ / "checkpoint.sphlab";
  std::string good_;
};

TEST_F(DamagedCheckpoint, TruncatedAnywhere) {
  for (const std::size_t keep : {std::size_t{0}, std::size_t{5}, std::size_t{17}, std::size_t{30},
                                 good_.size() / 2, good_.size() - 1})
    expect_refused(good_.substr(0, keep), keep < 18 ? "does not start" : "", "cut at " + std::to_string(keep));
}

TEST_F(DamagedCheckpoint, AByteChangedAnywhere) {
  for (const std::size_t at : {std::size_t{40}, good_.size() / 3, good_.size() - 20, good_.size() - 1}) {
    std::string bytes = good_;
    bytes[at] = static_cast<char>(bytes[at] ^ 0x10);
    expect_refused(bytes, "checksum", "byte " + std::to_string(at));
  }
  expect_refused(good_ + "more", "present", "appended to");
}

TEST_F(DamagedCheckpoint, ForeignFilesAndOtherVersions) {
  expect_refused("title = \"a scene, not a checkpoint\"\n", "does not start", "a scene");
  expect_refused(std::string("\x89PNG\r\n\x1a\n", 8) + std::string(100, '\0'), "does not start", "a PNG");
  std::string other_version = good_;
  other_version[18] = 9;
  expect_refused(other_version, "format version 9", "another version");
  try {
    read_checkpoint(scratch_ / "absent.sphlab");
    ADD_FAILURE() << "a missing file was read";
  } catch (const CheckpointError& error) {
    EXPECT_NE(std::string(error.what()).find("absent.sphlab"), std::string::npos);
  }
}

}  // namespace
}  // namespace sphlab::io
