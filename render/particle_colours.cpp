#include "render/particle_colours.hpp"

#include <algorithm>

#include "render/colour_map.hpp"

namespace sphlab::render {
namespace {

constexpr std::size_t kScaleTableSize = 1024;

}  // namespace

std::uint32_t pack_rgba8(const std::array<float, 3>& colour) {
  std::uint32_t packed = 0xff000000u;
  for (std::size_t c = 0; c < 3; ++c) {
    const auto byte =
        static_cast<std::uint32_t>(std::lround(std::clamp(colour[c], 0.f, 1.f) * 255));
    packed |= byte << (8 * c);
  }
  return packed;
}

ParticleColours::ParticleColours(const FrameView& frame, const RenderSettings& settings)
    : colour_by_(settings.colour_by), scale_(settings.colour) {
  if (colour_by_ == ColourBy::body) {
    for (const auto& colour : frame.body_colours) table_.push_back(pack_rgba8(colour));
    return;
  }
  for (std::size_t i = 0; i < kScaleTableSize; ++i) {
    const double t = static_cast<double>(i) / (kScaleTableSize - 1);
    table_.push_back(pack_rgba8(colour_at(scale_.map, t)));
  }
  if (scale_.logarithmic) {
    log_min_ = std::log(scale_.min);
    inv_log_range_ = 1.0 / std::log(scale_.max / scale_.min);
  }
}

}  // namespace sphlab::render
