#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace sphlab {

// Positions, velocities and accelerations: three doubles, no alignment padding, so arrays of
// them are dense (24 bytes each) and the per-field arrays of `Particles` stay cache friendly.
using Vec3 = Eigen::Vector3d;
// Velocity gradients, (grad v)_ab = d v_a / d x_b: nine doubles, no padding either.
using Mat3 = Eigen::Matrix3d;

}  // namespace sphlab
