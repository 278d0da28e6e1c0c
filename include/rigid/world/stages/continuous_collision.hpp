#pragma once
/// @file
/// Stage 6b of the step, after the position projection: continuous collision between moving bodies
/// (WorldSettings::continuous_collision).
///
/// In:  every moving body's state at the step's start (the step's copy) and at its end (after
///      the position update and the projection); the records (swept, from classify() at the
///      step's start; in_contact); the broad phase's tree; the detector; this step's impacts.
/// Out: for the first impact of each swept body with another moving (or sleeping) body within
///      the step that the contact solver did not hold this step, both
///      bodies' states from the impact on (the collision impulse at the impact's time, the rest
///      of the step after it); the Impact appended; a sleeping body that was hit woken. Fixed
///      bodies are not swept against: free flight meets them at their exact times (exact_toi)
///      and the contact solver's speculative contacts hold the rest.
///
/// The motion. Over the step each body turns as interpolate() (collision/pose.hpp) from its
/// orientation at the start to the one at the end (a constant angular velocity); its centre
/// follows its parabola x0 + t v0 + t^2 a / 2 when it is in free flight this step (exact for the
/// step's constant load: the integrators of the Runge-Kutta family and the exact flow reach the
/// same end), else the straight line between its two positions; a fixed or sleeping body stands
/// still. Two bodies under the same gravity then approach each other along a straight line.
///
/// The time of impact: conservative advancement (collision/advancement.hpp) on the pair's
/// separation from the detector. No point of A moves relative to B by more than
///     mu = max |d/ds (x_A - x_B)| + theta_A rho_A + theta_B rho_B
/// per unit of the step fraction s (theta: the angle turned, rho: the bounding radius), so
/// surfaces d apart at s cannot touch before s + d / mu; a sphere approaching a face along its
/// normal under the same gravity lands on the root in one advancement, and any other approach
/// stops within the distance tolerance (1e-6 m) of it. A pair that already touches at the step's start is the
/// contact solver's, and so is one whose advancement does not converge within its guard.
///
/// The impact, at s: each body's state at s is its start state flown by the world's integrator
/// over s h when it was in free flight this step (exact along its own path), else the
/// interpolation of its start and end states. The contacts at the impact poses get the
/// collision impulse (response/impulse.hpp, resolve_impact_points) with the pair's restitution
/// (0 below the restitution threshold) and friction. Then a body in free flight flies the rest
/// of the step, (1 - s) h, from its new momenta; a body the solver moved keeps its solved end
/// state plus what the impulse changes over the rest of the step (x += (1 - s) h dv,
/// R <- exp((1 - s) h dw) R, p += dP, L += dL), since its contacts are not solved again within
/// the step.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "rigid/body/derived.hpp"
#include "rigid/collision/advancement.hpp"
#include "rigid/collision/filter.hpp"
#include "rigid/math/so3.hpp"
#include "rigid/response/impulse.hpp"
#include "rigid/response/contact_solver.hpp"
#include "rigid/response/material.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/broad_phase.hpp"
#include "rigid/world/settings.hpp"
#include "rigid/world/stages/free_flight.hpp"

namespace rigid::stages {

/// What continuous collision reads and writes of the world, for one step.
template <Scalar T, typename I, typename D>
struct SweepWorld {
  BodyStore<T>& store;               ///< the bodies, at the step's end
  const WorldSettings<T>& settings;  ///< continuous_collision, the restitution threshold
  I& integrator;                     ///< flies a free body to its impact and on from it
  D& detector;                       ///< the separation queries
  const AabbTree<T>& tree;           ///< the broad phase: the bodies a sweep may meet
  /// The step's copy: the state at the step's start of every body that moved (awake, kinematic).
  const std::vector<std::pair<BodyIndex, typename BodyStore<T>::State>>& start;
  std::vector<Impact<T>>& impacts;  ///< the step's impacts, appended to
};

/// Stage 6b (the file comment).
template <Scalar T, typename I, typename D>
class ContinuousCollision {
  using State = typename BodyStore<T>::State;

