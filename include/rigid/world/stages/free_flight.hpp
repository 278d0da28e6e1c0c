#pragma once
/// @file
/// Stage 5 of the step for a body with no contact: free flight with the world's integrator,
/// between exact-time impacts with fixed bodies when WorldSettings::exact_toi is on.
///
/// In:  the body's record and state at x_n, the fixed bodies (bounded and half-spaces) with
///      their boxes, the detector, the integrator.
/// Out: the body's state at t + h; every impact resolved, appended to the step's impacts.
///
/// A sphere against a fixed half-space: the first root of its ballistic quadratic (analytic).
/// Any bounded shape against any other fixed body: conservative advancement (Mirtich 1996,
/// PhD thesis §2.3) along the integrator's own trajectory, refined by a safeguarded secant; a
/// pair with a triangle mesh is sampled at the thicker body's inner radius and bisected.

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "rigid/body/derived.hpp"
#include "rigid/body/forces.hpp"
#include "rigid/collision/advancement.hpp"
#include "rigid/collision/filter.hpp"
#include "rigid/response/impulse.hpp"
#include "rigid/response/material.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/broad_phase.hpp"
#include "rigid/world/settings.hpp"

namespace rigid {
namespace detail {
/// A force field that is one constant wrench over the step (gravity plus the user's loads).
template <Scalar T>
struct ConstantLoad {
  Wrench<T> load;  ///< force (N) and torque (N m), world frame
  /// The wrench, whatever the time and state.
  template <OrientationRepresentation O>
  Wrench<T> operator()(T, const State<O>&, const MassProperties<T>&) const {
    return load;
  }
};

/// A contact's signed separation: minus its depth when the surfaces overlap, else its gap (m).
template <Scalar T>
[[nodiscard]] T signed_separation(const Contact<T>& c) {
  return c.depth > T(0) ? -c.depth : c.separation;
}

/// The signed separation of bodies a and b at poses pa, pb from the world's detector with contact
/// margin `margin`: the smallest contact separation (minus the depth when they overlap), or
/// `margin` itself when nothing is reported (the surfaces are then further apart than that, a
/// valid lower bound for conservative advancement). The nearest contact's normal (from b
/// towards a) goes to *normal if given. `contacts` is scratch; the contacts stay in it.
template <Scalar T, typename D>
[[nodiscard]] T nearest_separation(D& detector, BodyIndex a, const Pose<T>& pa, BodyIndex b, const Pose<T>& pb, T margin,
                                   std::vector<Contact<T>>& contacts, Vec3<T>* normal) {
  contacts.clear();
  detector.append(a, pa, b, pb, contacts, margin);
  T d = margin;
  for (const auto& c : contacts) {
    const T sc = signed_separation(c);
    if (sc < d || (sc == d && normal)) {
      d = sc;
      if (normal) *normal = c.normal_world;
    }
  }
  return d;
}
}  // namespace detail

namespace stages {

/// What free flight reads and writes of the world, bound for one step (begin()).
template <Scalar T, typename I, typename D>
struct FlightWorld {
  BodyStore<T>& store;               ///< the bodies
  const WorldSettings<T>& settings;  ///< exact_toi, max_impacts_per_step, restitution threshold
  I& integrator;                     ///< moves a free body
  D& detector;                       ///< the separation queries of conservative advancement
  const std::vector<Aabb<T>>& boxes;       ///< each body's box
  std::vector<Impact<T>>& impacts;         ///< the step's impacts, appended to
};

/// Stage 5 for the bodies with no contact (the file comment).
template <Scalar T, typename I, typename D>
class FreeFlight {
  using State = typename BodyStore<T>::State;

 public:
  /// Room for this many target bodies.
  void reserve(std::size_t bodies) { targets_.reserve(bodies); }

  /// Binds the world for this step and collects the fixed bodies a free body may hit.
  void begin(const FlightWorld<T, I, D>& world) {
    world_.emplace(world);
    if (D::enabled && world.settings.exact_toi) collect_targets();
  }

