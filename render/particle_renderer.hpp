// Draws a FrameView to an Image with OpenGL on Mesa's software rasteriser (OSMesa/llvmpipe).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "render/frame.hpp"

namespace sphlab::render {

class OsMesaContext;
struct CameraProjection;
class OverlayPainter;
class SplatRenderer;
class TrailHistory;
struct GpuObjects;

// The logarithmic colour range of a column-density map, kg/m^2.
struct ColumnDensityRange {
  double min = 0;
  double max = 0;
};

// Particles are splatted by a compute shader into a float image (splat_renderer.hpp): soft
// sprites coloured by scalar or body, or column density. A tone map turns that into 8 bits;
// trails, then markers (opaque discs, far to near) are drawn over it, and the overlays (dashed
// circles, text, scale and colour bars) last.
//
// Threading: the constructor creates an OpenGL context that belongs to the constructing thread.
// draw() and the destructor must run on that thread (draw() throws std::logic_error otherwise).
class ParticleRenderer {
 public:
  // Throws std::invalid_argument for a non-positive size and std::runtime_error if no GL
  // context or GPU resources can be created.
  ParticleRenderer(int width, int height);
  ~ParticleRenderer();
  ParticleRenderer(const ParticleRenderer&) = delete;
  ParticleRenderer& operator=(const ParticleRenderer&) = delete;

  // `settings.width` and `settings.height` must equal the renderer's size; the frame's arrays
  // must agree in length and hold what the settings need (mass for column density, body and
  // body_colours for ColourBy::body; std::invalid_argument otherwise). Overlays need the font
  // (std::runtime_error naming its path if it cannot be read).
  Image draw(const FrameView& frame, const RenderSettings& settings);
  // Also draws `trails`: each particle's path through the frames remembered there, ending at
  // its position in `frame` (which then needs `id`). Nothing more if settings.trail_frames is 0.
  Image draw(const FrameView& frame, const RenderSettings& settings, const TrailHistory& trails);

  // The column-density range in use: the settings' own, or once resolved from the first
  // non-empty frame when automatic. Empty before any column-density frame has been drawn.
  std::optional<ColumnDensityRange> column_range() const { return column_range_; }

  // The last frame's column density in kg/m^2, row 0 at the top, width x height values (each
  // particle's mass per unit area at its own depth). Throws std::logic_error unless the last
  // draw() was a column-density map, or if called from another thread.
  std::vector<float> read_column_density();

  // Wall-clock seconds the last draw() took, projection to read-back and overlays.
  double last_draw_seconds() const { return last_draw_seconds_; }

 private:
  Image draw_frame(const FrameView& frame, const RenderSettings& settings,
                   const TrailHistory* trails);
  // Sets column_range_ from the settings, or once from the percentiles of `frame`'s map.
  void resolve_column_range(const FrameView& frame, const RenderSettings& settings,
                            const CameraProjection& projection);

  int width_;
  int height_;
  std::unique_ptr<OsMesaContext> context_;
  std::unique_ptr<GpuObjects> gpu_;
  std::unique_ptr<SplatRenderer> splats_;
  std::unique_ptr<OverlayPainter> overlay_;            // created with the first overlay drawn
  std::optional<ColumnDensityRange> column_range_;     // in use
  std::optional<ColumnDensityRange> automatic_range_;  // from the first frame with gas
  double last_draw_seconds_ = 0;
};

}  // namespace sphlab::render