 public:
  /// Room for this many bodies.
  void reserve(std::size_t bodies) { start_slot_.reserve(bodies); }

  /// At the step's start, before the contacts are prepared: marks the moving bodies this step
  /// sweeps (record.swept): a BodyDesc::bullet, or a body whose velocities move a point at its
  /// bounding radius further in the step than continuous_fraction of its thickness. A mesh or a
  /// half-space is never swept. Returns how many are.
  static std::size_t classify(BodyStore<T>& store, const WorldSettings<T>& settings, T h) {
    std::size_t swept = 0;
    const bool on = D::enabled && settings.continuous_collision;
    for (const auto* set : {&store.awake(), &store.kinematic()}) {
      for (const BodyIndex i : *set) {
        BodyRecord<T>& b = store.records[i];
        b.swept = false;
        if (!on || !b.shape || b.half_space || b.mesh) continue;
        if (!b.bullet) {
          // |w| <= |L| |I^-1|, bounded by the largest absolute row sum of I_body^-1 (any induced
          // norm bounds the spectral one): no 3x3 product per body.
          const State& s = store.states[i];
          const T speed = s.p_world.norm() * b.mass.inverse_mass();
          const T spin = s.L_world.norm() * b.mass.I_body_inverse().cwiseAbs().rowwise().sum().maxCoeff();
          if (!((speed + spin * b.outer_radius) * h > settings.continuous_fraction * b.thickness)) continue;
        }
        b.swept = true;
        ++swept;
      }
    }
    return swept;
  }

  /// The file comment's sweep of every swept body, after the position update; `ignores(a, b)`
  /// is true for a pair that never collides (a joint's bodies). `solved` are this step's
  /// contact constraints: a pair the contact solver held this step is its own, not swept again
  /// (its impulse would be applied twice). t0: the step's start (s).
  template <typename Ignores>
  void run(const SweepWorld<T, I, D>& world, const std::vector<ContactConstraint<T>>& solved, T t0, T h, Ignores&& ignores) {
    BodyStore<T>& store = world.store;
    sweeps_.clear();
    for (std::size_t k = 0; k < world.start.size(); ++k) {
      const BodyIndex i = world.start[k].first;
      if (store.records[i].swept) sweeps_.push_back(i);
    }
    if (sweeps_.empty()) return;
    std::sort(sweeps_.begin(), sweeps_.end());
    if (start_slot_.size() < store.size()) start_slot_.resize(store.size(), no_slot);
    for (std::size_t k = 0; k < world.start.size(); ++k) start_slot_[world.start[k].first] = static_cast<std::uint32_t>(k);
    world_ = &world;
    t0_ = t0, h_ = h;
    solved_.clear();
    for (const auto& c : solved)
      if (store.records[c.a].swept || store.records[c.b].swept) solved_.push_back(ordered(c.a, c.b));
    std::sort(solved_.begin(), solved_.end());
    events_.clear();
    for (const BodyIndex swept_body : sweeps_) {
      const BodyRecord<T>& ra = store.records[swept_body];
      const Motion ma = motion(swept_body);
      const T rho = ra.outer_radius;
      const Aabb<T> box0 = world_aabb(*ra.shape, ma.p0, T(0)), box1 = world_aabb(*ra.shape, ma.p1, T(0));
      // The union of the end boxes holds every point's chord; a turning point strays from its
      // chord by at most its arc's sagitta, below both theta rho and 2 rho.
      const T grow = std::min(T(2) * rho, ma.theta * rho) + T(2) * distance_tolerance + world.settings.broad_phase_margin;
      Aabb<T> swept{box0.lo.cwiseMin(box1.lo), box0.hi.cwiseMax(box1.hi)};
      swept.lo.array() -= grow;
      swept.hi.array() += grow;
      Event first{std::numeric_limits<T>::infinity(), swept_body, swept_body, Vec3<T>::UnitZ()};
      const auto test = [&](BodyIndex other) {
        if (other == swept_body) return;
        const BodyRecord<T>& rb = store.records[other];
        // Fixed bodies are exact_toi's (free flight) and the contact solver's.
        if (!rb.shape || rb.mesh || rb.type == BodyType::fixed || !filters_accept(ra.filter, rb.filter)) return;
        if (rb.swept && other < swept_body) return;  // that sweep tests the pair
        if (ra.type == BodyType::kinematic && rb.type == BodyType::kinematic) return;  // neither can respond
        if (ignores(swept_body, other) || std::binary_search(solved_.begin(), solved_.end(), ordered(swept_body, other)))
          return;
        const Touch touch = first_touch(ma, motion(other));
        if (touch.hit && touch.s < first.s) first = {touch.s, swept_body, other, touch.normal};
      };
      world.tree.query(swept, [&](ProxyId, BodyIndex other) { test(other); }, ra.filter);
      for (const BodyIndex hs : store.half_spaces()) {
        const WorldPlane<T> plane = store.plane(hs);
        if (touches_half_space(swept, plane.normal, plane.offset)) test(hs);
      }
      if (first.s <= T(1)) events_.push_back(first);
    }
    // The earliest impacts first; a body in an earlier one is left to the next step's contacts.
    std::sort(events_.begin(), events_.end(), [](const Event& x, const Event& y) {
      return x.s != y.s ? x.s < y.s : x.a != y.a ? x.a < y.a : x.b < y.b;
    });
    hit_.clear();
    for (const Event& e : events_) {
      if (std::find(hit_.begin(), hit_.end(), e.a) != hit_.end() || std::find(hit_.begin(), hit_.end(), e.b) != hit_.end())
        continue;
      if (resolve(e)) hit_.push_back(e.a), hit_.push_back(e.b);
    }
    for (std::size_t k = 0; k < world.start.size(); ++k) start_slot_[world.start[k].first] = no_slot;
    world_ = nullptr;
  }

