#include "render/particle_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/stopwatch.hpp"
#include "render/camera_projection.hpp"
#include "render/colour_map.hpp"
#include "render/gl.hpp"
#include "render/gl_program.hpp"
#include "render/osmesa_context.hpp"
#include "render/overlay.hpp"
#include "render/particle_colours.hpp"
#include "render/shaders.hpp"
#include "render/splat_renderer.hpp"
#include "render/trails.hpp"

namespace sphlab::render {
namespace {

// Markers stand for bodies that must stay visible however far away they are.
constexpr float kMinMarkerRadiusPx = 4.0f;
// Per marker: x, y, z, radius, r, g, b.
constexpr int kMarkerFloats = 8;
// Trails are clipped this fraction of the target's distance in front of the camera.
constexpr double kTrailNearFraction = 1e-3;

void float_attribute(GLuint index, int components, int stride_floats, int offset_floats) {
  glEnableVertexAttribArray(index);
  glVertexAttribPointer(index, components, GL_FLOAT, GL_FALSE,
                        stride_floats * static_cast<GLsizei>(sizeof(float)),
                        reinterpret_cast<const void*>(offset_floats * sizeof(float)));
}

void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument(message);
}

void validate(const FrameView& frame, const RenderSettings& settings) {
  const std::size_t n = frame.size();
  require(frame.position.size() == 3 * n && frame.scalar.size() == n,
          "FrameView arrays disagree: " + std::to_string(n) + " smoothing lengths, " +
              std::to_string(frame.position.size()) + " position components, " +
              std::to_string(frame.scalar.size()) + " scalars");
  if (settings.mode == ColourMode::column_density) {
    require(frame.mass.size() == n, "a column-density map needs FrameView::mass for all " +
                                        std::to_string(n) + " particles, got " +
                                        std::to_string(frame.mass.size()));
  }
  if (settings.colour_by == ColourBy::body) {
    require(frame.body.size() == n, "colouring by body needs FrameView::body for all " +
                                        std::to_string(n) + " particles, got " +
                                        std::to_string(frame.body.size()));
    const auto largest = std::max_element(frame.body.begin(), frame.body.end());
    require(largest == frame.body.end() || *largest < frame.body_colours.size(),
            "FrameView::body_colours has no colour for body " +
                (largest == frame.body.end() ? std::string() : std::to_string(*largest)));
  }
}

void validate(const RenderSettings& settings, int width, int height) {
  require(settings.width == width && settings.height == height,
          "RenderSettings size " + std::to_string(settings.width) + "x" +
              std::to_string(settings.height) + " differs from the renderer's " +
              std::to_string(width) + "x" + std::to_string(height));
  require(settings.min_sprite_px > 0 && settings.min_sprite_px <= settings.max_sprite_px,
          "RenderSettings needs 0 < min_sprite_px <= max_sprite_px");
  require(settings.trail_frames >= 0, "RenderSettings::trail_frames is negative");
  if (settings.mode == ColourMode::sprites && settings.colour_by == ColourBy::scalar) {
    validate(settings.colour);
  }
  const ColumnDensityScale& column = settings.column;
  if (settings.mode == ColourMode::column_density) {
    require(column.automatic
                ? 0 <= column.low_percentile && column.low_percentile < column.high_percentile &&
                      column.high_percentile <= 100
                : 0 < column.min && column.min < column.max,
            "column-density scale needs 0 <= low < high <= 100 percentiles, or 0 < min < max");
  }
}

// Row 0 of a GL read-back is the bottom of the picture; Image wants the top first.
void flip_rows(Image& image) {
  const std::size_t row_bytes = static_cast<std::size_t>(image.width) * 4;
  for (int top = 0, bottom = image.height - 1; top < bottom; ++top, --bottom) {
    const auto top_row = image.rgba.begin() + static_cast<std::ptrdiff_t>(top * row_bytes);
    const auto bottom_row = image.rgba.begin() + static_cast<std::ptrdiff_t>(bottom * row_bytes);
    std::swap_ranges(top_row, top_row + static_cast<std::ptrdiff_t>(row_bytes), bottom_row);
  }
}

// The value below which a `percentile` (0 to 100) of the values lie; reorders them.
double percentile(std::vector<float>& values, double percent) {
  const auto rank = static_cast<std::ptrdiff_t>(
      std::lround(percent / 100 * static_cast<double>(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + rank, values.end());
  return values[static_cast<std::size_t>(rank)];
}

}  // namespace

// Every GL object the renderer owns apart from the splat pass; created and destroyed with the
// context current.
struct GpuObjects {
  GlProgram trails{shaders::kTrailVertex, shaders::kTrailFragment};
  GlProgram markers{shaders::kMarkerVertex, shaders::kMarkerFragment};
  GLuint trail_vao = 0, trail_buffer = 0;
  GLuint marker_vao = 0, marker_buffer = 0;

  // Reused between frames so a steady stream of frames allocates nothing.
  std::vector<TrailVertex> trail_staging;
  std::vector<float> marker_staging;

  GpuObjects();
  ~GpuObjects();
  GpuObjects(const GpuObjects&) = delete;
  GpuObjects& operator=(const GpuObjects&) = delete;
};

GpuObjects::GpuObjects() {
  glGenVertexArrays(1, &trail_vao);
  glGenBuffers(1, &trail_buffer);
  glBindVertexArray(trail_vao);
  glBindBuffer(GL_ARRAY_BUFFER, trail_buffer);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(TrailVertex),
                        reinterpret_cast<const void*>(offsetof(TrailVertex, position)));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(TrailVertex),
                        reinterpret_cast<const void*>(offsetof(TrailVertex, rgba)));

