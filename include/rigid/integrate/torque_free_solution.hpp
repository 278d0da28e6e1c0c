#pragma once
/// @file
/// The closed-form motion of a free rigid body (no force, no torque): the body-frame angular
/// momentum from Jacobi elliptic functions and the orientation from it (Landau and Lifshitz,
/// Mechanics §37; Celledoni, Fasso, Safstrom and Zanna, SIAM J. Sci. Comput. 30, 2008).
/// The exact-free integrator advances a state by this flow; tests and benchmarks use
/// TorqueFreeSolution as the exact reference.
///
/// Physics, in the principal frame (moments I1, I2, I3, body angular momentum M = I Omega):
///   Euler:     dM/dt = M x Omega,         kinematics: dR/dt = R [Omega]x,   L = R M constant,
/// with two integrals, G^2 = |M|^2 and 2E = sum M_i^2 / I_i. Order the axes so that I2 is
/// the middle moment and axis 3 is the one M circulates about: the largest moment when
/// G^2 > 2E I2, the smallest when G^2 < 2E I2. In the second case the canonical axes are
/// (e3, -e2, e1) of the ascending order (a proper rotation, so Euler's equations keep their
/// form), I1 > I2 > I3, every formula below holds unchanged, and lambda is negative. With
///   r = (I3 - I2)/(I3 - I1),  s = (I2 - I1)/(I3 - I1)      (both in [0, 1], r + s = 1),
/// and mu = M / G, the solution is (LL §37, eqs. 37.10-37.11, rewritten without cancellation)
///   M1 = G a1 cn(tau), M2 = G a2 sn(tau), M3 = G a3 dn(tau),   tau = lambda (t - t0),
///   a1^2 = mu1^2 + mu2^2 I1 r / I2,   a2^2 = mu1^2 I2 / (I1 r) + mu2^2,
///   a3^2 = mu2^2 I3 s / I2 + mu3^2,
///   lambda = G (I3 - I1) sqrt(D / (I1 I2 I3)),   D = r (mu2^2 s / I2 + mu3^2 / I3),
///   m  = s (mu1^2 / I1 + mu2^2 r / I2) / D,
///   mc = 1 - m = (r mu3^2 / I3 - s mu1^2 / I1) / D.
/// Each a_i^2 and D is a sum of non-negative terms; 2E I3 - G^2 and G^2 - 2E I1, which LL
/// write as differences, never get formed. mc is the one genuine difference: its numerator
/// is the (signed) distance from the separatrix, known only as well as the state itself.
/// Substituting shows dM/dt = M x Omega with d sn = cn dn, d cn = -sn dn, d dn = -m sn cn.
///
/// Orientation. Let Rz be the rotation about the world axis along L (taken as z of an
/// "L frame"). With the z-x-z Euler angles of LL §35, body to L frame is
/// P = Rz(phi) Rx(theta) Rz(psi), and the last two factors are fixed by M alone:
/// B(M) = Rx(theta) Rz(psi) is the rotation whose rows are
///   ( M2, -M1, 0 ) / rho,   ( M1 M3, M2 M3, -rho^2 ) / (G rho),   M / G,   rho = |(M1, M2)|,
/// so that B M = G e_z. The precession angle obeys (LL eq. 37.15)
///   dphi/dt = G (M1^2/I1 + M2^2/I2) / (M1^2 + M2^2).
/// Writing M1^2 + M2^2 = G^2 - M3^2 with M3 = G a3 dn, dn^2 = 1 - m sn^2, this is
///   dphi/dt = G/I3 + G (I3 - I1) / (I1 I3 (1 + n sn^2 tau)),   n = I3 s / (I1 r),
/// and integrating, with Psi(u) = integral_0^u sn^2 / (1 + n sn^2),
///   phi(t) = G t / I1 - G (I3 - I1) n / (I1 I3 lambda) (Psi(tau1) - Psi(tau0)).
/// Psi is an incomplete elliptic integral of the third kind; for |u| <= K it is
///   Psi(u) = sn^3 R_J(cn^2, dn^2, 1, 1 + n sn^2) / 3    (DLMF 19.25.14 scaled by sn^2),
/// and Psi(u + 2K j) = Psi(u) + 2 j Psi(K), Psi(K) = R_J(0, mc, 1, 1 + n) / 3. Then
///   R(t) = R0 B(M0)^T Rz(phi) B(M(t)).
/// The initial phase tau0 (with sn, cn, dn fixed by M0) is u = sn R_F(cn^2, dn^2, 1) on
/// [-K, K] (DLMF 19.25.5), or +-2K - u when cn < 0.
///
/// Exact special cases, which the formulas above would divide by zero on:
///  - two equal moments (symmetric top): T = G^2/(2 I_t) + M_c^2 (1/I_c - 1/I_t)/2 is a sum
///    of two commuting terms, so R(t) = exp(t [L/I_t]x) R0 exp(t nu [e_c]x) with
///    nu = M_c (1/I_c - 1/I_t) (LL §33); all three equal: R(t) = exp(t [L/I]x) R0;
///  - M along a principal axis (two components exactly zero): steady rotation about it, also
///    about the middle axis (an unstable equilibrium is still an equilibrium).