  /// Body id, with no contact this step, from t0 to t0 + h (begin() first): the integrator,
  /// between exact impacts if enabled.
  void fly(BodyIndex id, T t0, T h) {
    BodyRecord<T>& b = world_->store.records[id];
    State& s = world_->store.states[id];
    const detail::ConstantLoad<T> load{Wrench<T>{b.mass.mass() * world_->settings.gravity + b.force, b.torque}};
    const bool sphere_and_planes = b.radius != T(0) && !world_->store.half_spaces().empty();
    // Without a detector nothing collides: no target, no plane.
    if (!D::enabled || !world_->settings.exact_toi || !b.shape || (!sphere_and_planes && targets_.empty())) {
      world_->integrator.step(s, b.mass, t0, h, load);
      return;
    }
    // Exact impacts of a sphere with fixed half-spaces: its centre follows
    // x(t) = x0 + v0 t + a t^2 / 2 (exact for the constant load of the step), so the gap
    // n.x(t) - offset - r to each plane is a quadratic whose first root is the time of impact.
    // Every other fixed body (and every half-space for any other shape) gets its first time of
    // impact by conservative advancement along the integrator's own trajectory (first_impact);
    // the earlier of the two wins, the analytic root on a tie.
    T done = 0;
    for (int k = 0; k <= world_->settings.max_impacts_per_step; ++k) {
      const T rest = h - done;
      const Vec3<T> a = b.mass.inverse_mass() * load.load.force;
      const Vec3<T> v0 = s.p_world * b.mass.inverse_mass();
      T best = std::numeric_limits<T>::infinity();
      BodyIndex hit = 0;
      Vec3<T> hit_n = Vec3<T>::Zero();
      if (b.radius != T(0)) {
        for (const BodyIndex hs : world_->store.half_spaces()) {
          if (world_->store.records[hs].type != BodyType::fixed || !filters_accept(b.filter, world_->store.records[hs].filter)) continue;
          const WorldPlane<T> plane = world_->store.plane(hs);
          const Vec3<T>& nw = plane.normal;
          const T tau = first_root(T(0.5) * nw.dot(a), nw.dot(v0), nw.dot(s.x_world) - plane.offset - b.radius);
          if (tau <= rest && tau < best) best = tau, hit = hs, hit_n = nw;
        }
      }
      ToiHit advanced;
      if constexpr (D::enabled) {
        if (bounded_targets_ > 0 || (b.radius == T(0) && !targets_.empty()))
          advanced = first_impact(id, t0 + done, std::min(rest, best), load);
      }
      const bool by_advancement = advanced.time < best;
      if (by_advancement) best = advanced.time, hit = advanced.other;
      if (!(best <= rest) || k == world_->settings.max_impacts_per_step) {
        if (rest > T(0)) world_->integrator.step(s, b.mass, t0 + done, rest, load);
        return;
      }
      if (best > T(0)) world_->integrator.step(s, b.mass, t0 + done, best, load);
      done += best;
      if (by_advancement) {
        // Not converged within its iteration guard: the body was moved to a time at which it is
        // still apart (safe), and the search starts again from there.
        if (!advanced.touching) continue;
        T e = T(-1);
        if constexpr (D::enabled) e = impact_at_contacts(id, hit, advanced.normal, t0 + done);
        if (e == T(0)) {  // plastic, as below
          if (h - done > T(0)) world_->integrator.step(s, b.mass, t0 + done, h - done, load);
          return;
        }
        continue;
      }
      // The collision impulse of docs/conventions.md (B static: 1/m_b = 0, I_b^-1 = 0) at the contact point.
      ImpulseBody<T> A, B;
      A.inv_mass = b.mass.inverse_mass();
      A.inv_inertia = inverse_inertia_world(b.mass, s);
      A.v = s.p_world * A.inv_mass;
      A.w = rigid::angular_velocity(b.mass, s);
      const Vec3<T> ra = -b.radius * hit_n, rb = Vec3<T>::Zero();
      const T vn = hit_n.dot(relative_velocity(A, ra, B, rb));
      const T e = -vn > world_->settings.solver.restitution_threshold
                      ? combine_restitution(b.material, world_->store.records[hit].material) : T(0);
      resolve_impact(A, ra, B, rb, hit_n, e, combine_friction(b.material, world_->store.records[hit].material));
      s.p_world = b.mass.mass() * A.v;
      s.L_world = inertia_world(b.mass, s) * A.w;
      world_->impacts.push_back({world_->store.id(id), world_->store.id(hit), t0 + done, -vn});
      if (e == T(0)) {  // a plastic touch-down: the contact solver takes over next step
        if (h - done > T(0)) world_->integrator.step(s, b.mass, t0 + done, h - done, load);
        return;
      }
    }
  }

