// Camera motion over a movie: fixed, orbiting the target, following a moving point, and
// zooming through keyframes. Pure functions of time (FollowSmoother aside), so any frame's
// camera can be computed on its own.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <vector>

#include "render/frame.hpp"

namespace sphlab::render {

struct Keyframe {
  double time = 0;  // seconds of simulated time
  double value = 0;
};

// The value at `time` through `keys` (strictly increasing in time): exactly each key's value at
// its time, held before the first and after the last, and in between a monotone cubic Hermite
// curve (Fritsch & Carlson 1980, SIAM J. Numer. Anal. 17, 238): continuous with a continuous
// slope, and never beyond the values of the two keys around it. Throws std::invalid_argument
// for no keys or times out of order.
double interpolate_keyframes(std::span<const Keyframe> keys, double time);

struct CameraPath {
  // The camera circles the target about `orbit_axis` once per `orbit_period` seconds of
  // simulated time (negative: the other way round; 0: no orbit), starting from where the base
  // camera is, at the base camera's elevation above the plane perpendicular to the axis unless
  // `orbit_elevation_deg` is given. An orbiting camera's up is the axis.
  double orbit_period = 0;
  std::array<double, 3> orbit_axis{0, 0, 1};
  std::optional<double> orbit_elevation_deg;
  // Distance from the target in metres over time (empty: the base camera's).
  std::vector<Keyframe> distance_keys;
  // Vertical field of view in degrees over time (empty: the base camera's).
  std::vector<Keyframe> fov_keys;
};

// The camera at `time`: `base` moved along `path`. With `target` (e.g. a body's smoothed centre
// of mass from FollowSmoother) the camera looks at it from the base camera's offset from its own
// target; otherwise at base.target. An empty path gives `base` itself (a fixed camera).
// Throws std::invalid_argument if the base camera sits on its target, or for a zero orbit axis.
Camera camera_at(double time, const CameraPath& path, const Camera& base,
                 const std::optional<std::array<double, 3>>& target = std::nullopt);

// Smooths a followed point so the camera does not jitter with it: each update moves the
// smoothed point 1 - exp(-dt / time_constant) of the way to the new target, which does not
// depend on how often frames come. The first update starts at the target.
class FollowSmoother {
 public:
  // Throws std::invalid_argument unless time_constant >= 0 (0: no smoothing).
  explicit FollowSmoother(double time_constant);

  // The smoothed point at `time` (seconds, not decreasing between calls).
  std::array<double, 3> update(const std::array<double, 3>& target, double time);

  // What the smoothing remembers: a run continued from a checkpoint carries it on.
  struct State {
    std::optional<std::array<double, 3>> smoothed;
    double last_time = 0;
  };
  State state() const { return {smoothed_, last_time_}; }
  void restore(const State& state) {
    smoothed_ = state.smoothed;
    last_time_ = state.last_time;
  }

 private:
  double time_constant_;
  std::optional<std::array<double, 3>> smoothed_;
  double last_time_ = 0;
};

}  // namespace sphlab::render
