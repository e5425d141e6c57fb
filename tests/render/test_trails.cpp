#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "media_readers.hpp"
#include "render/movie_pipeline.hpp"
#include "render/particle_renderer.hpp"
#include "render/trails.hpp"
#include "scratch_folder.hpp"

namespace sphlab::render {
namespace {

constexpr int kSize = 96;

double focal_px() {
  return (kSize / 2.0) / std::tan(Camera{}.vertical_fov_deg * std::numbers::pi / 360.0);
}

RenderSettings trail_settings() {
  RenderSettings settings;
  settings.width = kSize;
  settings.height = kSize;
  settings.trail_frames = 2;
  settings.trail_opacity = 1;
  settings.colour_by = ColourBy::body;
  settings.min_sprite_px = settings.max_sprite_px = 2;  // tiny sprites, far from the test line
  return settings;
}

FrameView particle_at(float x, float y) {
  FrameView frame;
  frame.position = {x, y, 0};
  frame.smoothing_length = {1e-3f};
  frame.scalar = {1};
  frame.body = {0};
  frame.id = {7};
  frame.body_colours = {{1, 1, 1}};
  return frame;
}

bool lit(const Image& image, int x, int y) {
  return image.pixel(x, y)[0] > 64;
}

TEST(Trails, StraightMotionLeavesALineBetweenOldAndNewPositions) {
  ParticleRenderer renderer(kSize, kSize);
  TrailHistory history(2);
  const FrameView before = particle_at(-0.3f, 0.1f);
  const FrameView after = particle_at(0.3f, 0.1f);
  history.remember(before);
  const Image image = renderer.draw(after, trail_settings(), history);

  // The segment from (-0.3, 0.1) to (0.3, 0.1) is a row of the picture (world +y is up).
  const int row = static_cast<int>(kSize / 2.0 - 0.1 * focal_px());
  const int from = static_cast<int>(kSize / 2.0 - 0.3 * focal_px());
  const int to = static_cast<int>(kSize / 2.0 + 0.3 * focal_px());
  for (int x = from + 3; x <= to - 3; ++x) {
    // A one-pixel line may fall on either row next to its exact position.
    EXPECT_TRUE(lit(image, x, row) || lit(image, x, row - 1) || lit(image, x, row + 1)) << x;
  }
  // Nothing away from it.
  for (int x = 0; x < kSize; ++x) {
    EXPECT_FALSE(lit(image, x, row + 6)) << x;
    EXPECT_FALSE(lit(image, x, row - 6)) << x;
  }
  // Without trails, only the sprite at the new position shows.
  const Image plain = renderer.draw(after, trail_settings());
  EXPECT_FALSE(lit(plain, (from + to) / 2, row));
}

TEST(Trails, FadeWithAgeAndStopWhereTheParticleWasNotYet) {
  TrailHistory history(4);
  FrameView frame = particle_at(0, 0);
  history.remember(particle_at(-0.2f, 0));  // oldest
  history.remember(particle_at(-0.1f, 0));
  const ParticleColours colours(frame, trail_settings());
  std::vector<TrailVertex> vertices;
  history.segments(frame, colours, 0.9, 1, vertices);
  ASSERT_EQ(vertices.size(), 4u);  // two segments: now → −0.1 → −0.2
  const auto alpha = [](const TrailVertex& v) { return static_cast<int>(v.rgba >> 24); };
  EXPECT_EQ(alpha(vertices[0]), std::lround(0.9 * 255));
  EXPECT_EQ(alpha(vertices[2]), std::lround(0.6 * 255));  // one third of the opacity less
  EXPECT_FLOAT_EQ(vertices[3].position[0], -0.2f);

  FrameView newcomer = particle_at(0, 0);
  newcomer.id = {8};  // not in any remembered frame
  history.segments(newcomer, ParticleColours(newcomer, trail_settings()), 0.9, 1, vertices);
  EXPECT_TRUE(vertices.empty());
  history.segments(frame, colours, 0.9, 2, vertices);  // id 7 is not a multiple of 2
  EXPECT_TRUE(vertices.empty());
}

TEST(Trails, NeedIds) {
  TrailHistory history(3);
  FrameView frame = particle_at(0, 0);
  frame.id.clear();
  EXPECT_THROW(history.remember(frame), std::invalid_argument);
  ParticleRenderer renderer(kSize, kSize);
  EXPECT_THROW(renderer.draw(frame, trail_settings(), history), std::invalid_argument);
  EXPECT_THROW(TrailHistory(0), std::invalid_argument);
}

TEST(Trails, MoviePipelineDrawsThem) {
  const testing::ScratchFolder folder;
  MovieSettings settings;
  settings.render = trail_settings();
  settings.render.trail_frames = 3;
  settings.video.output = folder / "trails.mp4";
  settings.video.width = settings.video.height = kSize;
  settings.frame_folder = folder / "frames";
  {
    MoviePipeline pipeline(settings);
    for (int i = 0; i < 3; ++i) pipeline.submit(particle_at(-0.3f + 0.3f * i, 0));
    pipeline.finish();
  }
  const Image last = testing::read_png(folder / "frames" / "frame_00002.png");
  // The trail runs back from x = 0.3 through 0 to −0.3 along the middle row.
  const int row = kSize / 2;
  const int x = static_cast<int>(kSize / 2.0 - 0.15 * focal_px());
  EXPECT_TRUE(lit(last, x, row) || lit(last, x, row - 1));
}

}  // namespace
}  // namespace sphlab::render