 private:
  static constexpr std::uint32_t no_slot = std::numeric_limits<std::uint32_t>::max();
  static constexpr T distance_tolerance = T(1e-6);  // m: surfaces this close count as touching
  static constexpr int max_advancements = 64;
  static constexpr int impulse_sweeps = 64;

  struct Motion {
    BodyIndex body;
    Pose<T> p0, p1;  // at the step's start and end
    T theta;         // the angle turned over the step (rad)
    // The centre at the fraction s: p0.position + s c + s^2 bend / 2 (the file comment).
    Vec3<T> c, bend;
    [[nodiscard]] Pose<T> at(T s) const {
      const Pose<T> chord = interpolate(p0, p1, s);
      return {p0.position + s * c + (s * s / T(2)) * bend, chord.rotation};
    }
  };
  [[nodiscard]] static std::pair<BodyIndex, BodyIndex> ordered(BodyIndex a, BodyIndex b) {
    return a < b ? std::pair{a, b} : std::pair{b, a};
  }

  struct Touch {
    bool hit = false;
    T s = T(1);
    Vec3<T> normal = Vec3<T>::UnitZ();  // from B towards A
  };
  struct Event {
    T s;
    BodyIndex a, b;
    Vec3<T> normal;  // from b towards a
  };

  // Body i's motion over the step: standing still unless it moved (a start state in the copy);
  // a body in free flight on its parabola x0 + t v0 + t^2 a / 2 (exact for the constant load of
  // the step), any other on the chord of its two poses.
  [[nodiscard]] Motion motion(BodyIndex i) const {
    const Pose<T> p1 = world_->store.pose(i);
    const std::uint32_t slot = i < start_slot_.size() ? start_slot_[i] : no_slot;
    if (slot == no_slot) return {i, p1, p1, T(0), Vec3<T>::Zero(), Vec3<T>::Zero()};
    const State& s0 = world_->start[slot].second;
    const Pose<T> p0{s0.x_world, s0.orientation};
    const T theta = so3_log<T>(Mat3<T>(p1.rotation * p0.rotation.transpose())).norm();
    if (flew(i)) {
      const BodyRecord<T>& b = world_->store.records[i];
      const Vec3<T> a = world_->settings.gravity + b.mass.inverse_mass() * b.force;
      return {i, p0, p1, theta, Vec3<T>(h_ * b.mass.inverse_mass() * s0.p_world), Vec3<T>(h_ * h_ * a)};
    }
    return {i, p0, p1, theta, Vec3<T>(p1.position - p0.position), Vec3<T>::Zero()};
  }

