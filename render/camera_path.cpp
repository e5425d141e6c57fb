#include "render/camera_path.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "render/vec3.hpp"

namespace sphlab::render {
namespace {

// Fritsch–Carlson slopes: the mean of the neighbouring secants' slopes where they agree in sign,
// zero at extrema and at the first and last keys (the value is held beyond them), and limited
// so the curve between two keys stays within their values.
std::vector<double> monotone_slopes(std::span<const Keyframe> keys) {
  const std::size_t n = keys.size();
  std::vector<double> secant(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    secant[i] = (keys[i + 1].value - keys[i].value) / (keys[i + 1].time - keys[i].time);
  }
  std::vector<double> slope(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (secant[i - 1] * secant[i] > 0) slope[i] = (secant[i - 1] + secant[i]) / 2;
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    if (secant[i] == 0) {
      slope[i] = slope[i + 1] = 0;
      continue;
    }
    const double a = slope[i] / secant[i], b = slope[i + 1] / secant[i];
    // Outside the circle a^2 + b^2 <= 9 the cubic would overshoot; scale back onto it.
    if (a * a + b * b > 9) {
      const double tau = 3 / std::hypot(a, b);
      slope[i] = tau * a * secant[i];
      slope[i + 1] = tau * b * secant[i];
    }
  }
  return slope;
}

}  // namespace

double interpolate_keyframes(std::span<const Keyframe> keys, double time) {
  if (keys.empty()) throw std::invalid_argument("interpolating keyframes needs at least one key");
  for (std::size_t i = 1; i < keys.size(); ++i) {
    if (!(keys[i].time > keys[i - 1].time)) {
      throw std::invalid_argument("keyframe times must increase strictly");
    }
  }
  if (time <= keys.front().time) return keys.front().value;
  if (time >= keys.back().time) return keys.back().value;
  const auto after = std::upper_bound(keys.begin(), keys.end(), time,
                                      [](double t, const Keyframe& key) { return t < key.time; });
  const std::size_t i = static_cast<std::size_t>(after - keys.begin()) - 1;
  const std::vector<double> slope = monotone_slopes(keys);
  const double h = keys[i + 1].time - keys[i].time;
  const double s = (time - keys[i].time) / h;
  // Cubic Hermite basis functions on [0, 1].
  const double h00 = (1 + 2 * s) * (1 - s) * (1 - s);
  const double h10 = s * (1 - s) * (1 - s);
  const double h01 = s * s * (3 - 2 * s);
  const double h11 = s * s * (s - 1);
  return h00 * keys[i].value + h10 * h * slope[i] + h01 * keys[i + 1].value +
         h11 * h * slope[i + 1];
}

Camera camera_at(double time, const CameraPath& path, const Camera& base,
                 const std::optional<std::array<double, 3>>& target) {
  const Vec3 offset = subtract(base.position, base.target);
  if (!(length(offset) > 0)) throw std::invalid_argument("base camera sits on its target");
  Camera camera = base;
  camera.target = target.value_or(base.target);
  double distance = length(offset);
  Vec3 direction = scaled(offset, 1 / distance);  // from the target towards the camera

  if (path.orbit_period != 0) {
    const double axis_length = length(path.orbit_axis);
    if (!(axis_length > 0)) throw std::invalid_argument("camera orbit axis is zero");
    const Vec3 axis = scaled(path.orbit_axis, 1 / axis_length);
    const double height = dot(direction, axis);
    const Vec3 planar = subtract(direction, scaled(axis, height));
    const Vec3 start =
        length(planar) > 1e-12 ? scaled(planar, 1 / length(planar)) : perpendicular(axis);
    const Vec3 quarter = cross(axis, start);
    const double elevation = path.orbit_elevation_deg
                                 ? *path.orbit_elevation_deg * std::numbers::pi / 180
                                 : std::atan2(height, length(planar));
    const double azimuth = 2 * std::numbers::pi * time / path.orbit_period;
    direction =
        add(scaled(add(scaled(start, std::cos(azimuth)), scaled(quarter, std::sin(azimuth))),
                   std::cos(elevation)),
            scaled(axis, std::sin(elevation)));
    camera.up = axis;
  }
  if (!path.distance_keys.empty()) distance = interpolate_keyframes(path.distance_keys, time);
  if (!path.fov_keys.empty()) camera.vertical_fov_deg = interpolate_keyframes(path.fov_keys, time);
  const bool moved = path.orbit_period != 0 || !path.distance_keys.empty() || target.has_value();
  // A fixed camera keeps its position exactly, not as target + offset rounded.
  if (moved) camera.position = add(camera.target, scaled(direction, distance));
  return camera;
}

FollowSmoother::FollowSmoother(double time_constant) : time_constant_(time_constant) {
  if (!(time_constant >= 0)) throw std::invalid_argument("follow time constant must be >= 0");
}

std::array<double, 3> FollowSmoother::update(const std::array<double, 3>& target, double time) {
  if (!smoothed_ || time_constant_ == 0) {
    smoothed_ = target;
  } else {
    const double dt = std::max(time - last_time_, 0.0);
    const double fraction = 1 - std::exp(-dt / time_constant_);
    smoothed_ = add(*smoothed_, scaled(subtract(target, *smoothed_), fraction));
  }
  last_time_ = time;
  return *smoothed_;
}

}  // namespace sphlab::render
