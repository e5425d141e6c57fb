#include "render/overlay.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>

#include "common/constants.hpp"
#include "render/colour_map.hpp"
#include "render/text_renderer.hpp"
#include "render/vec3.hpp"

namespace sphlab::render {
namespace {

constexpr std::array<float, 3> kWhite{1, 1, 1};
constexpr std::array<float, 3> kBlack{0, 0, 0};
// Dark edges around bars and lines, so they read on light and dark gas alike.
constexpr float kEdgeOpacity = 0.85f;

std::string printf_string(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// 1 <= value: three significant figures ("2.35", "12.3", "123", "1234").
std::string three_figures(double value) {
  for (const auto& [below, format] : {std::pair{10.0, "%.2f"}, std::pair{100.0, "%.1f"}}) {
    const std::string text = printf_string(format, value);
    if (std::stod(text) < below) return text;
  }
  return printf_string("%.0f", value);
}

// A whole number with its digits in groups of three if it has five or more ("20 000").
std::string grouped(double whole) {
  const std::string digits = printf_string("%.0f", whole);
  if (digits.size() < 5) return digits;
  std::string out;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0) out += ' ';
    out += digits[i];
  }
  return out;
}

std::string superscript(int exponent) {
  static constexpr const char* kDigits[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string out = exponent < 0 ? "⁻" : "";
  for (const char digit : std::to_string(std::abs(exponent))) out += kDigits[digit - '0'];
  return out;
}

// "2.5" rather than "2.50", "3" rather than "3.00".
std::string trimmed(std::string text) {
  if (text.find('.') == std::string::npos) return text;
  while (text.back() == '0') text.pop_back();
  if (text.back() == '.') text.pop_back();
  return text;
}

// Screen position (row 0 at the top) of a world point, or nothing behind the camera.
struct ScreenPoint {
  double x = 0, y = 0;
  bool visible = false;
};

ScreenPoint to_screen(const Vec3& p, const CameraProjection& projection, int width, int height) {
  const std::array<float, 16>& m = projection.view;
  const double eye_x = m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12];
  const double eye_y = m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13];
  const double depth = -(m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14]);
  if (!(depth > 0)) return {};
  const double px_per_metre = projection.focal_px / depth;
  return {width / 2.0 + eye_x * px_per_metre, height / 2.0 - eye_y * px_per_metre, true};
}

// Coverage of thick anti-aliased lines within a region of the picture, combined by maximum so
// joints are not drawn twice, then laid over it in one go: a dark edge one pixel wider on each
// side, then the colour.
class LineCanvas {
 public:
  explicit LineCanvas(const PixelRect& region)
      : region_(region),
        line_(static_cast<std::size_t>(region.width) * static_cast<std::size_t>(region.height)),
        edge_(line_.size()) {}

  void segment(double x0, double y0, double x1, double y1, double line_width) {
    const double half = line_width / 2 + 1;  // the edge's half width
    const int left = std::max(region_.x, static_cast<int>(std::floor(std::min(x0, x1) - half)));
    const int right = std::min(region_.x + region_.width - 1,
                               static_cast<int>(std::ceil(std::max(x0, x1) + half)));
    const int top = std::max(region_.y, static_cast<int>(std::floor(std::min(y0, y1) - half)));
    const int bottom = std::min(region_.y + region_.height - 1,
                                static_cast<int>(std::ceil(std::max(y0, y1) + half)));
    const double dx = x1 - x0, dy = y1 - y0;
    const double length2 = dx * dx + dy * dy;
    for (int y = top; y <= bottom; ++y) {
      for (int x = left; x <= right; ++x) {
        const double px = x + 0.5 - x0, py = y + 0.5 - y0;
        const double along = length2 > 0 ? std::clamp((px * dx + py * dy) / length2, 0.0, 1.0) : 0;
        const double distance = std::hypot(px - along * dx, py - along * dy);
        const auto coverage = [&](double half_width) {
          return static_cast<float>(std::clamp(half_width + 0.5 - distance, 0.0, 1.0));
        };
        const std::size_t i = index(x, y);
        line_[i] = std::max(line_[i], coverage(line_width / 2));
        edge_[i] = std::max(edge_[i], coverage(half));
      }
    }
  }