  // How far a point of body i turns over the step at most: theta rho (0 for no turn, also for a
  // half-space, which only translates).
  [[nodiscard]] T turn(const Motion& m) const {
    return m.theta == T(0) ? T(0) : m.theta * world_->store.records[m.body].outer_radius;
  }

  // The first s in [0, 1] at which a and b touch (the file comment), if they do.
  Touch first_touch(const Motion& a, const Motion& b) {
    const T tol = distance_tolerance;
    // d/ds of the centres' difference is (c_a - c_b) + s (bend_a - bend_b): bounded by the two
    // norms; under the same gravity the bends cancel and the bound is the closing speed itself.
    const T mu = (a.c - b.c).norm() + (a.bend - b.bend).norm() + turn(a) + turn(b);
    Touch touch;
    auto d_at = [&](T s) {
      const T margin = std::max(mu * (T(1) - s), T(0)) + T(2) * tol;
      return detail::nearest_separation(world_->detector, a.body, a.at(s), b.body, b.at(s), margin, contacts_, &touch.normal);
    };
    const T d0 = d_at(T(0));
    if (d0 <= tol) return {};
    const Advancement<T> advanced = advance_to_touch(d_at, d0, mu, T(1), tol, max_advancements);
    if (advanced.result != Advancement<T>::Result::touching) return {};
    touch.hit = true;
    touch.s = advanced.time;
    return touch;
  }

  // Whether body i flew this step with the integrator from its start state along one path: in
  // free flight, with no exact-time impact in the step.
  [[nodiscard]] bool flew(BodyIndex i) const {
    const BodyRecord<T>& b = world_->store.records[i];
    if (b.type != BodyType::dynamic || b.in_contact || b.sleeping || start_slot_[i] == no_slot) return false;
    const BodyId id = world_->store.id(i);
    for (const auto& im : world_->impacts)
      if (im.body == id || im.other == id) return false;
    return true;
  }

  [[nodiscard]] detail::ConstantLoad<T> load(BodyIndex i) const {
    const BodyRecord<T>& b = world_->store.records[i];
    return {Wrench<T>{b.mass.mass() * world_->settings.gravity + b.force, b.torque}};
  }

  // Body i's state at the fraction s of the step (the file comment).
  [[nodiscard]] State state_at(BodyIndex i, T s) const {
    const std::uint32_t slot = start_slot_[i];
    if (slot == no_slot) return world_->store.states[i];
    const State& s0 = world_->start[slot].second;
    State q = s0;
    if (flew(i)) {
      if (s > T(0)) world_->integrator.step(q, world_->store.records[i].mass, t0_, s * h_, load(i));
      return q;
    }
    const State& s1 = world_->store.states[i];
    const Pose<T> p = interpolate(Pose<T>{s0.x_world, s0.orientation}, Pose<T>{s1.x_world, s1.orientation}, s);
    q.x_world = p.position;
    q.orientation = p.rotation;
    q.p_world = s0.p_world + s * (s1.p_world - s0.p_world);
    q.L_world = s0.L_world + s * (s1.L_world - s0.L_world);
    return q;
  }

  [[nodiscard]] ImpulseBody<T> impulse_body(BodyIndex i, const State& q) const {
    const BodyRecord<T>& b = world_->store.records[i];
    ImpulseBody<T> body;
    if (b.type == BodyType::dynamic) {
      body.inv_mass = b.mass.inverse_mass();
      body.inv_inertia = inverse_inertia_world(b.mass, q);
      body.v = q.p_world * body.inv_mass;
      body.w = rigid::angular_velocity(b.mass, q);
    } else if (b.type == BodyType::kinematic) {
      body.v = q.p_world;  // unit mass properties: p = v, L = w
      body.w = q.L_world;
    }
    return body;
  }

