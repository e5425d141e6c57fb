#include "render/trails.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace sphlab::render {

TrailHistory::TrailHistory(int frames) : frames_(frames) {
  if (frames < 1) throw std::invalid_argument("trails need to span at least one frame");
}

void TrailHistory::remember(const FrameView& frame) {
  if (frame.id.size() != frame.size()) {
    throw std::invalid_argument("trails need FrameView::id for all " +
                                std::to_string(frame.size()) + " particles");
  }
  if (frames_ == 1) return;
  // Reuse the oldest entry's storage for the newest.
  Remembered entry;
  if (static_cast<int>(history_.size()) == frames_ - 1) {
    entry = std::move(history_.back());
    history_.pop_back();
  }
  entry.position = frame.position;
  const auto largest = std::max_element(frame.id.begin(), frame.id.end());
  entry.index_of_id.assign(largest == frame.id.end() ? 0 : std::size_t{*largest} + 1, kAbsent);
  for (std::size_t i = 0; i < frame.id.size(); ++i) {
    entry.index_of_id[frame.id[i]] = static_cast<std::uint32_t>(i);
  }
  history_.push_front(std::move(entry));
}

void TrailHistory::segments(const FrameView& frame, const ParticleColours& colours, double opacity,
                            std::uint32_t id_stride, std::vector<TrailVertex>& out) const {
  out.clear();
  const double fade_per_segment = frames_ > 1 ? opacity / (frames_ - 1) : 0;
  std::vector<std::uint32_t> alpha_bits(history_.size());
  for (std::size_t age = 0; age < history_.size(); ++age) {
    const double alpha =
        std::clamp(opacity - static_cast<double>(age) * fade_per_segment, 0.0, 1.0);
    alpha_bits[age] = static_cast<std::uint32_t>(std::lround(alpha * 255)) << 24;
  }
  const auto vertex = [](const float* p, std::uint32_t rgba) {
    return TrailVertex{{p[0], p[1], p[2]}, rgba};
  };
  for (std::size_t i = 0; i < frame.size(); ++i) {
    const std::uint32_t id = frame.id[i];
    if (id % id_stride != 0) continue;
    const std::uint32_t rgb = colours(frame, i) & 0x00ffffffu;
    const float* newer = frame.position.data() + 3 * i;
    for (std::size_t age = 0; age < history_.size(); ++age) {
      const Remembered& older = history_[age];
      if (id >= older.index_of_id.size() || older.index_of_id[id] == kAbsent) break;
      const float* position = older.position.data() + 3 * std::size_t{older.index_of_id[id]};
      out.push_back(vertex(newer, rgb | alpha_bits[age]));
      out.push_back(vertex(position, rgb | alpha_bits[age]));
      newer = position;
    }
  }
}

}  // namespace sphlab::render
