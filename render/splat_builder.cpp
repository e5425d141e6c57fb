#include "render/splat_builder.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <optional>

#include "render/column_kernel.hpp"
#include "render/parallel.hpp"
#include "render/particle_colours.hpp"

namespace sphlab::render {
namespace {

constexpr std::uint32_t kCulled = 0xffffffffu;
// The pyramid stops once a level would be smaller than this in either direction.
constexpr int kMinLevelPx = 4;
constexpr int kMaxLevels = 8;
constexpr auto kColumnNormalisation = static_cast<float>(kColumnKernelNormalisation);

int divide_rounding_up(int value, int divisor) {
  return (value + divisor - 1) / divisor;
}

std::vector<SplatLevel> make_levels(int width, int height) {
  std::vector<SplatLevel> levels;
  std::uint32_t first_tile = 0;
  for (int scale = 1; static_cast<int>(levels.size()) < kMaxLevels; scale *= 2) {
    SplatLevel level;
    level.width = divide_rounding_up(width, scale);
    level.height = divide_rounding_up(height, scale);
    if (!levels.empty() && std::min(level.width, level.height) < kMinLevelPx) break;
    level.tiles_x = divide_rounding_up(level.width, kSplatTilePx);
    level.tiles_y = divide_rounding_up(level.height, kSplatTilePx);
    level.first_tile = first_tile;
    first_tile += static_cast<std::uint32_t>(level.tiles_x * level.tiles_y);
    levels.push_back(level);
  }
  return levels;
}

// The finest level whose pixels make `radius` (level-0 pixels) at most kMaxSplatRadiusPx:
// ceil(log2(radius / kMaxSplatRadiusPx)), read off the float's exponent and mantissa bits rather
// than found by a loop, whose varying trip count mispredicted a branch per particle.
int pyramid_level(float radius, int coarsest) {
  const auto bits = std::bit_cast<std::uint32_t>(radius / kMaxSplatRadiusPx);
  const int exponent = static_cast<int>(bits >> 23) - 127;  // radius >= 0: no sign bit
  const int rounded_up = exponent + ((bits & 0x7fffffu) != 0 ? 1 : 0);
  return std::clamp(rounded_up, 0, coarsest);
}

}  // namespace

SplatBuilder::SplatBuilder(int width, int height) : levels_(make_levels(width, height)) {
  total_tiles_ = levels_.back().first_tile +
                 static_cast<std::uint32_t>(levels_.back().tiles_x * levels_.back().tiles_y);
}

std::size_t SplatBuilder::project(const FrameView& frame, const RenderSettings& settings,
                                  const CameraProjection& projection) {
  const bool column = settings.mode == ColourMode::column_density;
  std::optional<ParticleColours> colours;
  if (!column) colours.emplace(frame, settings);
  // Sprite sizes are given as diameters.
  const auto sprite_scale = static_cast<float>(settings.sprite_scale / 2);
  const auto min_sprite_radius = static_cast<float>(settings.min_sprite_px / 2);
  const auto max_sprite_radius = static_cast<float>(settings.max_sprite_px / 2);

  const std::size_t n = frame.size();
  records_.resize(n);
  tiles_.resize(n);
  const int chunks = chunk_count(n);
  chunk_counts_.resize(static_cast<std::size_t>(chunks));
  const std::array<float, 16>& m = projection.view;
  const auto focal_px = static_cast<float>(projection.focal_px);
  const float centre_x = levels_[0].width / 2.0f;
  const float centre_y = levels_[0].height / 2.0f;
  const int coarsest = static_cast<int>(levels_.size()) - 1;
  std::vector<int> chunk_deepest(static_cast<std::size_t>(chunks), -1);

  for_each_chunk(n, chunks, [&](int chunk, std::size_t begin, std::size_t end) {
    std::vector<std::uint32_t>& counts = chunk_counts_[static_cast<std::size_t>(chunk)];
    counts.assign(total_tiles_, 0);
    int deepest = -1;
    for (std::size_t i = begin; i < end; ++i) {
      tiles_[i] = kCulled;
      const float* p = frame.position.data() + 3 * i;
      // The same world → eye transform as the shaders (column-major view matrix).
      const float eye_x = m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12];
      const float eye_y = m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13];
      const float depth = -(m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14]);
      if (!(depth > 0)) continue;  // behind the camera (or NaN)
      const float px_per_metre = focal_px / depth;
      const float projected_h = frame.smoothing_length[i] * px_per_metre;
      const float radius =
          column ? std::max(projected_h, kMinColumnRadiusPx)
                 : std::clamp(projected_h * sprite_scale, min_sprite_radius, max_sprite_radius);
      const int level = pyramid_level(radius, coarsest);
      // 2^-level, built from its exponent bits.
      const auto inv_scale = std::bit_cast<float>(static_cast<std::uint32_t>(127 - level) << 23);
      // Only a splat too large even for the coarsest level is shrunk to fit it.
      const float level_radius = std::min(radius * inv_scale, kMaxSplatRadiusPx);
      const float x = (centre_x + eye_x * px_per_metre) * inv_scale;
      const float y = (centre_y + eye_y * px_per_metre) * inv_scale;
      const SplatLevel& target = levels_[static_cast<std::size_t>(level)];
      if (!(x + level_radius > 0 && x - level_radius < target.width && y + level_radius > 0 &&
            y - level_radius < target.height)) {
        continue;  // off the picture (or NaN)
      }
      const int tile_x = std::clamp(static_cast<int>(std::floor((x - level_radius) / kSplatTilePx)),
                                    0, target.tiles_x - 1);
      const int tile_y = std::clamp(static_cast<int>(std::floor((y - level_radius) / kSplatTilePx)),
                                    0, target.tiles_y - 1);
      std::uint32_t last_word = 0;
      if (column) {
        // 9 m / (2 pi h^2) with h the drawn radius in metres at the particle's depth; grouped so
        // that only a column density beyond float range could overflow.
        const float per_metre = px_per_metre * inv_scale / level_radius;  // 1 / h
        const float amplitude = frame.mass[i] * (kColumnNormalisation * per_metre * per_metre);
        last_word = std::bit_cast<std::uint32_t>(amplitude);
      } else {
        last_word = (*colours)(frame, i);
      }
      records_[i] = {std::bit_cast<std::uint32_t>(x), std::bit_cast<std::uint32_t>(y),
                     std::bit_cast<std::uint32_t>(1 / (level_radius * level_radius)), last_word};
      const std::uint32_t tile =
          target.first_tile + static_cast<std::uint32_t>(tile_y * target.tiles_x + tile_x);
      tiles_[i] = tile;
      ++counts[tile];
      deepest = std::max(deepest, level);
    }
    chunk_deepest[static_cast<std::size_t>(chunk)] = deepest;
  });

  tile_start_.assign(total_tiles_ + 1, 0);
  std::uint32_t running = 0;
  for (std::uint32_t tile = 0; tile < total_tiles_; ++tile) {
    tile_start_[tile] = running;
    for (const auto& counts : chunk_counts_) running += counts[tile];
  }
  tile_start_[total_tiles_] = running;
  levels_in_use_ = *std::max_element(chunk_deepest.begin(), chunk_deepest.end()) + 1;
  return running;
}

