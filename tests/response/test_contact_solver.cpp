// The contact solver on its own (response/contact_solver.hpp): SolverBody and ContactConstraint
// values built by hand, one manifold at a time, no World and no FCL. Every expected number is
// derived in the comment above its check from the formulas of docs/conventions.md ("The
// collision impulse") and the solver's header comment:
//   effective mass   K = 1/mA + 1/mB + (ra x n).IA^-1 (ra x n) + (rb x n).IB^-1 (rb x n), m_n = 1/K
//   velocity row     dlambda = m_n (target - v_rel), accumulated lambda >= 0 (impulse = mass x dv)
//   Coulomb          |lambda_t| <= mu lambda_n
//   restitution      v_rel+ = -e v_rel-, j = -(1 + e) v_rel- / K
//   positions        C = clamp(beta (s + slop), -max_correction, 0), lambda = -C / K
// Tolerances are multiples of the scalar's machine epsilon (stated with each check), so float
// and double are held to the same number of rounding errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "rigid/response/contact_solver.hpp"

using namespace rigid;

namespace {

template <typename T>
constexpr T eps = std::numeric_limits<T>::epsilon();

template <typename T>
constexpr T g = T(9.81);  // m/s^2
template <typename T>
constexpr T h = T(1) / T(60);  // s, one step

std::string describe(double actual, double expected, double tol) {
  std::ostringstream o;
  o.precision(17);
  o << actual << " vs expected " << expected << " (tolerance " << tol << ", off by " << actual - expected << ")";
  return o.str();
}

// |actual - expected| <= tol, printing all three at full precision when it fails.
#define CHECK_WITHIN(actual, expected, tol)                                                \
  do {                                                                                     \
    const double a_ = static_cast<double>(actual), e_ = static_cast<double>(expected), t_ = static_cast<double>(tol);           \
    INFO(#actual ": " << describe(a_, e_, t_));                                            \
    CHECK(std::abs(a_ - e_) <= t_);                                                        \
  } while (false)

// A solid sphere: I = 2/5 m r^2 about every axis.
template <typename T>
ImpulseBody<T> sphere_dyn(T m, T r) {
  ImpulseBody<T> b;
  b.inv_mass = T(1) / m;
  b.inv_inertia = (T(5) / (T(2) * m * r * r)) * Mat3<T>::Identity();
  return b;
}

// A solid box of half extents (a, b, c): I = m/3 diag(b^2 + c^2, a^2 + c^2, a^2 + b^2)
// (m/12 ((2b)^2 + (2c)^2) and so on), axes along the world's (R = E).
template <typename T>
ImpulseBody<T> box_dyn(T m, const Vec3<T>& half) {
  const T a2 = half.x() * half.x(), b2 = half.y() * half.y(), c2 = half.z() * half.z();
  ImpulseBody<T> b;
  b.inv_mass = T(1) / m;
  b.inv_inertia = Vec3<T>(T(3) / (m * (b2 + c2)), T(3) / (m * (a2 + c2)), T(3) / (m * (a2 + b2))).asDiagonal();
  return b;
}

template <typename T>
SolverBody<T> body(const ImpulseBody<T>& dyn, const std::type_identity_t<Vec3<T>>& x,
                   const std::type_identity_t<Vec3<T>>& v = Vec3<T>::Zero()) {
  SolverBody<T> s;
  s.dyn = dyn;
  s.dyn.v = v;
  s.x = x;
  return s;
}

// A fixed body: 1/m = 0, I^-1 = 0 (docs/conventions.md), at x.
template <typename T>
SolverBody<T> fixed_at(const std::type_identity_t<Vec3<T>>& x = Vec3<T>::Zero()) {
  SolverBody<T> s;
  s.x = x;
  return s;
}

// One contact point, n from b towards a. A side's anchor is `local` in its body's frame with
// its surface `round` behind it along n (a sphere: its centre and its radius).
template <typename T>
ContactConstraint<T> contact(BodyIndex a, BodyIndex b, const Vec3<T>& n, const Vec3<T>& local_a, T round_a,
                             const Vec3<T>& local_b, T round_b, T friction = T(0), T restitution = T(0)) {
  ContactConstraint<T> c;
  c.a = a;
  c.b = b;
  c.n = n;
  c.local_a = local_a;
  c.round_a = round_a;
  c.local_b = local_b;
  c.round_b = round_b;
  c.friction = friction;
  c.restitution = restitution;
  return c;
}

// The solver's calls in the world's order (world.hpp, advance()): prepare, manifolds, friction
// rows, [collision pass], [velocity kick], warm start, blocks, velocity iterations, [shock],
// [positions].
template <typename T>
struct Pipeline {
  std::vector<SolverBody<T>> bodies;
  std::vector<ContactConstraint<T>> cs;
  SolverSettings<T> settings;
  std::vector<std::uint32_t> starts;
  std::vector<typename ContactSolver<T>::Mat4> blocks;

  void prepare() {
    ContactSolver<T>::prepare(cs, bodies, settings);
    ContactSolver<T>::find_manifolds(cs, starts);
    ContactSolver<T>::prepare_friction(cs, bodies, starts);
  }
  // The sweeps run on the constraints' rows (contact_rows.hpp), whose impulses go back after.
  void solve(int iterations, bool warm = false) {
    gather();
    if (warm) ContactSolver<T>::warm_start(rows, bodies, starts);
    ContactSolver<T>::prepare_blocks(cs, bodies, starts, blocks);
    ContactSolver<T>::solve_velocities(rows, bodies, iterations, starts, blocks);
    rows.scatter(cs, starts);
  }
  // Shock propagation with the bodies' levels, on the rows too; `order` is left holding the
  // level-sorted manifolds for solve_positions.
  void shock(const std::vector<int>& level, std::vector<std::uint32_t>& order) {
    std::vector<typename ContactSolver<T>::Mat4> scratch;
    std::vector<std::uint32_t> level_counts;
    gather();
    ContactSolver<T>::shock_propagation(rows, bodies, level, settings.shock_iterations, starts, order, level_counts,
                                        scratch);
    rows.scatter(cs, starts);
  }
  void gather() {
    rows.resize(cs, starts);
    rows.gather(cs, starts, 0, starts.size() - 1);
  }
  ContactRows<T> rows;
  // The normal relative velocity of constraint i, n.(vA + wA x ra - vB - wB x rb).
  T vn(std::size_t i) const { return row_velocity(cs[i].row_n, bodies[cs[i].a].dyn, bodies[cs[i].b].dyn); }
  T max_abs_vn() const {
    T worst = 0;
    for (std::size_t i = 0; i < cs.size(); ++i) worst = std::max(worst, std::abs(vn(i)));
    return worst;
  }
};

// A sphere (index 1) of mass m and radius r standing on a fixed ground (index 0, the plane
// z = 0), its centre at (0, 0, r): the contact anchors are the sphere's centre with the radius,
// and the ground's material point under it.
template <typename T>
Pipeline<T> sphere_on_ground(T m, T r, const Vec3<T>& v, T mu = T(0), T e = T(0)) {
  Pipeline<T> p;
  p.bodies = {fixed_at<T>(), body(sphere_dyn(m, r), Vec3<T>(0, 0, r), v)};
  p.cs = {contact<T>(1, 0, Vec3<T>::UnitZ(), Vec3<T>::Zero(), r, Vec3<T>::Zero(), T(0), mu, e)};
  p.prepare();
  return p;
}

// A box (index 1) of half extents `half` lying flat on the fixed ground (index 0) on its four
// bottom corners, centre at (0, 0, c).
template <typename T>
Pipeline<T> box_on_ground(T m, const Vec3<T>& half, const Vec3<T>& v, T mu = T(0)) {
  Pipeline<T> p;
  p.bodies = {fixed_at<T>(), body(box_dyn(m, half), Vec3<T>(0, 0, half.z()), v)};
  for (const T sx : {T(1), T(-1)})
    for (const T sy : {T(1), T(-1)})
      p.cs.push_back(contact<T>(1, 0, Vec3<T>::UnitZ(), Vec3<T>(sx * half.x(), sy * half.y(), -half.z()), T(0),
                                Vec3<T>(sx * half.x(), sy * half.y(), T(0)), T(0), mu));
  p.prepare();
  return p;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// make_row: the effective mass
// ---------------------------------------------------------------------------------------------

TEMPLATE_TEST_CASE("make_row: a point contact on a sphere has K = 1/m along n and 7/(2m) along a tangent",
                   "[response][solver][effective-mass]", float, double) {
  using T = TestType;
  const T m = T(1.3), r = T(0.25);
  const ImpulseBody<T> A = sphere_dyn(m, r), ground{};
  const Vec3<T> n(0, 0, 1), ra(0, 0, -r), rb = Vec3<T>::Zero();
  // Along n: ra x n = 0 (the normal passes through the centre), so K = 1/m + 0 = 0.76923 1/kg.
  const VelocityRow<T> rn = make_row(A, ra, ground, rb, n);
  CHECK_WITHIN(rn.k_a, T(1) / m, 2 * eps<T> / m);
  CHECK(rn.k_b == T(0));  // a fixed body has 1/m = 0 and I^-1 = 0
  CHECK_WITHIN(rn.mass, m, 4 * eps<T> * m);
  // Along t = x: |ra x t| = r, (ra x t).I^-1 (ra x t) = r^2 / (2/5 m r^2) = 5/(2m), so
  // K = 1/m + 5/(2m) = 7/(2m): the effective mass 2m/7 of a sphere pushed at its rim
  // (the 5/7 of a sliding ball that starts to roll).
  const VelocityRow<T> rt = make_row(A, ra, ground, rb, Vec3<T>(1, 0, 0));
  CHECK_WITHIN(rt.k_a, T(7) / (T(2) * m), 8 * eps<T> / m);
  CHECK_WITHIN(rt.mass, T(2) * m / T(7), 8 * eps<T> * m);
  // Two spheres touching (B of mass 0.4 at rb = +r n): K_n = 1/mA + 1/mB; along a tangent both
  // turn, K_t = 7/2 (1/mA + 1/mB).
  const T mb = T(0.4);
  const ImpulseBody<T> B = sphere_dyn(mb, r);
  const VelocityRow<T> pn = make_row(A, ra, B, Vec3<T>(0, 0, r), n);
  CHECK_WITHIN(pn.k_a + pn.k_b, T(1) / m + T(1) / mb, 8 * eps<T> / mb);
  CHECK_WITHIN(pn.mass, m * mb / (m + mb), 8 * eps<T> * mb);
  const VelocityRow<T> pt = make_row(A, ra, B, Vec3<T>(0, 0, r), Vec3<T>(0, 1, 0));
  CHECK_WITHIN(pt.k_a + pt.k_b, T(3.5) * (T(1) / m + T(1) / mb), 16 * eps<T> / mb);
  // The twist row: n.I^-1 n = 5/(2 m r^2) per sphere.
  const VelocityRow<T> tw = make_twist_row(A, B, n);
  CHECK_WITHIN(tw.k_a + tw.k_b, T(2.5) / (r * r) * (T(1) / m + T(1) / mb), 16 * eps<T> / (mb * r * r));
}

TEMPLATE_TEST_CASE("make_row: a box corner off its centre has K = 1/m + b^2/Ixx + a^2/Iyy, in any orientation",
                   "[response][solver][effective-mass]", float, double) {
  using T = TestType;
  // Box 0.6 x 0.4 x 0.2 m (half extents a, b, c = 0.3, 0.2, 0.1), m = 3 kg:
  // Ixx = m/3 (b^2 + c^2) = 0.05, Iyy = m/3 (a^2 + c^2) = 0.10, Izz = m/3 (a^2 + b^2) = 0.13 kg m^2.
  const T m = 3, a = T(0.3), b = T(0.2), c = T(0.1);
  const ImpulseBody<T> box = box_dyn(m, Vec3<T>(a, b, c)), ground{};
  const Vec3<T> ra(a, b, -c);  // the bottom corner (+a, +b)
  const Vec3<T> zero = Vec3<T>::Zero(), ex = Vec3<T>::UnitX(), ez = Vec3<T>::UnitZ();
  // Along n = z: ra x n = (b, -a, 0), so K = 1/m + b^2/Ixx + a^2/Iyy = 1/3 + 0.04/0.05 + 0.09/0.10
  // = 2.0333... 1/kg (m_n = 0.4918 kg: a corner is six times lighter than the box).
  const T k_n = T(1) / T(3) + T(0.8) + T(0.9);
  const VelocityRow<T> rn = make_row(box, ra, ground, zero, ez);
  CHECK_WITHIN(rn.k_a, k_n, 16 * eps<T> * k_n);
  CHECK_WITHIN(rn.mass, T(1) / k_n, 16 * eps<T> / k_n);
  // Along x: ra x x = (0, -c, -b), so K = 1/m + c^2/Iyy + b^2/Izz = 1/3 + 0.1 + 0.04/0.13 = 0.741026.
  const T k_x = T(1) / T(3) + T(0.1) + T(0.04) / T(0.13);
  const VelocityRow<T> rx = make_row(box, ra, ground, zero, ex);
  CHECK_WITHIN(rx.k_a, k_x, 16 * eps<T> * k_x);
  // The same as inverse_effective_mass (impulse.hpp), which the collision pass uses.
  CHECK_WITHIN(rn.k_a + rn.k_b, inverse_effective_mass(box, ra, ground, zero, ez),
               4 * eps<T> * k_n);
  // K is a scalar of the geometry: rotating the box, its corner and n by the same Q (world
  // I^-1 = Q I_body^-1 Q^T) leaves it as it was.
  const Mat3<T> Q = (Eigen::AngleAxis<T>(T(0.7), Vec3<T>(1, 2, 3).normalized())).toRotationMatrix();
  ImpulseBody<T> turned = box;
  turned.inv_inertia = Q * box.inv_inertia * Q.transpose();
  const VelocityRow<T> rq = make_row(turned, Vec3<T>(Q * ra), ground, zero, Vec3<T>(Q.col(2)));
  CHECK_WITHIN(rq.k_a, k_n, 64 * eps<T> * k_n);
  // The row velocity is the convention's v_rel = n.(vA + wA x ra - vB - wB x rb).
  turned.v = Vec3<T>(T(0.3), T(-1.2), T(0.5));
  turned.w = Vec3<T>(T(2), T(-0.5), T(1.5));
  ImpulseBody<T> mover{};
  mover.v = Vec3<T>(T(0.1), T(0.2), T(-0.4));
  mover.w = Vec3<T>(T(-1), T(0.25), T(3));
  const Vec3<T> rb(T(0.05), T(-0.2), T(0.4));
  const VelocityRow<T> rv = make_row(turned, Vec3<T>(Q * ra), mover, rb, Vec3<T>(Q.col(2)));
  const T expected = Q.col(2).dot(turned.v + turned.w.cross(Q * ra) - mover.v - mover.w.cross(rb));
  CHECK_WITHIN(row_velocity(rv, turned, mover), expected, 32 * eps<T> * T(4));
}

// ---------------------------------------------------------------------------------------------
// The velocity solve: resting contacts
// ---------------------------------------------------------------------------------------------

TEMPLATE_TEST_CASE("velocity solve: a sphere resting on a fixed body takes exactly m g h and stops, no friction",
                   "[response][solver][resting]", float, double) {
  using T = TestType;
  // The step's gravity kick leaves v = -g h (0.1635 m/s down). The contact's target is
  // v_rel+ = 0 with K = 1/m (ra x n = 0), so one row update applies lambda = m_n (0 - v_rel)
  // = m g h and later sweeps find v_rel = 0 and add nothing. Friction: the cold first sweep
  // bounds it by mu * 0 and later sweeps see no slip, so it stays 0.
  SECTION("m = 1.3 kg: to the rounding of 1 / (1/m)") {
    const T m = T(1.3), r = T(0.1);
    Pipeline<T> p = sphere_on_ground(m, r, Vec3<T>(0, 0, -g<T> * h<T>), T(0.5));
    p.solve(p.settings.velocity_iterations);
    // Tolerance: 4 roundings of m g h (1/m, 1/(1/m), the product, the update).
    CHECK_WITHIN(p.cs[0].impulse_n, m * g<T> * h<T>, 4 * eps<T> * m * g<T> * h<T>);
    CHECK_WITHIN(p.vn(0), 0, 4 * eps<T> * g<T> * h<T>);
    CHECK(p.cs[0].impulse_t1 == T(0));
    CHECK(p.cs[0].impulse_t2 == T(0));
    CHECK(p.bodies[1].dyn.w == Vec3<T>::Zero());  // ra x n = 0 exactly: no spin
  }
  SECTION("m = 2 kg (1/m exact): bit-exact") {
    // 1/m = 0.5 and 1/0.5 = 2 are exact, so lambda = 2 (g h) and v = -g h + 0.5 lambda = 0 exactly.
    Pipeline<T> p = sphere_on_ground(T(2), T(0.1), Vec3<T>(0, 0, -g<T> * h<T>), T(0.5));
    p.solve(p.settings.velocity_iterations);
    CHECK(p.cs[0].impulse_n == T(2) * (g<T> * h<T>));
    CHECK(p.bodies[1].dyn.v == Vec3<T>::Zero());
  }
}

TEMPLATE_TEST_CASE("velocity solve: a box on four corner contacts takes m g h, a quarter at each corner, no spin",
                   "[response][solver][resting][block]", float, double) {
  using T = TestType;
  // Box 0.6 x 0.4 x 0.2 m, 3 kg, lying flat, v = -g h after the kick. The four corners form one
  // manifold, solved as one block (contact_solver.hpp, block_inverse: 2 to 4 points, all
  // touching). Its K_ij = 1/m + y_i y_j / Ixx + x_i x_j / Iyy has the vector of ones as an
  // eigenvector (sum x_j = sum y_j = 0) with eigenvalue 4/m, and v_n = -g h (1, 1, 1, 1) lies
  // along it, so the regularised inverse gives d = g h / (4/m + eps_K) (1, 1, 1, 1): each
  // corner m g h / 4 / (1 + eps_K m / 4), eps_K = sqrt(eps) * mean(K_ii), a relative shortfall
  // of sqrt(eps) (1 + 0.8 m + 0.9 m) / 4 ~ 1.4 sqrt(eps) that leaves v_n = -1.4 sqrt(eps) g h;
  // the next block removes all but (1.4 sqrt(eps))^2 of it, so after the 10 sweeps the corners
  // are equal and m g h / 4 to round-off. What round-off can still put into the impulses is
  // along K's null vector (+1, -1, -1, +1) (four coplanar points of a rigid pair constrain
  // only three motions): it moves nothing, so no sweep removes it; its size is the inverse's
  // round-off amplified by cond(K + eps_K E) ~ 1 / sqrt(eps), i.e. ~ sqrt(eps) relative.
  // Tolerances: the total and the velocities 64 eps; each corner 2 sqrt(eps) of m g h / 4, for
  // that null-direction part (measured: +-0.34 sqrt(eps) in float, +-0.51 sqrt(eps) in double,
  // in the pattern (+, -, -, +)). Gauss-Seidel order plays no part: the block solves all four
  // at once, and its sweeps only remove the eps_K shortfall (the null part stays as it is).
  const T m = 3;
  const Vec3<T> half(T(0.3), T(0.2), T(0.1));
  Pipeline<T> p = box_on_ground(m, half, Vec3<T>(0, 0, -g<T> * h<T>), T(0.5));
  REQUIRE(p.starts.size() == 2);  // one manifold of four points
  const T mgh = m * g<T> * h<T>;
  {
    // One sweep is the block solve alone: every corner within the eps_K shortfall of m g h / 4
    // (measured 1 to 2 sqrt(eps) low; point by point, one sweep would leave corners tens of
    // per cent apart), tolerance 4 sqrt(eps).
    Pipeline<T> once = p;
    once.solve(1);
    for (std::size_t i = 0; i < 4; ++i) {
      INFO("corner " << i << " after one sweep");
      CHECK_WITHIN(once.cs[i].impulse_n, mgh / 4, 4 * std::sqrt(eps<T>) * mgh / 4);
    }
    CHECK(once.max_abs_vn() <= 4 * std::sqrt(eps<T>) * g<T> * h<T>);
  }
  p.solve(p.settings.velocity_iterations);
  T total = 0;
  for (const auto& c : p.cs) total += c.impulse_n;
  CHECK_WITHIN(total, mgh, 64 * eps<T> * mgh);
  for (std::size_t i = 0; i < 4; ++i) {
    INFO("corner " << i);
    CHECK_WITHIN(p.cs[i].impulse_n, mgh / 4, 2 * std::sqrt(eps<T>) * mgh / 4);
    CHECK_WITHIN(p.vn(i), 0, 64 * eps<T> * g<T> * h<T>);
  }
  // No spin: |w| times the largest lever (0.36 m) within 64 eps of g h.
  CHECK_WITHIN(p.bodies[1].dyn.w.norm() * half.template head<2>().norm(), 0, 64 * eps<T> * g<T> * h<T>);
  CHECK_WITHIN(p.bodies[1].dyn.v.norm(), 0, 64 * eps<T> * g<T> * h<T>);
  // Friction at the manifold centre: nothing slides, nothing twists.
  CHECK(std::abs(p.cs[0].impulse_t1) + std::abs(p.cs[0].impulse_t2) <= 64 * eps<T> * mgh);
  CHECK(std::abs(p.cs[0].impulse_twist) <= 64 * eps<T> * mgh * half.norm());
}

TEMPLATE_TEST_CASE("velocity solve: a box with a fifth contact at its centre (point by point) still takes m g h",
                   "[response][solver][resting]", float, double) {
  using T = TestType;
  // Five points are more than one block (max_block = 4), so the rows are solved one by one in
  // Gauss-Seidel order; the split between the points is then not unique (five points, three
  // motions) and depends on the order, but the total is fixed by momentum: the box's v goes
  // from -g h to 0, so sum lambda = m g h (impulse = mass x velocity change). Gauss-Seidel
  // converges geometrically: after 10 sweeps v_n within 1e-3 of g h (measured 2e-5: the box
  // still rocks at 1e-6 rad/s), after 200 sweeps within 256 eps of g h (measured: round-off
  // from 40 sweeps on). The split is the order's: measured 0.792 m g h / 4 at each corner and
  // 0.832 m g h / 4 at the centre, listed corners first; it is not asserted.
  const T m = 3;
  const Vec3<T> half(T(0.3), T(0.2), T(0.1));
  Pipeline<T> p = box_on_ground(m, half, Vec3<T>(0, 0, -g<T> * h<T>));
  p.cs.push_back(contact<T>(1, 0, Vec3<T>::UnitZ(), Vec3<T>(0, 0, -half.z()), T(0), Vec3<T>::Zero(), T(0)));
  p.prepare();
  REQUIRE(p.starts.size() == 2);
  const T mgh = m * g<T> * h<T>;
  auto total = [&] {
    T s = 0;
    for (const auto& c : p.cs) s += c.impulse_n;
    return s;
  };
  p.solve(10);
  CHECK_WITHIN(total(), mgh, T(1e-3) * mgh);
  CHECK(p.max_abs_vn() <= T(1e-3) * g<T> * h<T>);
  p.solve(190);
  CHECK_WITHIN(total(), mgh, 256 * eps<T> * mgh);
  CHECK(p.max_abs_vn() <= 256 * eps<T> * g<T> * h<T>);
  CHECK_WITHIN(p.bodies[1].dyn.w.norm() * half.norm(), 0, 256 * eps<T> * g<T> * h<T>);
  for (const auto& c : p.cs) CHECK(c.impulse_n >= T(0));
}

// ---------------------------------------------------------------------------------------------
// Friction
// ---------------------------------------------------------------------------------------------

TEMPLATE_TEST_CASE("friction: a fast sliding sphere gets exactly mu times the normal impulse, against the slip",
                   "[response][solver][friction]", float, double) {
  using T = TestType;
  // Sphere m = 1.3 kg, r = 0.1 m, mu = 0.5, sliding along +x at u = 2 m/s with the kick -g h.
  // Sweep 1: friction bounded by mu * 0 (cold), then lambda_n = m g h (K_n = 1/m). Sweep 2: the
  // slip u needs lambda_t = u / K_t = 2 m u / 7 = 0.743 N s (K_t = 7/(2m), make_row above) but
  // the Coulomb disc allows mu m g h = 0.1063 N s: sliding, lambda_t = mu lambda_n along -x.
  // Its lever ra = -r z makes w_y = (5 / (2 m r^2)) r mu m g h = 5 mu g h / (2 r), v_x = u - mu g h;
  // the normal row does not see it (ra x n = 0), so lambda_n stays m g h. Every later sweep is
  // clamped again. Tolerance 16 eps of each quantity.
  const T m = T(1.3), r = T(0.1), mu = T(0.5), u = 2;
  const T gh = g<T> * h<T>;
  REQUIRE(u > T(3.5) * mu * gh);  // slides: the cone cannot stop it
  Pipeline<T> p = sphere_on_ground(m, r, Vec3<T>(u, 0, -gh), mu);
  p.solve(p.settings.velocity_iterations);
  const ContactConstraint<T>& c = p.cs[0];
  CHECK_WITHIN(c.impulse_n, m * gh, 16 * eps<T> * m * gh);
  const Vec3<T> Pt = c.impulse_t1 * c.t1 + c.impulse_t2 * c.t2;  // world friction impulse on the sphere
  CHECK_WITHIN(Pt.x(), -mu * c.impulse_n, 16 * eps<T> * mu * m * gh);
  CHECK_WITHIN(Pt.y(), 0, 16 * eps<T> * mu * m * gh);
  CHECK_WITHIN(std::hypot(c.impulse_t1, c.impulse_t2), mu * c.impulse_n, 16 * eps<T> * mu * m * gh);
  const SolverBody<T>& s = p.bodies[1];
  CHECK_WITHIN(s.dyn.v.x(), u - mu * gh, 16 * eps<T> * u);
  CHECK_WITHIN(s.dyn.v.z(), 0, 16 * eps<T> * gh);
  CHECK_WITHIN(s.dyn.w.y(), T(5) * mu * gh / (T(2) * r), 16 * eps<T> * T(5) * mu * gh / (T(2) * r));
  CHECK_WITHIN(s.dyn.w.x(), 0, 16 * eps<T>);
  CHECK_WITHIN(s.dyn.w.z(), 0, 16 * eps<T>);
}

TEMPLATE_TEST_CASE("friction: a slow sliding sphere is stopped at the contact (static), rolling at 5/7 u",
                   "[response][solver][friction]", float, double) {
  using T = TestType;
  // Same sphere at u = 0.1 m/s: stopping the slip needs lambda_t = 2 m u / 7 = 0.0371 N s, inside
  // the cone mu m g h = 0.1063 N s, so sweep 2 applies exactly that: v_x = u - (2u/7) = 5u/7,
  // w_y = (5/(2 m r^2)) r (2 m u/7) = 5u/(7r), and the contact point's slip v_x - r w_y = 0
  // (the textbook sliding-to-rolling ball, in one step). Tolerance 16 eps u.
  const T m = T(1.3), r = T(0.1), mu = T(0.5), u = T(0.1);
  const T gh = g<T> * h<T>;
  REQUIRE(u < T(3.5) * mu * gh);
  Pipeline<T> p = sphere_on_ground(m, r, Vec3<T>(u, 0, -gh), mu);
  p.solve(p.settings.velocity_iterations);
  const ContactConstraint<T>& c = p.cs[0];
  const SolverBody<T>& s = p.bodies[1];
  const Vec3<T> slip = s.dyn.v + s.dyn.w.cross(c.ra);
  CHECK_WITHIN(slip.x(), 0, 16 * eps<T> * u);
  CHECK_WITHIN(slip.y(), 0, 16 * eps<T> * u);
  CHECK_WITHIN(s.dyn.v.x(), T(5) * u / T(7), 16 * eps<T> * u);
  CHECK_WITHIN(s.dyn.w.y(), T(5) * u / (T(7) * r), 16 * eps<T> * u / r);
  const Vec3<T> Pt = c.impulse_t1 * c.t1 + c.impulse_t2 * c.t2;
  CHECK_WITHIN(Pt.x(), -T(2) * m * u / T(7), 16 * eps<T> * m * u);
  CHECK(Pt.norm() < mu * c.impulse_n);  // strictly inside the Coulomb disc
  CHECK_WITHIN(c.impulse_n, m * gh, 16 * eps<T> * m * gh);
}

TEMPLATE_TEST_CASE("friction: a slowly sliding box on four corners is stopped, the front corners loaded more",
                   "[response][solver][friction][block]", float, double) {
  using T = TestType;
  // Box 0.6 x 0.4 x 0.2 m, 3 kg, mu = 0.5, sliding at u = 0.05 m/s along +x (mu g h = 0.082 m/s
  // would be the most friction can take away: it sticks). Friction acts once at the manifold's
  // centre (0, 0, -c) from the box's centre. At rest afterwards (v = 0, w = 0) the impulses
  // balance: friction F = m u along -x; torque about the centre from F at (0, 0, -c) is
  // (0, c F, 0), from the corner loads N_i at (x_i, y_i, -c) it is (sum y_i N_i, -sum x_i N_i, 0),
  // so sum x_i N_i = c m u, and with sum N_i = m g h and the block's symmetric (least-norm)
  // split in y: each front corner (x = +a) N+ = m g h / 4 + c m u / (4a), each back one
  // N- = m g h / 4 - c m u / (4a) (0.1226 +- 0.0125 N s, +-10.19 %). The friction rows and the
  // normal block are solved one after the other, so this converges over the sweeps (measured:
  // v = 1e-7 m/s after 10, round-off after 20 in float and 40 in double). Tolerances after 40
  // sweeps: v, w r and the friction impulse 64 eps of u and m u; each corner 2 sqrt(eps) of
  // m g h / 4, the part along the block's null vector as in the box at rest above.
  const T m = 3, mu = T(0.5), u = T(0.05);
  const Vec3<T> half(T(0.3), T(0.2), T(0.1));
  const T gh = g<T> * h<T>, mgh = m * gh;
  Pipeline<T> p = box_on_ground(m, half, Vec3<T>(u, 0, -gh), mu);
  p.solve(40);
  const SolverBody<T>& b = p.bodies[1];
  const T tol_v = 64 * eps<T> * u;
  CHECK_WITHIN(b.dyn.v.norm(), 0, tol_v);
  CHECK_WITHIN(b.dyn.w.norm() * half.norm(), 0, tol_v);
  const ContactConstraint<T>& c0 = p.cs[0];
  const Vec3<T> Pt = c0.impulse_t1 * c0.t1 + c0.impulse_t2 * c0.t2;
  CHECK_WITHIN(Pt.x(), -m * u, 64 * eps<T> * m * u);
  const T front = mgh / 4 + half.z() * m * u / (4 * half.x()), back = mgh / 4 - half.z() * m * u / (4 * half.x());
  for (std::size_t i = 0; i < 4; ++i) {
    const bool is_front = p.cs[i].local_a.x() > T(0);
    INFO("corner " << i << (is_front ? " (front)" : " (back)"));
    CHECK_WITHIN(p.cs[i].impulse_n, is_front ? front : back, 2 * std::sqrt(eps<T>) * mgh / 4);
  }
}

// ---------------------------------------------------------------------------------------------
// Warm starting
// ---------------------------------------------------------------------------------------------

TEMPLATE_TEST_CASE("warm start: last step's impulses first give the converged solve in one sweep",
                   "[response][solver][warm-start]", float, double) {
  using T = TestType;
  // Two spheres stacked on the ground: s1 (1.5 kg) on the ground, s2 (0.7 kg) on s1, both
  // kicked to -g h. Converged: s2's contact carries lambda_1 = m2 g h (it stops s2), the
  // ground lambda_0 = (m1 + m2) g h (it stops both). Plain Gauss-Seidel from zero converges
  // only geometrically: its first sweep gives lambda_0 = m1 g h (s1 stopped), then at the upper
  // contact K = 1/m1 + 1/m2, lambda_1 = g h m1 m2 / (m1 + m2), which pushes s1 back down at
  // -g h m2 / (m1 + m2): a residual of g h m2 / (m1 + m2) = 0.0520 m/s after one sweep.
  // Warm started with the converged impulses (what the last step of a resting stack left),
  // the bodies start at rest and one sweep changes nothing. Tolerances: 64 eps of g h and of
  // each impulse (the warm start adds the impulses in another order than the sweeps did).
  const T m1 = T(1.5), m2 = T(0.7), r = T(0.1), gh = g<T> * h<T>;
  const Vec3<T> kick(0, 0, -gh);
  auto stack = [&] {
    Pipeline<T> p;
    p.bodies = {fixed_at<T>(), body(sphere_dyn(m1, r), Vec3<T>(0, 0, r), kick),
                body(sphere_dyn(m2, r), Vec3<T>(0, 0, 3 * r), kick)};
    p.cs = {contact<T>(1, 0, Vec3<T>::UnitZ(), Vec3<T>::Zero(), r, Vec3<T>::Zero(), T(0), T(0.5)),
            contact<T>(2, 1, Vec3<T>::UnitZ(), Vec3<T>::Zero(), r, Vec3<T>::Zero(), r, T(0.5))};
    p.prepare();
    return p;
  };
  // Step 1, cold, run to convergence.
  Pipeline<T> cold = stack();
  cold.solve(200);
  CHECK_WITHIN(cold.cs[0].impulse_n, (m1 + m2) * gh, 64 * eps<T> * (m1 + m2) * gh);
  CHECK_WITHIN(cold.cs[1].impulse_n, m2 * gh, 64 * eps<T> * m2 * gh);
  CHECK(cold.max_abs_vn() <= 64 * eps<T> * gh);
  // The same step cold, one sweep only: the residual derived above.
  Pipeline<T> one = stack();
  one.solve(1);
  CHECK_WITHIN(one.max_abs_vn(), gh * m2 / (m1 + m2), 16 * eps<T> * gh);
  // Step 2: same kick, the constraints carry step 1's impulses (as the world's cache does).
  Pipeline<T> warm = stack();
  for (std::size_t i = 0; i < warm.cs.size(); ++i) {
    warm.cs[i].impulse_n = cold.cs[i].impulse_n;
    warm.cs[i].impulse_t1 = cold.cs[i].impulse_t1;
    warm.cs[i].impulse_t2 = cold.cs[i].impulse_t2;
  }
  warm.prepare();  // prepare keeps the accumulated impulses
  warm.solve(1, /*warm=*/true);
  CHECK(warm.max_abs_vn() < one.max_abs_vn());
  CHECK(warm.max_abs_vn() <= 64 * eps<T> * gh);
  for (std::size_t i = 0; i < warm.cs.size(); ++i) {
    INFO("contact " << i);
    CHECK_WITHIN(warm.cs[i].impulse_n, cold.cs[i].impulse_n, 64 * eps<T> * (m1 + m2) * gh);
    CHECK_WITHIN(warm.cs[i].impulse_t1, cold.cs[i].impulse_t1, 64 * eps<T> * (m1 + m2) * gh);
    CHECK_WITHIN(warm.cs[i].impulse_t2, cold.cs[i].impulse_t2, 64 * eps<T> * (m1 + m2) * gh);
  }
  for (std::size_t k = 1; k < 3; ++k) {
    INFO("body " << k);
    CHECK_WITHIN((warm.bodies[k].dyn.v - cold.bodies[k].dyn.v).norm(), 0, 64 * eps<T> * gh);
    CHECK_WITHIN((warm.bodies[k].dyn.w - cold.bodies[k].dyn.w).norm(), 0, 64 * eps<T> * gh / r);
  }
}

// ---------------------------------------------------------------------------------------------
// The sweeps' rows
// ---------------------------------------------------------------------------------------------

TEMPLATE_TEST_CASE("rows: gathered from the constraints and scattered back, a manifold's friction on its first point",
                   "[response][solver][rows]", float, double, long double) {
  using T = TestType;
  // A sphere on the ground (pair 1-0, one point: friction at the point) and a box on its four
  // corners (pair 2-0: friction and twist at the centroid, on the first corner). The rows are
  // copies, so every check is exact: what gather reads is the constraints' values, and what
  // scatter writes is the rows' values, to the constraint that carries it.
  const T r = T(0.1);
  const Vec3<T> half(T(0.3), T(0.2), T(0.1));
  Pipeline<T> p;
  p.bodies = {fixed_at<T>(), body(sphere_dyn(T(1), r), Vec3<T>(0, 0, r)),
              body(box_dyn(T(3), half), Vec3<T>(T(2), 0, half.z()))};
  p.cs.push_back(contact<T>(1, 0, Vec3<T>::UnitZ(), Vec3<T>::Zero(), r, Vec3<T>::Zero(), T(0), T(0.5)));
  for (const T sx : {T(1), T(-1)})
    for (const T sy : {T(1), T(-1)})
      p.cs.push_back(contact<T>(2, 0, Vec3<T>::UnitZ(), Vec3<T>(sx * half.x(), sy * half.y(), -half.z()), T(0),
                                Vec3<T>(T(2) + sx * half.x(), sy * half.y(), T(0)), T(0), T(0.5)));
  for (std::size_t i = 0; i < p.cs.size(); ++i) p.cs[i].impulse_n = T(0.25) * T(i + 1);
  p.prepare();
  REQUIRE(p.starts == std::vector<std::uint32_t>{0, 1, 5});
  p.cs[0].impulse_t1 = T(0.125);
  p.cs[1].impulse_t2 = T(-0.375);
  p.cs[1].impulse_twist = T(0.0625);
  p.gather();
  const auto& points = p.rows.points();
  const auto& manifolds = p.rows.manifolds();
  REQUIRE(points.size() == 5);
  REQUIRE(manifolds.size() == 2);
  for (std::size_t i = 0; i < 5; ++i) {
    INFO("point " << i);
    CHECK(points[i].impulse_n == p.cs[i].impulse_n);
    CHECK(points[i].bias == p.cs[i].bias);
    CHECK(points[i].row_n.lin == p.cs[i].row_n.lin);
    CHECK(points[i].row_n.inv_ang_a == p.cs[i].row_n.inv_ang_a);
    CHECK(points[i].row_n.mass == p.cs[i].row_n.mass);
  }
  CHECK((manifolds[0].a == 1 && manifolds[0].b == 0 && manifolds[1].a == 2 && manifolds[1].b == 0));
  CHECK((manifolds[0].point_friction && !manifolds[0].central));
  CHECK((manifolds[1].central && !manifolds[1].point_friction));
  CHECK(manifolds[0].impulse_t1 == T(0.125));
  CHECK(manifolds[1].impulse_t2 == T(-0.375));
  CHECK(manifolds[1].impulse_twist == T(0.0625));
  CHECK(manifolds[1].friction == T(0.5));
  CHECK(manifolds[1].twist_radius == p.cs[1].twist_radius);
  CHECK(manifolds[1].row_t1.ang_b == p.cs[1].row_t1.ang_b);
  CHECK(manifolds[1].row_twist.mass == p.cs[1].row_twist.mass);

  // Scattered back in the constraints' order: each point's normal impulse, the friction to the
  // first point of each manifold; the others' friction impulses stay 0 (prepare_friction's).
  for (std::size_t i = 0; i < 5; ++i) p.rows.points()[i].impulse_n = T(10) + T(i);
  p.rows.manifolds()[0].impulse_t2 = T(3);
  p.rows.manifolds()[1].impulse_t1 = T(4);
  p.rows.scatter(p.cs, p.starts);
  for (std::size_t i = 0; i < 5; ++i) CHECK(p.cs[i].impulse_n == T(10) + T(i));
  CHECK((p.cs[0].impulse_t1 == T(0.125) && p.cs[0].impulse_t2 == T(3)));
  CHECK((p.cs[1].impulse_t1 == T(4) && p.cs[1].impulse_t2 == T(-0.375) && p.cs[1].impulse_twist == T(0.0625)));
  for (std::size_t i = 2; i < 5; ++i) CHECK((p.cs[i].impulse_t1 == T(0) && p.cs[i].impulse_t2 == T(0)));

  // Rows gathered from a copy in another manifold order (the box first, as a coloured schedule
  // may lay them out) go back to the manifold `order` names: rows' manifold k to order[k].
  std::vector<ContactConstraint<T>> scheduled(p.cs.begin() + 1, p.cs.end());
  scheduled.push_back(p.cs[0]);
  const std::vector<std::uint32_t> scheduled_starts{0, 4, 5}, order{1, 0};
  ContactRows<T> rows;
  rows.resize(scheduled, scheduled_starts);
  rows.gather(scheduled, scheduled_starts, 0, 2);
  for (std::size_t i = 0; i < 5; ++i) rows.points()[i].impulse_n = T(20) + T(i);
  rows.manifolds()[0].impulse_t1 = T(5);  // the box's
  rows.manifolds()[1].impulse_t1 = T(6);  // the sphere's
  rows.scatter(p.cs, p.starts, &order);
  CHECK(p.cs[0].impulse_n == T(24));
  for (std::size_t i = 1; i < 5; ++i) CHECK(p.cs[i].impulse_n == T(20) + T(i - 1));
  CHECK((p.cs[0].impulse_t1 == T(6) && p.cs[1].impulse_t1 == T(5)));
}

// ---------------------------------------------------------------------------------------------
// The collision pass
// ---------------------------------------------------------------------------------------------

TEMPLATE_TEST_CASE("collision pass: a head-on impact of two spheres leaves at -e v, keeps momentum, loses (1-e^2) mu v^2/2",
                   "[response][solver][collision]", float, double) {
  using T = TestType;
  // A (2 kg) at (-0.1, 0, 0) moving +x at 3 m/s, B (3 kg) at (0.1, 0, 0) moving -x at 1 m/s,
  // radii 0.1, touching at the origin; n from B towards A = -x, so v_rel- = n.(vA - vB) = -4 m/s
  // (approaching). Central impact: K = 1/mA + 1/mB = 5/6, j = (1 + e) 4 / K = 4.8 (1 + e) N s,
  // v_rel+ = -e v_rel- = 4 e; momentum mA vA + mB vB = 3 kg m/s stays; the kinetic energy drops by
  // (1 - e^2) mu_red v^2 / 2 with mu_red = mA mB / (mA + mB) = 1.2 kg, i.e. 9.6 (1 - e^2) J.
  const T ma = 2, mb = 3, r = T(0.1), e = GENERATE(T(0), T(0.3), T(1));
  INFO("e = " << e);
  Pipeline<T> p;
  p.bodies = {body(sphere_dyn(ma, r), Vec3<T>(-r, 0, 0), Vec3<T>(3, 0, 0)),
              body(sphere_dyn(mb, r), Vec3<T>(r, 0, 0), Vec3<T>(-1, 0, 0))};
  p.cs = {contact<T>(0, 1, Vec3<T>(-1, 0, 0), Vec3<T>::Zero(), r, Vec3<T>::Zero(), r, T(0.4), e)};
  p.prepare();
  auto momentum = [&] { return Vec3<T>(ma * p.bodies[0].dyn.v + mb * p.bodies[1].dyn.v); };
  auto energy = [&] { return T(0.5) * (ma * p.bodies[0].dyn.v.squaredNorm() + mb * p.bodies[1].dyn.v.squaredNorm()); };
  const Vec3<T> p0 = momentum();
  const T E0 = energy(), v_in = p.vn(0);
  CHECK(v_in == T(-4));
  const std::size_t applied = ContactSolver<T>::resolve_collisions(p.cs, p.bodies, p.settings);
  CHECK(applied == 1);  // one impulse; the second sweep finds the pair separating
  CHECK_WITHIN(p.vn(0), -e * v_in, 16 * eps<T> * 4);
  // Momentum: round-off of |mA vA| + |mB vB| = 9 kg m/s.
  CHECK_WITHIN((momentum() - p0).norm(), 0, 8 * eps<T> * 9);
  // Energy: E0 = (2 * 9 + 3 * 1) / 2 = 10.5 J; the loss within 32 eps of E0.
  const T mu_red = ma * mb / (ma + mb);
  CHECK_WITHIN(E0 - energy(), (T(1) - e * e) * mu_red * v_in * v_in / 2, 32 * eps<T> * E0);
  // Each velocity from j: vA = 3 - j/mA, vB = -1 + j/mB, j = 4.8 (1 + e).
  const T j = T(4.8) * (T(1) + e);
  CHECK_WITHIN(p.bodies[0].dyn.v.x(), T(3) - j / ma, 16 * eps<T> * 3);
  CHECK_WITHIN(p.bodies[1].dyn.v.x(), T(-1) + j / mb, 16 * eps<T> * 3);
  CHECK(p.bodies[0].dyn.w == Vec3<T>::Zero());  // central: no spin, friction finds no slip
}

TEMPLATE_TEST_CASE("collision pass: below the restitution threshold no bounce, the contact solve makes it plastic",
                   "[response][solver][collision]", float, double) {
  using T = TestType;
  // The same pair at v_rel- = -0.05 m/s, slower than restitution_threshold = 0.1 m/s, with e = 1:
  // the collision pass applies nothing (velocities bit for bit). The contact solve (e = 0)
  // then brings v_rel to 0 with lambda = mu_red 0.05 = 0.06 N s, where a bounce would have
  // given 2 * 0.06 and v_rel+ = +0.05.
  const T ma = 2, mb = 3, r = T(0.1);
  Pipeline<T> p;
  p.bodies = {body(sphere_dyn(ma, r), Vec3<T>(-r, 0, 0), Vec3<T>(T(0.03), 0, 0)),
              body(sphere_dyn(mb, r), Vec3<T>(r, 0, 0), Vec3<T>(T(-0.02), 0, 0))};
  p.cs = {contact<T>(0, 1, Vec3<T>(-1, 0, 0), Vec3<T>::Zero(), r, Vec3<T>::Zero(), r, T(0), T(1))};
  p.prepare();
  CHECK_WITHIN(p.vn(0), -0.05, 4 * eps<T>);
  const auto before = p.bodies;
  CHECK(ContactSolver<T>::resolve_collisions(p.cs, p.bodies, p.settings) == 0);
  CHECK(p.bodies[0].dyn.v == before[0].dyn.v);
  CHECK(p.bodies[1].dyn.v == before[1].dyn.v);
  p.solve(p.settings.velocity_iterations);
  CHECK_WITHIN(p.vn(0), 0, 16 * eps<T> * T(0.05));
  CHECK_WITHIN(p.cs[0].impulse_n, T(1.2) * T(0.05), 16 * eps<T> * T(0.06));
}

TEMPLATE_TEST_CASE("collision pass: Newton's cradle of 3 equal spheres passes the impulse down the row",
                   "[response][solver][collision][cradle]", float, double) {
  using T = TestType;
  // Three 0.3 kg spheres (r = 0.05) touching along x at -2r, 0, 2r; ball 0 comes in at u = 1.7 m/s,
  // e = 1. Equal masses, central, e = 1: each impact exchanges the two velocities
  // (j = 2 u / (2/m) = m u). Contacts listed along the row: sweep 1 exchanges 0-1 (ball 1 at u)
  // then 1-2 (ball 2 at u); sweep 2 finds nothing approaching. Listed the other way round the
  // impulse needs one sweep per contact (sweep 1: 1-2 at rest, 0-1; sweep 2: 1-2), so a
  // collision_sweeps limit of 1 stops it at the middle ball. Velocities within 8 eps u
  // (1 / (1/m) rounding), momentum m u and energy m u^2 / 2 within 16 eps.
  const T m = T(0.3), r = T(0.05), u = T(1.7);
  auto cradle = [&](bool reversed) {
    Pipeline<T> p;
    p.bodies = {body(sphere_dyn(m, r), Vec3<T>(-2 * r, 0, 0), Vec3<T>(u, 0, 0)),
                body(sphere_dyn(m, r), Vec3<T>(0, 0, 0)), body(sphere_dyn(m, r), Vec3<T>(2 * r, 0, 0))};
    // n from b towards a: from the right ball towards the left one, -x.
    const auto c01 = contact<T>(0, 1, Vec3<T>(-1, 0, 0), Vec3<T>::Zero(), r, Vec3<T>::Zero(), r, T(0), T(1));
    const auto c12 = contact<T>(1, 2, Vec3<T>(-1, 0, 0), Vec3<T>::Zero(), r, Vec3<T>::Zero(), r, T(0), T(1));
    p.cs = reversed ? std::vector{c12, c01} : std::vector{c01, c12};
    p.prepare();
    return p;
  };
  for (const bool reversed : {false, true}) {
    INFO((reversed ? "contacts listed from the far end" : "contacts listed along the row"));
    Pipeline<T> p = cradle(reversed);
    CHECK(ContactSolver<T>::resolve_collisions(p.cs, p.bodies, p.settings) == 2);
    CHECK_WITHIN(p.bodies[0].dyn.v.norm(), 0, 8 * eps<T> * u);
    CHECK_WITHIN(p.bodies[1].dyn.v.norm(), 0, 8 * eps<T> * u);
    CHECK_WITHIN(p.bodies[2].dyn.v.x(), u, 8 * eps<T> * u);
    T px = 0, E = 0;
    for (const auto& b : p.bodies) px += m * b.dyn.v.x(), E += T(0.5) * m * b.dyn.v.squaredNorm();
    CHECK_WITHIN(px, m * u, 16 * eps<T> * m * u);
    CHECK_WITHIN(E, T(0.5) * m * u * u, 16 * eps<T> * m * u * u);
  }
  // The sweep limit: one sweep over the far-end-first list reaches the middle ball only.
  Pipeline<T> p = cradle(true);
  p.settings.collision_sweeps = 1;
  CHECK(ContactSolver<T>::resolve_collisions(p.cs, p.bodies, p.settings) == 1);
  CHECK_WITHIN(p.bodies[1].dyn.v.x(), u, 8 * eps<T> * u);
  CHECK_WITHIN(p.bodies[2].dyn.v.norm(), 0, 8 * eps<T> * u);
}

TEMPLATE_TEST_CASE("collision pass: a speculative contact (bias < 0) is left to the contact solve",
                   "[response][solver][collision]", float, double) {
  using T = TestType;
  // The pass skips a contact whose surfaces are still apart (contact_solver.hpp,
  // resolve_collisions): a sphere 1 cm above the ground at 2 m/s down, bias = -gap / h.
  Pipeline<T> p = sphere_on_ground(T(1), T(0.1), Vec3<T>(0, 0, -2), T(0), T(1));
  p.cs[0].bias = T(-0.01) / h<T>;
  const Vec3<T> v0 = p.bodies[1].dyn.v;
  CHECK(ContactSolver<T>::resolve_collisions(p.cs, p.bodies, p.settings) == 0);
  CHECK(p.bodies[1].dyn.v == v0);
  // The contact solve lets it close its gap within the step and no more: v_rel+ = bias = -0.6 m/s,
  // lambda = m (bias - v_rel-) = 1 * (-0.6 + 2) = 1.4 N s.
  p.solve(p.settings.velocity_iterations);
  CHECK_WITHIN(p.vn(0), p.cs[0].bias, 16 * eps<T> * 2);
  CHECK_WITHIN(p.cs[0].impulse_n, T(2) + p.cs[0].bias, 16 * eps<T> * 2);
}

// ---------------------------------------------------------------------------------------------
// The position pass
// ---------------------------------------------------------------------------------------------

namespace {

// Two spheres overlapping by `depth` along z: A (index 0, 1.25 kg) above B (index 1, 0.8 kg),
// radius r each, A moving along +x and B along -y (velocities the pass must not touch).
template <typename T>
Pipeline<T> overlapping_pair(T depth, T r) {
  Pipeline<T> p;
  p.bodies = {body(sphere_dyn(T(1.25), r), Vec3<T>(0, 0, 2 * r - depth), Vec3<T>(T(0.5), 0, 0)),
              body(sphere_dyn(T(0.8), r), Vec3<T>::Zero(), Vec3<T>(0, T(-0.2), 0))};
  p.cs = {contact<T>(0, 1, Vec3<T>::UnitZ(), Vec3<T>::Zero(), r, Vec3<T>::Zero(), r)};
  p.prepare();
  return p;
}

// The separation the position rule leaves after k iterations of one contact, by the formula
// itself in long double: s <- s - clamp(beta (s + slop), -max_correction, 0) (with K the pair's
// effective mass, lambda = -C / K moves the surfaces apart by K lambda = -C).
template <typename T>
long double expected_separation(long double s, const SolverSettings<T>& set, int k) {
  for (int i = 0; i < k; ++i)
    s -= std::clamp((long double)set.baumgarte * (s + (long double)set.linear_slop),
                    -(long double)set.max_correction, 0.0L);
  return s;
}

}  // namespace

TEMPLATE_TEST_CASE("position pass: the separation approaches -slop from below by (1 - beta)^k, clamped at max_correction",
                   "[response][solver][positions]", float, double) {
  using T = TestType;
  const T r = T(0.1);
  SECTION("d = 5 cm: never clamped, s_k = -slop + (1 - beta)^k (s_0 + slop)") {
    // beta (s + slop) = -0.01 m > -max_correction = -0.2 m: the rule removes the fraction beta of
    // the penetration beyond the slop each iteration, s_k + slop = 0.8^k (s_0 + slop):
    // s_4 = -slop + 0.4096 (-0.05 + slop) = -0.02048 m (double). Tolerance: the positions
    // (~0.2 m) are rounded once an iteration and the separation is a difference of them:
    // 8 eps (2r) per iteration.
    const T d = T(0.05);
    for (int k = 1; k <= 8; ++k) {
      Pipeline<T> p = overlapping_pair(d, r);
      p.settings.position_iterations = k;
      const T slop = p.settings.linear_slop;
      const T left = ContactSolver<T>::solve_positions(p.cs, p.bodies, p.settings);
      const T s = p.cs[0].n.dot(p.cs[0].surface_a(p.bodies[0].x, p.bodies[0].R) -
                                p.cs[0].surface_b(p.bodies[1].x, p.bodies[1].R));
      const long double closed = -(long double)slop + std::pow(0.8L, k) * (-(long double)d + slop);
      INFO("k = " << k);
      CHECK_WITHIN(s, closed, 8 * k * eps<T> * 2 * r);
      CHECK_WITHIN(s, expected_separation((long double)-d, p.settings, k), 8 * k * eps<T> * 2 * r);
      CHECK(s < -slop);                 // from below: never past the slop
      CHECK_WITHIN(left, -s, 4 * eps<T> * 2 * r);  // the returned penetration is what is left
    }
  }
  SECTION("d = 1.5 m: clamped at max_correction until beta |s + slop| <= max_correction") {
    // r = 1: s_0 = -1.5; beta (s + slop) = -0.3, -0.26, -0.22 are clamped at -0.2 (s = -1.3, -1.1,
    // -0.9), then -0.18 is not: s_4 = -slop + 0.8 (-0.9 + slop) = -0.72 m, s_5 = -0.576, ...
    const T big_r = 1, d = T(1.5);
    const T s_expect[] = {T(-1.3), T(-1.1), T(-0.9), T(-0.72), T(-0.576)};
    for (int k = 1; k <= 6; ++k) {
      Pipeline<T> p = overlapping_pair(d, big_r);
      p.settings.position_iterations = k;
      (void)ContactSolver<T>::solve_positions(p.cs, p.bodies, p.settings);
      const T s = p.cs[0].n.dot(p.cs[0].surface_a(p.bodies[0].x, p.bodies[0].R) -
                                p.cs[0].surface_b(p.bodies[1].x, p.bodies[1].R));
      INFO("k = " << k);
      CHECK_WITHIN(s, expected_separation((long double)-d, p.settings, k), 8 * k * eps<T> * 2 * big_r);
      // The slop (2e-6 m double, 3e-5 m float) shifts the unclamped iterates by 0.2 slop.
      if (k <= 5) CHECK_WITHIN(s, s_expect[k - 1], 8 * k * eps<T> * 2 * big_r + p.settings.linear_slop);
    }
  }
}

TEMPLATE_TEST_CASE("position pass: moves positions only, keeps the centre of mass, and books L_correction",
                   "[response][solver][positions]", float, double) {
  using T = TestType;
  // After the pass: velocities bit for bit (linear momentum mA vA + mB vB unchanged), the
  // centre of mass unchanged (A moves P/mA, B moves -P/mB) to round-off of the positions, the
  // spheres' orientations unchanged (anchored on their centres, ra x P = 0 exactly), and
  // L_correction as documented: with P the total pseudo-impulse along n and u the pair's
  // centre-of-mass velocity, L_a = (vA - u) x P, L_b = -(vB - u) x P, so that the pair's total
  // angular momentum sum (m x x v) + L_correction stays what it was (the orbital change
  // P x (vA - vB) of the move is booked as spin). P from the displacement: P = mA (xA' - xA).
  const T r = T(0.1), d = T(0.05);
  Pipeline<T> p = overlapping_pair(d, r);
  p.settings.position_iterations = 4;
  const auto before = p.bodies;
  const T ma = T(1) / p.bodies[0].dyn.inv_mass, mb = T(1) / p.bodies[1].dyn.inv_mass;
  (void)ContactSolver<T>::solve_positions(p.cs, p.bodies, p.settings);
  for (std::size_t k = 0; k < 2; ++k) {
    INFO("body " << k);
    CHECK(p.bodies[k].dyn.v == before[k].dyn.v);
    CHECK(p.bodies[k].dyn.w == before[k].dyn.w);
    CHECK(p.bodies[k].R == before[k].R);
  }
  const Vec3<T> com0 = (ma * before[0].x + mb * before[1].x) / (ma + mb);
  const Vec3<T> com1 = (ma * p.bodies[0].x + mb * p.bodies[1].x) / (ma + mb);
  CHECK_WITHIN((com1 - com0).norm(), 0, 16 * eps<T> * 2 * r);
  // P along n = z, its size from the closed-form remaining depth: the surfaces moved
  // s_4 - s_0 = 0.4096 ... apart, and K = 1/mA + 1/mB: |P| = (s_4 - s_0) / K.
  const T s0 = -d, s4 = -p.settings.linear_slop + std::pow(T(0.8), 4) * (-d + p.settings.linear_slop);
  const Vec3<T> P = ((s4 - s0) / (T(1) / ma + T(1) / mb)) * Vec3<T>::UnitZ();
  CHECK_WITHIN((ma * (p.bodies[0].x - before[0].x) - P).norm(), 0, 64 * eps<T> * P.norm() + 8 * eps<T> * ma * 2 * r);
  const Vec3<T> u = (ma * before[0].dyn.v + mb * before[1].dyn.v) / (ma + mb);
  const Vec3<T> La = (before[0].dyn.v - u).cross(P), Lb = -(before[1].dyn.v - u).cross(P);
  const T L_tol = 64 * eps<T> * P.norm() * T(0.7) + 8 * eps<T> * ma * 2 * r * T(0.7);  // |vA - vB| ~ 0.54 m/s
  CHECK_WITHIN((p.bodies[0].L_correction - La).norm(), 0, L_tol);
  CHECK_WITHIN((p.bodies[1].L_correction - Lb).norm(), 0, L_tol);
  CHECK(La.norm() > T(1e-3));  // the test has something to see: 3.0e-3 kg m^2/s
  auto angular_momentum = [&](const std::vector<SolverBody<T>>& bs) {
    return Vec3<T>(ma * bs[0].x.cross(bs[0].dyn.v) + mb * bs[1].x.cross(bs[1].dyn.v) + bs[0].L_correction +
                   bs[1].L_correction);
  };
  CHECK_WITHIN((angular_momentum(p.bodies) - angular_momentum(before)).norm(), 0, L_tol);
}

// ---------------------------------------------------------------------------------------------
// Mass ratio
// ---------------------------------------------------------------------------------------------

TEMPLATE_TEST_CASE("mass ratio 1000:1: a single contact still gets the exact impulse in every pass",
                   "[response][solver][mass-ratio]", float, double) {
  using T = TestType;
  // A 1000 kg sphere A on a 1 kg sphere B, free space, one contact (n = z, from B towards A).
  // mu_red = mA mB / (mA + mB) = 1000/1001 kg, K = 1/mu_red = 1.001 1/kg.
  const T M = 1000, m = 1, r = T(0.1), mu_red = M * m / (M + m);
  auto pair = [&](const Vec3<T>& va, const Vec3<T>& vb, T e) {
    Pipeline<T> p;
    p.bodies = {body(sphere_dyn(M, r), Vec3<T>(0, 0, 2 * r), va), body(sphere_dyn(m, r), Vec3<T>::Zero(), vb)};
    p.cs = {contact<T>(0, 1, Vec3<T>::UnitZ(), Vec3<T>::Zero(), r, Vec3<T>::Zero(), r, T(0), e)};
    p.prepare();
    return p;
  };
  SECTION("velocity solve: heavy on light, kicked by -g h: lambda = mu_red g h, common velocity") {
    // lambda = m_n (0 - v_rel) = mu_red g h; both end at the centre-of-mass velocity -M g h / (M + m).
    const T gh = g<T> * h<T>;
    Pipeline<T> p = pair(Vec3<T>(0, 0, -gh), Vec3<T>::Zero(), T(0));
    p.solve(1);
    CHECK_WITHIN(p.cs[0].impulse_n, mu_red * gh, 8 * eps<T> * mu_red * gh);
    CHECK_WITHIN(p.vn(0), 0, 8 * eps<T> * gh);
    CHECK_WITHIN(p.bodies[0].dyn.v.z(), -M * gh / (M + m), 8 * eps<T> * gh);
    CHECK_WITHIN(p.bodies[1].dyn.v.z(), -M * gh / (M + m), 8 * eps<T> * gh);
  }
  SECTION("collision pass: heavy onto light at 2 m/s, e = 0.5: j = 1.5 mu_red 2, v_rel+ = 1 m/s") {
    Pipeline<T> p = pair(Vec3<T>(0, 0, -2), Vec3<T>::Zero(), T(0.5));
    CHECK(ContactSolver<T>::resolve_collisions(p.cs, p.bodies, p.settings) == 1);
    CHECK_WITHIN(p.vn(0), 1, 16 * eps<T> * 2);
    // j = m_B vB' (B started at rest): 1.5 * 2 * 1000/1001 = 2.997 N s.
    CHECK_WITHIN(m * p.bodies[1].dyn.v.z(), -T(3) * mu_red, 16 * eps<T> * 3);
    CHECK_WITHIN(M * p.bodies[0].dyn.v.z() + m * p.bodies[1].dyn.v.z(), -M * 2, 16 * eps<T> * M * 2);
  }
  SECTION("position pass: one iteration removes beta (d - slop), split 1:1000 between the two") {
    // C = beta (-d + slop), lambda = -C / K: A moves -C (1/M) / K = -C/1001 up, B moves C 1000/1001.
    const T d = T(0.05);
    Pipeline<T> p = pair(Vec3<T>::Zero(), Vec3<T>::Zero(), T(0));
    p.bodies[0].x.z() -= d;
    p.settings.position_iterations = 1;
    const T C = p.settings.baumgarte * (-d + p.settings.linear_slop);
    const Vec3<T> xa = p.bodies[0].x;
    (void)ContactSolver<T>::solve_positions(p.cs, p.bodies, p.settings);
    CHECK_WITHIN(p.bodies[0].x.z() - xa.z(), -C * m / (M + m), 16 * eps<T> * 2 * r);
    CHECK_WITHIN(p.bodies[1].x.z(), C * M / (M + m), 16 * eps<T> * 2 * r);
  }
}

// ---------------------------------------------------------------------------------------------
// Shock propagation
// ---------------------------------------------------------------------------------------------

TEMPLATE_TEST_CASE("shock propagation: a 1000 kg sphere on a 1 kg sphere on the ground stops exactly",
                   "[response][solver][shock]", float, double) {
  using T = TestType;
  // Ground (level 0), light sphere L (1 kg, level 1), heavy H (1000 kg, level 2), both kicked to
  // -g h. Two Gauss-Seidel sweeps leave H sinking into L (each sweep stops L, then the upper
  // row shares H's approach in the ratio 1:1000, so H slows by ~1/1000 of it a sweep). Shock propagation then solves level 1 (L on the ground, ground
  // frozen: L stops) and level 2 with L frozen (H's row mass is M alone): H stops relative to
  // L, so both end at rest, and H's contact has carried H's whole momentum change:
  // lambda_HL = M g h (impulse = mass x velocity change, the only contact on H). Tolerances
  // 64 eps of g h and of M g h.
  const T M = 1000, m = 1, r = T(0.1), gh = g<T> * h<T>;
  Pipeline<T> p;
  p.bodies = {fixed_at<T>(), body(sphere_dyn(m, r), Vec3<T>(0, 0, r), Vec3<T>(0, 0, -gh)),
              body(sphere_dyn(M, r), Vec3<T>(0, 0, 3 * r), Vec3<T>(0, 0, -gh))};
  p.cs = {contact<T>(1, 0, Vec3<T>::UnitZ(), Vec3<T>::Zero(), r, Vec3<T>::Zero(), T(0), T(0.5)),
          contact<T>(2, 1, Vec3<T>::UnitZ(), Vec3<T>::Zero(), r, Vec3<T>::Zero(), r, T(0.5))};
  p.prepare();
  p.solve(2);
  CHECK(p.max_abs_vn() > T(0.5) * gh);  // far from converged
  const std::vector<int> level{0, 1, 2};
  std::vector<std::uint32_t> order;
  p.shock(level, order);
  CHECK_WITHIN(p.bodies[1].dyn.v.norm(), 0, 64 * eps<T> * gh);
  CHECK_WITHIN(p.bodies[2].dyn.v.norm(), 0, 64 * eps<T> * gh);
  CHECK_WITHIN(p.cs[1].impulse_n, M * gh, 64 * eps<T> * M * gh);
  CHECK(p.cs[0].impulse_n >= T(0));
}

TEMPLATE_TEST_CASE("shock propagation takes the manifolds level by level, in manifold order within a level",
                   "[response][solver][shock]", float, double, long double) {
  using T = TestType;
  // A manifold's level is its higher body's; level 0 (two immovable bodies, or one asleep on
  // the ground) and an unlevelled body (-1) are left out. Six one-point manifolds whose levels
  // come in the order 2, 1, 2, 1, -, -: the pass must take them as 1, 3 (level 1), then 0, 2
  // (level 2), the order solve_positions' last pass reuses, and a stable sort by level gives.
  const T r = T(0.1);
  Pipeline<T> p;
  p.bodies = {fixed_at<T>()};
  for (int i = 1; i <= 6; ++i) p.bodies.push_back(body(sphere_dyn(T(1), r), Vec3<T>(T(i), 0, r)));
  const Vec3<T> n = Vec3<T>::UnitZ(), o = Vec3<T>::Zero();
  p.cs = {contact<T>(1, 2, n, o, r, o, r), contact<T>(2, 0, n, o, r, o, T(0)), contact<T>(3, 4, n, o, r, o, r),
          contact<T>(4, 0, n, o, r, o, T(0)), contact<T>(5, 0, n, o, r, o, T(0)), contact<T>(6, 0, n, o, r, o, T(0))};
  p.prepare();
  const std::vector<int> level{0, 2, 1, 2, 1, -1, 0};
  std::vector<std::uint32_t> order{7, 7, 7, 7, 7, 7, 7, 7};  // stale scratch: replaced, not appended to
  p.shock(level, order);
  CHECK(order == std::vector<std::uint32_t>{1, 3, 0, 2});
}

// ---------------------------------------------------------------------------------------------
// Fixed bodies
// ---------------------------------------------------------------------------------------------

TEMPLATE_TEST_CASE("a fixed body (inv_mass 0) is never moved by any pass", "[response][solver][fixed]", float,
                   double) {
  using T = TestType;
  // A fixed ground (index 0) off the origin and turned 30 degrees about z, carrying a sphere that
  // hits it at 2 m/s with e = 0.5 and slides (mu = 0.5), penetrating 1 cm, and a box on four
  // corners (the block path), pressed in 1 cm too. Every pass in the world's order: prepare,
  // friction rows, collisions, kick, warm start (with impulses), velocity sweeps, shock
  // propagation, positions. The ground's SolverBody must come out bit for bit as it went in,
  // and with no spin booked on it or on the bodies (a pair with an immovable body gets no
  // L_correction).
  const T r = T(0.1);
  const Vec3<T> half(T(0.3), T(0.2), T(0.1));
  SolverBody<T> ground = fixed_at<T>(Vec3<T>(T(5), T(-2), T(0)));
  ground.R = Eigen::AngleAxis<T>(T(std::numbers::pi / 6), Vec3<T>::UnitZ()).toRotationMatrix();
  Pipeline<T> p;
  p.bodies = {ground, body(sphere_dyn(T(1), r), Vec3<T>(T(5), T(-2), r - T(0.01)), Vec3<T>(T(0.5), 0, -2)),
              body(box_dyn(T(3), half), Vec3<T>(T(6), T(-2), half.z() - T(0.01)), Vec3<T>(T(0.2), 0, -T(0.5)))};
  const Mat3<T> Rt = ground.R.transpose();
  p.cs.push_back(contact<T>(1, 0, Vec3<T>::UnitZ(), Vec3<T>::Zero(), r, Vec3<T>::Zero(), T(0), T(0.5), T(0.5)));
  for (const T sx : {T(1), T(-1)})
    for (const T sy : {T(1), T(-1)}) {
      const Vec3<T> corner_world(T(6) + sx * half.x(), T(-2) + sy * half.y(), T(0));
      p.cs.push_back(contact<T>(2, 0, Vec3<T>::UnitZ(), Vec3<T>(sx * half.x(), sy * half.y(), -half.z()), T(0),
                                Vec3<T>(Rt * (corner_world - ground.x)), T(0), T(0.5), T(0.5)));
    }
  for (auto& c : p.cs) c.impulse_n = T(0.1);  // a warm start to apply
  p.prepare();
  REQUIRE(p.starts.size() == 3);
  CHECK(ContactSolver<T>::resolve_collisions(p.cs, p.bodies, p.settings) >= 2);
  for (std::size_t k = 1; k < 3; ++k) p.bodies[k].dyn.v.z() -= g<T> * h<T>;
  p.solve(p.settings.velocity_iterations, /*warm=*/true);
  std::vector<std::uint32_t> order;
  const std::vector<int> level{0, 1, 1};
  p.shock(level, order);
  for (std::size_t k = 1; k < 3; ++k) p.bodies[k].x += h<T> * p.bodies[k].dyn.v;  // the world's position update
  const T left = ContactSolver<T>::solve_positions(p.cs, p.bodies, p.settings, &level, &order, &p.starts);
  const SolverBody<T>& G = p.bodies[0];
  CHECK(G.x == ground.x);
  CHECK(G.R == ground.R);
  CHECK(G.dyn.v == Vec3<T>::Zero());
  CHECK(G.dyn.w == Vec3<T>::Zero());
  CHECK(G.L_correction == Vec3<T>::Zero());
  for (std::size_t k = 1; k < 3; ++k) CHECK(p.bodies[k].L_correction == Vec3<T>::Zero());
  CHECK(left < T(0.01));  // the dynamic bodies did get moved out
  // Something happened to the others: the sphere bounced off (v_z > 0).
  CHECK(p.bodies[1].dyn.v.z() > T(0));
}

TEMPLATE_TEST_CASE("two immovable bodies: K = 0, no impulse, nothing moves, the penetration is reported",
                   "[response][solver][fixed]", float, double) {
  using T = TestType;
  // docs/conventions.md: "when both are immovable K = 0 and no impulse is applied". A kinematic
  // body (inv_mass 0, moving at 1 m/s) pressed 1 cm into a fixed one, approaching.
  Pipeline<T> p;
  SolverBody<T> kin = fixed_at<T>(Vec3<T>(0, 0, T(0.09)));
  kin.dyn.v = Vec3<T>(0, 0, -1);
  p.bodies = {kin, fixed_at<T>()};
  p.cs = {contact<T>(0, 1, Vec3<T>::UnitZ(), Vec3<T>::Zero(), T(0.1), Vec3<T>::Zero(), T(0), T(0.5), T(1))};
  p.prepare();
  CHECK(p.cs[0].row_n.mass == T(0));
  const auto before = p.bodies;
  // resolve_impact applies j = 0 (K = 0), which the pass must neither count nor sweep on (it
  // once returned collision_sweeps = 16 here; the World drops such pairs before the pass).
  CHECK(ContactSolver<T>::resolve_collisions(p.cs, p.bodies, p.settings) == 0);
  p.solve(p.settings.velocity_iterations);
  CHECK(p.cs[0].impulse_n == T(0));
  const T left = ContactSolver<T>::solve_positions(p.cs, p.bodies, p.settings);
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(p.bodies[k].dyn.v == before[k].dyn.v);
    CHECK(p.bodies[k].x == before[k].x);
    CHECK(p.bodies[k].R == before[k].R);
  }
  CHECK_WITHIN(left, 0.01, 8 * eps<T>);
}