 private:
  // ---- exact impacts against any fixed body (settings.exact_toi) -----------------------
  //
  // Conservative advancement (collision/advancement.hpp) along the trajectory the
  // integrator itself gives: d(tau) is the signed separation of the body at the pose
  // world_->integrator.step(copy, tau) reaches against the fixed body, and no point of the body
  // moves faster than mu (in m per unit tau, below), so it cannot touch before
  // tau + d(tau) / mu. The last iterates are refined by a safeguarded secant on d(tau), so a
  // smooth approach (a sphere falling on a face) lands on the root to ~1e-13 m, not on the
  // advancement's tolerance. Only fixed bodies: both bodies moving are left to the contact
  // solver at the start of the next step (see WorldSettings::exact_toi).

  // Surfaces this close count as touching: TimeOfImpactOptions' distance_tolerance (the world
  // does not include time_of_impact.hpp, which needs FCL).
  static constexpr T toi_distance_tolerance = T(1e-6);
  static constexpr int toi_max_advancement_iterations = 64;
  static constexpr int toi_max_refinement_iterations = 48;
  static constexpr int toi_max_samples = 4096;
  static constexpr int toi_impulse_sweeps = 64;

  struct ToiHit {
    T time = std::numeric_limits<T>::infinity();  // from the start of the search
    BodyIndex other = 0;
    bool touching = false;  // false: time is only a safe time (the iteration guard stopped it)
    Vec3<T> normal = Vec3<T>::UnitZ();  // from the fixed body towards the moving one
  };

  // The fixed bodies a free body may hit this step.
  void collect_targets() {
    targets_.clear();
    targets_.assign(world_->store.fixed_bounded().begin(), world_->store.fixed_bounded().end());
    bounded_targets_ = targets_.size();
    for (const BodyIndex i : world_->store.half_spaces())
      if (world_->store.records[i].type == BodyType::fixed) targets_.push_back(i);
  }


  // Signed separation of body id at state q from the fixed body `other`, from the detector
  // with contact margin `margin`: the smallest contact separation, or `margin` itself when
  // nothing is reported (the surfaces are then further apart than that, a valid lower bound for
  // the advancement). Callers ask with a margin of at least 2 tol, so that "nothing reported"
  // never reads as touching. The nearest contact's normal goes to *normal. The contacts stay in
  // contacts_.
  T separation_at(BodyIndex id, const State& q, BodyIndex other, T margin, Vec3<T>* normal) {
    return detail::nearest_separation(world_->detector, id, Pose<T>{q.x_world, q.orientation}, other,
                                      world_->store.pose(other), margin, contacts_, normal);
  }

  // The same for the state a step of tau from body id's current one reaches (left in q).
  T separation_after(BodyIndex id, T t, T tau, const detail::ConstantLoad<T>& load, BodyIndex other, T margin, State& q,
                     Vec3<T>* normal) {
    q = world_->store.states[id];
    if (tau > T(0)) world_->integrator.step(q, world_->store.records[id].mass, t, tau, load);
    return separation_at(id, q, other, margin, normal);
  }

  // Whether the body, touching `other` now (contacts in contacts_), moves into it at any of
  // the touching points: then the impact is now; otherwise the pair is leaving (e.g. it has just
  // bounced) and is skipped for the rest of the step.
  [[nodiscard]] bool approaching_now(BodyIndex id, const State& q) const {
    const BodyRecord<T>& b = world_->store.records[id];
    const Vec3<T> v = q.p_world * b.mass.inverse_mass();
    const Vec3<T> w = rigid::angular_velocity(b.mass, q);
    for (const auto& c : contacts_) {
      const Vec3<T> r = c.point_world - q.x_world;
      if (detail::signed_separation(c) <= toi_distance_tolerance && c.normal_world.dot(v + w.cross(r)) < -round_off_speed(v, w, r))
        return true;
    }
    return false;
  }

  // A normal speed this small is round-off of the point's velocity (64 ulps): a point that has
  // just been given -e times its approach speed must not count as approaching again.
  [[nodiscard]] static T round_off_speed(const Vec3<T>& v, const Vec3<T>& w, const Vec3<T>& r) {
    return T(64) * std::numeric_limits<T>::epsilon() * (v.norm() + w.norm() * r.norm());
  }

