// Recent particle positions, by id, drawn as trails fading with age (the collapse scene's view).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <vector>

#include "render/frame.hpp"
#include "render/particle_colours.hpp"

namespace sphlab::render {

// One end of a trail segment: world position and RGBA8 colour (red lowest, alpha the fade).
struct TrailVertex {
  std::array<float, 3> position;
  std::uint32_t rgba;
};

// Keeps the positions of the last few frames by particle id. Particles may come and go (a
// trail ends at the first remembered frame that lacks its particle); memory grows with the
// largest id, so ids should be compact (0 to about the particle count).
class TrailHistory {
 public:
  // Trails span `frames` frames including the one being drawn, so frames - 1 are remembered.
  // Throws std::invalid_argument unless frames >= 1.
  explicit TrailHistory(int frames);

  // Remembers `frame` as the newest, forgetting the oldest beyond the span. Needs `frame.id`
  // (std::invalid_argument otherwise).
  void remember(const FrameView& frame);
  std::size_t remembered() const { return history_.size(); }
  int frames() const { return frames_; }

  // Appends to `out` (after clearing it) vertex pairs, one per segment, from the position in
  // `frame` of each particle whose id is a multiple of `id_stride` back through the remembered
  // frames, newest first. The newest segment has alpha `opacity`, and each older one a further
  // 1 / (frames - 1) of it less.
  void segments(const FrameView& frame, const ParticleColours& colours, double opacity,
                std::uint32_t id_stride, std::vector<TrailVertex>& out) const;

 private:
  static constexpr std::uint32_t kAbsent = 0xffffffffu;
  struct Remembered {
    std::vector<float> position;             // x, y, z per particle, as in the frame
    std::vector<std::uint32_t> index_of_id;  // kAbsent where no particle has that id
  };

  int frames_;
  std::deque<Remembered> history_;  // newest first
};

}  // namespace sphlab::render