#include <algorithm>
#include <array>
#include <cmath>

#include "rigid/body/mass_properties.hpp"
#include "rigid/body/state.hpp"
#include "rigid/math/elliptic.hpp"
#include "rigid/math/symmetric_eigen.hpp"
#include "rigid/math/so3.hpp"

namespace rigid {

/// I_body = V diag(moments) V^T with V a rotation (det +1). A diagonal I_body (the body axes
/// are principal, the fast path) gives V = E without any eigen-decomposition. Unlike
/// principal_axes() (mesh/principal_axes.hpp), which sorts the moments and fixes canonical
/// axes for presenting a mesh, this keeps the body's own axes and order when they are already
/// principal: the integrators only need some principal frame, and the cheapest one.
template <Scalar T>
struct BodyPrincipalFrame {
  Vec3<T> moments;                  ///< principal moments of inertia (kg m^2)
  Mat3<T> V = Mat3<T>::Identity();  ///< columns: the principal axes in body coordinates
  bool body_axes_are_principal = true;  ///< I_body was diagonal already: V = E
};

/// A principal frame of I_body (kg m^2, body axes), without decomposition when it is diagonal.
template <Scalar T>
[[nodiscard]] BodyPrincipalFrame<T> body_principal_frame(const Mat3<T>& I_body) {
  BodyPrincipalFrame<T> out;
  if (I_body(0, 1) == T(0) && I_body(0, 2) == T(0) && I_body(1, 2) == T(0) && I_body(1, 0) == T(0) &&
      I_body(2, 0) == T(0) && I_body(2, 1) == T(0)) {
    out.moments = I_body.diagonal();
    return out;
  }
  const auto eig = symmetric_eigen<T, 3>(I_body);
  out.moments = eig.values;
  out.V = eig.vectors;
  if (out.V.determinant() < T(0)) out.V.col(2) = -out.V.col(2);
  out.body_axes_are_principal = false;
  return out;
}

/// The torque-free flow over time t from body momentum M0: R(t) = R0 * rotation and
/// M(t) = rotation^T M0 (principal frame).
template <Scalar T>
struct TorqueFreeFlow {
  Mat3<T> rotation;  ///< the principal frame at t relative to t = 0
  Vec3<T> M;         ///< the angular momentum in the principal frame at t (kg m^2/s)
};

namespace detail {

/// A proper signed permutation P: canonical coordinate i is sign[i] * principal coordinate
/// index[i]; det P = +1 is kept by every construction below.
template <Scalar T>
struct SignedPermutation {
  std::array<int, 3> index{0, 1, 2};
  std::array<T, 3> sign{T(1), T(1), T(1)};

  [[nodiscard]] Vec3<T> to_canonical(const Vec3<T>& v) const {
    return {sign[0] * v[index[0]], sign[1] * v[index[1]], sign[2] * v[index[2]]};
  }
  [[nodiscard]] Vec3<T> from_canonical(const Vec3<T>& c) const {
    Vec3<T> v;
    for (int i = 0; i < 3; ++i) v[index[i]] = sign[i] * c[i];
    return v;
  }
  /// P^T A P: the canonical-frame matrix A seen in the principal frame.
  [[nodiscard]] Mat3<T> from_canonical(const Mat3<T>& A) const {
    Mat3<T> out;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) out(index[i], index[j]) = sign[i] * sign[j] * A(i, j);
    return out;
  }
};

/// Body to L frame, up to the precession angle: B M = |M| e_z (see the header comment).
template <Scalar T>
[[nodiscard]] Mat3<T> momentum_frame(const Vec3<T>& mu) {
  const T rho = std::hypot(mu[0], mu[1]);
  const T g = mu.norm();
  Mat3<T> B;
  B << mu[1] / rho, -mu[0] / rho, T(0),
       mu[0] * mu[2] / (g * rho), mu[1] * mu[2] / (g * rho), -rho / g,
       mu[0] / g, mu[1] / g, mu[2] / g;
  return B;
}

template <Scalar T>
[[nodiscard]] Mat3<T> rotation_about_axis(int axis, T angle) {
  Vec3<T> phi = Vec3<T>::Zero();
  phi[axis] = angle;
  return so3_exp(phi);
}

}  // namespace detail

