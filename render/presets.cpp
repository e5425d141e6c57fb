#include "render/presets.hpp"

namespace sphlab::render {

FrameSize frame_size(FramePreset preset) {
  return preset == FramePreset::hd1080 ? FrameSize{1920, 1080} : FrameSize{1280, 720};
}

}  // namespace sphlab::render
