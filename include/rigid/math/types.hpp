#pragma once
// The scalar-templated Eigen aliases every other header speaks in.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rigid {

template <typename T> using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T> using Vec4 = Eigen::Matrix<T, 4, 1>;
template <typename T> using Mat3 = Eigen::Matrix<T, 3, 3>;
template <typename T> using Quat = Eigen::Quaternion<T>;

// The scalars the library is tested on; any IEEE floating type should work.
template <typename T>
concept Scalar = std::is_floating_point_v<T>;

}  // namespace rigid