/// The exact flow. J: principal moments (> 0), M0: body angular momentum in the principal
/// frame, t: any real time (negative runs the flow backwards).
template <Scalar T>
[[nodiscard]] TorqueFreeFlow<T> torque_free_flow(const Vec3<T>& J, const Vec3<T>& M0, T t) {
  // A few comparisons a call: the flow would otherwise return NaN, or throw a misleading
  // "argument too large" from the elliptic functions for a NaN t.
  if (!(J.array() > T(0)).all() || !J.allFinite())
    throw InvalidArgument(detail::concat("torque_free_flow: principal moments must be finite and > 0, got ", J.transpose()));
  if (!M0.allFinite())
    throw InvalidArgument(detail::concat("torque_free_flow: body angular momentum must be finite, got ", M0.transpose()));
  if (!std::isfinite(t)) throw InvalidArgument(detail::concat("torque_free_flow: time must be finite, got ", t));
  const T G = M0.norm();
  if (G == T(0) || t == T(0)) return {Mat3<T>::Identity(), M0};
  std::array<int, 3> ix{0, 1, 2};
  std::sort(ix.begin(), ix.end(), [&](int a, int b) { return J[a] < J[b]; });
  const T I_lo = J[ix[0]], I_mid = J[ix[1]], I_hi = J[ix[2]];

  // Moments equal to 16 ulps are treated as equal: the symmetric formula is then exact for
  // a body that differs from the given one by round-off in I.
  const T tie = T(16) * std::numeric_limits<T>::epsilon() * I_hi;
  if (I_hi - I_lo <= tie) {  // isotropic: Omega = M / I is constant
    const T I = (I_lo + I_mid + I_hi) / T(3);
    return {so3_exp<T>((t / I) * M0), M0};
  }
  if (I_mid - I_lo <= tie || I_hi - I_mid <= tie) {  // symmetric top, odd axis c
    const bool odd_is_hi = I_mid - I_lo <= tie;
    const int c = odd_is_hi ? ix[2] : ix[0];
    const T It = odd_is_hi ? (I_lo + I_mid) / T(2) : (I_mid + I_hi) / T(2);
    const T nu = M0[c] * (T(1) / J[c] - T(1) / It);
    const Mat3<T> D = so3_exp<T>((t / It) * M0) * detail::rotation_about_axis(c, t * nu);
    return {D, D.transpose() * M0};
  }
  const auto steady = [&]() -> TorqueFreeFlow<T> {
    return {so3_exp<T>(t * M0.cwiseQuotient(J)), M0};
  };
  if ((M0.array() == T(0)).count() >= 2) return steady();  // spin about a principal axis

  // The ascending frame, made proper by the sign of the middle axis.
  detail::SignedPermutation<T> P;
  P.index = ix;
  const bool even = (ix[0] == 0 && ix[1] == 1) || (ix[0] == 1 && ix[1] == 2) || (ix[0] == 2 && ix[1] == 0);
  P.sign[1] = even ? T(1) : T(-1);
  T I1 = I_lo, I2 = I_mid, I3 = I_hi;
  T r = (I3 - I2) / (I3 - I1), s = (I2 - I1) / (I3 - I1);
  Vec3<T> mu = P.to_canonical(M0) / G;
  T distance = r * mu[2] * mu[2] / I3 - s * mu[0] * mu[0] / I1;  // ~ G^2 - 2 E I2
  if (distance < T(0)) {  // circulation about the smallest moment: swap axes 1 and 3
    std::swap(P.index[0], P.index[2]);
    std::swap(P.sign[0], P.sign[2]);
    P.sign[1] = -P.sign[1];  // (e3, -e2, e1) is proper
    std::swap(I1, I3);
    std::swap(r, s);
    mu = P.to_canonical(M0) / G;
    distance = -distance;
  }
  if (mu[2] < T(0)) {  // the rotation by pi about axis 1 maps solutions to solutions
    P.sign[1] = -P.sign[1];
    P.sign[2] = -P.sign[2];
    mu = P.to_canonical(M0) / G;
  }
  const T m1 = mu[0] * mu[0], m2 = mu[1] * mu[1], m3 = mu[2] * mu[2];
  const T D = r * (m2 * s / I2 + m3 / I3);
  const T a1 = std::sqrt(m1 + m2 * I1 * r / I2);
  const T a2 = std::sqrt(m1 * I2 / (I1 * r) + m2);
  const T a3 = std::sqrt(m2 * I3 * s / I2 + m3);
  if (!(a1 > T(0)) || !(a2 > T(0)) || !(mu[2] > T(0)) || !(D > T(0))) return steady();  // underflow
  T m = s * (m1 / I1 + m2 * r / I2) / D;
  T mc = distance / D;
  // The smaller of the two is accurate; the other is re-formed from it exactly.
  if (m > mc) m = T(1) - mc; else mc = T(1) - m;
  // Signed: in the swapped frame (I3 < I1) the proper axes (e3, -e2, e1) run the phase
  // backwards (I1 a1 lambda = (I3 - I2) a2 a3 from Euler's first equation).
  const T lambda = G * (I3 - I1) * std::sqrt(D / (I1 * I2 * I3));
  const T n = I3 * s / (I1 * r);

  T cn0 = mu[0] / a1, sn0 = mu[1] / a2;
  const T dn0 = mu[2] / a3;
  if (mc == T(0) && cn0 < T(0)) {  // on the separatrix: the rotation by pi about axis 3
    P.sign[0] = -P.sign[0];
    P.sign[1] = -P.sign[1];
    mu = P.to_canonical(M0) / G;
    cn0 = -cn0;
    sn0 = -sn0;
  }
  const EllipticParameter<T> E(m, mc);
  const T K = E.K();
  const bool separatrix = (mc == T(0));
  // On the separatrix sn = tanh, so the phase is asinh(sn / cn) (sinh = tanh / sech), which
  // stays finite where cn^2 and dn^2 would underflow in R_F.
  const T u0 = (sn0 == T(0)) ? T(0)
               : separatrix  ? std::asinh(sn0 / cn0)
                             : sn0 * carlson_rf(cn0 * cn0, dn0 * dn0, T(1));
  long long j0 = 0;
  T tau0 = u0, orient0 = T(1);  // Psi(tau0) = 2 j0 Psi(K) + orient0 Psi(u0)
  if (cn0 < T(0)) {
    j0 = (sn0 >= T(0)) ? 1 : -1;
    tau0 = T(2) * T(j0) * K - u0;
    orient0 = T(-1);
  }
  const T tau1 = tau0 + lambda * t;
  const long long j1 = E.half_periods(tau1);
  const T u1 = (mc == T(0)) ? tau1 : tau1 - T(2) * T(j1) * K;
  JacobiElliptic<T> e1 = E.reduced(u1);
  const auto Psi = [&](T sn, T cn, T dn) {
    const T s2 = sn * sn;
    return (s2 == T(0)) ? T(0) : s2 * sn * carlson_rj(cn * cn, dn * dn, T(1), T(1) + n * s2) / T(3);
  };
  // On the separatrix Psi has a closed form: with tanh^2/(1 + n tanh^2) =
  // (1 - 1/(1 + n tanh^2)) / n and d/du [u + sqrt(n) atan(sqrt(n) tanh u)] = (1 + n)/(1 + n tanh^2 u),
  //   Psi(u) = (u - atan(sqrt(n) tanh u) / sqrt(n)) / (1 + n),
  // which also holds for u far out, where sech^2 u underflows and R_J(0, 0, 1, p) diverges.
  const auto Psi_separatrix = [&](T u) {
    const T rn = std::sqrt(n);
    return (u - std::atan(rn * std::tanh(u)) / rn) / (T(1) + n);
  };
  T phi = (G / I1) * t;
  if (n != T(0)) {
    T dPsi = separatrix ? Psi_separatrix(tau1) - Psi_separatrix(tau0)
                        : Psi(e1.sn, e1.cn, e1.dn) - orient0 * Psi(sn0, cn0, dn0);
    if (j1 != j0) dPsi += T(2) * T(j1 - j0) * carlson_rj(T(0), mc, T(1), T(1) + n) / T(3);
    // G (I3 - I1) n / (I1 I3 lambda) with lambda signed as above.
    phi -= (s / (I1 * I1 * r)) * std::sqrt(I1 * I2 * I3 / D) * dPsi;
  }
  if (j1 % 2 != 0) {
    e1.sn = -e1.sn;
    e1.cn = -e1.cn;
  }
  const Vec3<T> mu1(a1 * e1.cn, a2 * e1.sn, a3 * e1.dn);
  const Mat3<T> Rz = detail::rotation_about_axis(2, phi);
  const Mat3<T> Dc = detail::momentum_frame(mu).transpose() * Rz * detail::momentum_frame(mu1);
  return {P.from_canonical(Dc), G * P.from_canonical(mu1)};
}