  // The first impact of free body id with any fixed body within [t, t + horizon], searched
  // only against the fixed bodies whose box overlaps the body's swept box.
  ToiHit first_impact(BodyIndex id, T t, T horizon, const detail::ConstantLoad<T>& load) {
    ToiHit first;
    if (!(horizon > T(0))) return first;
    const BodyRecord<T>& b = world_->store.records[id];
    const State& s = world_->store.states[id];
    const Shape<T>& shape = *b.shape;
    // The speed bound mu. Translation: a step of tau from (x0, p0) under the constant force
    // gives x(tau) = x0 + tau (v0 + tau a) (semi-implicit Euler; x0 + tau v0 + tau^2 a / 2 for
    // the Runge-Kutta family and the exact flow), so |dx/dtau| <= |v0| + 2 |a| horizon. Rotation:
    // the step turns the body by the rotation vector phi(tau) = tau w1(tau),
    // w1 = I^-1 (L0 + tau torque), and the exponential and Cayley maps turn points no faster
    // than |dphi/dtau| (their Jacobians have norm <= 1), which is at most
    // (|L0| + 2 |torque| horizon) / I_min: |I^-1 u| <= |u| / I_min for the smallest principal
    // moment I_min, and 1 / I_min <= the largest absolute row sum of I0^-1 (any induced norm
    // bounds the spectral one). The exact motion obeys the same bound (|L(t)| <= |L0| +
    // |torque| t). A point at most rho (the bounding radius) from the centre of mass then moves
    // at most |dx/dtau| + omega_max rho.
    const T rho = bounding_radius(shape);
    const T accel = (b.mass.inverse_mass() * load.load.force).norm();
    const T speed = s.p_world.norm() * b.mass.inverse_mass();
    const T inv_moment = b.mass.I_body_inverse().cwiseAbs().rowwise().sum().maxCoeff();
    const T omega_max = (s.L_world.norm() + T(2) * horizon * load.load.torque.norm()) * inv_moment;
    const T mu = speed + T(2) * accel * horizon + omega_max * rho;
    // The swept box: the boxes at the start and at the trial end united (which holds the chord
    // between a point's two positions), grown by how far a point strays from that chord: the
    // centre by at most |x''| horizon^2 / 8 = |a| horizon^2 / 4 (x'' <= 2 a above), the turning
    // part by its speed bound times the horizon (a Lipschitz curve keeps within L T of its chord),
    // and never more than 2 rho.
    State end = s;
    world_->integrator.step(end, b.mass, t, horizon, load);
    const Aabb<T> box0 = world_aabb(shape, world_->store.pose(id), T(0));
    const Aabb<T> box1 = world_aabb(shape, Pose<T>{end.x_world, end.orientation}, T(0));
    const T grow = accel * horizon * horizon / T(4) + std::min(T(2) * rho, omega_max * rho * horizon) +
                   toi_distance_tolerance + world_->settings.broad_phase_margin;
    Aabb<T> swept{box0.lo.cwiseMin(box1.lo), box0.hi.cwiseMax(box1.hi)};
    swept.lo.array() -= grow;
    swept.hi.array() += grow;
    for (const BodyIndex other : targets_) {
      const BodyRecord<T>& o = world_->store.records[other];
      if (!filters_accept(b.filter, o.filter)) continue;
      if (o.half_space) {
        if (b.radius != T(0)) continue;  // a sphere's planes have the analytic root
        const WorldPlane<T> plane = world_->store.plane(other);
        if (!touches_half_space(swept, plane.normal, plane.offset)) continue;
      } else {
        const Aabb<T>& ob = world_->boxes[other];
        if (!overlap(swept, ob)) continue;
      }
      const T limit = std::min(horizon, first.time);
      // The detector reports separated surfaces (its margin) exactly for the analytic pairs and
      // by GJK for convex ones; a mesh may be non-convex, and FCL's BVH then reports only
      // crossing triangles, so a mesh pair (a compound with a mesh child too: the records' mesh
      // flag) is sampled instead (a half-space is analytic).
      const bool mesh_pair = !o.half_space && (b.mesh || o.mesh);
      const ToiHit hit = mesh_pair ? sample_to_contact(id, other, t, limit, load, mu)
                                   : advance_to_contact(id, other, t, limit, load, mu, rho);
      if (hit.time < first.time) first = hit;
    }
    return first;
  }