  void lay_over(Image& image, const std::array<float, 3>& colour) const {
    for (int y = region_.y; y < region_.y + region_.height; ++y) {
      for (int x = region_.x; x < region_.x + region_.width; ++x) {
        const std::size_t i = index(x, y);
        if (edge_[i] <= 0) continue;
        blend_pixel(image, x, y, kBlack, kEdgeOpacity * edge_[i]);
        blend_pixel(image, x, y, colour, line_[i]);
      }
    }
  }

 private:
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y - region_.y) * static_cast<std::size_t>(region_.width) +
           static_cast<std::size_t>(x - region_.x);
  }

  PixelRect region_;
  std::vector<float> line_, edge_;
};

// The fractions [enter, leave] of the segment from -> to inside the rectangle (Liang-Barsky);
// enter >= leave when it misses it.
std::pair<double, double> clip_to(const ScreenPoint& from, const ScreenPoint& to, double left,
                                  double right, double top, double bottom) {
  double enter = 0, leave = 1;
  const double dx = to.x - from.x, dy = to.y - from.y;
  const std::array<std::pair<double, double>, 4> sides{
      {{-dx, from.x - left}, {dx, right - from.x}, {-dy, from.y - top}, {dy, bottom - from.y}}};
  for (const auto& [p, q] : sides) {
    if (p == 0) {
      if (q < 0) return {1, 0};
      continue;
    }
    const double r = q / p;
    if (p < 0)
      enter = std::max(enter, r);
    else
      leave = std::min(leave, r);
  }
  return {enter, leave};
}

void draw_dashed_circle(Image& image, const DashedCircle& circle,
                        const CameraProjection& projection, const OverlayLayout& layout) {
  const double normal_length = length(circle.normal);
  if (!(circle.radius > 0 && normal_length > 0)) return;
  const Vec3 normal = scaled(circle.normal, 1 / normal_length);
  // Two unit vectors spanning the circle's plane.
  const Vec3 u = perpendicular(normal);
  const Vec3 v = cross(normal, u);

  // Enough points that each chord is about two pixels long at the centre's distance.
  const double depth = projection.depth_of(circle.centre);
  const double radius_px = depth > 0 ? circle.radius * projection.focal_px / depth : 0;
  const int count = std::clamp(static_cast<int>(std::numbers::pi * radius_px), 64, 8192);
  std::vector<ScreenPoint> points;
  double left = image.width, right = 0, top = image.height, bottom = 0;
  for (int k = 0; k <= count; ++k) {
    const double angle = 2 * std::numbers::pi * k / count;
    Vec3 point = circle.centre;
    for (std::size_t c = 0; c < 3; ++c) {
      point[c] += circle.radius * (std::cos(angle) * u[c] + std::sin(angle) * v[c]);
    }
    points.push_back(to_screen(point, projection, image.width, image.height));
    if (points.back().visible) {
      left = std::min(left, points.back().x), right = std::max(right, points.back().x);
      top = std::min(top, points.back().y), bottom = std::max(bottom, points.back().y);
    }
  }
  const double reach = layout.line_width / 2.0 + 2;
  const int x0 = std::max(0, static_cast<int>(std::floor(left - reach)));
  const int x1 = std::min(image.width, static_cast<int>(std::ceil(right + reach)) + 1);
  const int y0 = std::max(0, static_cast<int>(std::floor(top - reach)));
  const int y1 = std::min(image.height, static_cast<int>(std::ceil(bottom + reach)) + 1);
  if (x0 >= x1 || y0 >= y1) return;

  LineCanvas canvas(PixelRect{x0, y0, x1 - x0, y1 - y0});
  // Along the screen arc, each period of two dash lengths draws one dash, shortened by half the
  // line width at either end so its round caps make it as long as the gap after it.
  const double dash = layout.dash_px;
  const double period = 2 * dash;
  const double cap = std::min(layout.line_width / 2.0, dash / 4);
  const std::array<double, 3> boundaries{cap, dash - cap, period + cap};
  double arc = 0;  // screen distance travelled along the circle
  for (std::size_t k = 1; k < points.size(); ++k) {
    const ScreenPoint& from = points[k - 1];
    const ScreenPoint& to = points[k];
    if (!from.visible || !to.visible) continue;
    const double length = std::hypot(to.x - from.x, to.y - from.y);
    // Walk only the part of the chord over the canvas: a circle far larger than the view (a
    // Roche limit of a moon of almost no density) has chords millions of pixels long, and
    // dashing all of them would take hours. The dash phase carries on over the rest.
    const auto [enter, leave] = clip_to(from, to, x0 - reach, x1 + reach, y0 - reach, y1 + reach);
    if (enter >= leave) {
      arc += length;
      continue;
    }
    arc += enter * length;
    const double end = leave * length;
    for (double done = enter * length; done < end;) {
      const double phase = arc - std::floor(arc / period) * period;
      const double next =
          *std::find_if(boundaries.begin(), boundaries.end(), [&](double b) { return b > phase; });
      // At least a micro-pixel, so rounding at a boundary cannot stall the walk.
      const double step = std::min(end - done, std::max(next - phase, 1e-6));
      if (phase >= boundaries[0] && phase < boundaries[1]) {
        const double a = done / length, b = (done + step) / length;
        canvas.segment(from.x + a * (to.x - from.x), from.y + a * (to.y - from.y),
                       from.x + b * (to.x - from.x), from.y + b * (to.y - from.y),
                       layout.line_width);
      }
      done += step;
      arc += step;
    }
    arc += length - end;
  }
  canvas.lay_over(image, circle.colour);
}

