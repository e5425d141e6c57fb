#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>
#include <thread>

#include "render/particle_renderer.hpp"

namespace sphlab::render {
namespace {

// A small square picture keeps each draw cheap; the camera sits at z = 1 looking at the origin.
constexpr int kSize = 64;
constexpr double kCentre = kSize / 2.0;

double focal_px(const Camera& camera) {
  return (kSize / 2.0) / std::tan(camera.vertical_fov_deg * std::numbers::pi / 360.0);
}

// Smoothing length giving a sprite of `diameter_px` at the camera's target (depth 1).
float smoothing_for_diameter(double diameter_px) {
  return static_cast<float>(diameter_px / focal_px(Camera{}));
}

RenderSettings small_settings() {
  RenderSettings settings;
  settings.width = kSize;
  settings.height = kSize;
  settings.background = {0.1f, 0.2f, 0.3f};
  settings.colour = {ColourMap::hot, 1.0, 100.0, true};
  return settings;
}

void add_particle(FrameView& frame, std::array<float, 3> position, float h, float scalar) {
  frame.position.insert(frame.position.end(), position.begin(), position.end());
  frame.smoothing_length.push_back(h);
  frame.scalar.push_back(scalar);
}

std::array<int, 3> to_bytes(const std::array<float, 3>& colour) {
  return {static_cast<int>(std::lround(colour[0] * 255)),
          static_cast<int>(std::lround(colour[1] * 255)),
          static_cast<int>(std::lround(colour[2] * 255))};
}

// True if the pixel's RGB is within `tolerance` of `expected` on every channel.
::testing::AssertionResult pixel_near(const Image& image, int x, int y,
                                      const std::array<int, 3>& expected, int tolerance) {
  const auto p = image.pixel(x, y);
  for (int c = 0; c < 3; ++c) {
    if (std::abs(p[c] - expected[c]) > tolerance) {
      return ::testing::AssertionFailure()
             << "pixel (" << x << ", " << y << ") is (" << int(p[0]) << ", " << int(p[1]) << ", "
             << int(p[2]) << "), expected (" << expected[0] << ", " << expected[1] << ", "
             << expected[2] << ") +- " << tolerance;
    }
  }
  return ::testing::AssertionSuccess();
}

int brightness(const Image& image, int x, int y) {
  const auto p = image.pixel(x, y);
  return p[0] + p[1] + p[2];
}

// Pixels along row y that differ from the background.
int lit_width(const Image& image, int y, const std::array<int, 3>& background) {
  int lit = 0;
  for (int x = 0; x < image.width; ++x) lit += pixel_near(image, x, y, background, 1) ? 0 : 1;
  return lit;
}

// 8-bit output of a float colour may round either way.
constexpr int kRounding = 1;

TEST(ParticleRenderer, SingleSpriteIsCentred) {
  ParticleRenderer renderer(kSize, kSize);
  FrameView frame;
  add_particle(frame, {0, 0, 0}, smoothing_for_diameter(8), 100);
  const RenderSettings settings = small_settings();
  const Image image = renderer.draw(frame, settings);
  ASSERT_EQ(image.width, kSize);
  ASSERT_EQ(image.height, kSize);

  int best_x = 0, best_y = 0;
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      if (brightness(image, x, y) > brightness(image, best_x, best_y)) best_x = x, best_y = y;
    }
  }
  // Pixel centres sit at +0.5; the image centre lies between four pixels.
  EXPECT_LE(std::hypot(best_x + 0.5 - kCentre, best_y + 0.5 - kCentre), 1.0);

  const std::array<int, 3> background = to_bytes(settings.background);
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const auto p = image.pixel(x, y);
      const auto mirrored_x = image.pixel(kSize - 1 - x, y);
      const auto mirrored_y = image.pixel(x, kSize - 1 - y);
      for (int c = 0; c < 3; ++c) {
        // The sprite's float coordinates may round to 8 bits differently on either side.
        EXPECT_NEAR(p[c], mirrored_x[c], kRounding) << "x mirror of (" << x << ", " << y << ")";
        EXPECT_NEAR(p[c], mirrored_y[c], kRounding) << "y mirror of (" << x << ", " << y << ")";
      }
      EXPECT_EQ(p[3], 255) << "alpha at (" << x << ", " << y << ")";
      // Beyond the 4 px radius (plus a pixel for the pixel's own extent) is background.
      if (std::hypot(x + 0.5 - kCentre, y + 0.5 - kCentre) > 5.0) {
        EXPECT_TRUE(pixel_near(image, x, y, background, kRounding));
      }
    }
  }
}

