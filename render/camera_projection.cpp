#include "render/camera_projection.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "render/vec3.hpp"

namespace sphlab::render {
namespace {

// The world axis most perpendicular to `direction`.
Vec3 least_aligned_axis(const Vec3& direction) {
  Vec3 axis{0, 0, 0};
  std::size_t smallest = 0;
  for (std::size_t i = 1; i < 3; ++i) {
    if (std::abs(direction[i]) < std::abs(direction[smallest])) smallest = i;
  }
  axis[smallest] = 1;
  return axis;
}

}  // namespace

double CameraProjection::depth_of(const std::array<double, 3>& point) const {
  return dot(subtract(point, position), forward);
}

CameraProjection make_projection(const Camera& camera, int width, int height) {
  const Vec3 to_target = subtract(camera.target, camera.position);
  if (!(length(to_target) > 0)) {
    throw std::invalid_argument("camera target coincides with its position");
  }
  if (!(camera.vertical_fov_deg > 0 && camera.vertical_fov_deg < 180)) {
    throw std::invalid_argument("camera vertical_fov_deg must be in (0, 180)");
  }
  const Vec3 forward = normalised(to_target);
  // Parallel within ~0.06 degrees counts as degenerate: the basis would be numerically unstable.
  Vec3 right = cross(forward, camera.up);
  if (!(length(camera.up) > 0) || length(right) < 1e-6 * length(camera.up)) {
    right = cross(forward, least_aligned_axis(forward));
  }
  right = normalised(right);
  const Vec3 up = cross(right, forward);

  CameraProjection projection;
  projection.position = camera.position;
  projection.forward = forward;
  // Rows of the rotation are right, up and −forward; the translation moves the camera to 0.
  const std::array<Vec3, 3> rows{right, up, Vec3{-forward[0], -forward[1], -forward[2]}};
  for (std::size_t row = 0; row < 3; ++row) {
    for (std::size_t column = 0; column < 3; ++column) {
      projection.view[column * 4 + row] = static_cast<float>(rows[row][column]);
    }
    projection.view[12 + row] = static_cast<float>(-dot(rows[row], camera.position));
  }
  projection.view[15] = 1;

  const double half_fov = camera.vertical_fov_deg * std::numbers::pi / 360.0;
  projection.focal = 1.0 / std::tan(half_fov);
  projection.aspect = static_cast<double>(width) / height;
  projection.focal_px = projection.focal * height / 2.0;
  return projection;
}

}  // namespace sphlab::render
