#pragma once
// The free-body problems of the work-precision sweep (issue 6), defined once for rigid's sweep
// and for the peer programs, with their exact answers and the error measures both report.
//
// Every problem is one solid box (principal axes = body axes), R(0) = identity, so body and
// world frames agree at t = 0. The exact motion is
//   rotation  the closed-form torque-free flow (TorqueFreeSolution, Jacobi elliptic functions;
//             Landau and Lifshitz, Mechanics §37), evaluated in long double;
//   position  x(t) = x0 + v0 t + g t^2 / 2 (uniform gravity exerts no torque about the centre
//             of mass, so the rotation stays torque-free).

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string_view>
#include <vector>

#include "rigid/body/mass_properties.hpp"
#include "rigid/integrate/torque_free_solution.hpp"
#include "rigid/math/so3.hpp"

namespace rigid::bench {

struct FreeBodyProblem {
  std::string_view name;
  std::string_view description;
  std::array<double, 3> box;          // side lengths (m) along body x, y, z
  double mass;                        // kg
  std::array<double, 3> omega_body0;  // rad/s
  std::array<double, 3> velocity0;    // m/s, world
  double gravity;                     // m/s^2 along -z (0: none)
  double duration;                    // s
  std::array<double, 8> steps;        // the step sizes swept (s), largest first
};

inline constexpr std::array<FreeBodyProblem, 3> free_body_problems{{
    // The tennis-racket flip (issue 6 and issue 8's figures): spin about the middle axis with
    // a perturbation of 1e-3 of it; the body flips about every 3.7 s.
    {"racket", "1 x 2 x 3 m box, w = (0.01, 10, 0.01) rad/s, 20 s", {1, 2, 3}, 1, {0.01, 10, 0.01}, {0, 0, 0}, 0, 20,
     {1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5}},
    // A thin rod spun fast about its long (smallest-moment) axis with a small wobble: moments
    // in the ratio 1 : 200, so the stiff axial rate meets slow precession of the long axis.
    {"thin", "0.05 x 0.05 x 1 m rod, w = (1, 0.5, 100) rad/s, 2 s", {0.05, 0.05, 1}, 1, {1, 0.5, 100}, {0, 0, 0}, 0, 2,
     {2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5}},
    // A spinning box thrown upwards under gravity: a parabola and a torque-free rotation.
    {"projectile", "0.1 x 0.2 x 0.3 m box thrown at (5, 0, 10) m/s, w = (1, 2, 3) rad/s, g = 9.81, 2 s",
     {0.1, 0.2, 0.3}, 1, {1, 2, 3}, {5, 0, 10}, 9.81, 2, {1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5}},
}};

[[nodiscard]] inline const FreeBodyProblem* find_free_body_problem(std::string_view name) {
  for (const auto& p : free_body_problems)
    if (p.name == name) return &p;
  return nullptr;
}

template <Scalar T>
[[nodiscard]] Vec3<T> as_vec(const std::array<double, 3>& a) {
  return Vec3<T>(T(a[0]), T(a[1]), T(a[2]));
}

template <Scalar T>
[[nodiscard]] MassProperties<T> problem_mass(const FreeBodyProblem& p) {
  return MassProperties<T>::solid_box(T(p.mass), as_vec<T>(p.box));
}

// The final state of a run, in double, whatever scalar or engine produced it.
struct FinalState {
  Vec3<double> x_world;
  Mat3<double> R_wb;
  Vec3<double> omega_body;
  Vec3<double> L_world;
};

// The errors the sweep plots, all at t = duration.
struct FreeBodyErrors {
  double angle_rad = 0;           // geodesic angle |log(R_exact^T R)|
  double omega_rel = 0;           // |w_body - w_exact| / |w_exact|
  double energy_rel_drift = 0;    // |E - E0| / E0 (rotational kinetic energy)
  double momentum_rel_drift = 0;  // |L_world - L0| / |L0|
  double position_error = 0;      // |x - x_exact| (m)
};

// The exact answer at t = duration, computed once per problem in long double.
struct ExactAnswer {
  FinalState state;
  double energy0 = 0;
  Vec3<double> L0;
};

[[nodiscard]] inline ExactAnswer exact_answer(const FreeBodyProblem& p) {
  using L = long double;
  const MassProperties<L> m = problem_mass<L>(p);
  const Vec3<L> J = m.I_body().diagonal();
  const TorqueFreeSolution<L> exact(J, as_vec<L>(p.omega_body0));
  const L t = L(p.duration);
  ExactAnswer out;
  out.state.R_wb = exact.orientation(t).cast<double>();
  out.state.omega_body = exact.angular_velocity_body(t).cast<double>();
  out.state.L_world = exact.angular_momentum_world().cast<double>();
  const Vec3<L> g(0, 0, -L(p.gravity));
  out.state.x_world = (as_vec<L>(p.velocity0) * t + g * t * t / L(2)).cast<double>();
  out.energy0 = double(exact.energy());
  out.L0 = out.state.L_world;
  return out;
}

[[nodiscard]] inline FreeBodyErrors free_body_errors(const FreeBodyProblem& p, const ExactAnswer& exact,
                                                     const FinalState& s) {
  const Vec3<double> J = problem_mass<double>(p).I_body().diagonal();
  FreeBodyErrors e;
  e.angle_rad = so3_angle_between<double>(exact.state.R_wb, s.R_wb);
  e.omega_rel = (s.omega_body - exact.state.omega_body).norm() / exact.state.omega_body.norm();
  const double energy = 0.5 * s.omega_body.dot(J.cwiseProduct(s.omega_body));
  e.energy_rel_drift = std::abs(energy - exact.energy0) / exact.energy0;
  e.momentum_rel_drift = (s.L_world - exact.L0).norm() / exact.L0.norm();
  e.position_error = (s.x_world - exact.state.x_world).norm();
  return e;
}

// Median of a sample (copied: the caller's order is kept); 0 for an empty one.
[[nodiscard]] inline double median(std::span<const double> values) {
  std::vector<double> v(values.begin(), values.end());
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace rigid::bench
