#include "render/splat_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "render/colour_map.hpp"
#include "render/gl_program.hpp"
#include "render/particle_colours.hpp"
#include "render/shaders.hpp"

namespace sphlab::render {
namespace {

// Workgroups stack this many tiles vertically (shaders::kSplatComputeBody's local size).
constexpr int kTilesPerWorkgroup = 8;

GLuint make_texture(GLenum format, int width, int height) {
  GLuint texture = 0;
  glGenTextures(1, &texture);
  glBindTexture(GL_TEXTURE_2D, texture);
  glTexStorage2D(GL_TEXTURE_2D, 1, format, width, height);
  // Only ever read with texelFetch.
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return texture;
}

// Entries in the column-density colour table: finer than 8-bit output can show.
constexpr std::size_t kColourTableSize = 1024;

std::string splat_source(bool sprites, bool coarser, bool final) {
  // Level 0's sums are not needed once tone-mapped, unless read back (a separate pass).
  const bool store_level = !final;
  return std::string("#version 430 core\n") + "#define SPRITES " + (sprites ? "1" : "0") +
         "\n#define COARSER " + (coarser ? "1" : "0") + "\n#define FINAL " + (final ? "1" : "0") +
         "\n#define STORE_LEVEL " + (store_level ? "1" : "0") + "\n" + shaders::kSplatComputeBody;
}

}  // namespace

struct SplatRenderer::Levels {
  GLenum format;
  std::vector<GLuint> textures;  // finest first

  Levels(ColourMode mode, std::span<const SplatLevel> sizes)
      : format(mode == ColourMode::sprites ? GL_RGBA16F : GL_R32F) {
    for (const SplatLevel& level : sizes) {
      textures.push_back(make_texture(format, level.width, level.height));
    }
  }
  ~Levels() { glDeleteTextures(static_cast<GLsizei>(textures.size()), textures.data()); }
  Levels(const Levels&) = delete;
  Levels& operator=(const Levels&) = delete;
};

SplatRenderer::SplatRenderer(int width, int height) : builder_(width, height) {
  glGenBuffers(1, &splat_buffer_);
  glGenBuffers(1, &tile_buffer_);
  glGenTextures(1, &splat_texture_);
  glGenTextures(1, &tile_texture_);
  glGenBuffers(1, &colour_buffer_);
  glGenTextures(1, &colour_texture_);
  picture_ = make_texture(GL_RGBA8, width, height);
  glGenFramebuffers(1, &picture_framebuffer_);
  glBindFramebuffer(GL_FRAMEBUFFER, picture_framebuffer_);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, picture_, 0);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("picture framebuffer is incomplete");
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  throw_on_gl_error("splat renderer set-up");
}

SplatRenderer::~SplatRenderer() {
  programs_.clear();
  sprite_levels_.reset();
  column_levels_.reset();
  glDeleteFramebuffers(1, &picture_framebuffer_);
  const GLuint textures[] = {splat_texture_, tile_texture_, colour_texture_, picture_};
  glDeleteTextures(4, textures);
  const GLuint buffers[] = {splat_buffer_, tile_buffer_, colour_buffer_};
  glDeleteBuffers(3, buffers);
}

SplatRenderer::Levels& SplatRenderer::levels_for(ColourMode mode) {
  std::unique_ptr<Levels>& levels = mode == ColourMode::sprites ? sprite_levels_ : column_levels_;
  if (!levels) levels = std::make_unique<Levels>(mode, builder_.levels());
  return *levels;
}

const GlProgram& SplatRenderer::program(ColourMode mode, bool coarser, bool final) {
  const bool sprites = mode == ColourMode::sprites;
  std::unique_ptr<GlProgram>& program = programs_[sprites * 4 + coarser * 2 + final];
  if (!program)
    program = std::make_unique<GlProgram>(splat_source(sprites, coarser, final).c_str());
  return *program;
}

void SplatRenderer::upload(std::size_t count) {
  // The sorted splats go straight into the buffer's fresh storage (at least one record: an
  // empty buffer texture is not allowed).
  const auto splat_bytes =
      static_cast<GLsizeiptr>(std::max<std::size_t>(count, 1) * sizeof(SplatRecord));
  glBindBuffer(GL_TEXTURE_BUFFER, splat_buffer_);
  glBufferData(GL_TEXTURE_BUFFER, splat_bytes, nullptr, GL_STREAM_DRAW);
  void* mapped = glMapBufferRange(GL_TEXTURE_BUFFER, 0, splat_bytes,
                                  GL_MAP_WRITE_BIT | GL_MAP_INVALIDATE_BUFFER_BIT);
  if (mapped == nullptr) throw_on_gl_error("mapping the splat buffer");
  builder_.write_sorted({static_cast<SplatRecord*>(mapped), count});
  glUnmapBuffer(GL_TEXTURE_BUFFER);
  const std::span<const std::uint32_t> tile_start = builder_.tile_start();
  glBindBuffer(GL_TEXTURE_BUFFER, tile_buffer_);
  glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(tile_start.size_bytes()),
               tile_start.data(), GL_STREAM_DRAW);
  glBindBuffer(GL_TEXTURE_BUFFER, 0);
  glBindTexture(GL_TEXTURE_BUFFER, splat_texture_);
  glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32UI, splat_buffer_);
  glBindTexture(GL_TEXTURE_BUFFER, tile_texture_);
  glTexBuffer(GL_TEXTURE_BUFFER, GL_R32UI, tile_buffer_);
}

