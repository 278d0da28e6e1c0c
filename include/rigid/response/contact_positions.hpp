#pragma once
/// @file
/// The position pass of ContactSolver (contact_solver.hpp's file comment, "positions"): the
/// nonlinear Gauss-Seidel projection, its level-by-level shock pass for heavy bodies on light
/// ones, and the penetration it leaves. Members of ContactSolver, defined here so that the
/// position pass, which moves poses, reads apart from the velocity passes, which move
/// momenta. contact_solver.hpp includes this header at its end.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "rigid/math/so3.hpp"
#include "rigid/response/contact_solver.hpp"
#include "rigid/response/impulse.hpp"

namespace rigid {

template <Scalar T>
T ContactSolver<T>::solve_positions(const std::vector<ContactConstraint<T>>& cs, std::vector<SolverBody<T>>& bodies,
                                    const SolverSettings<T>& s, const std::vector<int>* level,
                                    const std::vector<std::uint32_t>* order,
                                    const std::vector<std::uint32_t>* starts) {
  for (int it = 0; it < s.position_iterations; ++it) {
    bool done = true;
    for (const auto& c : cs) done = !project_points(&c, 1, bodies, s) && done;
    if (done) break;
  }
  if (level && order && starts) shock_positions(cs, bodies, s, *level, *order, *starts);
  T worst = T(0);
  for (const auto& c : cs) worst = std::max(worst, penetration_of(&c, 1, bodies));
  return worst;
}

template <Scalar T>
void ContactSolver<T>::shock_positions(const std::vector<ContactConstraint<T>>& cs, std::vector<SolverBody<T>>& bodies,
                                       const SolverSettings<T>& s, const std::vector<int>& level,
                                       const std::vector<std::uint32_t>& order, const std::vector<std::uint32_t>& starts) {
  if (s.position_iterations > 0) {
    for (const std::uint32_t m : order) {
      const std::uint32_t first = starts[m], last = starts[m + 1];
      const ContactConstraint<T>& head = cs[first];
      const int L = std::max(level[head.a], level[head.b]);
      const Movable mv{level[head.a] >= L, level[head.b] >= L};
      if (mv.a == mv.b) continue;  // same level: no body below the other
      const T inv_upper = bodies[mv.a ? head.a : head.b].dyn.inv_mass;
      const T inv_lower = bodies[mv.a ? head.b : head.a].dyn.inv_mass;
      if (!(inv_lower > s.shock_mass_ratio * inv_upper)) continue;
      for (int it = 0; it < s.position_iterations; ++it) {
        bool done = true;
        for (std::uint32_t k = first; k < last; ++k)
          done = !project_out(cs[k], bodies[cs[k].a], bodies[cs[k].b], s, mv) && done;
        if (done) break;
      }
    }
  }
}

template <Scalar T>
bool ContactSolver<T>::project_points(const ContactConstraint<T>* c, int count, std::vector<SolverBody<T>>& bodies,
                                      const SolverSettings<T>& s) {
  bool corrected = false;
  for (int i = 0; i < count; ++i) corrected = project_out(c[i], bodies[c[i].a], bodies[c[i].b], s, Movable{}) || corrected;
  return corrected;
}

template <Scalar T>
T ContactSolver<T>::penetration_of(const ContactConstraint<T>* c, int count, const std::vector<SolverBody<T>>& bodies) {
  T worst = T(0);
  for (int i = 0; i < count; ++i) {
    const SolverBody<T>& A = bodies[c[i].a];
    const SolverBody<T>& B = bodies[c[i].b];
    worst = std::max(worst, -c[i].n.dot(c[i].surface_a(A.x, A.R) - c[i].surface_b(B.x, B.R)));
  }
  return worst;
}

template <Scalar T>
bool ContactSolver<T>::project_out(const ContactConstraint<T>& c, SolverBody<T>& A, SolverBody<T>& B, const SolverSettings<T>& s,
                                   Movable mv) {
  const Vec3<T> pa = c.surface_a(A.x, A.R), pb = c.surface_b(B.x, B.R);
  const T sep = c.n.dot(pa - pb);
  const T C = std::clamp(s.baumgarte * (sep + s.linear_slop), -s.max_correction, T(0));
  if (C == T(0)) return false;
  const bool move_a = mv.a && A.dyn.inv_mass > T(0), move_b = mv.b && B.dyn.inv_mass > T(0);
  const Vec3<T> ra = pa - A.x, rb = pb - B.x;
  const ImpulseBody<T> frozen{};
  const T k = inverse_effective_mass(move_a ? A.dyn : frozen, ra, move_b ? B.dyn : frozen, rb, c.n);
  if (!(k > T(0))) return true;
  const Vec3<T> P = (-C / k) * c.n;
  // Moving two dynamic bodies apart by P / m_a and -P / m_b keeps their centre of mass but
  // changes their orbital angular momentum by P x (v_a - v_b): the correction acts as an
  // impulse pair at one world point, P / tau and back after tau -> 0, whose two impulses
  // conserve angular momentum, and over that tau the bodies' lever arms turn the orbital
  // change into spin: L_a += (v_a - u) x P, L_b -= (v_b - u) x P, with u the pair's
  // centre-of-mass velocity (the frame in which the pulses' point rests). A pair with a body
  // that cannot move exchanges momentum with it anyway and gets no such term.
  if (move_a && move_b) {
    const T ma = T(1) / A.dyn.inv_mass, mb = T(1) / B.dyn.inv_mass;
    const Vec3<T> u = (ma * A.dyn.v + mb * B.dyn.v) / (ma + mb);
    A.L_correction += (A.dyn.v - u).cross(P);
    B.L_correction -= (B.dyn.v - u).cross(P);
  }
  if (move_a) {
    A.x += A.dyn.inv_mass * P;
    A.R = so3_cayley_left<T>(A.dyn.inv_inertia * ra.cross(P), A.R);
  }
  if (move_b) {
    B.x -= B.dyn.inv_mass * P;
    B.R = so3_cayley_left<T>(Vec3<T>(-(B.dyn.inv_inertia * rb.cross(P))), B.R);
  }
  return true;
}

}  // namespace rigid