/// The closed-form motion from given initial conditions, for use as an exact reference.
template <Scalar T>
class TorqueFreeSolution {
 public:
  /// principal_moments: I1, I2, I3 > 0 (the body axes are principal); w_body0: body-frame
  /// angular velocity at t = 0; R0: body to world at t = 0.
  TorqueFreeSolution(const Vec3<T>& principal_moments, const Vec3<T>& w_body0,
                     const Mat3<T>& R0 = Mat3<T>::Identity())
      : J_(principal_moments), M0_(principal_moments.cwiseProduct(w_body0)), R0_(R0) {
    if (!(J_.array() > T(0)).all() || !J_.allFinite())
      throw InvalidArgument(detail::concat("principal moments must be finite and > 0, got ", J_.transpose()));
    if (!w_body0.allFinite())
      throw InvalidArgument(detail::concat("initial angular velocity must be finite, got ", w_body0.transpose()));
    // A rotation to sqrt(eps): a matrix converted from a lower precision passes.
    if (!R0.allFinite() || orthonormality_error(R0) > std::sqrt(std::numeric_limits<T>::epsilon()))
      throw InvalidArgument(detail::concat("initial orientation must be a rotation, got\n", R0));
  }

  /// From a state and general mass properties: the motion of that state with no loads.
  template <OrientationRepresentation O>
    requires std::same_as<typename O::Scalar, T>
  static TorqueFreeSolution from_state(const MassProperties<T>& m, const State<O>& s) {
    require_finite(s, "state for the torque-free solution");
    const BodyPrincipalFrame<T> axes = body_principal_frame(m.I_body());
    const Mat3<T> R_principal = s.R_wb() * axes.V;
    const Vec3<T> M0 = R_principal.transpose() * s.L_world;
    TorqueFreeSolution out(axes.moments, M0.cwiseQuotient(axes.moments), R_principal);
    out.V_ = axes.V;
    return out;
  }

