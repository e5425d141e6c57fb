// Named frame sizes for movies.
#pragma once

namespace sphlab::render {

struct FrameSize {
  int width = 0;
  int height = 0;
};

enum class FramePreset { hd720, hd1080 };

// 720p is 1280 x 720 and 1080p 1920 x 1080 (both even, as H.264's 4:2:0 needs).
FrameSize frame_size(FramePreset preset);

}  // namespace sphlab::render