  // The impact of event e (the file comment); false if no contact point approaches (a graze).
  bool resolve(const Event& e) {
    BodyStore<T>& store = world_->store;
    const T tol = distance_tolerance;
    const Motion ma = motion(e.a), mb = motion(e.b);
    // The impact poses, A pushed tol into B along the normal so that a face meeting a face
    // reports its whole manifold (not the one nearest point of two faces apart by round-off).
    Pose<T> pa = ma.at(e.s);
    const Pose<T> pb = mb.at(e.s);
    pa.position -= tol * e.normal;
    contacts_.clear();
    world_->detector.append(e.a, pa, e.b, pb, contacts_, T(2) * tol);
    if (contacts_.empty()) return false;
    State qa = state_at(e.a, e.s), qb = state_at(e.b, e.s);
    ImpulseBody<T> A = impulse_body(e.a, qa), B = impulse_body(e.b, qb);
    points_.clear();
    T approach = 0;
    bool approaching = false;
    for (const auto& c : contacts_) {
      ImpactPoint<T> p;
      p.ra = c.point_world - pa.position;
      p.rb = c.point_world - pb.position;
      p.n = c.normal_world;
      p.vn0 = p.n.dot(relative_velocity(A, p.ra, B, p.rb));
      approach = std::max(approach, -p.vn0);
      const T round_off = T(64) * std::numeric_limits<T>::epsilon() *
                          (A.v.norm() + B.v.norm() + A.w.norm() * p.ra.norm() + B.w.norm() * p.rb.norm());
      approaching = approaching || -p.vn0 > round_off;
      points_.push_back(p);
    }
    if (!approaching) return false;
    const BodyRecord<T>& ra = store.records[e.a];
    const BodyRecord<T>& rb = store.records[e.b];
    const T restitution =
        approach > world_->settings.solver.restitution_threshold ? combine_restitution(ra.material, rb.material) : T(0);
    resolve_impact_points(A, B, points_, restitution, combine_friction(ra.material, rb.material), approach, impulse_sweeps);
    carry_on(e.b, qb, B, e.s);
    carry_on(e.a, qa, A, e.s);
    world_->impacts.push_back({store.id(e.a), store.id(e.b), t0_ + e.s * h_, approach});
    return true;
  }

  // Body i, at state q at the fraction s, leaves the impact with velocities `after`: its state
  // at the step's end (the file comment).
  void carry_on(BodyIndex i, State q, const ImpulseBody<T>& after, T s) {
    BodyStore<T>& store = world_->store;
    BodyRecord<T>& b = store.records[i];
    if (b.type != BodyType::dynamic) return;
    const Vec3<T> p_after = b.mass.mass() * after.v;
    const Vec3<T> L_after = inertia_world(b.mass, q) * after.w;
    const T rest = (T(1) - s) * h_;
    if (flew(i)) {
      q.p_world = p_after;
      q.L_world = L_after;
      if (rest > T(0)) world_->integrator.step(q, b.mass, t0_ + s * h_, rest, load(i));
      store.states[i] = q;
      return;
    }
    if (b.sleeping) store.wake_island(i);
    State& end = store.states[i];
    const Vec3<T> dp = p_after - q.p_world, dL = L_after - q.L_world;
    end.p_world += dp;
    end.L_world += dL;
    end.x_world += rest * b.mass.inverse_mass() * dp;
    const Vec3<T> dw = inverse_inertia_world(b.mass, end) * dL;
    if (dw != Vec3<T>::Zero()) end.orientation = so3_exp<T>(Vec3<T>(rest * dw)) * end.orientation;
  }

  const SweepWorld<T, I, D>* world_ = nullptr;
  T t0_ = 0, h_ = 0;
  std::vector<BodyIndex> sweeps_;          // the swept bodies, ascending
  std::vector<std::uint32_t> start_slot_;  // by body: its slot in the step's copy, or no_slot
  std::vector<Event> events_;
  std::vector<std::pair<BodyIndex, BodyIndex>> solved_;  // the contact solver's pairs with a swept body, sorted
  std::vector<BodyIndex> hit_;             // bodies in an impact this step
  std::vector<Contact<T>> contacts_;
  std::vector<ImpactPoint<T>> points_;
};

}  // namespace rigid::stages