TEST(ParticleRenderer, WorldUpIsImageTopAndWorldRightIsImageRight) {
  ParticleRenderer renderer(kSize, kSize);
  RenderSettings settings = small_settings();
  settings.background = {0, 0, 0};
  FrameView frame;
  add_particle(frame, {0.2f, 0.1f, 0}, smoothing_for_diameter(6), 100);
  const Image image = renderer.draw(frame, settings);
  // The camera looks down -z with +y up, so +x is to the right and +y towards row 0.
  const int x = static_cast<int>(kCentre + 0.2 * focal_px(frame.camera));
  const int y = static_cast<int>(kCentre - 0.1 * focal_px(frame.camera));
  EXPECT_GT(brightness(image, x, y), 3 * 200);
  EXPECT_EQ(brightness(image, kSize - 1 - x, y), 0);
  EXPECT_EQ(brightness(image, x, kSize - 1 - y), 0);
}

TEST(ParticleRenderer, SpriteDiameterFollowsProjectedSmoothingLength) {
  ParticleRenderer renderer(kSize, kSize);
  RenderSettings settings = small_settings();
  const std::array<int, 3> background = to_bytes(settings.background);
  const int row = kSize / 2;
  FrameView frame;
  add_particle(frame, {0, 0, 0}, smoothing_for_diameter(10), 100);
  // The sprite's rim has zero weight, so the lit span is the diameter to within a pixel.
  EXPECT_NEAR(lit_width(renderer.draw(frame, settings), row, background), 10, 1);

  settings.sprite_scale = 0.6;
  EXPECT_NEAR(lit_width(renderer.draw(frame, settings), row, background), 6, 1);

  // Twice as far away, half the size.
  settings.sprite_scale = 1;
  frame.position = {0, 0, -1};
  EXPECT_NEAR(lit_width(renderer.draw(frame, settings), row, background), 5, 1);
}

TEST(ParticleRenderer, LargeSpriteDrawnAtHalfResolutionStaysRoundAndCentred) {
  ParticleRenderer renderer(kSize, kSize);
  const RenderSettings settings = small_settings();
  FrameView frame;
  // 12 px across: radius 6 is over kMaxSplatRadiusPx, so it is splatted at half resolution.
  add_particle(frame, {0, 0, 0}, smoothing_for_diameter(12), 100);
  const Image image = renderer.draw(frame, settings);
  const std::array<int, 3> background = to_bytes(settings.background);
  // Bilinear upsampling spreads the rim by at most one coarse (two fine) pixel.
  EXPECT_NEAR(lit_width(image, kSize / 2, background), 12, 2);
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const auto p = image.pixel(x, y);
      const auto mirrored = image.pixel(kSize - 1 - x, kSize - 1 - y);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[c], mirrored[c], kRounding);
      if (std::hypot(x + 0.5 - kCentre, y + 0.5 - kCentre) > 6.0 + 2.0 + 1.0) {
        EXPECT_TRUE(pixel_near(image, x, y, background, kRounding));
      }
    }
  }
}

TEST(ParticleRenderer, SpriteDiameterIsClampedToSettings) {
  ParticleRenderer renderer(kSize, kSize);
  RenderSettings settings = small_settings();
  settings.min_sprite_px = 4;
  settings.max_sprite_px = 8;
  const std::array<int, 3> background = to_bytes(settings.background);
  FrameView tiny, huge;
  add_particle(tiny, {0, 0, 0}, smoothing_for_diameter(0.5), 100);
  add_particle(huge, {0, 0, 0}, smoothing_for_diameter(40), 100);
  // Within a pixel, as above.
  EXPECT_NEAR(lit_width(renderer.draw(tiny, settings), kSize / 2, background), 4, 1);
  EXPECT_NEAR(lit_width(renderer.draw(huge, settings), kSize / 2, background), 8, 1);
}

