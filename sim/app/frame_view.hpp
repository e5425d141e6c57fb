#pragma once

#include <optional>

#include "render/camera_path.hpp"
#include "render/frame.hpp"
#include "sim/run/simulation.hpp"
#include "sim/scene/scene.hpp"

namespace sphlab::app {

// Turns simulation states into what the render thread draws: a read-only copy of the particles
// (positions, smoothing lengths, the colour quantity, masses, body ids and ids), the point
// masses as discs, the Roche limit as a dashed circle, and the camera of that moment.
class FrameViews {
 public:
  explicit FrameViews(const Scene& scene);

  // The render settings for the whole movie; colour ranges not given in the scene are taken
  // from this first state and then held, so colours compare between frames.
  render::RenderSettings settings(const Simulation& first) const;

  render::FrameView view(const Simulation& sim);

  // The camera's smoothing of a followed body: a run continued from a checkpoint carries it on.
  std::optional<render::FollowSmoother::State> follow_state() const;
  void restore_follow_state(const render::FollowSmoother::State& state);

 private:
  double colour_value(const Particles& gas, std::size_t i) const;

  const Scene& scene_;
  render::CameraPath path_;
  render::Camera base_camera_;
  std::optional<render::FollowSmoother> follow_;
  std::optional<std::uint16_t> follow_body_;
};

render::Camera to_render_camera(const CameraSpec& camera);

}  // namespace sphlab::app
