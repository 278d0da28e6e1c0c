#pragma once
/// @file
/// The cross-product matrix: skew(a) * b == a.cross(b).
///
///   [a]x = [  0   -a3   a2 ]
///          [  a3   0   -a1 ]
///          [ -a2   a1   0  ]
/// (docs/conventions.md, "The cross-product matrix"; the lecture slides this project grew from
/// had the first row wrong.)

#include "rigid/math/types.hpp"

namespace rigid {

/// [a]x, the cross-product matrix of a: skew(a) * b == a.cross(b).
template <typename T>
[[nodiscard]] Mat3<T> skew(const Vec3<T>& a) {
  Mat3<T> S;
  S << T(0), -a.z(), a.y(),
       a.z(), T(0), -a.x(),
      -a.y(), a.x(), T(0);
  return S;
}

/// The inverse of skew on skew-symmetric matrices; for a general matrix, the axial vector of
/// its skew-symmetric part.
template <typename T>
[[nodiscard]] Vec3<T> unskew(const Mat3<T>& S) {
  return T(0.5) * Vec3<T>(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1));
}

}  // namespace rigid
