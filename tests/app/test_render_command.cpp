// `sphlab render` as a lecturer meets it, through the built program: a small Roche run filmed
// again draws the run's own frames when nothing is changed, another movie of the same length
// from another camera, a still of the size asked for; what would need the simulation again, a
// folder without frame data and a damaged frame are refused with exit 2 and one line.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "tests/render/media_readers.hpp"
#include "tests/support/scratch_folder.hpp"
#include "tests/support/text_file.hpp"

namespace sphlab::app {
namespace {

namespace fs = std::filesystem;

const fs::path roche_scene = fs::path(SPHLAB_SOURCE_DIR) / "scenes" / "roche.toml";

using testing::read_file;
std::string quote(const fs::path& path) { return testing::quote(path.string()); }

class RenderCommand : public ::testing::Test {
 protected:
  // One small run shared by the tests (11 frames of 160x90, its PNGs kept for comparison).
  static void SetUpTestSuite() {
    scratch_ = new testing::ScratchFolder("sphlab-test-render");
    run_status_ = sphlab("run " + quote(roche_scene) + " --out " + quote(run_folder()) +
                         " --frames --set resolution.particles=400 --set time.end=0.3"
                         " --set resolution.width=160 --set resolution.height=90");
  }
  static void TearDownTestSuite() { delete scratch_; }

  static fs::path run_folder() { return scratch_->path() / "run"; }
  static fs::path path(const std::string& name) { return scratch_->path() / name; }

  // Runs `sphlab ARGS`, keeping stdout and stderr; returns the exit status (-1 for a crash).
  static int sphlab(const std::string& args) {
    const fs::path out = path("stdout.txt"), err = path("stderr.txt");
    const std::string command =
        std::string(SPHLAB_BINARY) + " " + args + " > " + quote(out) + " 2> " + quote(err);
    const int status = std::system(command.c_str());
    stdout_ = read_file(out);
    stderr_ = read_file(err);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  void SetUp() override { ASSERT_EQ(run_status_, 0) << stderr_; }

  void expect_refused(const std::string& args, const std::string& mention) {
    EXPECT_EQ(sphlab(args), 2) << args << "\n" << stderr_;
    EXPECT_NE(stderr_.find(mention), std::string::npos) << stderr_;
    EXPECT_EQ(std::count(stderr_.begin(), stderr_.end(), '\n'), 1) << "one line: " << stderr_;
  }

  static inline testing::ScratchFolder* scratch_ = nullptr;
  static inline int run_status_ = -1;
  static inline std::string stdout_, stderr_;
};

TEST_F(RenderCommand, UnchangedSettingsDrawTheRunsOwnFrames) {
  const fs::path out = path("same");
  ASSERT_EQ(sphlab("render " + quote(run_folder()) + " --out " + quote(out) +
                   " --set output.frames=true"),
            0)
      << stderr_;
  for (const char* frame : {"frame_00000.png", "frame_00005.png", "frame_00010.png"})
    EXPECT_TRUE(read_file(run_folder() / "frames" / frame) == read_file(out / "frames" / frame)) << frame;
}

TEST_F(RenderCommand, AnotherCameraGivesAsManyFramesThatDiffer) {
  const fs::path out = path("camera");
  ASSERT_EQ(sphlab("render " + quote(run_folder()) + " --out " + quote(out) +
                   " --set 'camera.position=[0,-60000,20000]'"),
            0)
      << stderr_;
  const auto original = render::testing::decode_video(run_folder() / "roche.mp4");
  const auto again = render::testing::decode_video(out / "roche.mp4");
  ASSERT_EQ(original.frames.size(), 11u);
  ASSERT_EQ(again.frames.size(), original.frames.size());
  EXPECT_FALSE(again.frames.back().y == original.frames.back().y);
  EXPECT_FALSE(fs::exists(run_folder() / "rerender")) << "--out was given";
}

TEST_F(RenderCommand, StillIsAPngOfTheFrameSize) {
  const fs::path png = path("still.png");
  ASSERT_EQ(sphlab("render " + quote(run_folder()) + " --still 0.15 --png " + quote(png) +
                   " --set resolution.width=200 --set resolution.height=100"),
            0)
      << stderr_;
  const render::Image image = render::testing::read_png(png);
  EXPECT_EQ(image.width, 200);
  EXPECT_EQ(image.height, 100);
}

TEST_F(RenderCommand, KeysThatChangeThePhysicsAreRefused) {
  for (const char* key : {"physics.gravity.theta=0.5", "resolution.particles=100",
                          "output.interval=0.01"})
    expect_refused("render " + quote(run_folder()) + " --set " + key, "sphlab run");
}

TEST_F(RenderCommand, FolderWithoutFrameDataIsRefused) {
  fs::create_directories(path("empty"));
  expect_refused("render " + quote(path("empty")), "frame_data = true");
  expect_refused("render " + quote(path("missing")), "no such run folder");
}

TEST_F(RenderCommand, DamagedFrameIsRefusedByName) {
  const fs::path copy = path("damaged");
  fs::copy(run_folder(), copy, fs::copy_options::recursive);
  const fs::path frame = copy / "frame_data" / "frame_00004.hdf5";
  fs::resize_file(frame, fs::file_size(frame) / 2);
  // Met after four frames were drawn, so after their progress lines: the last line says it.
  EXPECT_EQ(sphlab("render " + quote(copy)), 2) << stderr_;
  EXPECT_NE(stderr_.find("error: " + frame.string()), std::string::npos) << stderr_;
  EXPECT_FALSE(fs::exists(copy / "rerender" / "roche.mp4"));
}

}  // namespace
}  // namespace sphlab::app