// A filled rectangle with a one-pixel dark edge around it.
void draw_bar(Image& image, const PixelRect& rect, const std::array<float, 3>& colour) {
  for (int y = rect.y - 1; y <= rect.y + rect.height; ++y) {
    for (int x = rect.x - 1; x <= rect.x + rect.width; ++x) {
      const bool inside =
          x >= rect.x && x < rect.x + rect.width && y >= rect.y && y < rect.y + rect.height;
      if (inside) {
        blend_pixel(image, x, y, colour, 1);
      } else {
        blend_pixel(image, x, y, kBlack, kEdgeOpacity);
      }
    }
  }
}

}  // namespace

std::string format_elapsed_time(double seconds) {
  struct Unit {
    const char* name;
    double seconds;
  };
  using constants::year;
  static constexpr Unit kUnits[] = {
      {"s", 1},      {"min", 60},          {"h", 3600},          {"days", 86400},
      {"yr", year},  {"kyr", 1e3 * year},  {"Myr", 1e6 * year},  {"Gyr", 1e9 * year}};
  if (!(seconds > 0))
    return seconds == 0 ? "t = 0 s" : "t = " + printf_string("%.3g", seconds) + " s";
  const Unit* unit = &kUnits[0];
  for (const Unit& candidate : kUnits) {
    if (seconds >= candidate.seconds) unit = &candidate;
  }
  const double value = seconds / unit->seconds;
  const std::string number = value < 1 ? printf_string("%.3g", value) : three_figures(value);
  return "t = " + number + " " + unit->name;
}

RoundLength round_length_at_most(double max_metres) {
  if (!(max_metres > 0) || !std::isfinite(max_metres)) return {};
  struct Unit {
    const char* name;
    double metres;
    double from;  // used from this length up
  };
  static constexpr Unit kUnits[] = {{"m", 1, 0},
                                    {"km", 1e3, 1e3},
                                    {"AU", constants::AU, 0.1 * constants::AU},
                                    {"pc", constants::parsec, 0.1 * constants::parsec},
                                    {"kpc", 1e3 * constants::parsec, 1e3 * constants::parsec}};
  const Unit* unit = &kUnits[0];
  for (const Unit& candidate : kUnits) {
    if (max_metres >= candidate.from) unit = &candidate;
  }
  const double value = max_metres / unit->metres;
  const double power = std::pow(10.0, std::floor(std::log10(value)));
  const double leading = value / power;
  const double mantissa = leading >= 5 ? 5 : leading >= 2 ? 2 : 1;
  const double length = mantissa * power;
  const std::string number = length >= 1 ? grouped(length) : trimmed(printf_string("%.6f", length));
  return {length * unit->metres, number + " " + unit->name};
}

