#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "render/colour_map.hpp"
#include "render/overlay.hpp"
#include "render/particle_renderer.hpp"

namespace sphlab::render {
namespace {

TEST(OverlayText, ElapsedTimeIsInUnitsThatFit) {
  EXPECT_EQ(format_elapsed_time(0), "t = 0 s");
  EXPECT_EQ(format_elapsed_time(42), "t = 42.0 s");
  EXPECT_EQ(format_elapsed_time(90), "t = 1.50 min");
  EXPECT_EQ(format_elapsed_time(2.35 * 3600), "t = 2.35 h");
  EXPECT_EQ(format_elapsed_time(12.3 * 86400), "t = 12.3 days");
  EXPECT_EQ(format_elapsed_time(250 * 86400), "t = 250 days");
  EXPECT_EQ(format_elapsed_time(3 * 365.25 * 86400), "t = 3.00 yr");
  EXPECT_EQ(format_elapsed_time(1.2e3 * 365.25 * 86400), "t = 1.20 kyr");
  EXPECT_EQ(format_elapsed_time(4.5e9 * 365.25 * 86400), "t = 4.50 Gyr");
  EXPECT_EQ(format_elapsed_time(9.999), "t = 10.0 s");  // rounding carries to the next figure
}

TEST(OverlayText, RoundLengthsAreOneTwoOrFiveInAFittingUnit) {
  const RoundLength km = round_length_at_most(2.3e7);
  EXPECT_DOUBLE_EQ(km.metres, 2e7);
  EXPECT_EQ(km.label, "20 000 km");
  EXPECT_EQ(round_length_at_most(5500).label, "5 km");
  EXPECT_EQ(round_length_at_most(420).label, "200 m");
  const RoundLength au = round_length_at_most(3.1e11);
  EXPECT_DOUBLE_EQ(au.metres, 2 * 1.495978707e11);
  EXPECT_EQ(au.label, "2 AU");
  EXPECT_EQ(round_length_at_most(0.3 * 1.495978707e11).label, "0.2 AU");
  EXPECT_EQ(round_length_at_most(1e17).label, "2 pc");
  EXPECT_EQ(round_length_at_most(0.0).label, "");
}

TEST(OverlayText, NumbersSwitchToPowersOfTenOutsideAReadableRange) {
  EXPECT_EQ(format_number(0), "0");
  EXPECT_EQ(format_number(2.5), "2.5");
  EXPECT_EQ(format_number(1500), "1500");
  EXPECT_EQ(format_number(25000), "25000");
  EXPECT_EQ(format_number(12345), "12300");
  EXPECT_EQ(format_number(2.5e5), "2.5×10⁵");
  EXPECT_EQ(format_number(1e-4), "10⁻⁴");
  EXPECT_EQ(format_number(9.999e6), "10⁷");
}

TEST(OverlayText, ColourBarTicksFollowTheScale) {
  const std::vector<ColourBarTick> decades = colour_bar_ticks(0.5, 2e4, true);
  ASSERT_EQ(decades.size(), 5u);  // 1, 10, 100, 1000, 10^4
  EXPECT_DOUBLE_EQ(decades.front().value, 1);
  EXPECT_EQ(decades.front().label, "10⁰");
  EXPECT_EQ(decades.back().label, "10⁴");

  const std::vector<ColourBarTick> narrow = colour_bar_ticks(1.5, 30, true);
  std::vector<double> values;
  for (const ColourBarTick& tick : narrow) values.push_back(tick.value);
  EXPECT_EQ(values, (std::vector<double>{2, 5, 10, 20}));

  const std::vector<ColourBarTick> linear = colour_bar_ticks(0, 1, false);
  ASSERT_EQ(linear.size(), 6u);  // steps of 0.2
  EXPECT_EQ(linear[1].label, "0.2");
  EXPECT_EQ(linear.back().label, "1");
}

// Overlays on an empty black frame, where anything lit is the overlay.
constexpr int kWidth = 640;
constexpr int kHeight = 360;

RenderSettings overlay_settings() {
  RenderSettings settings;
  settings.width = kWidth;
  settings.height = kHeight;
  return settings;
}

bool lit(const Image& image, int x, int y) {
  const auto p = image.pixel(x, y);
  return p[0] + p[1] + p[2] > 0;
}

int lit_in(const Image& image, const PixelRect& rect) {
  int count = 0;
  for (int y = std::max(rect.y, 0); y < std::min(rect.y + rect.height, image.height); ++y) {
    for (int x = std::max(rect.x, 0); x < std::min(rect.x + rect.width, image.width); ++x) {
      count += lit(image, x, y) ? 1 : 0;
    }
  }
  return count;
}

TEST(Overlay, TimeLabelAppearsTopLeftAndNowhereElse) {
  ParticleRenderer renderer(kWidth, kHeight);
  RenderSettings settings = overlay_settings();
  settings.overlay.time_label = true;
  FrameView frame;
  frame.time = 2.35 * 3600;
  const Image image = renderer.draw(frame, settings);
  const OverlayLayout layout = overlay_layout(kWidth, kHeight);
  // The label's box, with room for the outline.
  const PixelRect label{0, 0, kWidth / 2, layout.margin + 2 * layout.text_px};
  EXPECT_GT(lit_in(image, label), 50);
  EXPECT_EQ(lit_in(image, PixelRect{0, 0, kWidth, kHeight}), lit_in(image, label));
}

TEST(Overlay, TitleAppearsTopCentre) {
  ParticleRenderer renderer(kWidth, kHeight);
  RenderSettings settings = overlay_settings();
  settings.overlay.title = "Roche limit";
  const Image image = renderer.draw(FrameView{}, settings);
  const OverlayLayout layout = overlay_layout(kWidth, kHeight);
  const int band = layout.margin + 2 * layout.title_px;
  const int left = lit_in(image, PixelRect{0, 0, kWidth / 2, band});
  const int right = lit_in(image, PixelRect{kWidth / 2, 0, kWidth / 2, band});
  EXPECT_GT(left + right, 100);
  // Centred: about as much ink either side of the middle.
  EXPECT_NEAR(left, right, 0.3 * (left + right));
  EXPECT_EQ(lit_in(image, PixelRect{0, band, kWidth, kHeight - band}), 0);
}

TEST(Overlay, ScaleBarIsTheRoundLengthAtTheTargetsDistance) {
  ParticleRenderer renderer(kWidth, kHeight);
  RenderSettings settings = overlay_settings();
  settings.overlay.scale_bar = true;
  FrameView frame;
  frame.camera.position = {0, 0, 3.7e7};  // 37 000 km from the target
  const Image image = renderer.draw(frame, settings);

  const OverlayLayout layout = overlay_layout(kWidth, kHeight);
  const double focal_px =
      (kHeight / 2.0) / std::tan(frame.camera.vertical_fov_deg * std::numbers::pi / 360.0);
  const double metres_per_px = 3.7e7 / focal_px;
  const RoundLength length = round_length_at_most(layout.scale_bar_max_px * metres_per_px);
  // The bar's middle row: white from its left end for its length.
  const int row = layout.scale_bar_bottom - layout.scale_bar_thickness / 2;
  int white = 0;
  for (int x = 0; x < kWidth; ++x) white += image.pixel(x, row)[0] == 255 ? 1 : 0;
  // The brief's one pixel: the bar's length is rounded to whole pixels.
  EXPECT_NEAR(white, length.metres / metres_per_px, 1.0);
  EXPECT_TRUE(lit(image, layout.scale_bar_left, row));
  // Its label sits above it.
  EXPECT_GT(
      lit_in(image, PixelRect{layout.scale_bar_left, row - 2 * layout.text_px - 4,
                              static_cast<int>(length.metres / metres_per_px), 2 * layout.text_px}),
      30);
}

TEST(Overlay, ColourBarShowsTheMapWithTicksAndLabel) {
  ParticleRenderer renderer(kWidth, kHeight);
  RenderSettings settings = overlay_settings();
  settings.overlay.colour_bar = true;
  settings.overlay.colour_quantity = "density";
  settings.overlay.colour_units = "kg/m³";
  settings.colour = {ColourMap::viridis, 1, 1e4, true};
  const Image image = renderer.draw(FrameView{}, settings);
  const PixelRect bar = overlay_layout(kWidth, kHeight).colour_bar;
  const int middle = bar.x + bar.width / 2;
  const auto top = image.pixel(middle, bar.y);
  const auto bottom = image.pixel(middle, bar.y + bar.height - 1);
  // viridis' published ends, within 8-bit rounding.
  EXPECT_NEAR(top[0], 0xfd, 1);
  EXPECT_NEAR(top[1], 0xe7, 1);
  EXPECT_NEAR(top[2], 0x25, 1);
  EXPECT_NEAR(bottom[0], 0x44, 1);
  EXPECT_NEAR(bottom[1], 0x01, 1);
  EXPECT_NEAR(bottom[2], 0x54, 1);
  // Tick labels to its left, the quantity above it.
  EXPECT_GT(lit_in(image, PixelRect{bar.x - kWidth / 6, bar.y, kWidth / 6 - 2, bar.height}), 100);
  EXPECT_GT(lit_in(image, PixelRect{bar.x - kWidth / 3, bar.y - bar.width * 3,
                                    kWidth / 3 + bar.width, bar.width * 3 - 2}),
            50);
}

TEST(Overlay, DashedCircleIsDrawnAtItsProjectedRadiusInAlternatingDashes) {
  ParticleRenderer renderer(kWidth, kHeight);
  const RenderSettings settings = overlay_settings();
  FrameView frame;
  const double focal_px =
      (kHeight / 2.0) / std::tan(frame.camera.vertical_fov_deg * std::numbers::pi / 360.0);
  const double radius_px = 120;
  // Facing the camera (which looks down -z), so it projects to a circle.
  frame.circles.push_back(DashedCircle{{0, 0, 0}, radius_px / focal_px, {0, 0, 1}, {1, 0.5f, 0}});
  const Image image = renderer.draw(frame, settings);

  // Walk the circle one pixel of arc at a time, counting lit stretches.
  const int samples = static_cast<int>(2 * std::numbers::pi * radius_px);
  int lit_samples = 0, dashes = 0;
  bool previous = false;
  for (int k = 0; k <= samples; ++k) {
    const double angle = 2 * std::numbers::pi * k / samples;
    const int x = static_cast<int>(kWidth / 2.0 + radius_px * std::cos(angle));
    const int y = static_cast<int>(kHeight / 2.0 - radius_px * std::sin(angle));
    const bool on = image.pixel(x, y)[0] > 128;  // the circle's orange, not just its dark edge
    lit_samples += on ? 1 : 0;
    dashes += on && !previous ? 1 : 0;
    previous = on;
  }
  const OverlayLayout layout = overlay_layout(kWidth, kHeight);
  // Dashes and gaps of equal length: half the circle lit, one dash per two dash lengths (the
  // line's width and anti-aliased ends make dashes slightly longer than gaps).
  EXPECT_NEAR(static_cast<double>(lit_samples) / samples, 0.5, 0.12);
  EXPECT_NEAR(dashes, 2 * std::numbers::pi * radius_px / (2 * layout.dash_px), 2);
  // Nothing well inside or outside the ring.
  EXPECT_EQ(lit_in(image, PixelRect{kWidth / 2 - 60, kHeight / 2 - 60, 120, 120}), 0);
  EXPECT_FALSE(lit(image, 5, 5));
}

// A circle a million times the view (the Roche limit of a moon of almost no density): only the
// arc across the picture is dashed. Dashing every chord of it, millions of pixels each, took
// hours and hung a run at its end; with the TIMEOUT of the unit label this fails fast instead.
TEST(Overlay, AHugeDashedCircleIsDashedOnlyWhereItCrossesThePicture) {
  ParticleRenderer renderer(kWidth, kHeight);
  const RenderSettings settings = overlay_settings();
  FrameView frame;
  const double radius = 1e6 * frame.camera.position[2];
  // Centred so that its rim passes through the middle of the view.
  frame.circles.push_back(DashedCircle{{radius, 0, 0}, radius, {0, 0, 1}, {1, 0.5f, 0}});
  const Image image = renderer.draw(frame, settings);
  int lit_column = 0;
  for (int y = 0; y < kHeight; ++y) lit_column += image.pixel(kWidth / 2, y)[0] > 128 ? 1 : 0;
  // The rim is a near-vertical line through the centre, dashed: about half of it lit.
  EXPECT_NEAR(static_cast<double>(lit_column) / kHeight, 0.5, 0.15);
}

TEST(Overlay, MissingFontIsNamedInTheError) {
  ParticleRenderer renderer(kWidth, kHeight);
  RenderSettings settings = overlay_settings();
  settings.overlay.time_label = true;
  settings.overlay.font_path = "/nonexistent/NoSuchFont.ttf";
  try {
    renderer.draw(FrameView{}, settings);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/NoSuchFont.ttf"), std::string::npos)
        << error.what();
  }
}

TEST(Overlay, LayoutScalesWithHeight) {
  const OverlayLayout small = overlay_layout(1280, 720);
  const OverlayLayout large = overlay_layout(1920, 1080);
  // Same proportions, within the rounding of each size to whole pixels.
  EXPECT_NEAR(large.text_px, 1.5 * small.text_px, 1);
  EXPECT_NEAR(large.colour_bar.height, 1.5 * small.colour_bar.height, 1);
  EXPECT_NEAR(large.margin, 1.5 * small.margin, 1);
  EXPECT_EQ(large.colour_bar.x + large.colour_bar.width + large.margin, 1920);
}

}  // namespace
}  // namespace sphlab::render
