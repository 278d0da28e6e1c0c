#pragma once
/// @file
/// The closest point of a segment and of a triangle to a point (Ericson, "Real-Time Collision
/// Detection", 2005, §5.1). Plain geometry, apart from the contact kernels that use it
/// (primitive_contacts.hpp, mesh_contacts.hpp) because the point queries (point_query.hpp) and
/// the shape casts (shape_cast.hpp) need the same closest points.

#include <algorithm>

#include "rigid/math/types.hpp"

namespace rigid::detail {

// The closest point to p on the segment [p0, p1].
template <Scalar T>
Vec3<T> closest_on_segment(const Vec3<T>& p0, const Vec3<T>& p1, const Vec3<T>& p) {
  const Vec3<T> d = p1 - p0;
  const T dd = d.squaredNorm();
  if (!(dd > T(0))) return p0;
  return p0 + std::clamp((p - p0).dot(d) / dd, T(0), T(1)) * d;
}

// The closest point of triangle (a, b, c) to p, by its Voronoi regions (Ericson, "Real-Time
// Collision Detection", 2005, §5.1.5). `interior` tells whether it is inside the face.
template <Scalar T>
Vec3<T> closest_on_triangle(const Vec3<T>& p, const Vec3<T>& a, const Vec3<T>& b, const Vec3<T>& c, bool& interior) {
  interior = false;
  const Vec3<T> ab = b - a, ac = c - a, ap = p - a;
  const T d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= T(0) && d2 <= T(0)) return a;
  const Vec3<T> bp = p - b;
  const T d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= T(0) && d4 <= d3) return b;
  const T vc = d1 * d4 - d3 * d2;
  if (vc <= T(0) && d1 >= T(0) && d3 <= T(0)) return a + d1 / (d1 - d3) * ab;
  const Vec3<T> cp = p - c;
  const T d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= T(0) && d5 <= d6) return c;
  const T vb = d5 * d2 - d1 * d6;
  if (vb <= T(0) && d2 >= T(0) && d6 <= T(0)) return a + d2 / (d2 - d6) * ac;
  const T va = d3 * d6 - d5 * d4;
  if (va <= T(0) && (d4 - d3) >= T(0) && (d5 - d6) >= T(0)) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const T denom = T(1) / (va + vb + vc);
  interior = true;
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace rigid::detail