void SplatRenderer::bind_splats() const {
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_BUFFER, splat_texture_);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_BUFFER, tile_texture_);
}

void SplatRenderer::set_tone_map(const GlProgram& program, const ToneMap& tone) {
  program.set("u_background", tone.background);
  if (mode_ == ColourMode::sprites) {
    program.set("u_exposure", static_cast<float>(tone.exposure));
    return;
  }
  const double inv_log_range = 1.0 / std::log(tone.column_max / tone.column_min);
  program.set("u_log_min", static_cast<float>(std::log(tone.column_min)));
  program.set("u_inv_log_range", static_cast<float>(inv_log_range));
  program.set("u_fade", static_cast<float>(std::log(10.0) * inv_log_range));
  if (colour_table_map_ != tone.column_map) {
    std::vector<std::uint32_t> table;
    for (std::size_t i = 0; i < kColourTableSize; ++i) {
      table.push_back(pack_rgba8(colour_at(tone.column_map, i / double(kColourTableSize - 1))));
    }
    glBindBuffer(GL_TEXTURE_BUFFER, colour_buffer_);
    glBufferData(GL_TEXTURE_BUFFER, static_cast<GLsizeiptr>(table.size() * sizeof(table[0])),
                 table.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_TEXTURE_BUFFER, 0);
    glActiveTexture(GL_TEXTURE3);
    glBindTexture(GL_TEXTURE_BUFFER, colour_texture_);
    glTexBuffer(GL_TEXTURE_BUFFER, GL_R32UI, colour_buffer_);
    colour_table_map_ = tone.column_map;
  }
  glActiveTexture(GL_TEXTURE3);
  glBindTexture(GL_TEXTURE_BUFFER, colour_texture_);
}

void SplatRenderer::dispatch(int level, const std::optional<ToneMap>& tone) {
  Levels& levels = levels_for(mode_);
  const auto index = static_cast<std::size_t>(level);
  const bool coarser = level < top_level_;
  const bool final = tone.has_value();
  const GlProgram& shader = program(mode_, coarser, final);
  shader.use();
  if (coarser) {
    glActiveTexture(GL_TEXTURE2);
    glBindTexture(GL_TEXTURE_2D, levels.textures[index + 1]);
  }
  if (final) {
    glBindImageTexture(1, picture_, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA8);
    set_tone_map(shader, *tone);
  } else {
    glBindImageTexture(0, levels.textures[index], 0, GL_FALSE, 0, GL_WRITE_ONLY, levels.format);
  }
  const SplatLevel& size = builder_.levels()[index];
  shader.set("u_size", std::array<int, 2>{size.width, size.height});
  shader.set("u_tiles", std::array<int, 2>{size.tiles_x, size.tiles_y});
  shader.set("u_first_tile", static_cast<int>(size.first_tile));
  glDispatchCompute(
      static_cast<GLuint>(size.tiles_x),
      static_cast<GLuint>((size.tiles_y + kTilesPerWorkgroup - 1) / kTilesPerWorkgroup), 1);
  // The next level reads this one; the picture is then drawn over and read back.
  glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT |
                  GL_TEXTURE_UPDATE_BARRIER_BIT);
}

void SplatRenderer::draw(const FrameView& frame, const RenderSettings& settings,
                         const CameraProjection& projection, const std::optional<ToneMap>& tone) {
  mode_ = settings.mode;
  upload(builder_.project(frame, settings, projection));
  bind_splats();
  // Coarsest first, each level adding the one above it; level 0 is always drawn, even empty.
  top_level_ = std::max(builder_.levels_in_use(), 1) - 1;
  for (int level = top_level_; level > 0; --level) dispatch(level, std::nullopt);
  dispatch(0, tone);
  level0_kept_ = !tone.has_value();
  glActiveTexture(GL_TEXTURE0);
  throw_on_gl_error("splatting particles");
}

GLuint SplatRenderer::column_density() {
  if (mode_ != ColourMode::column_density) return 0;
  if (!level0_kept_) {
    bind_splats();
    dispatch(0, std::nullopt);
    glActiveTexture(GL_TEXTURE0);
    throw_on_gl_error("keeping the column density");
    level0_kept_ = true;
  }
  return levels_for(mode_).textures[0];
}

}  // namespace sphlab::render
