#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "media_readers.hpp"
#include "render/bench.hpp"
#include "scratch_folder.hpp"

namespace sphlab::render {
namespace {

// The mean rate over the frames drawn cannot exceed twice the median frame's: at least half of
// the frames took at least the median time, so they alone add up to half the count times it.
void expect_rates_of_the_same_frames(const RenderBenchResult& result) {
  EXPECT_TRUE(std::isfinite(result.median_render_fps) && result.median_render_fps > 0);
  EXPECT_LE(result.render_fps, 2 * result.median_render_fps);
}

TEST(RendererBench, EncodesEveryFrameItDrewIncludingThoseReplayed) {
  // 40 frames, more than the 32 kept in memory, so the last ones are replayed backwards.
  const testing::ScratchFolder folder;
  RenderBenchOptions options;
  options.particles = 2000;
  options.width = 64;
  options.height = 48;
  options.frames = 40;
  options.movie = folder / "bench.mp4";
  const RenderBenchResult result = bench_render(options);
  EXPECT_EQ(result.particles, 2000u);
  EXPECT_EQ(result.frames, 40);
  expect_rates_of_the_same_frames(result);
  EXPECT_TRUE(std::isfinite(result.encode_fps) && result.encode_fps > 0);

  const testing::DecodedVideo video = testing::decode_video(*options.movie);
  EXPECT_EQ(video.width, 64);
  EXPECT_EQ(video.height, 48);
  ASSERT_EQ(video.frames.size(), 40u);
  // The cloud is drawn: its dense centre is bright (limited range: 16 is black, 235 white), far
  // brighter than the sparse outskirts in the corner.
  const testing::YuvFrame& first = video.frames.front();
  EXPECT_GT(first.luma(32, 24), 128);
  EXPECT_LT(first.luma(0, 0) + 50, first.luma(32, 24));
}

TEST(RendererBench, TemporaryMovieIsDeleted) {
  const RenderBenchResult result = bench_render(2000, 64, 48, 3);
  EXPECT_EQ(result.frames, 3);
  EXPECT_EQ(result.width, 64);
  EXPECT_EQ(result.height, 48);
  const std::string prefix = "sphlab-bench-" + std::to_string(::getpid());
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::temp_directory_path())) {
    EXPECT_EQ(entry.path().filename().string().find(prefix), std::string::npos) << entry.path();
  }
}

TEST(RendererBench, ColumnDensityModeWithoutEncoding) {
  RenderBenchOptions options;
  options.particles = 3000;
  options.width = 64;
  options.height = 48;
  options.frames = 3;
  options.mode = ColourMode::column_density;
  options.encode = false;
  const RenderBenchResult result = bench_render(options);
  EXPECT_EQ(result.mode, ColourMode::column_density);
  EXPECT_EQ(result.frames, 3);
  expect_rates_of_the_same_frames(result);
  EXPECT_EQ(result.encode_fps, 0);  // nothing was encoded, so no rate is made up
}

}  // namespace
}  // namespace sphlab::render