  glGenVertexArrays(1, &marker_vao);
  glGenBuffers(1, &marker_buffer);
  glBindVertexArray(marker_vao);
  glBindBuffer(GL_ARRAY_BUFFER, marker_buffer);
  float_attribute(0, 3, kMarkerFloats, 0);
  float_attribute(1, 1, kMarkerFloats, 3);
  float_attribute(2, 3, kMarkerFloats, 4);
  float_attribute(3, 1, kMarkerFloats, 7);
  for (GLuint index = 0; index < 4; ++index) glVertexAttribDivisor(index, 1);
  glBindVertexArray(0);

  // No depth test: trails and markers are drawn in order over the tone-mapped picture.
  glDisable(GL_DEPTH_TEST);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  throw_on_gl_error("renderer set-up");
}

GpuObjects::~GpuObjects() {
  const GLuint arrays[] = {trail_vao, marker_vao};
  glDeleteVertexArrays(2, arrays);
  const GLuint buffers[] = {trail_buffer, marker_buffer};
  glDeleteBuffers(2, buffers);
}

namespace {

void set_camera_uniforms(const GlProgram& program, const CameraProjection& projection) {
  program.set_matrix("u_view", projection.view);
  program.set("u_focal", static_cast<float>(projection.focal));
  program.set("u_aspect", static_cast<float>(projection.aspect));
}

void draw_trails(GpuObjects& gpu, const FrameView& frame, const RenderSettings& settings,
                 const CameraProjection& projection, const TrailHistory& trails) {
  std::vector<TrailVertex>& vertices = gpu.trail_staging;
  const std::size_t cap = std::max<std::size_t>(settings.trail_max_particles, 1);
  const auto stride = static_cast<std::uint32_t>((frame.size() + cap - 1) / cap);
  trails.segments(frame, ParticleColours(frame, settings), settings.trail_opacity,
                  std::max(stride, 1u), vertices);
  if (vertices.empty()) return;
  glBindBuffer(GL_ARRAY_BUFFER, gpu.trail_buffer);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(TrailVertex)),
               vertices.data(), GL_STREAM_DRAW);
  const GlProgram& program = gpu.trails;
  program.use();
  set_camera_uniforms(program, projection);
  program.set("u_near", static_cast<float>(kTrailNearFraction *
                                           std::max(projection.depth_of(frame.camera.target),
                                                    std::numeric_limits<double>::min())));
  // Lines thicken with the picture so they read the same at 720p and 1080p.
  glLineWidth(std::max(1.0f, static_cast<float>(settings.height) / 720.0f));
  glEnable(GL_BLEND);
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  glBindVertexArray(gpu.trail_vao);
  glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(vertices.size()));
  glDisable(GL_BLEND);
}

void draw_markers(GpuObjects& gpu, const FrameView& frame, const CameraProjection& projection,
                  int width, int height) {
  if (frame.markers.empty()) return;
  // Far to near, so a nearer body covers a farther one.
  std::vector<std::size_t> order(frame.markers.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::vector<double> depth(frame.markers.size());
  for (std::size_t i = 0; i < depth.size(); ++i) {
    depth[i] = projection.depth_of(frame.markers[i].position);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return depth[a] > depth[b]; });

  std::vector<float>& staging = gpu.marker_staging;
  staging.clear();
  for (const std::size_t i : order) {
    const Marker& marker = frame.markers[i];
    for (const double x : marker.position) staging.push_back(static_cast<float>(x));
    staging.push_back(static_cast<float>(marker.radius));
    staging.insert(staging.end(), marker.colour.begin(), marker.colour.end());
    staging.push_back(marker.glow ? 1.0f : 0.0f);
  }
  glBindBuffer(GL_ARRAY_BUFFER, gpu.marker_buffer);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(staging.size() * sizeof(float)),
               staging.data(), GL_STREAM_DRAW);

  const GlProgram& program = gpu.markers;
  program.use();
  set_camera_uniforms(program, projection);
  program.set("u_focal_px", static_cast<float>(projection.focal_px));
  program.set("u_min_radius_px", kMinMarkerRadiusPx);
  program.set("u_viewport_px",
              std::array<float, 2>{static_cast<float>(width), static_cast<float>(height)});
  glEnable(GL_BLEND);
  // Anti-aliased rims blend over the picture; destination alpha stays 1.
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  glBindVertexArray(gpu.marker_vao);
  glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, static_cast<GLsizei>(frame.markers.size()));
  glDisable(GL_BLEND);
}

}  // namespace

