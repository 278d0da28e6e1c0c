#pragma once
/// @file
/// Time of impact within a step, for two bodies each moving from a pose at the start of the
/// step to one at its end (interpolate() in pose.hpp: straight-line translation, constant world
/// angular velocity). Times are fractions s in [0, 1] of the step.
///
/// Two methods, as the formulation names them:
///
/// conservative_advancement   (Mirtich 1996, "Impulse-based dynamic simulation of rigid body
///   systems", PhD thesis, §2.3; Zhang, Redon, Lee, Kim 2006, "Continuous collision detection
///   for articulated models using Taylor models and temporal culling"). No point of A moves
///   relative to B by more than
///       mu = |dx_A - dx_B| + |phi_A| r_A + |phi_B| r_B
///   over the whole step (r: the bounding radius about the body origin, phi: the rotation
///   vector of the step), so with separation d the bodies cannot touch before s + d / mu.
///   Advancing by that bound never steps over the first contact, and for a pure translation
///   along the separating direction it lands on it in one step (exact for a sphere falling on
///   a plane or a box face). Separation comes from the analytic half-space support, the
///   sphere-sphere formula, or FCL's GJK distance (GST_LIBCCD) — meshes included; a compound's
///   is the least over its children.
///
/// bisection   samples the step uniformly, finely enough that the relative motion between two
///   samples is below the thinner body's inner radius (shapes.hpp), so a small fast body
///   cannot jump over a thin one between samples; then bisects the first interval on whose end
///   the bodies overlap, on the sign of the separation. Meshes (no inner radius) need
///   options.samples.
///
/// Both report the last time at which the bodies are still apart by more than the tolerance
/// (safe to advance to) and the bracket it was found in. FCL's own continuousCollide is not
/// used: on this FCL its screw, spline and polynomial modes were wrong, missed or crashed and
/// the default solver tunnels (measured, see issue 4).

#include <algorithm>
#include <cmath>

#include "rigid/collision/advancement.hpp"
#include "rigid/collision/narrow_phase.hpp"