const char* name_of(ColourMap map) {
  switch (map) {
    case ColourMap::hot:
      return "hot";
    case ColourMap::viridis:
      return "viridis";
    case ColourMap::inferno:
      return "inferno";
  }
  return "?";
}

// The maps' published end colours, not derived from render/'s own tables.
std::array<int, 3> published_first(ColourMap map) {
  return map == ColourMap::hot       ? std::array{0, 0, 0}
         : map == ColourMap::viridis ? std::array{0x44, 0x01, 0x54}
                                     : std::array{0x00, 0x00, 0x04};
}
std::array<int, 3> published_last(ColourMap map) {
  return map == ColourMap::hot       ? std::array{255, 255, 255}
         : map == ColourMap::viridis ? std::array{0xfd, 0xe7, 0x25}
                                     : std::array{0xfc, 0xff, 0xa4};
}

}  // namespace

// Names the parameter in test output instead of dumping its bytes.
void PrintTo(ColourMap map, std::ostream* out) {
  *out << name_of(map);
}

namespace {

class ColourMapEnds : public ::testing::TestWithParam<ColourMap> {};

TEST_P(ColourMapEnds, AppearInRenderedPixels) {
  ParticleRenderer renderer(kSize, kSize);
  RenderSettings settings = small_settings();
  settings.colour.map = GetParam();
  settings.background = {0.5f, 0.5f, 0.5f};  // neither end of either map
  // Deep stacks of particles make the stack centres fully opaque, so they show the map's
  // colour itself rather than a blend with the background.
  FrameView frame;
  const float h = smoothing_for_diameter(10);
  for (int i = 0; i < 20; ++i) {
    add_particle(frame, {-0.2f, 0, 0}, h, static_cast<float>(settings.colour.min));
    add_particle(frame, {0.2f, 0, 0}, h, static_cast<float>(settings.colour.max));
  }
  const Image image = renderer.draw(frame, settings);
  const double offset_px = 0.2 * focal_px(frame.camera);
  const int low_x = static_cast<int>(kCentre - offset_px);
  const int high_x = static_cast<int>(kCentre + offset_px);

  EXPECT_TRUE(pixel_near(image, low_x, kSize / 2, published_first(GetParam()), kRounding));
  EXPECT_TRUE(pixel_near(image, high_x, kSize / 2, published_last(GetParam()), kRounding));
}

INSTANTIATE_TEST_SUITE_P(ParticleRenderer, ColourMapEnds,
                         ::testing::Values(ColourMap::hot, ColourMap::viridis, ColourMap::inferno),
                         [](const auto& info) { return std::string(name_of(info.param)); });

TEST(ParticleRenderer, ColouringByBodyUsesTheBodyColours) {
  ParticleRenderer renderer(kSize, kSize);
  RenderSettings settings = small_settings();
  settings.colour_by = ColourBy::body;
  FrameView frame;
  frame.body_colours = {{1, 0, 0}, {0.2f, 0.4f, 1.0f}};
  // Deep stacks, as above, so the centres are opaque; the scalars would map to white.
  const float h = smoothing_for_diameter(8);
  for (int i = 0; i < 20; ++i) {
    add_particle(frame, {-0.2f, 0, 0}, h, 100);
    frame.body.push_back(0);
    add_particle(frame, {0.2f, 0, 0}, h, 100);
    frame.body.push_back(1);
  }
  const Image image = renderer.draw(frame, settings);
  const double offset_px = 0.2 * focal_px(frame.camera);
  EXPECT_TRUE(pixel_near(image, static_cast<int>(kCentre - offset_px), kSize / 2,
                         to_bytes(frame.body_colours[0]), kRounding));
  EXPECT_TRUE(pixel_near(image, static_cast<int>(kCentre + offset_px), kSize / 2,
                         to_bytes(frame.body_colours[1]), kRounding));

  frame.body.back() = 2;  // no colour for body 2
  EXPECT_THROW(renderer.draw(frame, settings), std::invalid_argument);
}

TEST(ParticleRenderer, DenseStackKeepsItsColourInsteadOfSaturating) {
  ParticleRenderer renderer(kSize, kSize);
  RenderSettings settings = small_settings();
  settings.background = {0, 0, 0};
  // t = 0.5 on the hot map is orange (1, 0.5, 0); plain additive 8-bit blending of thousands
  // of these would clip to yellow or white.
  FrameView frame;
  for (int i = 0; i < 5000; ++i) add_particle(frame, {0, 0, 0}, smoothing_for_diameter(10), 10);
  const Image image = renderer.draw(frame, settings);
  // Orange within 8-bit rounding.
  EXPECT_TRUE(pixel_near(image, kSize / 2, kSize / 2, {255, 128, 0}, kRounding));
}

TEST(ParticleRenderer, FaintRimsOfManySpritesAddUp) {
  ParticleRenderer renderer(kSize, kSize);
  RenderSettings settings = small_settings();
  settings.background = {0, 0, 0};
  settings.exposure = 0.01;  // one sprite alone barely registers at this exposure
  FrameView one, many;
  add_particle(one, {0, 0, 0}, smoothing_for_diameter(10), 100);
  for (int i = 0; i < 1000; ++i) add_particle(many, {0, 0, 0}, smoothing_for_diameter(10), 100);
  const int centre = kSize / 2;
  const int lone = brightness(renderer.draw(one, settings), centre, centre);
  const int summed = brightness(renderer.draw(many, settings), centre, centre);
  // 1 - exp(-0.01) of white is 2.5 of 255 per channel; 1000 of them make 1 - exp(-10).
  EXPECT_LE(lone, 3 * 3);
  EXPECT_GE(summed, 3 * 254);
}

TEST(ParticleRenderer, ParticlesBehindTheCameraAreNotDrawn) {
  ParticleRenderer renderer(kSize, kSize);
  const RenderSettings settings = small_settings();
  FrameView frame;
  add_particle(frame, {0, 0, 2}, smoothing_for_diameter(10), 100);  // behind, on the axis
  add_particle(frame, {0, 0, 1}, smoothing_for_diameter(10), 100);  // at the camera itself
  const Image image = renderer.draw(frame, settings);
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      ASSERT_TRUE(pixel_near(image, x, y, to_bytes(settings.background), kRounding));
    }
  }
}

