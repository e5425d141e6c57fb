// Drawing a frame's particles with a GL compute shader (shaders.hpp's splat pass) into float
// images, from the tiles SplatBuilder sorts them into, and tone-mapping them into the picture.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "render/camera_projection.hpp"
#include "render/frame.hpp"
#include "render/gl.hpp"
#include "render/splat_builder.hpp"

namespace sphlab::render {

class GlProgram;

// How the finest level's sums become the 8-bit picture.
struct ToneMap {
  std::array<float, 3> background{0, 0, 0};
  double exposure = 3;  // sprites: RenderSettings::exposure
  // Column density: the logarithmic colour map's range (kg/m^2) and map.
  double column_min = 1;
  double column_max = 10;
  ColourMap column_map = ColourMap::inferno;
};

// Needs a current GL 4.3 context, on whose thread every call must be made.
class SplatRenderer {
 public:
  SplatRenderer(int width, int height);
  ~SplatRenderer();
  SplatRenderer(const SplatRenderer&) = delete;
  SplatRenderer& operator=(const SplatRenderer&) = delete;

  // Splats the frame's particles; with `tone`, also writes the picture. The frame and settings
  // must have been validated.
  void draw(const FrameView& frame, const RenderSettings& settings,
            const CameraProjection& projection, const std::optional<ToneMap>& tone);

  // The last draw's full-size column density (R32F, kg/m^2), drawn again without the tone map
  // if that draw kept only the picture; 0 unless it drew column density.
  GLuint column_density();
  // The RGBA8 picture the last draw with a tone map wrote, and a framebuffer drawing into it.
  GLuint picture_framebuffer() const { return picture_framebuffer_; }

 private:
  // One mode's pyramid of float images (RGBA16F sprite sums, R32F column density), created on
  // first use.
  struct Levels;
  Levels& levels_for(ColourMode mode);
  const GlProgram& program(ColourMode mode, bool coarser, bool final);
  void upload(std::size_t count);
  void bind_splats() const;
  void dispatch(int level, const std::optional<ToneMap>& tone);
  void set_tone_map(const GlProgram& program, const ToneMap& tone);

  SplatBuilder builder_;
  GLuint splat_buffer_ = 0, splat_texture_ = 0;
  GLuint tile_buffer_ = 0, tile_texture_ = 0;
  GLuint picture_ = 0, picture_framebuffer_ = 0;
  GLuint colour_buffer_ = 0, colour_texture_ = 0;  // the column-density map as RGBA8 entries
  std::optional<ColourMap> colour_table_map_;
  // What the last draw did, for column_density().
  ColourMode mode_ = ColourMode::sprites;
  int top_level_ = 0;
  bool level0_kept_ = false;
  std::unique_ptr<Levels> sprite_levels_;
  std::unique_ptr<Levels> column_levels_;
  std::map<int, std::unique_ptr<GlProgram>> programs_;  // by variant, compiled on first use
};

}  // namespace sphlab::render