void SplatBuilder::write_sorted(std::span<SplatRecord> out) const {
  const std::size_t n = tiles_.size();
  const int chunks = static_cast<int>(chunk_counts_.size());
  // Each chunk writes its splats of a tile after those of the chunks before it, so the order is
  // the particles' own within a tile, as with one thread.
  std::vector<std::vector<std::uint32_t>> cursors(static_cast<std::size_t>(chunks));
  for (int chunk = 0; chunk < chunks; ++chunk) {
    std::vector<std::uint32_t>& cursor = cursors[static_cast<std::size_t>(chunk)];
    cursor.assign(tile_start_.begin(), tile_start_.end() - 1);
    for (int before = 0; before < chunk; ++before) {
      const std::vector<std::uint32_t>& counts = chunk_counts_[static_cast<std::size_t>(before)];
      for (std::uint32_t tile = 0; tile < total_tiles_; ++tile) cursor[tile] += counts[tile];
    }
  }
  for_each_chunk(n, chunks, [&](int chunk, std::size_t begin, std::size_t end) {
    std::vector<std::uint32_t>& cursor = cursors[static_cast<std::size_t>(chunk)];
    for (std::size_t i = begin; i < end; ++i) {
      if (tiles_[i] != kCulled) out[cursor[tiles_[i]]++] = records_[i];
    }
  });
}

}  // namespace sphlab::render