  // Conservative advancement of body id towards the static `other` over [t, t + horizon].
  ToiHit advance_to_contact(BodyIndex id, BodyIndex other, T t, T horizon, const detail::ConstantLoad<T>& load, T mu,
                            T rho) {
    const State& s = world_->store.states[id];
    const T tol = toi_distance_tolerance;
    State q;
    Vec3<T> n = Vec3<T>::UnitZ();
    // d(tau), asking the detector about everything the body can reach in the rest of the
    // horizon: with nothing reported within it, the advancement steps past the horizon at once.
    auto d_at = [&](T tau, Vec3<T>* normal) {
      return separation_after(id, t, tau, load, other, std::max(mu * (horizon - tau), T(0)) + T(2) * tol, q, normal);
    };
    ToiHit none;
    T tau = 0;
    T d = d_at(T(0), &n);
    if (d <= tol) {
      if (!approaching_now(id, q)) return none;
      return {T(0), other, true, n};
    }
    if (!(mu > T(0))) return none;  // not moving: d never changes
    const Advancement<T> advanced =
        advance_to_touch([&](T at) { return d_at(at, &n); }, d, mu, horizon, tol, toi_max_advancement_iterations);
    if (advanced.result == Advancement<T>::Result::apart) return none;
    if (advanced.result == Advancement<T>::Result::gave_up) return {advanced.time, other, false, n};  // a safe time
    tau = advanced.time, d = advanced.distance;
    const T tau_prev = advanced.previous_time, d_prev = advanced.previous_distance;
    // Refinement: a secant on d(tau) from the last two iterates, kept inside the bracket
    // [lo, hi] (d(lo) > 0 >= d(hi)) once one is known (bisection if it leaves it); before that
    // it may extrapolate past tau only so far that no point moves more than 16 tol (an
    // extrapolation further than that is not trusted: the advancement's tau stands).
    const T fine = std::max(tol * T(1e-7), T(64) * std::numeric_limits<T>::epsilon() * (s.x_world.norm() + rho));
    const T reach_limit = T(16) * tol / mu;
    T lo = tau_prev, d_lo = d_prev, hi = std::numeric_limits<T>::infinity();
    if (d > T(0)) lo = tau, d_lo = d;
    else hi = tau;
    T x1 = tau_prev, f1 = d_prev, x2 = tau, f2 = d;
    T best_tau = tau, best_d = d;
    Vec3<T> best_n = n;
    for (int it = 0; it < toi_max_refinement_iterations && std::abs(f2) > fine && f2 != f1; ++it) {
      T cand = x2 - f2 * (x2 - x1) / (f2 - f1);
      if (hi < std::numeric_limits<T>::infinity()) {
        if (!(hi - lo > T(4) * std::numeric_limits<T>::epsilon() * horizon)) break;
        if (!(cand > lo && cand < hi)) cand = T(0.5) * (lo + hi);
      } else if (!(cand > lo && cand <= lo + reach_limit && cand <= horizon)) {
        break;
      }
      const T dc = d_at(cand, &n);
      x1 = x2, f1 = f2, x2 = cand, f2 = dc;
      (dc > T(0) ? lo : hi) = cand;
      if (dc > T(0)) d_lo = dc;
      if (dc >= -tol && (std::abs(dc) < std::abs(best_d) || best_d < -tol)) best_tau = cand, best_d = dc, best_n = n;
    }
    if (best_d < -tol) {
      // The detector's separation was not a lower bound (a clipped manifold, a cylinder's rim
      // polygon): the last time known to be apart instead.
      best_tau = lo, best_d = d_lo;
      d_at(lo, &best_n);
    }
    return {best_tau, other, true, best_n};
  }

  // A pair with a mesh: the detector's overlap test at samples close enough that the relative
  // motion between two is below the thicker body's inner radius (the thinner one cannot be
  // jumped over: the thicker one's inner ball would have to cross it between two samples; at
  // most toi_max_samples, beyond which that no longer holds), then bisection of the first
  // interval that ends overlapping, to 1e-9 of the horizon (the surfaces then overlap by at most
  // mu 1e-9 horizon). Two meshes (no inner radius) are not covered: no impact time.
  ToiHit sample_to_contact(BodyIndex id, BodyIndex other, T t, T horizon, const detail::ConstantLoad<T>& load, T mu) {
    const BodyRecord<T>& b = world_->store.records[id];
    const T tol = toi_distance_tolerance;
    State q;
    Vec3<T> n = Vec3<T>::UnitZ();
    auto d_at = [&](T tau, Vec3<T>* normal) { return separation_after(id, t, tau, load, other, T(2) * tol, q, normal); };
    ToiHit none;
    if (d_at(T(0), &n) <= tol) {
      if (!approaching_now(id, q)) return none;
      return {T(0), other, true, n};
    }
    const T thin = std::max(inner_radius(*b.shape), inner_radius(*world_->store.records[other].shape));
    if (!(mu > T(0)) || !(thin > T(0))) return none;
    const T wanted = std::ceil(mu * horizon / thin);
    const int samples = wanted < T(toi_max_samples) ? std::max(1, static_cast<int>(wanted)) : toi_max_samples;
    T lo = 0;
    for (int k = 1; k <= samples; ++k) {
      const T tau = horizon * T(k) / T(samples);
      if (d_at(tau, nullptr) > T(0)) {
        lo = tau;
        continue;
      }
      T hi = tau;
      for (int it = 0; it < toi_max_refinement_iterations && hi - lo > T(1e-9) * horizon; ++it) {
        const T mid = T(0.5) * (lo + hi);
        (d_at(mid, nullptr) > T(0) ? lo : hi) = mid;
      }
      d_at(hi, &n);
      return {hi, other, true, n};
    }
    return none;
  }

