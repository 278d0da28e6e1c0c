#pragma once
/// @file
/// Principal moments and axes of an inertia tensor: I = axes diag(moments) axes^T with the
/// moments ascending and axes a rotation (columns right-handed, det +1).
///
/// The eigenvectors of a repeated moment are any basis of its eigenspace, and which one
/// Eigen's solver returns depends on round-off. So moments closer than sqrt(eps) of the
/// largest count as repeated and their axes are fixed by a rule that depends only on the
/// distinct axis: below that gap the solver's vectors are uncertain by more than sqrt(eps)
/// anyway (their error is eps |I| / gap), while the canonical axes diagonalise I to within the
/// gap, which is also below sqrt(eps) |I|.
///   all three repeated: the mesh's own axes (identity);
///   two repeated: the distinct axis v, then the mesh axis e_k least aligned with v (lowest k
///     on ties) projected onto the plane normal to v, then their cross product;
///   all distinct: the solver's axes.
/// Every distinct axis is signed so its largest-magnitude component is positive (lowest index
/// on ties), and the last axis is the cross product of the first two.

#include <algorithm>
#include <cmath>
#include <limits>

#include "rigid/error.hpp"
#include "rigid/math/symmetric_eigen.hpp"
#include "rigid/math/types.hpp"

namespace rigid {

/// I = axes diag(moments) axes^T: the principal decomposition of an inertia tensor.
template <Scalar T>
struct PrincipalAxes {
  Vec3<T> moments = Vec3<T>::Zero();  ///< principal moments (kg m^2), ascending
  Mat3<T> axes = Mat3<T>::Identity();   ///< columns: the principal axes in the tensor's frame, a rotation (det +1)
};

namespace detail {

template <Scalar T>
[[nodiscard]] Vec3<T> canonical_sign(const Vec3<T>& v) {
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(v[i]) > std::abs(v[k])) k = i;
  return v[k] < T(0) ? Vec3<T>(-v) : v;
}

// A unit vector normal to the unit vector v: the coordinate axis least aligned with v,
// with its v component removed.
template <Scalar T>
[[nodiscard]] Vec3<T> canonical_normal(const Vec3<T>& v) {
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(v[i]) < std::abs(v[k])) k = i;
  const Vec3<T> e = Vec3<T>::Unit(k);
  return (e - e.dot(v) * v).normalized();
}

}  // namespace detail

/// The principal moments (ascending) and axes (canonical, as the file comment says) of an
/// inertia tensor (kg m^2); throws InvalidArgument for a non-finite entry.
template <Scalar T>
[[nodiscard]] PrincipalAxes<T> principal_axes(const Mat3<T>& inertia) {
  if (!inertia.allFinite())
    throw InvalidArgument(detail::concat("inertia tensor has a non-finite entry:\n", inertia));
  const auto eig = symmetric_eigen<T, 3>(T(0.5) * (inertia + inertia.transpose()));

  PrincipalAxes<T> out;
  out.moments = eig.values;
  const Mat3<T>& V = eig.vectors;
  const Vec3<T>& m = out.moments;
  const T gap = std::sqrt(std::numeric_limits<T>::epsilon()) *
                std::max(std::abs(m[0]), std::abs(m[2]));
  const bool low_pair = m[1] - m[0] <= gap, high_pair = m[2] - m[1] <= gap;

  if (low_pair && high_pair) {
    out.axes.setIdentity();
  } else if (low_pair) {
    const Vec3<T> v = detail::canonical_sign<T>(V.col(2).normalized());
    const Vec3<T> u = detail::canonical_normal(v);
    out.axes.col(0) = u;
    out.axes.col(1) = v.cross(u);
    out.axes.col(2) = v;
  } else if (high_pair) {
    const Vec3<T> v = detail::canonical_sign<T>(V.col(0).normalized());
    const Vec3<T> u = detail::canonical_normal(v);
    out.axes.col(0) = v;
    out.axes.col(1) = u;
    out.axes.col(2) = v.cross(u);
  } else {
    out.axes.col(0) = detail::canonical_sign<T>(V.col(0).normalized());
    out.axes.col(1) = detail::canonical_sign<T>(V.col(1).normalized());
    out.axes.col(2) = out.axes.col(0).cross(out.axes.col(1));
  }
  return out;
}

}  // namespace rigid