  /// The flow from time 0 to t (s), in the principal frame.
  [[nodiscard]] TorqueFreeFlow<T> flow(T t) const { return torque_free_flow(J_, M0_, t); }
  /// Body-frame quantities (body = the frame the solution was given in).
  [[nodiscard]] Vec3<T> angular_momentum_body(T t) const { return V_ * flow(t).M; }
  /// The angular velocity in the body frame at t (rad/s).
  [[nodiscard]] Vec3<T> angular_velocity_body(T t) const { return V_ * flow(t).M.cwiseQuotient(J_); }
  /// Body to world at time t.
  [[nodiscard]] Mat3<T> orientation(T t) const { return R0_ * flow(t).rotation * V_.transpose(); }
  /// L in the world frame, constant (kg m^2/s).
  [[nodiscard]] Vec3<T> angular_momentum_world() const { return R0_ * M0_; }
  /// The kinetic energy, constant (J).
  [[nodiscard]] T energy() const { return T(0.5) * M0_.dot(M0_.cwiseQuotient(J_)); }
  /// The principal moments J1, J2, J3 (kg m^2).
  [[nodiscard]] const Vec3<T>& principal_moments() const { return J_; }

 private:
  Vec3<T> J_;
  Vec3<T> M0_;
  Mat3<T> R0_;
  Mat3<T> V_ = Mat3<T>::Identity();
};

}  // namespace rigid
