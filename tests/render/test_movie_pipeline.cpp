#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>
#include <string>

#include "media_readers.hpp"
#include "render/movie_pipeline.hpp"
#include "common/partial_file.hpp"
#include "common/stopwatch.hpp"
#include "scratch_folder.hpp"

namespace sphlab::render {
namespace {

constexpr int kWidth = 96;
constexpr int kHeight = 64;

MovieSettings small_movie(const std::filesystem::path& output) {
  MovieSettings settings;
  settings.render.width = kWidth;
  settings.render.height = kHeight;
  settings.video.output = output;
  settings.video.width = kWidth;
  settings.video.height = kHeight;
  settings.queue_capacity = 2;  // small, so submit() really has to wait
  return settings;
}

// Frame i shows one white marker whose x position grows with i.
FrameView frame_with_marker_at(int i, int frames) {
  FrameView frame;
  const double x = -0.4 + 0.8 * i / (frames - 1);
  frame.markers.push_back(Marker{{x, 0, 0}, 0.02, {1, 1, 1}});
  frame.time = i;
  return frame;
}

double marker_column(const Image& image) {
  double sum = 0, count = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.pixel(x, y)[0] > 127) sum += x, count += 1;
    }
  }
  return count > 0 ? sum / count : -1;
}

std::string frame_name(int i) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05d.png", i);
  return name;
}

TEST(MoviePipeline, DeliversEverySubmittedFrameInOrder) {
  const testing::ScratchFolder folder;
  MovieSettings settings = small_movie(folder / "movie.mp4");
  settings.frame_folder = folder / "frames";
  constexpr int kFrames = 12;
  {
    const Stopwatch wall;
    MoviePipeline pipeline(settings);
    for (int i = 0; i < kFrames; ++i) pipeline.submit(frame_with_marker_at(i, kFrames));
    pipeline.finish();
    const double elapsed = wall.seconds();
    const PipelineStats stats = pipeline.stats();
    EXPECT_EQ(stats.frames_done, static_cast<std::size_t>(kFrames));
    // One worker draws, saves and encodes each frame in turn: every stage took some time, and
    // together they took no longer than the pipeline ran (a stage counted twice would).
    EXPECT_GT(stats.render_seconds, 0);
    EXPECT_GT(stats.png_seconds, 0);
    EXPECT_GT(stats.encode_seconds, 0);
    EXPECT_LE(stats.render_seconds + stats.png_seconds + stats.encode_seconds, elapsed);
    // The worker's first draw compiles shaders while 12 frames are offered to a 2-frame queue,
    // so submit() must have waited, and only within the run.
    EXPECT_GT(stats.submit_blocked_seconds, 0);
    EXPECT_LE(stats.submit_blocked_seconds, elapsed);
  }

  EXPECT_EQ(testing::decode_video(settings.video.output).frames.size(),
            static_cast<std::size_t>(kFrames));
  double previous_column = -1;
  for (int i = 0; i < kFrames; ++i) {
    const Image image = testing::read_png(*settings.frame_folder / frame_name(i));
    const double column = marker_column(image);
    EXPECT_GT(column, previous_column) << "frame " << i << " is out of order";
    previous_column = column;
  }
  EXPECT_FALSE(std::filesystem::exists(*settings.frame_folder / frame_name(kFrames)));
}

TEST(MoviePipeline, PngTimeIsCountedOnlyWhenFramesAreSaved) {
  const testing::ScratchFolder folder;
  MovieSettings settings = small_movie(folder / "movie.mp4");
  MoviePipeline pipeline(settings);
  for (int i = 0; i < 3; ++i) pipeline.submit(frame_with_marker_at(i, 3));
  pipeline.finish();
  const PipelineStats stats = pipeline.stats();
  EXPECT_EQ(stats.frames_done, 3u);
  EXPECT_EQ(stats.png_seconds, 0);
  EXPECT_GT(stats.render_seconds, 0);
  EXPECT_EQ(folder.file_count(), 1u);  // the movie alone
}

TEST(MoviePipeline, DestroyedWithoutFinishLeavesNoMovie) {
  const testing::ScratchFolder folder;
  const MovieSettings settings = small_movie(folder / "movie.mp4");
  {
    MoviePipeline pipeline(settings);
    for (int i = 0; i < 6; ++i) pipeline.submit(frame_with_marker_at(i, 6));
  }
  EXPECT_EQ(folder.file_count(), 0u);
}

TEST(MoviePipeline, WorkerErrorIsRethrownToTheSubmitter) {
  const testing::ScratchFolder folder;
  MovieSettings settings = small_movie(folder / "movie.mp4");
  settings.frame_folder = folder / "frames";
  // A folder where frame 1's PNG must go makes the worker fail on its second frame.
  std::filesystem::create_directories(*settings.frame_folder / frame_name(1));
  MoviePipeline pipeline(settings);
  bool thrown = false;
  try {
    for (int i = 0; i < 50; ++i) pipeline.submit(frame_with_marker_at(i, 50));
    pipeline.finish();
  } catch (const std::runtime_error& error) {
    thrown = true;
    EXPECT_NE(std::string(error.what()).find(frame_name(1)), std::string::npos) << error.what();
  }
  EXPECT_TRUE(thrown);
  EXPECT_THROW(pipeline.finish(), std::runtime_error) << "the failure is reported again";
  EXPECT_FALSE(std::filesystem::exists(settings.video.output));
  EXPECT_FALSE(std::filesystem::exists(partial_path_for(settings.video.output)));
}

TEST(MoviePipeline, SetUpErrorsSurfaceFromTheConstructor) {
  const testing::ScratchFolder folder;
  EXPECT_THROW(MoviePipeline(small_movie(folder / "missing" / "movie.mp4")), std::runtime_error);

  MovieSettings mismatched = small_movie(folder / "movie.mp4");
  mismatched.video.width = 2 * kWidth;
  EXPECT_THROW(MoviePipeline{mismatched}, std::invalid_argument);
}

TEST(MoviePipeline, SubmitAfterFinishIsRefused) {
  const testing::ScratchFolder folder;
  MoviePipeline pipeline(small_movie(folder / "movie.mp4"));
  pipeline.finish();
  EXPECT_THROW(pipeline.submit(FrameView{}), std::logic_error);
}

}  // namespace
}  // namespace sphlab::render
