#pragma once
/// @file
/// The scalar-templated Eigen aliases every other header speaks in.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rigid {

/// A column 3-vector (a position, velocity, force, ... in the frame its name says).
template <typename T> using Vec3 = Eigen::Matrix<T, 3, 1>;
/// A column 4-vector (quaternion coefficients [x y z w], Eigen's order).
template <typename T> using Vec4 = Eigen::Matrix<T, 4, 1>;
/// A 3x3 matrix (a rotation, an inertia tensor).
template <typename T> using Mat3 = Eigen::Matrix<T, 3, 3>;
/// A quaternion (w, x, y, z); a unit one is a rotation.
template <typename T> using Quat = Eigen::Quaternion<T>;

/// The scalars the library is tested on; any IEEE floating type should work.
template <typename T>
concept Scalar = std::is_floating_point_v<T>;

}  // namespace rigid
