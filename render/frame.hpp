// The renderer's whole view of a simulation: a read-only snapshot of what to draw, and how.
// render/ never sees sim/'s particle arrays; the program copies what a frame needs into this.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace sphlab::render {

// A plain RGBA8 picture, row 0 at the top (the GL read-back is flipped into this order).
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4

  std::array<std::uint8_t, 4> pixel(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 4;
    return {rgba[i], rgba[i + 1], rgba[i + 2], rgba[i + 3]};
  }
};

// A pinhole camera in the simulation's frame (metres).
struct Camera {
  std::array<double, 3> position{0, 0, 1};
  std::array<double, 3> target{0, 0, 0};
  std::array<double, 3> up{0, 1, 0};
  double vertical_fov_deg = 40.0;
};

// Something that is not an SPH particle but should be seen: a planet, a sink (star).
struct Marker {
  std::array<double, 3> position{};
  double radius = 0;  // metres; drawn at least a few pixels wide
  std::array<float, 3> colour{1, 1, 1};
  bool glow = false;  // a star: a bright core in a soft halo, not a solid disc
};

// A circle in the world, drawn dashed over the picture (e.g. a planet's Roche limit).
struct DashedCircle {
  std::array<double, 3> centre{};
  double radius = 0;                      // metres
  std::array<double, 3> normal{0, 0, 1};  // the circle lies in the plane perpendicular to this
  std::array<float, 3> colour{1, 1, 1};
};

struct FrameView {
  double time = 0;                      // seconds since the start of the run
  std::vector<float> position;          // x, y, z per particle, metres
  std::vector<float> smoothing_length;  // metres (kernel support radius)
  std::vector<float> scalar;            // the quantity to colour by, e.g. density in kg/m^3
  std::vector<float> mass;              // kg per particle; needed for ColourMode::column_density
  std::vector<std::uint16_t> body;      // which body each particle came from
  std::vector<std::uint32_t> id;        // stable across frames; needed for trails
  // Colour of each body, indexed by `body`; needed for ColourBy::body.
  std::vector<std::array<float, 3>> body_colours;
  std::vector<Marker> markers;
  std::vector<DashedCircle> circles;
  Camera camera;

  std::size_t size() const { return smoothing_length.size(); }
};

enum class ColourMap { hot, viridis, inferno };

// How `FrameView::scalar` maps to colour: [min, max], logarithmic or linear, through a colour map.
struct ColourScale {
  ColourMap map = ColourMap::hot;
  double min = 1;
  double max = 10;
  bool logarithmic = true;
};

// What the picture shows.
enum class ColourMode {
  // Soft sprites of each particle's own colour, blended by weight (the thesis's look).
  sprites,
  // Mass per unit area along the line of sight (kg/m^2) through a logarithmic colour map, each
  // particle's SPH kernel integrated along the view direction (as SPLASH draws SPH).
  column_density,
};

// Where a sprite's colour comes from (ColourMode::sprites only).
enum class ColourBy {
  scalar,  // FrameView::scalar through RenderSettings::colour
  body,    // FrameView::body_colours[body]
};

// The logarithmic colour range of a column-density map.
struct ColumnDensityScale {
  ColourMap map = ColourMap::inferno;
  // Automatic: [min, max] are the given percentiles of the first frame's non-empty pixels, then
  // kept for the whole movie so brightness means the same throughout.
  bool automatic = true;
  double low_percentile = 1.0;
  double high_percentile = 99.5;
  double min = 1;  // kg/m^2, used unless automatic
  double max = 10;
};

// Annotations drawn over the finished picture, laid out relative to its height.
struct OverlaySettings {
  bool time_label = false;  // FrameView::time in units chosen to fit ("t = 2.35 h"), top left
  bool scale_bar = false;   // a round length at the camera target's distance, bottom left
  // The colour scale with its quantity, units and ticks, at the right edge (none for sprites
  // coloured by body).
  bool colour_bar = false;
  std::string title;  // top centre; empty for none
  // The colour bar's label for ColourMode::sprites with ColourBy::scalar, e.g. "density" and
  // "kg/m³" (UTF-8). A column-density map is always labelled "column density" in kg/m².
  std::string colour_quantity;
  std::string colour_units;
  std::string font_path = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
};

struct RenderSettings {
  int width = 1280;
  int height = 720;
  ColourMode mode = ColourMode::sprites;
  ColourBy colour_by = ColourBy::scalar;
  ColourScale colour;         // sprites coloured by scalar
  ColumnDensityScale column;  // ColourMode::column_density
  // Sprite diameter in pixels is the projected smoothing length times this, clamped to the range.
  double sprite_scale = 1.0;
  double min_sprite_px = 2.0;
  double max_sprite_px = 12.0;
  std::array<float, 3> background{0, 0, 0};
  // How quickly accumulated sprite weight turns opaque: a pixel covering total weight w shows
  // its particles' mean colour with opacity 1 - exp(-exposure * w) over the background
  // (w = 1 is one sprite's centre, so 3 makes a lone sprite's centre 95 % opaque).
  double exposure = 3.0;
  OverlaySettings overlay;
  // Trails: each particle's path over the last `trail_frames` frames as lines fading with age
  // (0: none). Drawn by MoviePipeline, or by ParticleRenderer::draw given a TrailHistory.
  int trail_frames = 0;
  double trail_opacity = 0.8;  // of the newest segment; older ones fade linearly to zero
  // Trails are drawn for every n-th particle by id, n chosen to keep at most this many: lines
  // are slow on llvmpipe, and this many ten-frame trails already add a noticeable part of a
  // frame's cost (README, "Render bench").
  std::size_t trail_max_particles = 20000;
};

}  // namespace sphlab::render