std::string format_number(double value) {
  if (value == 0) return "0";
  const double magnitude = std::abs(value);
  if (magnitude >= 0.01 && magnitude < 1e5) {
    // Three significant figures without an exponent: 12300, 2.5, 0.0125.
    const int exponent = static_cast<int>(std::floor(std::log10(magnitude)));
    const int decimals = std::max(0, 2 - exponent);
    const double unit = std::pow(10.0, exponent - 2);
    const double rounded = exponent > 2 ? std::round(value / unit) * unit : value;
    char text[64];
    std::snprintf(text, sizeof text, "%.*f", decimals, rounded);
    return trimmed(text);
  }
  int exponent = static_cast<int>(std::floor(std::log10(magnitude)));
  double mantissa = value / std::pow(10.0, exponent);
  // Rounding may carry the mantissa to 10.
  if (std::abs(std::stod(printf_string("%.2f", mantissa))) >= 10) mantissa /= 10, ++exponent;
  const std::string power = "10" + superscript(exponent);
  const std::string digits = trimmed(printf_string("%.2f", mantissa));
  if (digits == "1") return power;
  if (digits == "-1") return "−" + power;
  return digits + "×" + power;
}

std::vector<ColourBarTick> colour_bar_ticks(double min, double max, bool logarithmic) {
  std::vector<ColourBarTick> ticks;
  if (logarithmic) {
    const double decades = std::log10(max / min);
    const bool with_multiples = decades < 2;
    // At most about 7 labelled decades.
    const int every = std::max(1, static_cast<int>(std::ceil(decades / 7)));
    for (int k = static_cast<int>(std::floor(std::log10(min)));
         k <= static_cast<int>(std::ceil(std::log10(max))); ++k) {
      if (k % every != 0) continue;
      for (const double m :
           with_multiples ? std::vector<double>{1, 2, 5} : std::vector<double>{1}) {
        const double v = m * std::pow(10.0, k);
        if (v < min * (1 - 1e-9) || v > max * (1 + 1e-9)) continue;
        // Whole decades read best as powers of ten throughout.
        ticks.push_back({v, with_multiples ? format_number(v) : "10" + superscript(k)});
      }
    }
  } else {
    const double raw_step = (max - min) / 5;
    const double power = std::pow(10.0, std::floor(std::log10(raw_step)));
    const double leading = raw_step / power;
    const double step = (leading <= 1 ? 1 : leading <= 2 ? 2 : leading <= 5 ? 5 : 10) * power;
    const double slack = 1e-9 * (max - min);
    for (double v = std::ceil(min / step) * step; v <= max + slack; v += step) {
      const double value = std::abs(v) < step * 1e-9 ? 0 : v;
      ticks.push_back({value, format_number(value)});
    }
  }
  if (ticks.size() < 2) ticks = {{min, format_number(min)}, {max, format_number(max)}};
  return ticks;
}

OverlayLayout overlay_layout(int width, int height) {
  const auto of_height = [height](double fraction) {
    return static_cast<int>(std::lround(fraction * height));
  };
  OverlayLayout layout;
  layout.margin = of_height(0.03);
  layout.text_px = std::max(8, of_height(0.03));
  layout.title_px = std::max(10, of_height(0.045));
  layout.colour_bar.width = std::max(4, of_height(0.025));
  layout.colour_bar.height = of_height(0.45);
  layout.colour_bar.x = width - layout.margin - layout.colour_bar.width;
  layout.colour_bar.y = (height - layout.colour_bar.height) / 2;
  layout.scale_bar_left = layout.margin;
  layout.scale_bar_bottom = height - 1 - layout.margin;
  layout.scale_bar_thickness = std::max(2, of_height(0.008));
  layout.scale_bar_max_px = static_cast<int>(std::lround(0.25 * width));
  layout.line_width = std::max(2, of_height(0.003));
  layout.dash_px = std::max(4, of_height(0.016));
  return layout;
}

bool has_overlays(const FrameView& frame, const RenderSettings& settings) {
  const OverlaySettings& overlay = settings.overlay;
  return overlay.time_label || overlay.scale_bar || overlay.colour_bar || !overlay.title.empty() ||
         !frame.circles.empty();
}

std::optional<ColourBarScale> colour_bar_scale(const RenderSettings& settings, double column_min,
                                               double column_max) {
  if (settings.mode == ColourMode::column_density) {
    return ColourBarScale{
        {settings.column.map, column_min, column_max, true}, "column density", "kg/m²"};
  }
  if (settings.colour_by == ColourBy::body) return std::nullopt;
  return ColourBarScale{settings.colour, settings.overlay.colour_quantity,
                        settings.overlay.colour_units};
}