namespace rigid {

/// When two moving bodies first touch within a step (times as fractions of the step).
template <Scalar T>
struct TimeOfImpact {
  bool hit = false;  ///< the bodies touch within the step
  T time = T(1);     ///< a fraction of the step; if hit, the bodies are still separated at time
  T upper = T(1);    ///< if hit, they touch or overlap at upper (time <= first contact <= upper)
  /// Distance queries spent.
  int iterations = 0;
};

/// Tolerances and limits of the time-of-impact searches.
template <Scalar T>
struct TimeOfImpactOptions {
  T distance_tolerance = T(1e-6);  ///< m: surfaces this close count as touching
  T time_tolerance = T(1e-9);      ///< bisection stops when the bracket is narrower
  /// Conservative advancement gives up (reporting the safe time) after this many steps.
  int max_iterations = 200;
  int samples = 0;                 ///< bisection: 0 = from the inner radii, else this many
  /// Bisection samples the motion at most this many times.
  int max_samples = 4096;
};

namespace detail {

/// Signed separation: the distance if apart, minus the deepest penetration if overlapping.
template <Scalar T>
[[nodiscard]] T separation(const Collider<T>& a, const Pose<T>& pa, const Collider<T>& b, const Pose<T>& pb) {
  const auto* ha = std::get_if<HalfSpace<T>>(&a.shape());
  const auto* hb = std::get_if<HalfSpace<T>>(&b.shape());
  if (ha && hb) return std::numeric_limits<T>::infinity();
  if (ha || hb) {
    const HalfSpace<T>& h = ha ? *ha : *hb;
    const Pose<T>& ph = ha ? pa : pb;
    const Shape<T>& s = ha ? b.shape() : a.shape();
    const Pose<T>& ps = ha ? pb : pa;
    const Vec3<T> n = ph.rotation * h.normal;
    const Vec3<T> lowest = ps.to_world(support<T>(s, Vec3<T>(-(ps.rotation.transpose() * n))));
    return n.dot(lowest) - (n.dot(ph.position) + h.offset);
  }
  if (a.compound() || b.compound()) {  // the union's separation: the least of its children's
    const bool on_a = a.compound();
    T least = std::numeric_limits<T>::infinity();
    for (const ChildCollider<T>& c : (on_a ? a : b).children()) {
      const Pose<T> pc = c.pose.moved_by(on_a ? pa : pb);
      least = std::min(least, on_a ? separation(c.collider, pc, b, pb) : separation(a, pa, c.collider, pc));
    }
    return least;
  }
  const auto* sa = std::get_if<Sphere<T>>(&a.shape());
  const auto* sb = std::get_if<Sphere<T>>(&b.shape());
  if (sa && sb) return (pa.position - pb.position).norm() - sa->radius - sb->radius;
  const double d = fcl_distance(a, pa, b, pb);
  if (d > 0.0) return T(d);
  // Overlapping (or FCL could not say): the deepest contact, if any.
  thread_local std::vector<Contact<T>> scratch;
  scratch.clear();
  ContactOptions<T> options;
  options.margin = T(0);
  append_contacts(a, pa, 0, b, pb, 1, scratch, options);
  T deepest = 0;
  for (const auto& c : scratch) deepest = std::max(deepest, c.depth);
  if (std::isnan(d) && scratch.empty())
    throw NumericalError("time of impact: FCL returned no usable distance and no contact");
  return -deepest;
}

template <Scalar T>
[[nodiscard]] T motion_bound(const Collider<T>& a, const Pose<T>& a0, const Pose<T>& a1, const Collider<T>& b,
                             const Pose<T>& b0, const Pose<T>& b1) {
  const T phi_a = so3_log<T>(a1.rotation * a0.rotation.transpose()).norm();
  const T phi_b = so3_log<T>(b1.rotation * b0.rotation.transpose()).norm();
  auto turn = [](T phi, const Collider<T>& c, const char* which) {
    if (phi == T(0)) return T(0);
    if (!is_bounded(c.shape()))
      throw InvalidArgument(detail::concat("time of impact: body ", which, " is a half-space and turns; a half-space may only translate"));
    return phi * bounding_radius(c.shape());
  };
  return ((a1.position - a0.position) - (b1.position - b0.position)).norm() + turn(phi_a, a, "A") + turn(phi_b, b, "B");
}

template <Scalar T>
void validate_options(const TimeOfImpactOptions<T>& o) {
  if (!(o.distance_tolerance >= T(0)) || !std::isfinite(o.distance_tolerance))
    throw InvalidArgument(detail::concat("time of impact: distance tolerance must be finite and >= 0, got ",
                                         o.distance_tolerance));
  if (!(o.time_tolerance >= T(0)) || !std::isfinite(o.time_tolerance))
    throw InvalidArgument(detail::concat("time of impact: time tolerance must be finite and >= 0, got ", o.time_tolerance));
  if (o.max_iterations < 1)
    throw InvalidArgument(detail::concat("time of impact: max_iterations must be >= 1, got ", o.max_iterations));
  if (o.samples < 0 || o.max_samples < 1)
    throw InvalidArgument(detail::concat("time of impact: samples must be >= 0 and max_samples >= 1, got ", o.samples,
                                         " and ", o.max_samples));
}

template <Scalar T>
void validate_motion(const Pose<T>& a0, const Pose<T>& a1, const Pose<T>& b0, const Pose<T>& b1) {
  require_valid_pose(a0, "start pose of body A");
  require_valid_pose(a1, "end pose of body A");
  require_valid_pose(b0, "start pose of body B");
  require_valid_pose(b1, "end pose of body B");
}

}  // namespace detail

/// Time of impact of A moving from pose a0 to a1 and B from b0 to b1 (linear in x, geodesic in
/// R over the step) by conservative advancement: safe steps from the distance and a bound on
/// the speed of every point.
template <Scalar T>
[[nodiscard]] TimeOfImpact<T> conservative_advancement(const Collider<T>& a, const Pose<T>& a0, const Pose<T>& a1,
                                                       const Collider<T>& b, const Pose<T>& b0, const Pose<T>& b1,
                                                       const TimeOfImpactOptions<T>& options = {}) {
  detail::validate_motion(a0, a1, b0, b1);
  detail::validate_options(options);
  const T mu = detail::motion_bound(a, a0, a1, b, b0, b1);
  auto d_at = [&](T s) { return detail::separation(a, interpolate(a0, a1, s), b, interpolate(b0, b1, s)); };
  TimeOfImpact<T> r;
  r.iterations = 1;
  const T d0 = d_at(T(0));
  if (d0 <= options.distance_tolerance) {
    r.hit = true, r.time = T(0), r.upper = T(0);
    return r;
  }
  // max_iterations counts distance queries, the one at the start included.
  const Advancement<T> advanced = advance_to_touch(d_at, d0, mu, T(1), options.distance_tolerance, options.max_iterations - 1);
  r.iterations = 1 + advanced.steps;
  using Result = typename Advancement<T>::Result;
  if (advanced.result == Result::apart) return r;
  if (advanced.result == Result::touching) {
    r.hit = true, r.time = advanced.time, r.upper = advanced.time;
    return r;
  }
  // Not converged: one more safe step, and report what is known to be safe.
  const T next = advanced.time + advanced.distance / mu;
  if (next > T(1)) return r;
  r.hit = true, r.time = next, r.upper = T(1);
  return r;
}

/// The same by sampling the motion and bisecting the first overlapping interval (a check for
/// conservative_advancement; can miss contacts between samples).
template <Scalar T>
[[nodiscard]] TimeOfImpact<T> bisection(const Collider<T>& a, const Pose<T>& a0, const Pose<T>& a1,
                                        const Collider<T>& b, const Pose<T>& b0, const Pose<T>& b1,
                                        const TimeOfImpactOptions<T>& options = {}) {
  detail::validate_motion(a0, a1, b0, b1);
  detail::validate_options(options);
  auto sep = [&](T s) { return detail::separation(a, interpolate(a0, a1, s), b, interpolate(b0, b1, s)); };
  TimeOfImpact<T> r;
  const T tol = options.distance_tolerance;
  if (sep(T(0)) <= tol) {
    r.hit = true, r.time = 0, r.upper = 0, r.iterations = 1;
    return r;
  }
  int n = options.samples;
  if (n <= 0) {
    const T thin = std::min(inner_radius(a.shape()), inner_radius(b.shape()));
    const T mu = detail::motion_bound(a, a0, a1, b, b0, b1);
    if (!(thin > T(0)))
      throw InvalidArgument("bisection time of impact: a shape without an inner radius (a mesh) needs options.samples");
    n = static_cast<int>(std::min<T>(std::ceil(mu / thin), T(options.max_samples)));
    n = std::max(n, 1);
  }
  T lo = 0;
  for (int k = 1; k <= n; ++k) {
    const T s = T(k) / T(n);
    ++r.iterations;
    if (sep(s) > tol) {
      lo = s;
      continue;
    }
    T hi = s;
    for (int it = 0; it < options.max_iterations && hi - lo > options.time_tolerance; ++it) {
      ++r.iterations;
      const T mid = (lo + hi) / T(2);
      (sep(mid) > tol ? lo : hi) = mid;
    }
    r.hit = true, r.time = lo, r.upper = hi;
    return r;
  }
  return r;
}

}  // namespace rigid
