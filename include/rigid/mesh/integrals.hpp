#pragma once
/// @file
/// The raw volume and surface integrals of a triangle mesh about a reference point o, with no
/// validation: the building block of validation (signed volume) and of mass properties.
///
/// Solid (divergence theorem): for a closed surface, the integral over the enclosed volume of
/// a polynomial equals a sum over the triangles of the same integral over the signed
/// tetrahedron (o, a, b, c); this is the surface-integral method of Mirtich 1996 ("Fast and
/// accurate computation of polyhedral mass properties") and Eberly ("Polyhedral Mass
/// Properties (Revisited)") written per tetrahedron. With a, b, c relative to o:
///   V_t         = a . (b x c) / 6
///   int r dV    = V_t (a + b + c) / 4
///   int r r^T dV = V_t / 20 (a a^T + b b^T + c c^T + s s^T),   s = a + b + c
/// (the tetrahedron is the image of the unit one under [a b c], whose second moments are
/// int x^2 = 1/60, int x y = 1/120 by direct integration).
/// Shell: a triangle of area A has int r dA = A s / 3 and int r r^T dA = A / 12 (a a^T + b b^T +
/// c c^T + s s^T) (the image of the unit triangle, int x^2 = 1/12, int x y = 1/24).
///
/// Taking o near the centroid matters: the terms grow with |o - mesh|^3 while the result does
/// not, so far from the origin raw sums cancel catastrophically. The sums run in blocks of
/// kBlock triangles, so the round-off grows like (kBlock + n / kBlock) eps instead of n eps.

#include <cmath>
#include <cstddef>
#include <type_traits>

#include "rigid/mesh/triangle_mesh.hpp"

namespace rigid {

/// The raw integrals of a mesh about a reference point o, in the mesh's coordinates (unit density).
template <Scalar T>
struct MeshIntegrals {
  Vec3<T> reference = Vec3<T>::Zero();  ///< o (m): every moment below is about this point
  T measure = T(0);                     ///< signed volume (m^3, solid) or area (m^2, shell)
  T magnitude = T(0);                   ///< sum of |per-triangle measure|: the scale of its round-off
  Vec3<T> first = Vec3<T>::Zero();      ///< integral of (r - o) (m^4 solid, m^3 shell)
  Mat3<T> second = Mat3<T>::Zero();     ///< integral of (r - o)(r - o)^T (m^5 solid, m^4 shell)
  std::size_t terms = 0;                ///< triangles summed
};

namespace detail {

inline constexpr std::size_t kIntegralBlock = 1024;

template <Scalar T>
struct MomentSums {
  T m{}, abs_m{}, sx{}, sy{}, sz{}, xx{}, yy{}, zz{}, xy{}, yz{}, zx{};

  void add(const MomentSums& o) {
    m += o.m; abs_m += o.abs_m;
    sx += o.sx; sy += o.sy; sz += o.sz;
    xx += o.xx; yy += o.yy; zz += o.zz; xy += o.xy; yz += o.yz; zx += o.zx;
  }
  // w: this triangle's weight, 6 V_t (solid) or 2 A_t (shell).
  void add_triangle(T w, T abs_w, const Vec3<T>& a, const Vec3<T>& b, const Vec3<T>& c) {
    const Vec3<T> s = a + b + c;
    m += w;
    abs_m += abs_w;
    sx += w * s.x(); sy += w * s.y(); sz += w * s.z();
    xx += w * (a.x() * a.x() + b.x() * b.x() + c.x() * c.x() + s.x() * s.x());
    yy += w * (a.y() * a.y() + b.y() * b.y() + c.y() * c.y() + s.y() * s.y());
    zz += w * (a.z() * a.z() + b.z() * b.z() + c.z() * c.z() + s.z() * s.z());
    xy += w * (a.x() * a.y() + b.x() * b.y() + c.x() * c.y() + s.x() * s.y());
    yz += w * (a.y() * a.z() + b.y() * b.z() + c.y() * c.z() + s.y() * s.z());
    zx += w * (a.z() * a.x() + b.z() * b.x() + c.z() * c.x() + s.z() * s.x());
  }
};

// measure_scale, first_scale, second_scale turn the weighted sums into integrals.
template <Scalar T, typename Weight>
MeshIntegrals<T> integrate(const TriangleMesh<T>& mesh, const Vec3<T>& o, Weight weight,
                           T measure_scale, T first_scale, T second_scale) {
  MomentSums<T> total, block;
  std::size_t in_block = 0;
  const auto& V = mesh.vertices;
  for (const auto& t : mesh.triangles) {
    const Vec3<T> a = V[t[0]] - o, b = V[t[1]] - o, c = V[t[2]] - o;
    const T w = weight(a, b, c);
    block.add_triangle(w, std::abs(w), a, b, c);
    if (++in_block == kIntegralBlock) {
      total.add(block);
      block = {};
      in_block = 0;
    }
  }
  total.add(block);

  MeshIntegrals<T> out;
  out.reference = o;
  out.measure = total.m * measure_scale;
  out.magnitude = total.abs_m * measure_scale;
  out.first = Vec3<T>(total.sx, total.sy, total.sz) * first_scale;
  out.second << total.xx, total.xy, total.zx,  //
      total.xy, total.yy, total.yz,            //
      total.zx, total.yz, total.zz;
  out.second *= second_scale;
  out.terms = mesh.triangles.size();
  return out;
}

}  // namespace detail

/// Signed-volume integrals about o (m, mesh coordinates). Indices must be in range (validate first).
template <Scalar T>
[[nodiscard]] MeshIntegrals<T> solid_integrals(const TriangleMesh<T>& mesh, const std::type_identity_t<Vec3<T>>& o) {
  // Weight 6 V_t = a . (b x c): V = sum / 6, first = sum s / 24, second = sum (...) / 120.
  return detail::integrate<T>(
      mesh, o, [](const Vec3<T>& a, const Vec3<T>& b, const Vec3<T>& c) { return a.dot(b.cross(c)); },
      T(1) / T(6), T(1) / T(24), T(1) / T(120));
}

/// Surface integrals (unit surface density) about o (m, mesh coordinates); orientation does not enter.
template <Scalar T>
[[nodiscard]] MeshIntegrals<T> shell_integrals(const TriangleMesh<T>& mesh, const std::type_identity_t<Vec3<T>>& o) {
  // Weight 2 A_t = |(b - a) x (c - a)|: A = sum / 2, first = sum s / 6, second = sum (...) / 24.
  return detail::integrate<T>(
      mesh, o,
      [](const Vec3<T>& a, const Vec3<T>& b, const Vec3<T>& c) { return (b - a).cross(c - a).norm(); },
      T(1) / T(2), T(1) / T(6), T(1) / T(24));
}

}  // namespace rigid
