// Render and encode throughput on a synthetic scene, for `sphlab bench render`.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>

#include "render/frame.hpp"

namespace sphlab::render {

struct RenderBenchOptions {
  std::size_t particles = 100000;
  int width = 1280;
  int height = 720;
  int frames = 30;
  ColourMode mode = ColourMode::sprites;
  int trail_frames = 0;  // > 0: also draw trails this many frames long
  bool encode = true;    // also time the H.264 encoder on the frames drawn
  // Where to keep the encoded movie; unset: a temporary file, deleted afterwards.
  std::optional<std::filesystem::path> movie;
};

struct RenderBenchResult {
  std::size_t particles;
  int width, height, frames;
  double render_fps;         // frames drawn per second of ParticleRenderer::draw
  double encode_fps;         // frames encoded per second of VideoEncoder work, including the flush
  double median_render_fps;  // 1 / the median frame's draw time
  ColourMode mode;
};

// Draws `frames` frames (after untimed warm-up frames: one, or as many as the trails are long)
// of a Plummer sphere of `particles` equal-mass particles with SPH-like smoothing lengths, built
// from a fixed seed, with the camera orbiting it (and, for trails, the cloud turning about its
// axis a little every frame); then encodes them to an MP4 of `frames` frames. Rendering and
// encoding are timed separately and do not overlap. At most 32 distinct frames are kept in
// memory: longer runs encode them back and forth, which keeps the motion continuous. Runs on the
// calling thread (llvmpipe and the splat preparation use their own threads).
RenderBenchResult bench_render(const RenderBenchOptions& options);
// Sprites at the given size, encoded to a temporary file.
RenderBenchResult bench_render(std::size_t particles, int width, int height, int frames);

}  // namespace sphlab::render