OverlayPainter::OverlayPainter() = default;
OverlayPainter::~OverlayPainter() = default;

TextRenderer& OverlayPainter::text(const std::string& font_path) {
  if (!text_ || font_path != font_path_) {
    text_ = std::make_unique<TextRenderer>(font_path);
    font_path_ = font_path;
  }
  return *text_;
}

void OverlayPainter::paint(Image& image, const FrameView& frame, const RenderSettings& settings,
                           const CameraProjection& projection,
                           const std::optional<ColourBarScale>& bar) {
  const OverlayLayout layout = overlay_layout(image.width, image.height);
  const OverlaySettings& overlay = settings.overlay;
  for (const DashedCircle& circle : frame.circles) {
    draw_dashed_circle(image, circle, projection, layout);
  }

  if (overlay.time_label) {
    TextRenderer& font = text(overlay.font_path);
    const std::string label = format_elapsed_time(frame.time);
    font.draw(image, label, layout.text_px, layout.margin,
              layout.margin + font.measure(label, layout.text_px).ascent, kWhite);
  }

  if (!overlay.title.empty()) {
    TextRenderer& font = text(overlay.font_path);
    const TextRenderer::Extent extent = font.measure(overlay.title, layout.title_px);
    font.draw(image, overlay.title, layout.title_px, (image.width - extent.width) / 2,
              layout.margin + extent.ascent, kWhite);
  }

  const double target_depth = projection.depth_of(frame.camera.target);
  if (overlay.scale_bar && target_depth > 0) {
    const double metres_per_px = target_depth / projection.focal_px;
    const RoundLength length = round_length_at_most(layout.scale_bar_max_px * metres_per_px);
    const int bar_px = static_cast<int>(std::lround(length.metres / metres_per_px));
    if (bar_px > 0) {
      const PixelRect rect{layout.scale_bar_left,
                           layout.scale_bar_bottom - layout.scale_bar_thickness + 1, bar_px,
                           layout.scale_bar_thickness};
      draw_bar(image, rect, kWhite);
      TextRenderer& font = text(overlay.font_path);
      const TextRenderer::Extent extent = font.measure(length.label, layout.text_px);
      font.draw(image, length.label, layout.text_px, rect.x + (bar_px - extent.width) / 2,
                rect.y - extent.descent - layout.text_px / 4, kWhite);
    }
  }

  if (overlay.colour_bar && bar) {
    const PixelRect& rect = layout.colour_bar;
    draw_bar(image, rect, kWhite);
    for (int row = 0; row < rect.height; ++row) {
      const Rgb colour =
          colour_at(bar->scale.map, 1.0 - row / double(std::max(rect.height - 1, 1)));
      for (int x = rect.x; x < rect.x + rect.width; ++x)
        blend_pixel(image, x, rect.y + row, colour, 1);
    }
    TextRenderer& font = text(overlay.font_path);
    const int tick_px = std::max(3, rect.width / 3);
    for (const ColourBarTick& tick :
         colour_bar_ticks(bar->scale.min, bar->scale.max, bar->scale.logarithmic)) {
      const double t = scale_position(bar->scale, tick.value);
      const int row = rect.y + static_cast<int>(std::lround((1 - t) * (rect.height - 1)));
      draw_bar(image, PixelRect{rect.x - tick_px - 1, row, tick_px, 1}, kWhite);
      const TextRenderer::Extent extent = font.measure(tick.label, layout.text_px);
      font.draw(image, tick.label, layout.text_px,
                rect.x - tick_px - 1 - layout.text_px / 3 - extent.width,
                row + (extent.ascent - extent.descent) / 2, kWhite);
    }
    std::string label = bar->quantity;
    if (!bar->units.empty()) {
      if (!label.empty()) label += ' ';
      label.append("[").append(bar->units).append("]");
    }
    if (!label.empty()) {
      const TextRenderer::Extent extent = font.measure(label, layout.text_px);
      font.draw(image, label, layout.text_px, rect.x + rect.width - extent.width,
                rect.y - extent.descent - layout.text_px / 2, kWhite);
    }
  }
}

}  // namespace sphlab::render