struct DiscMeasure {
  double area_px = 0;
  double centre_x = 0, centre_y = 0;
};

// Pixels where the marker's red dominates (coverage above one half), with their centroid.
DiscMeasure measure_red_disc(const Image& image) {
  DiscMeasure disc;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      if (image.pixel(x, y)[0] > 127) {
        disc.area_px += 1;
        disc.centre_x += x + 0.5;
        disc.centre_y += y + 0.5;
      }
    }
  }
  disc.centre_x /= disc.area_px;
  disc.centre_y /= disc.area_px;
  return disc;
}

TEST(ParticleRenderer, MarkerIsADiscOfItsProjectedRadius) {
  ParticleRenderer renderer(kSize, kSize);
  RenderSettings settings = small_settings();
  settings.background = {0, 0, 0};
  FrameView frame;
  const double radius_px = 10;
  frame.markers.push_back(Marker{{0, 0, 0}, radius_px / focal_px(frame.camera), {1, 0, 0}});
  const Image image = renderer.draw(frame, settings);
  const DiscMeasure disc = measure_red_disc(image);
  // A digitised disc's area matches pi r^2 to within its rim pixels: half a pixel of radius.
  EXPECT_NEAR(std::sqrt(disc.area_px / std::numbers::pi), radius_px, 0.5);
  // The rim digitises symmetrically, so the centroid sits on the centre to a fraction of a pixel.
  EXPECT_NEAR(disc.centre_x, kCentre, 0.25);
  EXPECT_NEAR(disc.centre_y, kCentre, 0.25);
  // Blending the anti-aliased rim must leave the picture opaque.
  for (std::size_t i = 3; i < image.rgba.size(); i += 4) ASSERT_EQ(image.rgba[i], 255) << i / 4;
}