  // The impact of body id (at its current state, time `when`) with the static `other` whose
  // nearest contact normal is n: the contacts at the pose pushed `tol` into `other` along n (so
  // that a face landing on a face reports its whole manifold, as FCL's box-box does only for
  // overlapping boxes, not the one nearest point of two faces apart by round-off; the lever arms
  // are those of the impact pose, since the centre and the points move together), then the
  // collision impulse (docs/conventions.md) with the pair's restitution and friction, shared
  // by the points (resolve_impact_points, response/impulse.hpp). Records the Impact; returns e,
  // or -1 if no point approaches (a graze: nothing to do).
  T impact_at_contacts(BodyIndex id, BodyIndex other, const Vec3<T>& n, T when) {
    const BodyRecord<T>& b = world_->store.records[id];
    State& s = world_->store.states[id];
    const T tol = toi_distance_tolerance;
    const Vec3<T> x_probe = s.x_world - tol * n;
    contacts_.clear();
    world_->detector.append(id, Pose<T>{x_probe, s.orientation}, other, world_->store.pose(other), contacts_, tol);
    ImpulseBody<T> A, B;
    A.inv_mass = b.mass.inverse_mass();
    A.inv_inertia = inverse_inertia_world(b.mass, s);
    A.v = s.p_world * A.inv_mass;
    A.w = rigid::angular_velocity(b.mass, s);
    points_.clear();
    T approach = 0;
    bool approaching = false;
    for (const auto& c : contacts_) {
      ImpactPoint<T> p;
      p.ra = c.point_world - x_probe;
      p.n = c.normal_world;
      p.vn0 = p.n.dot(relative_velocity(A, p.ra, B, p.rb));
      approach = std::max(approach, -p.vn0);
      approaching = approaching || -p.vn0 > round_off_speed(A.v, A.w, p.ra);
      points_.push_back(p);
    }
    if (!approaching) return T(-1);
    const T e = approach > world_->settings.solver.restitution_threshold
                    ? combine_restitution(b.material, world_->store.records[other].material) : T(0);
    const T friction = combine_friction(b.material, world_->store.records[other].material);
    resolve_impact_points(A, B, points_, e, friction, approach, toi_impulse_sweeps);
    s.p_world = b.mass.mass() * A.v;
    s.L_world = inertia_world(b.mass, s) * A.w;
    world_->impacts.push_back({world_->store.id(id), world_->store.id(other), when, approach});
    return e;
  }

  // The smallest t > 0 with A t^2 + B t + C = 0 where the gap C > 0 is closing (derivative
  // < 0); +inf if none. The root is taken from the numerically stable pair q / A, C / q.
  static T first_root(T A, T B, T C) {
    const T inf = std::numeric_limits<T>::infinity();
    if (!(C > T(0))) return inf;
    if (A == T(0)) return B < T(0) ? -C / B : inf;
    const T disc = B * B - T(4) * A * C;
    if (disc < T(0)) return inf;
    const T q = T(-0.5) * (B + (B >= T(0) ? T(1) : T(-1)) * std::sqrt(disc));
    T best = inf;
    for (const T r : {q / A, q != T(0) ? C / q : inf})
      if (r > T(0) && T(2) * A * r + B < T(0)) best = std::min(best, r);
    return best;
  }

  std::optional<FlightWorld<T, I, D>> world_;
  std::vector<BodyIndex> targets_;        // exact_toi: the fixed bodies, this step (bounded first)
  std::size_t bounded_targets_ = 0;    // ... of which bounded
  std::vector<Contact<T>> contacts_;   // scratch of the separation queries
  std::vector<ImpactPoint<T>> points_;  // the points of one impact
};

}  // namespace stages
}  // namespace rigid
