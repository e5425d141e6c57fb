#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "render/camera_path.hpp"
#include "render/presets.hpp"

namespace sphlab::render {
namespace {

using Vec3 = std::array<double, 3>;

// Positions here are of order 10; double rounding through trigonometry stays far below this.
constexpr double kTolerance = 1e-9;

void expect_near(const Vec3& actual, const Vec3& expected, double tolerance) {
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(actual[i], expected[i], tolerance) << i;
}

double distance(const Vec3& a, const Vec3& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

Camera base_camera() {
  Camera camera;
  camera.position = {10, 0, 3};
  camera.target = {1, 2, 0};
  return camera;
}

TEST(CameraPath, EmptyPathIsTheFixedBaseCamera) {
  const Camera camera = camera_at(123.0, CameraPath{}, base_camera());
  expect_near(camera.position, base_camera().position, 0);
  expect_near(camera.target, base_camera().target, 0);
  EXPECT_EQ(camera.vertical_fov_deg, base_camera().vertical_fov_deg);
}

TEST(CameraPath, OrbitStartsAtTheBaseCameraAndReturnsAfterOnePeriod) {
  CameraPath path;
  path.orbit_period = 600;
  const Camera start = camera_at(0, path, base_camera());
  expect_near(start.position, base_camera().position, kTolerance);
  const Camera again = camera_at(600, path, base_camera());
  expect_near(again.position, start.position, kTolerance);

  // Half way round: opposite side of the axis through the target, same height and distance.
  const Camera half = camera_at(300, path, base_camera());
  EXPECT_NEAR(distance(half.position, half.target), distance(start.position, start.target),
              kTolerance);
  EXPECT_NEAR(half.position[2], start.position[2], kTolerance);
  EXPECT_NEAR(half.position[0] - 1, -(start.position[0] - 1), kTolerance);
  EXPECT_NEAR(half.position[1] - 2, -(start.position[1] - 2), kTolerance);
  expect_near(half.up, path.orbit_axis, 0);
}

TEST(CameraPath, OrbitCanSetItsElevation) {
  CameraPath path;
  path.orbit_period = 100;
  path.orbit_elevation_deg = 30;
  const Camera camera = camera_at(37, path, base_camera());
  const double r = distance(camera.position, camera.target);
  EXPECT_NEAR(std::asin((camera.position[2] - camera.target[2]) / r) * 180 / std::numbers::pi, 30,
              1e-9);
}

TEST(CameraPath, ZoomKeysSetTheDistanceAndFieldOfView) {
  CameraPath path;
  path.distance_keys = {{0, 20}, {10, 5}, {30, 8}};
  path.fov_keys = {{5, 40}, {25, 20}};
  for (const Keyframe& key : path.distance_keys) {
    const Camera camera = camera_at(key.time, path, base_camera());
    EXPECT_NEAR(distance(camera.position, camera.target), key.value, kTolerance);
  }
  EXPECT_DOUBLE_EQ(camera_at(25, path, base_camera()).vertical_fov_deg, 20);
  EXPECT_DOUBLE_EQ(camera_at(-3, path, base_camera()).vertical_fov_deg, 40);  // held before
}

TEST(Keyframes, HitTheirValuesExactlyAtKeyTimes) {
  const std::vector<Keyframe> keys{{0, 1}, {2, 4}, {3, 4}, {7, -2}, {8, 10}};
  for (const Keyframe& key : keys) EXPECT_EQ(interpolate_keyframes(keys, key.time), key.value);
  EXPECT_EQ(interpolate_keyframes(keys, -5), 1);
  EXPECT_EQ(interpolate_keyframes(keys, 50), 10);
}

TEST(Keyframes, AreContinuousWithContinuousSlopeAndDoNotOvershoot) {
  const std::vector<Keyframe> keys{{0, 1}, {2, 4}, {3, 4}, {7, -2}, {8, 10}};
  const double step = 1e-6;
  for (const Keyframe& key : keys) {
    const double before = interpolate_keyframes(keys, key.time - step);
    const double at = interpolate_keyframes(keys, key.time);
    const double after = interpolate_keyframes(keys, key.time + step);
    // A finite slope moves the value by O(step) across a key...
    EXPECT_NEAR(before, at, 1e-4);
    EXPECT_NEAR(after, at, 1e-4);
    // ...and the slopes either side agree (a kink would differ by O(1)); second differences
    // over 1e-6 carry rounding of about 1e-10 / 1e-6.
    EXPECT_NEAR((at - before) / step, (after - at) / step, 1e-3) << "at t = " << key.time;
  }
  // Between two keys the curve stays within their values (monotone interpolation).
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    const double low = std::min(keys[i].value, keys[i + 1].value);
    const double high = std::max(keys[i].value, keys[i + 1].value);
    for (int k = 0; k <= 100; ++k) {
      const double t = keys[i].time + (keys[i + 1].time - keys[i].time) * k / 100;
      const double v = interpolate_keyframes(keys, t);
      EXPECT_GE(v, low - 1e-12);
      EXPECT_LE(v, high + 1e-12);
    }
  }
}

TEST(Keyframes, RefuseNoKeysOrTimesOutOfOrder) {
  EXPECT_THROW(interpolate_keyframes({}, 0), std::invalid_argument);
  const std::vector<Keyframe> unordered{{1, 0}, {1, 2}};
  EXPECT_THROW(interpolate_keyframes(unordered, 0), std::invalid_argument);
}

TEST(FollowSmoother, ConvergesToAFixedTarget) {
  FollowSmoother smoother(2.0);
  const Vec3 start{0, 0, 0}, target{10, -4, 2};
  expect_near(smoother.update(start, 0), start, 0);
  Vec3 smoothed{};
  for (int frame = 1; frame <= 300; ++frame) smoothed = smoother.update(target, frame * 0.1);
  // 30 s is 15 time constants: within exp(-15) of the way, about 3e-7 of the 11 m offset.
  expect_near(smoothed, target, 1e-5);
}

TEST(FollowSmoother, DoesNotDependOnTheFrameRate) {
  FollowSmoother coarse(1.0), fine(1.0);
  const Vec3 target{1, 0, 0};
  coarse.update({0, 0, 0}, 0);
  fine.update({0, 0, 0}, 0);
  Vec3 a{}, b{};
  for (int i = 1; i <= 10; ++i) a = coarse.update(target, i * 0.1);
  for (int i = 1; i <= 100; ++i) b = fine.update(target, i * 0.01);
  // Exponential smoothing composes exactly; only rounding differs.
  expect_near(a, b, 1e-12);
  EXPECT_NEAR(a[0], 1 - std::exp(-1.0), 1e-12);
}

TEST(FollowSmoother, MovesTheCameraWithTheTarget) {
  CameraPath path;
  const Vec3 followed{5, 5, 5};
  const Camera camera = camera_at(0, path, base_camera(), followed);
  expect_near(camera.target, followed, 0);
  const Vec3 offset{camera.position[0] - followed[0], camera.position[1] - followed[1],
                    camera.position[2] - followed[2]};
  expect_near(offset, {9, -2, 3}, kTolerance);  // the base camera's own offset
}

TEST(FramePresets, NameTheLectureSizes) {
  EXPECT_EQ(frame_size(FramePreset::hd1080).width, 1920);
  EXPECT_EQ(frame_size(FramePreset::hd1080).height, 1080);
  EXPECT_EQ(frame_size(FramePreset::hd720).width, 1280);
  EXPECT_EQ(frame_size(FramePreset::hd720).height, 720);
}

}  // namespace
}  // namespace sphlab::render