TEST(ParticleRenderer, DistantMarkerStaysAtLeastFourPixelsInRadius) {
  ParticleRenderer renderer(kSize, kSize);
  RenderSettings settings = small_settings();
  settings.background = {0, 0, 0};
  FrameView frame;
  frame.markers.push_back(Marker{{0, 0, 0}, 1e-6, {1, 0, 0}});
  const DiscMeasure disc = measure_red_disc(renderer.draw(frame, settings));
  // Half a pixel of radius, as above.
  EXPECT_NEAR(std::sqrt(disc.area_px / std::numbers::pi), 4.0, 0.5);
}

TEST(ParticleRenderer, StarMarkerIsAWhiteCoreInAFadingHalo) {
  ParticleRenderer renderer(kSize, kSize);
  RenderSettings settings = small_settings();
  settings.background = {0, 0, 0};
  FrameView frame;
  Marker star{{0, 0, 0}, 0, {0, 0, 1}};
  star.glow = true;
  frame.markers.push_back(star);
  const Image image = renderer.draw(frame, settings);
  auto blue = [&](int x, int y) { return image.rgba[4 * (y * image.width + x) + 2]; };
  auto red = [&](int x, int y) { return image.rgba[4 * (y * image.width + x)]; };
  const int c = kSize / 2;
  // The core (six pixels: 1.5 times a plain marker's least radius) is white, not the colour.
  EXPECT_GE(red(c, c), 250);
  EXPECT_GE(blue(c, c), 250);
  // The halo is the colour, fading outwards as 0.8 exp(-((r - 6) / 6)^2), r from the centre
  // (a pixel corner) to the pixel's centre; nothing past four core radii. Within 2 of 255 for
  // the 8-bit rounding and llvmpipe's interpolation.
  EXPECT_LT(red(c + 12, c), 10);
  const double r = std::hypot(12.5, 0.5);
  EXPECT_NEAR(blue(c + 12, c), 255 * 0.8 * std::exp(-std::pow((r - 6) / 6, 2)), 2);
  EXPECT_GT(blue(c + 12, c), blue(c + 18, c));
  EXPECT_EQ(blue(c + 26, c), 0);
}

TEST(ParticleRenderer, MarkerIsDrawnOverParticles) {
  ParticleRenderer renderer(kSize, kSize);
  RenderSettings settings = small_settings();
  FrameView frame;
  for (int i = 0; i < 50; ++i) add_particle(frame, {0, 0, 0}, smoothing_for_diameter(12), 100);
  frame.markers.push_back(Marker{{0, 0, 0}, 5 / focal_px(frame.camera), {0, 0, 1}});
  // Opaque blue at the centre: the marker replaces, not adds to, the white gas.
  EXPECT_TRUE(
      pixel_near(renderer.draw(frame, settings), kSize / 2, kSize / 2, {0, 0, 255}, kRounding));
}

TEST(ParticleRenderer, MismatchedInputIsRefused) {
  ParticleRenderer renderer(kSize, kSize);
  FrameView frame;
  add_particle(frame, {0, 0, 0}, 0.1f, 1);
  frame.scalar.push_back(2);  // one scalar too many
  EXPECT_THROW(renderer.draw(frame, small_settings()), std::invalid_argument);

  RenderSettings wrong_size = small_settings();
  wrong_size.width = 2 * kSize;
  EXPECT_THROW(renderer.draw(FrameView{}, wrong_size), std::invalid_argument);
}

TEST(ParticleRenderer, DrawOnAnotherThreadIsRefused) {
  ParticleRenderer renderer(kSize, kSize);
  bool refused = false;
  std::thread other([&] {
    try {
      renderer.draw(FrameView{}, small_settings());
    } catch (const std::logic_error&) {
      refused = true;
    }
  });
  other.join();
  EXPECT_TRUE(refused);
}

TEST(ParticleRenderer, ReportsItsDrawTime) {
  ParticleRenderer renderer(kSize, kSize);
  renderer.draw(FrameView{}, small_settings());
  EXPECT_GT(renderer.last_draw_seconds(), 0.0);
}

}  // namespace
}  // namespace sphlab::render
