// The colour each particle is drawn in, as sprites and as trails.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "render/frame.hpp"

namespace sphlab::render {

// A colour as RGBA8 with red in the lowest byte (GLSL's unpackUnorm4x8 order), alpha 255.
std::uint32_t pack_rgba8(const std::array<float, 3>& colour);

// ColourBy::scalar: the scalar through the colour scale (a table finer than 8-bit output can
// show); ColourBy::body: the body's colour. The frame and settings must have been validated.
class ParticleColours {
 public:
  ParticleColours(const FrameView& frame, const RenderSettings& settings);

  // Inline: called once per particle per frame.
  std::uint32_t operator()(const FrameView& frame, std::size_t i) const {
    if (colour_by_ == ColourBy::body) return table_[frame.body[i]];
    // scale_position() with the logarithm's constants hoisted out of the per-particle work.
    const double value = frame.scalar[i];
    double t = 0;
    if (!scale_.logarithmic) {
      t = (value - scale_.min) / (scale_.max - scale_.min);
    } else if (value > 0) {
      t = (std::log(value) - log_min_) * inv_log_range_;
    }
    t = std::clamp(t, 0.0, 1.0);
    return table_[static_cast<std::size_t>(t * static_cast<double>(table_.size() - 1) + 0.5)];
  }

 private:
  ColourBy colour_by_;
  ColourScale scale_;
  double log_min_ = 0;
  double inv_log_range_ = 0;
  std::vector<std::uint32_t> table_;  // along the scale, or per body
};

}  // namespace sphlab::render
