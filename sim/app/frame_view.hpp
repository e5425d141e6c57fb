#pragma once

#include <optional>

#include "render/camera_path.hpp"
#include "render/frame.hpp"
#include "sim/io/frame_data.hpp"
#include "sim/run/simulation.hpp"
#include "sim/scene/scene.hpp"

namespace sphlab::app {

// Turns simulation states into what the render thread draws: a read-only copy of the particles
// (positions, smoothing lengths, the colour quantity, masses, body ids and ids), the point
// masses as discs, the Roche limit as a dashed circle, and the camera of that moment.
class FrameViews {
 public:
  // Keeps a reference to `scene`, which must outlive it (a temporary is refused).
  explicit FrameViews(const Scene& scene);
  explicit FrameViews(const Scene&& scene) = delete;

  // The render settings for the whole movie; colour ranges not given in the scene are taken
  // from this first state and then held, so colours compare between frames.
  render::RenderSettings settings(const Simulation& first) const;
  // The same from a stored first frame: its values of the scene's colour quantity.
  render::RenderSettings settings(const io::FrameRecord& first) const;

  render::FrameView view(const Simulation& sim) { return record(sim).view; }
  // The view and what filming it again another way needs (the run's frame data).
  io::FrameRecord record(const Simulation& sim);

  // A stored frame as this scene films it: coloured by the scene's colour quantity, with the
  // Roche circle the scene asks for and, with `new_camera`, the camera on this scene's path
  // (following from the stored centres of mass, frames fed in order); otherwise the stored
  // camera. Frames skipped before a following camera's frame go through follow_to().
  render::FrameView refilm(io::FrameRecord stored, bool new_camera);
  // Advances a following camera's smoothing through a frame that is not drawn.
  void follow_to(const io::FrameBodies& bodies);

  // The camera's smoothing of a followed body: a run continued from a checkpoint carries it on.
  std::optional<render::FollowSmoother::State> follow_state() const;
  void restore_follow_state(const render::FollowSmoother::State& state);

 private:
  double colour_value(const Particles& gas, std::size_t i) const;
  render::RenderSettings settings_from(std::vector<double> first_values) const;
  std::vector<render::DashedCircle> roche_circles(const std::vector<render::Marker>& markers,
                                                  const std::vector<std::uint16_t>& marker_body) const;
  render::Camera camera(double time, const std::vector<std::array<double, 3>>& body_centre,
                        const std::vector<double>& body_mass);

  const Scene& scene_;
  render::CameraPath path_;
  render::Camera base_camera_;
  std::optional<render::FollowSmoother> follow_;
  std::optional<std::uint16_t> follow_body_;
};

render::Camera to_render_camera(const CameraSpec& camera);

}  // namespace sphlab::app