ParticleRenderer::ParticleRenderer(int width, int height)
    : width_(width),
      height_(height),
      context_(std::make_unique<OsMesaContext>(width, height)),
      gpu_(std::make_unique<GpuObjects>()),
      splats_(std::make_unique<SplatRenderer>(width, height)) {}

// The GL objects must go before the context that owns them, with that context current (it is
// bound to this thread already, so rebinding cannot fail).
ParticleRenderer::~ParticleRenderer() {
  context_->make_current();
  splats_.reset();
  gpu_.reset();
}

Image ParticleRenderer::draw(const FrameView& frame, const RenderSettings& settings) {
  return draw_frame(frame, settings, nullptr);
}

Image ParticleRenderer::draw(const FrameView& frame, const RenderSettings& settings,
                             const TrailHistory& trails) {
  return draw_frame(frame, settings, &trails);
}

std::vector<float> ParticleRenderer::read_column_density() {
  if (!context_->on_owner_thread()) {
    throw std::logic_error("ParticleRenderer::read_column_density called from another thread");
  }
  if (splats_->column_density() == 0) {
    throw std::logic_error("the last frame drawn was not a column-density map");
  }
  context_->make_current();
  const std::size_t row = static_cast<std::size_t>(width_);
  std::vector<float> column(row * static_cast<std::size_t>(height_));
  glBindTexture(GL_TEXTURE_2D, splats_->column_density());
  glGetTexImage(GL_TEXTURE_2D, 0, GL_RED, GL_FLOAT, column.data());
  throw_on_gl_error("reading the column density back");
  // GL's row 0 is the bottom one.
  for (std::size_t top = 0, bottom = static_cast<std::size_t>(height_) - 1; top < bottom;
       ++top, --bottom) {
    std::swap_ranges(column.begin() + static_cast<std::ptrdiff_t>(top * row),
                     column.begin() + static_cast<std::ptrdiff_t>((top + 1) * row),
                     column.begin() + static_cast<std::ptrdiff_t>(bottom * row));
  }
  return column;
}

void ParticleRenderer::resolve_column_range(const FrameView& frame, const RenderSettings& settings,
                                            const CameraProjection& projection) {
  const ColumnDensityScale& scale = settings.column;
  if (!scale.automatic) {
    column_range_ = ColumnDensityRange{scale.min, scale.max};
    return;
  }
  // Resolved once, from the first frame that had any gas.
  if (automatic_range_) {
    column_range_ = automatic_range_;
    return;
  }
  splats_->draw(frame, settings, projection, std::nullopt);
  std::vector<float> column(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_));
  glBindTexture(GL_TEXTURE_2D, splats_->column_density());
  glGetTexImage(GL_TEXTURE_2D, 0, GL_RED, GL_FLOAT, column.data());
  std::erase_if(column, [](float sigma) { return !(sigma > 0); });
  if (column.empty()) return;
  const double low = percentile(column, scale.low_percentile);
  const double high = percentile(column, scale.high_percentile);
  // A uniform picture has no spread; one decade above keeps the scale valid.
  automatic_range_ = ColumnDensityRange{low, high > low ? high : 10 * low};
  column_range_ = automatic_range_;
}

Image ParticleRenderer::draw_frame(const FrameView& frame, const RenderSettings& settings,
                                   const TrailHistory* trails) {
  if (!context_->on_owner_thread()) {
    throw std::logic_error("ParticleRenderer::draw called from a thread other than its creator's");
  }
  validate(settings, width_, height_);
  validate(frame, settings);
  const bool with_trails = trails != nullptr && settings.trail_frames > 0;
  if (with_trails) {
    require(frame.id.size() == frame.size(),
            "trails need FrameView::id for all " + std::to_string(frame.size()) + " particles");
  }
  const Stopwatch draw_time;
  context_->make_current();

  const CameraProjection projection = make_projection(frame.camera, width_, height_);
  if (settings.mode == ColourMode::column_density) {
    resolve_column_range(frame, settings, projection);
  }
  // Until there has been gas to take percentiles of, any range shows the empty picture.
  const ColumnDensityRange column = column_range_.value_or(ColumnDensityRange{1, 10});
  splats_->draw(
      frame, settings, projection,
      ToneMap{settings.background, settings.exposure, column.min, column.max, settings.column.map});
  glBindFramebuffer(GL_FRAMEBUFFER, splats_->picture_framebuffer());
  glViewport(0, 0, width_, height_);
  if (with_trails) draw_trails(*gpu_, frame, settings, projection, *trails);
  draw_markers(*gpu_, frame, projection, width_, height_);

  Image image{width_, height_,
              std::vector<std::uint8_t>(static_cast<std::size_t>(width_) *
                                        static_cast<std::size_t>(height_) * 4)};
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  throw_on_gl_error("ParticleRenderer::draw");
  flip_rows(image);
  if (has_overlays(frame, settings)) {
    if (!overlay_) overlay_ = std::make_unique<OverlayPainter>();
    overlay_->paint(image, frame, settings, projection,
                    colour_bar_scale(settings, column.min, column.max));
  }
  last_draw_seconds_ = draw_time.seconds();
  return image;
}

}  // namespace sphlab::render
