#pragma once
// World<T, I, D>: bodies, forces, contacts and the step loop.
//
//   T  the scalar (float, double, long double)
//   I  the integrator (rigid/integrate/): it advances every body that has no contact in the
//      step (free flight, the whole step or the pieces between exact impacts); bodies in
//      contact take the solver's split velocity / position update, which is semi-implicit
//      Euler (the only scheme the sequential-impulse velocity solve fits).
//   D  the detector: NoContacts (default, rigid::core only) or FclDetector (fcl_detector.hpp,
//      rigid::collision).
//
// THE STEP ORDER (step(h)) is that of Guendelman, Bridson and Fedkiw 2003 ("Nonconvex rigid
// bodies with stacking", SIGGRAPH): collisions, velocity update, contact, position update —
// with the contact step done as the sequential-impulse velocity-level loop of Catto
// ("Iterative Dynamics with Temporal Coherence", GDC 2005; Box2D's b2World::Step):
//   0. check the input (h, forces were checked when applied); keep a copy of every state
//   1. detect contacts at the positions x_n (broad phase, narrow phase); wake sleeping bodies
//      hit by moving ones; match last step's contacts (warm starting)
//   2. collisions, with the velocities v_n (before forces): every contact approaching faster
//      than the restitution threshold gets the impulse of DESIGN.md §2 with its e, sweeping
//      until none does (GBF 2003 §3: using the old velocities means the gravity kick of one
//      step can never turn a resting contact into a bounce)
//   3. velocity update v* = v + h (g + F/m), w* = w + h I^-1 tau, for bodies in contact
//   4. contact: warm start, then the velocity iterations with e = 0 (normal impulse clamped
//      >= 0, Coulomb friction in the disc mu lambda_n)
//   5. position update x_{n+1} = x_n + h v_{n+1}, R_{n+1} = cay(h w_{n+1}) R_n for bodies in
//      contact; the integrator I for free bodies (with exact impacts if enabled); kinematic
//      bodies move at their set velocity; static and sleeping bodies are not touched
//   6. position projection (NGS) of the contacts, positions only: no energy added
//   7. check every state is finite (else restore the copy and throw, naming the body);
//      commit: warm-start cache, sleeping, diagnostics, clear the applied forces, t += h
// The velocity-first order (3 before 5) is what makes resting contact exact: gravity's kick is
// cancelled by the contact impulse before it can move the body into the ground (GBF 2003 §3).
//
// Bodies are referred to by ids, indices that stay valid for the life of the world.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "rigid/body/derived.hpp"
#include "rigid/body/forces.hpp"
#include "rigid/body/state.hpp"
#include "rigid/collision/pose.hpp"
#include "rigid/error.hpp"
#include "rigid/integrate/integrator.hpp"
#include "rigid/integrate/semi_implicit_euler.hpp"
#include "rigid/math/so3.hpp"
#include "rigid/response/contact_solver.hpp"
#include "rigid/world/body.hpp"
#include "rigid/world/broad_phase.hpp"
#include "rigid/world/no_contacts.hpp"

namespace rigid {

template <Scalar T>
struct WorldSettings {
  Vec3<T> gravity = Vec3<T>(T(0), T(0), T(-9.81));
  SolverSettings<T> solver{};
  bool warm_starting = true;
  T warm_start_distance = T(0.02);  // m: a new contact inherits the impulses of last step's
                                    // contact of the same pair whose anchor on A was this close
  T broad_phase_margin = T(1e-6);   // m: as the narrow phase's contact margin
  // Speculative contacts (Catto, "Speculative contacts", 2013; Box2D v3's speculative
  // distance): a pair with a sphere reports its contact from this gap on, and the contact
  // lets the bodies approach by at most the gap within the step (target v_n >= -gap / h), so
  // a fast sphere stops at the surface instead of one step's travel inside it. Only plastic
  // pairs (combined restitution 0) get them: an elastic pair must meet to bounce. Pairs of two
  // non-spheres use the touching margin above (the polyhedral path gives one point for
  // surfaces apart, not a manifold), and with exact_toi a sphere against a static half-space
  // is left to the exact impact time.
  bool speculative_contacts = true;
  T speculative_distance = T(0.02);  // m, at least; a fast sphere's reach in the step if larger
  // Exact collision times (Mirtich 1996 ch. 2; the issue's --toi exact): a free sphere meeting
  // a static half-space within the step is advanced to the root of its ballistic quadratic,
  // the impulse of DESIGN.md §2 is applied there, and the rest of the step is integrated.
  bool exact_toi = false;
  int max_impacts_per_step = 8;
  // Sleeping (Box2D: b2_linearSleepTolerance, b2_angularSleepTolerance, b2_timeToSleep).
  bool sleeping = true;
  T sleep_linear_speed = T(0.01);   // m/s
  T sleep_angular_speed = T(0.035);  // rad/s (2 degrees/s)
  T time_to_sleep = T(0.5);         // s
  T sleep_max_penetration = T(1e-4);  // m: a body deeper than this in a contact stays awake
                                      // (the position projection is still removing it)
};

template <Scalar T>
struct StepDiagnostics {
  T time{};                 // after the step
  T kinetic_energy{};       // sum 1/2 m v.v + 1/2 w.L over dynamic bodies
  T potential_energy{};     // - sum m g.x over dynamic bodies (zero at the origin)
  Vec3<T> linear_momentum = Vec3<T>::Zero();    // sum p over dynamic bodies
  Vec3<T> angular_momentum = Vec3<T>::Zero();   // sum x x p + L about the origin
  std::size_t contact_count = 0;                // contacts detected at the start of the step
  T max_penetration{};      // deepest of those contacts (at x_n, before correction)
  T max_penetration_after{};  // deepest left at the same contacts after the step (x_{n+1})
  std::size_t awake_bodies = 0;     // dynamic bodies integrated
  std::size_t impacts = 0;          // exact-time impacts resolved in the step
  [[nodiscard]] T total_energy() const { return kinetic_energy + potential_energy; }
};

// One exact-time impact (settings.exact_toi).
template <Scalar T>
struct Impact {
  BodyId body{};
  BodyId other{};
  T time{};            // world time of the impact
  T normal_speed{};    // -v_rel- (> 0)
};

namespace detail {
// A force field that is one constant wrench over the step (gravity plus the user's loads).
template <Scalar T>
struct ConstantLoad {
  Wrench<T> load;
  template <OrientationRepresentation O>
  Wrench<T> operator()(T, const State<O>&, const MassProperties<T>&) const {
    return load;
  }
};
}  // namespace detail

template <Scalar T, typename I = SemiImplicitEuler, typename D = NoContacts<T>>
  requires Integrator<I, MatrixOrientation<T>>
class World {
 public:
  using Scalar = T;
  using O = MatrixOrientation<T>;
  using BodyState = State<O>;

  explicit World(WorldSettings<T> settings = {}, I integrator = {}, D detector = {})
      : settings_(std::move(settings)), integrator_(std::move(integrator)), detector_(std::move(detector)) {
    check_settings(settings_);
  }

  // ---- bodies -------------------------------------------------------------------------

  void reserve(std::size_t bodies, std::size_t contacts_per_body = 8) {
    bodies_.reserve(bodies);
    states_.reserve(bodies);
    backup_.reserve(bodies);
    solver_bodies_.reserve(bodies);
    boxes_.reserve(bodies);
    bounded_.reserve(bodies);
    parent_.reserve(bodies);
    island_min_.reserve(bodies);
    broad_.reserve(bodies);
    pairs_.reserve(contacts_per_body * bodies);
    contacts_.reserve(contacts_per_body * bodies);
    found_.reserve(contacts_per_body * bodies);
    constraints_.reserve(contacts_per_body * bodies);
    cache_.reserve(contacts_per_body * bodies);
  }

  BodyId add_body(const BodyDesc<T>& d) {
    if (!d.position.allFinite() || !d.orientation.allFinite() || !d.velocity.allFinite() ||
        !d.angular_velocity.allFinite())
      throw InvalidArgument(detail::concat("body ", bodies_.size(), ": non-finite initial pose or velocity"));
    require_valid_pose(Pose<T>{d.position, d.orientation}, "initial pose");
    require_valid(d.material);
    if (d.type == BodyType::dynamic && !d.mass)
      throw InvalidArgument(detail::concat("body ", bodies_.size(), ": a dynamic body needs mass properties"));
    if (d.shape && d.type == BodyType::dynamic && !is_bounded(*d.shape))
      throw InvalidArgument(detail::concat("body ", bodies_.size(), ": a half-space can only be static or kinematic"));
    if (d.type == BodyType::fixed && (d.velocity != Vec3<T>::Zero() || d.angular_velocity != Vec3<T>::Zero()))
      throw InvalidArgument(detail::concat("body ", bodies_.size(), ": a static body cannot move"));
    const auto id = static_cast<BodyId>(bodies_.size());
    Body b;
    b.type = d.type;
    b.material = d.material;
    // Static and kinematic bodies carry unit mass properties so that their state stores the
    // velocities as p = v and L = w; contacts see them as infinitely heavy.
    b.mass = d.type == BodyType::dynamic ? *d.mass : MassProperties<T>::from_principal(T(1), Vec3<T>::Ones());
    b.shape = d.shape;
    if (d.shape) {
      b.half_space = !is_bounded(*d.shape);
      b.radius = std::holds_alternative<Sphere<T>>(*d.shape) ? std::get<Sphere<T>>(*d.shape).radius : T(0);
    }
    BodyState s;
    s.x_world = d.position;
    s.orientation = d.orientation;
    s.p_world = b.mass.mass() * d.velocity;
    s.L_world = inertia_world(b.mass, s) * d.angular_velocity;
    if constexpr (D::enabled) {
      if (d.shape) detector_.add(id, *d.shape);
    }
    bodies_.push_back(std::move(b));
    states_.push_back(s);
    boxes_.emplace_back();
    if (d.shape && !bodies_.back().half_space) boxes_.back() = world_aabb(*d.shape, pose_of(id), settings_.broad_phase_margin);
    return id;
  }

  [[nodiscard]] std::size_t body_count() const { return bodies_.size(); }
  [[nodiscard]] const BodyState& state(BodyId id) const { return states_[checked(id)]; }
  [[nodiscard]] BodyType type(BodyId id) const { return bodies_[checked(id)].type; }
  [[nodiscard]] const MassProperties<T>& mass_properties(BodyId id) const { return bodies_[checked(id)].mass; }
  [[nodiscard]] const std::optional<Shape<T>>& shape(BodyId id) const { return bodies_[checked(id)].shape; }
  [[nodiscard]] const Material<T>& material(BodyId id) const { return bodies_[checked(id)].material; }
  [[nodiscard]] Vec3<T> velocity(BodyId id) const {
    const Body& b = bodies_[checked(id)];
    return states_[id].p_world * b.mass.inverse_mass();
  }
  [[nodiscard]] Vec3<T> angular_velocity(BodyId id) const {
    return rigid::angular_velocity(bodies_[checked(id)].mass, states_[id]);
  }
  [[nodiscard]] Pose<T> pose(BodyId id) const { return pose_of(checked(id)); }
  [[nodiscard]] bool sleeping(BodyId id) const { return bodies_[checked(id)].sleeping; }
  [[nodiscard]] T time() const { return time_; }
  [[nodiscard]] const WorldSettings<T>& settings() const { return settings_; }
  [[nodiscard]] const StepDiagnostics<T>& diagnostics() const { return diagnostics_; }
  // The contacts detected at the start of the last step (n from body_b towards body_a).
  [[nodiscard]] const std::vector<Contact<T>>& contacts() const { return contacts_; }
  // The solver's constraints of the last step, with their accumulated impulses.
  [[nodiscard]] const std::vector<ContactConstraint<T>>& constraints() const { return cache_; }
  [[nodiscard]] const std::vector<Impact<T>>& impacts() const { return impacts_; }

  void set_gravity(const Vec3<T>& g) {
    if (!g.allFinite()) throw InvalidArgument(detail::concat("gravity must be finite, got ", g.transpose()));
    settings_.gravity = g;
  }
  void set_material(BodyId id, const Material<T>& m) {
    checked(id);
    require_valid(m);
    bodies_[id].material = m;
  }
  // World-frame velocities; wakes the body. For a kinematic body this is its prescribed motion.
  void set_velocity(BodyId id, const Vec3<T>& v, const Vec3<T>& w) {
    Body& b = bodies_[checked(id)];
    if (!v.allFinite() || !w.allFinite())
      throw InvalidArgument(detail::concat("body ", id, ": non-finite velocity ", v.transpose(), " / ", w.transpose()));
    if (b.type == BodyType::fixed) throw InvalidArgument(detail::concat("body ", id, " is static: it cannot move"));
    states_[id].p_world = b.mass.mass() * v;
    states_[id].L_world = inertia_world(b.mass, states_[id]) * w;
    wake(id);
  }
  void set_pose(BodyId id, const Vec3<T>& x, const Mat3<T>& R) {
    checked(id);
    require_valid_pose(Pose<T>{x, R}, detail::concat("pose of body ", id));
    if (bodies_[id].type == BodyType::fixed)
      throw InvalidArgument(detail::concat("body ", id, " is static: it cannot move"));
    // L = I w must keep w: re-express it with the new orientation.
    const Vec3<T> w = angular_velocity(id);
    states_[id].x_world = x;
    states_[id].orientation = R;
    states_[id].L_world = inertia_world(bodies_[id].mass, states_[id]) * w;
    wake(id);
  }

  // Loads for the next step only (cleared after it), world frame; each wakes the body.
  void apply_force(BodyId id, const Vec3<T>& f) { apply_force_at_point(id, f, states_[checked(id)].x_world); }
  void apply_force_at_point(BodyId id, const Vec3<T>& f, const Vec3<T>& point_world) {
    Body& b = bodies_[checked(id)];
    if (!f.allFinite() || !point_world.allFinite())
      throw InvalidArgument(detail::concat("body ", id, ": non-finite force ", f.transpose(), " at ", point_world.transpose()));
    if (b.type != BodyType::dynamic) throw InvalidArgument(detail::concat("body ", id, " is ", name(b.type), ": forces do not move it"));
    b.force += f;
    b.torque += (point_world - states_[id].x_world).cross(f);
    wake(id);
  }
  void apply_torque(BodyId id, const Vec3<T>& tau) {
    Body& b = bodies_[checked(id)];
    if (!tau.allFinite()) throw InvalidArgument(detail::concat("body ", id, ": non-finite torque ", tau.transpose()));
    if (b.type != BodyType::dynamic) throw InvalidArgument(detail::concat("body ", id, " is ", name(b.type), ": torques do not move it"));
    b.torque += tau;
    wake(id);
  }
  void wake(BodyId id) {
    Body& b = bodies_[checked(id)];
    b.sleeping = false;
    b.sleep_time = T(0);
  }

  // ---- energy and momentum now --------------------------------------------------------

  [[nodiscard]] T kinetic_energy() const {
    T e = 0;
    for (std::size_t i = 0; i < bodies_.size(); ++i)
      if (bodies_[i].type == BodyType::dynamic) e += rigid::kinetic_energy(bodies_[i].mass, states_[i]);
    return e;
  }
  [[nodiscard]] T potential_energy() const {
    T e = 0;
    for (std::size_t i = 0; i < bodies_.size(); ++i)
      if (bodies_[i].type == BodyType::dynamic) e -= bodies_[i].mass.mass() * settings_.gravity.dot(states_[i].x_world);
    return e;
  }

  // ---- the step -----------------------------------------------------------------------

  void step(T h) {
    if (!(h > T(0)) || !std::isfinite(h)) throw InvalidArgument(detail::concat("step size must be finite and > 0, got ", h));
    const std::size_t n = bodies_.size();
    // Each applied load was finite, but their sum can overflow (two forces of 1e308 N): refused
    // here, naming the body, before anything changes (the contact solver would otherwise
    // carry the NaN to a neighbour, which the check at the end of the step names instead).
    for (std::size_t i = 0; i < n; ++i)
      if (!bodies_[i].force.allFinite() || !bodies_[i].torque.allFinite())
        throw NumericalError(detail::concat("body ", i, ": the loads applied for this step sum to a non-finite force (",
                                            bodies_[i].force.transpose(), ") or torque (", bodies_[i].torque.transpose(),
                                            "); the world was left as it was"));
    // 0. the copy a failed step restores (also the sleep flags the wake pass may change)
    backup_.assign(states_.begin(), states_.end());
    sleep_backup_.resize(n);
    for (std::size_t i = 0; i < n; ++i) sleep_backup_[i] = {bodies_[i].sleeping, bodies_[i].sleep_time};
    try {
      advance(h);
    } catch (...) {
      states_.assign(backup_.begin(), backup_.end());
      for (std::size_t i = 0; i < n; ++i) {
        bodies_[i].sleeping = sleep_backup_[i].first;
        bodies_[i].sleep_time = sleep_backup_[i].second;
      }
      throw;
    }
  }

  // The contacts at the current positions, every pair tested (also sleeping ones): runs the
  // detector and changes nothing else. The geometric figures the examples report at the end.
  struct Measurement {
    std::size_t contacts = 0;
    T max_penetration = 0;
  };
  [[nodiscard]] Measurement measure_contacts() {
    Measurement m;
    if constexpr (D::enabled) {
      detect(true);
      for (const auto& c : found_) {
        m.max_penetration = std::max(m.max_penetration, c.depth);
        m.contacts += touching(c);
      }
      found_.clear();
    }
    return m;
  }
  [[nodiscard]] T measure_max_penetration() { return measure_contacts().max_penetration; }

 private:
  struct Body {
    BodyType type = BodyType::dynamic;
    MassProperties<T> mass = MassProperties<T>::from_principal(T(1), Vec3<T>::Ones());
    std::optional<Shape<T>> shape;
    Material<T> material{};
    bool half_space = false;
    T radius = 0;  // a sphere's radius, 0 for other shapes
    Vec3<T> force = Vec3<T>::Zero(), torque = Vec3<T>::Zero();
    bool sleeping = false;
    T sleep_time = 0;
    bool in_contact = false;  // scratch, this step
  };

  static void check_settings(const WorldSettings<T>& s) {
    if (!s.gravity.allFinite()) throw InvalidArgument(detail::concat("gravity must be finite, got ", s.gravity.transpose()));
    const auto& v = s.solver;
    const auto count = [](int value, const char* what) {
      if (value < 0) throw InvalidArgument(detail::concat(what, " must be >= 0, got ", value));
    };
    const auto length = [](T value, const char* what) {
      if (!(value >= T(0)) || !std::isfinite(value))
        throw InvalidArgument(detail::concat(what, " must be finite and >= 0, got ", value));
    };
    count(v.velocity_iterations, "velocity_iterations");
    count(v.position_iterations, "position_iterations");
    count(v.collision_sweeps, "collision_sweeps");
    count(v.shock_iterations, "shock_iterations");
    count(s.max_impacts_per_step, "max_impacts_per_step");
    length(v.restitution_threshold, "restitution_threshold");
    length(v.linear_slop, "linear_slop");
    length(v.max_correction, "max_correction");
    length(s.warm_start_distance, "warm_start_distance");
    length(s.broad_phase_margin, "broad_phase_margin");
    length(s.speculative_distance, "speculative_distance");
    length(s.sleep_linear_speed, "sleep_linear_speed");
    length(s.sleep_angular_speed, "sleep_angular_speed");
    length(s.time_to_sleep, "time_to_sleep");
    length(s.sleep_max_penetration, "sleep_max_penetration");
    if (!(v.baumgarte >= T(0) && v.baumgarte <= T(1)))
      throw InvalidArgument(detail::concat("baumgarte must be in [0, 1], got ", v.baumgarte));
  }

  // A contact whose surfaces meet (within the touching margin), not a speculative one.
  [[nodiscard]] bool touching(const Contact<T>& c) const {
    return c.depth > T(0) || c.separation <= settings_.broad_phase_margin;
  }

  BodyId checked(BodyId id) const {
    if (id >= bodies_.size()) throw InvalidArgument(detail::concat("unknown body id ", id, " (the world has ", bodies_.size(), " bodies)"));
    return id;
  }
  [[nodiscard]] Pose<T> pose_of(BodyId id) const { return {states_[id].x_world, states_[id].orientation}; }

  [[nodiscard]] bool active(BodyId i) const {
    const Body& b = bodies_[i];
    if (b.type == BodyType::dynamic) return !b.sleeping;
    if (b.type == BodyType::kinematic) return states_[i].p_world != Vec3<T>::Zero() || states_[i].L_world != Vec3<T>::Zero();
    return false;
  }

  // 1. Broad phase then narrow phase into found_ (contacts at the current positions).
  void detect(bool measure_only, T h = T(0)) {
    const std::size_t n = bodies_.size();
    bounded_.clear();
    half_spaces_.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const Body& b = bodies_[i];
      if (!b.shape) continue;
      const auto id = static_cast<BodyId>(i);
      if (b.half_space) {
        half_spaces_.push_back(id);
        continue;
      }
      // Static and sleeping bodies keep the box computed when they last moved.
      if (b.type != BodyType::fixed && (!b.sleeping || measure_only))
        boxes_[i] = world_aabb(*b.shape, pose_of(id), margin_of(id, h));
      bounded_.push_back(id);
    }
    auto keep = [&](BodyId p, BodyId q) {
      const bool dyn = bodies_[p].type == BodyType::dynamic || bodies_[q].type == BodyType::dynamic;
      return dyn && (measure_only || active(p) || active(q));
    };
    broad_.pairs(boxes_, bounded_, keep, pairs_);
    for (const BodyId hs : half_spaces_) {
      const Pose<T> ph = pose_of(hs);
      const auto& plane = std::get<HalfSpace<T>>(*bodies_[hs].shape);
      const Vec3<T> nw = ph.rotation * plane.normal;
      const T off = plane.offset + nw.dot(ph.position);
      for (const BodyId i : bounded_)
        if (keep(i, hs) && touches_half_space(boxes_[i], nw, off))
          pairs_.push_back(i < hs ? CandidatePair{i, hs} : CandidatePair{hs, i});
    }
    std::sort(pairs_.begin(), pairs_.end());
    found_.clear();
    for (const auto& pr : pairs_)
      detector_.append(pr.a, pose_of(pr.a), pr.b, pose_of(pr.b), found_, pair_margin(pr.a, pr.b, h));
  }

  // How far a body can travel towards another within the step: |v| h plus gravity's g h^2.
  [[nodiscard]] T reach(BodyId i, T h) const {
    const T speed = bodies_[i].type == BodyType::fixed ? T(0) : states_[i].p_world.norm() * bodies_[i].mass.inverse_mass();
    return speed * h + settings_.gravity.norm() * h * h;
  }
  // The broad phase grows a sphere's box by the speculative distance, or its reach in the
  // step if larger, so that a fast sphere is caught a step before it would pass into another
  // body (the other box of the pair may stay tight: one grown box suffices for the overlap
  // test); every other box grows by the touching margin.
  [[nodiscard]] T margin_of(BodyId i, T h) const {
    if (bodies_[i].radius == T(0) || !settings_.speculative_contacts) return settings_.broad_phase_margin;
    return std::max({settings_.speculative_distance, settings_.broad_phase_margin, T(2) * reach(i, h)});
  }
  [[nodiscard]] T pair_margin(BodyId p, BodyId q, T h) const {
    const Body& a = bodies_[p];
    const Body& b = bodies_[q];
    if ((a.radius == T(0) && b.radius == T(0)) || !settings_.speculative_contacts) return settings_.broad_phase_margin;
    // An elastic pair meets and bounces from the touching state (or at the exact time): a
    // speculative contact would have to bounce it early, by up to a step.
    if (combine_restitution(a.material, b.material) > T(0)) return settings_.broad_phase_margin;
    if (settings_.exact_toi && (a.half_space || b.half_space)) {
      const Body& other = a.half_space ? a : b;  // the half-space
      if (other.type == BodyType::fixed) return settings_.broad_phase_margin;
    }
    return std::max({settings_.speculative_distance, settings_.broad_phase_margin, reach(p, h) + reach(q, h)});
  }

  [[nodiscard]] SolverBody<T> solver_body(std::size_t i) const {
    const Body& b = bodies_[i];
    const BodyState& s = states_[i];
    SolverBody<T> sb;
    sb.x = s.x_world;
    sb.R = s.orientation;
    sb.dyn.v = s.p_world * b.mass.inverse_mass();
    sb.dyn.w = rigid::angular_velocity(b.mass, s);
    if (b.type == BodyType::dynamic && !b.sleeping) {
      sb.dyn.inv_mass = b.mass.inverse_mass();
      // Isotropic bodies (spheres, cubes) skip the sandwich R I0^-1 R^T: it is I0^-1 itself.
      if (b.mass.isotropic())
        sb.dyn.inv_inertia = Mat3<T>::Identity() * b.mass.I_body_inverse()(0, 0);
      else
        sb.dyn.inv_inertia = s.orientation * b.mass.I_body_inverse() * s.orientation.transpose();
    }
    if (b.type == BodyType::dynamic && b.sleeping) sb.dyn.v.setZero(), sb.dyn.w.setZero();
    return sb;
  }

  // Builds constraints_ from found_, inheriting impulses from cache_ (last step's).
  void build_constraints() {
    constraints_.clear();
    std::size_t old = 0;
    used_.assign(cache_.size(), 0);
    for (const Contact<T>& k : found_) {
      ContactConstraint<T>& c = constraints_.emplace_back();  // in place: the row is large
      c.a = k.body_a;
      c.b = k.body_b;
      c.n = k.normal_world;
      const BodyState& sa = states_[c.a];
      const BodyState& sb = states_[c.b];
      // The two surface points, s/2 either side of the midpoint along n (s = -d when they
      // overlap: A's deepest point lies d/2 behind the midpoint). A detector that fills in only
      // the depth gets s = -depth.
      const T sep = k.depth > T(0) ? -k.depth : k.separation;
      c.separation = sep;
      const Vec3<T> pa = k.point_world + T(0.5) * sep * k.normal_world;
      const Vec3<T> pb = k.point_world - T(0.5) * sep * k.normal_world;
      c.local_a = sa.orientation.transpose() * (pa - sa.x_world);
      c.local_b = sb.orientation.transpose() * (pb - sb.x_world);
      c.friction = combine_friction(bodies_[c.a].material, bodies_[c.b].material);
      c.restitution = combine_restitution(bodies_[c.a].material, bodies_[c.b].material);
      if (settings_.warm_starting) {
        // cache_ and contacts_ are both sorted by pair: walk them together.
        while (old < cache_.size() && (cache_[old].a < c.a || (cache_[old].a == c.a && cache_[old].b < c.b))) ++old;
        const T r2 = settings_.warm_start_distance * settings_.warm_start_distance;
        for (std::size_t j = old; j < cache_.size() && cache_[j].a == c.a && cache_[j].b == c.b; ++j) {
          if (!used_[j] && (cache_[j].local_a - c.local_a).squaredNorm() <= r2 && cache_[j].n.dot(c.n) > T(0.9)) {
            used_[j] = 1;
            c.impulse_n = cache_[j].impulse_n;
            c.impulse_t1 = cache_[j].impulse_t1;
            c.impulse_t2 = cache_[j].impulse_t2;
            c.impulse_twist = cache_[j].impulse_twist;
            break;
          }
        }
      }
    }
  }

  // Steps 1-7 of the order in the header comment. Throws leave the caller to restore states_.
  void advance(T h) {
    const std::size_t n = bodies_.size();
    impacts_scratch_.clear();
    // 1. detection at x_n, then wake sleeping bodies that a moving body touches
    if constexpr (D::enabled) {
      detect(false, h);
      for (const auto& c : found_) {
        for (int side = 0; side < 2; ++side) {
          const BodyId s = side ? c.body_b : c.body_a, o = side ? c.body_a : c.body_b;
          Body& bs = bodies_[s];
          const Body& bo = bodies_[o];
          if (bs.type == BodyType::dynamic && bs.sleeping &&
              ((bo.type == BodyType::dynamic && !bo.sleeping && bo.sleep_time == T(0)) ||
               (bo.type == BodyType::kinematic && active(o)))) {
            bs.sleeping = false;
            bs.sleep_time = T(0);
          }
        }
      }
    } else {
      found_.clear();
    }
    // Contacts between two bodies that cannot respond (e.g. a body still asleep against the
    // ground) are kept for the diagnostics but not solved.
    for (auto& b : bodies_) b.in_contact = false;
    // 2. constraints, with the velocities before this step's forces
    solver_bodies_.clear();
    for (std::size_t i = 0; i < n; ++i) solver_bodies_.push_back(solver_body(i));
    build_constraints();
    {
      std::size_t kept = 0;
      for (std::size_t i = 0; i < constraints_.size(); ++i) {
        const auto& c = constraints_[i];
        if (solver_bodies_[c.a].dyn.inv_mass > T(0) || solver_bodies_[c.b].dyn.inv_mass > T(0)) {
          if (kept != i) constraints_[kept] = c;
          ++kept;
          bodies_[c.a].in_contact = bodies_[c.a].type == BodyType::dynamic || bodies_[c.a].in_contact;
          bodies_[c.b].in_contact = bodies_[c.b].type == BodyType::dynamic || bodies_[c.b].in_contact;
        }
      }
      constraints_.resize(kept);
    }
    ContactSolver<T>::prepare(constraints_, solver_bodies_, settings_.solver);
    // A speculative contact may close its gap within the step, no more; one within the
    // touching margin is a contact (bias 0, and the collision pass may bounce it).
    for (auto& c : constraints_) c.bias = c.separation > settings_.broad_phase_margin ? -c.separation / h : T(0);
    ContactSolver<T>::find_manifolds(constraints_, manifold_starts_);
    ContactSolver<T>::prepare_friction(constraints_, solver_bodies_, manifold_starts_);
    ContactSolver<T>::resolve_collisions(constraints_, solver_bodies_, settings_.solver);
    // 3. velocity update of the bodies in contact
    for (std::size_t i = 0; i < n; ++i) {
      Body& b = bodies_[i];
      if (!b.in_contact || b.sleeping) continue;
      SolverBody<T>& sb = solver_bodies_[i];
      sb.dyn.v += h * (settings_.gravity + b.mass.inverse_mass() * b.force);
      if (b.torque != Vec3<T>::Zero()) sb.dyn.w += h * (sb.dyn.inv_inertia * b.torque);
    }
    // 4. warm start and velocity iterations
    if (settings_.warm_starting) ContactSolver<T>::warm_start(constraints_, solver_bodies_);
    else for (auto& c : constraints_) c.impulse_n = c.impulse_t1 = c.impulse_t2 = T(0);
    ContactSolver<T>::prepare_blocks(constraints_, solver_bodies_, manifold_starts_, block_inverses_);
    ContactSolver<T>::solve_velocities(constraints_, solver_bodies_, settings_.solver.velocity_iterations,
                                       manifold_starts_, block_inverses_);
    if (settings_.solver.shock_iterations > 0 && !constraints_.empty()) {
      compute_levels();
      ContactSolver<T>::shock_propagation(constraints_, solver_bodies_, level_, settings_.solver.shock_iterations,
                                          manifold_starts_, order_scratch_, shock_blocks_);
    }
    // 5. positions
    const T t0 = time_;
    for (std::size_t i = 0; i < n; ++i) {
      Body& b = bodies_[i];
      BodyState& s = states_[i];
      SolverBody<T>& sb = solver_bodies_[i];
      if (b.type == BodyType::fixed) continue;
      if (b.type == BodyType::kinematic) {
        s.x_world += h * s.p_world;
        if (s.L_world != Vec3<T>::Zero()) s.orientation = so3_exp<T>(Vec3<T>(h * s.L_world)) * s.orientation;
        sb.x = s.x_world, sb.R = s.orientation;
        continue;
      }
      if (b.sleeping) continue;
      if (b.in_contact) {
        // Momenta from the solved velocities at R_n, then semi-implicit Euler positions.
        s.p_world = b.mass.mass() * sb.dyn.v;
        s.L_world = inertia_world(b.mass, s) * sb.dyn.w;
        sb.x = s.x_world + h * sb.dyn.v;
        sb.R = so3_cayley<T>(Vec3<T>(h * sb.dyn.w)) * s.orientation;
      } else {
        try {
          free_flight(static_cast<BodyId>(i), t0, h);
        } catch (const NumericalError& e) {
          throw NumericalError(detail::concat("body ", i, ": ", e.what()));
        }
      }
    }
    // 6. position projection, then the poses back into the states
    diagnostics_scratch_after_ = ContactSolver<T>::solve_positions(constraints_, solver_bodies_, settings_.solver);
    for (std::size_t i = 0; i < n; ++i) {
      if (!bodies_[i].in_contact || bodies_[i].sleeping) continue;
      states_[i].x_world = solver_bodies_[i].x;
      states_[i].orientation = solver_bodies_[i].R;
      orthonormalize(states_[i].orientation);
    }
    // 7. finiteness, then commit
    for (std::size_t i = 0; i < n; ++i)
      if (!states_[i].all_finite())
        throw NumericalError(detail::concat("step from t = ", time_, " (h = ", h, ") made the state of body ", i,
                                            " non-finite; the world was left as it was"));
    cache_.swap(constraints_);
    contacts_.swap(found_);
    impacts_.swap(impacts_scratch_);
    for (auto& b : bodies_) b.force.setZero(), b.torque.setZero();
    time_ = t0 + h;
    if (settings_.sleeping) update_sleep(h);
    fill_diagnostics();
  }

  // Contact levels for shock propagation: 0 for bodies the solver cannot move, then the
  // breadth-first distance over contacts (ties broken by id order: deterministic); -1 if not
  // connected to any immovable body.
  void compute_levels() {
    const std::size_t n = bodies_.size();
    level_.assign(n, -1);
    adj_start_.assign(n + 1, 0);
    for (const auto& c : constraints_) ++adj_start_[c.a + 1], ++adj_start_[c.b + 1];
    for (std::size_t i = 0; i < n; ++i) adj_start_[i + 1] += adj_start_[i];
    adj_.resize(adj_start_[n]);
    adj_fill_.assign(adj_start_.begin(), adj_start_.end() - 1);
    for (const auto& c : constraints_) adj_[adj_fill_[c.a]++] = c.b, adj_[adj_fill_[c.b]++] = c.a;
    queue_.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (solver_bodies_[i].dyn.inv_mass == T(0) && adj_start_[i + 1] > adj_start_[i])
        level_[i] = 0, queue_.push_back(static_cast<BodyId>(i));
    for (std::size_t q = 0; q < queue_.size(); ++q) {
      const BodyId u = queue_[q];
      for (std::uint32_t k = adj_start_[u]; k < adj_start_[u + 1]; ++k) {
        const BodyId v = adj_[k];
        if (level_[v] < 0 && solver_bodies_[v].dyn.inv_mass > T(0)) level_[v] = level_[u] + 1, queue_.push_back(v);
      }
    }
  }

  // A body with no contact this step: the integrator, between exact impacts if enabled.
  void free_flight(BodyId id, T t0, T h) {
    Body& b = bodies_[id];
    BodyState& s = states_[id];
    const detail::ConstantLoad<T> load{Wrench<T>{b.mass.mass() * settings_.gravity + b.force, b.torque}};
    if (!settings_.exact_toi || b.radius == T(0) || half_spaces_.empty()) {
      integrator_.step(s, b.mass, t0, h, load);
      return;
    }
    // Exact impacts of this sphere with static half-spaces: its centre follows
    // x(t) = x0 + v0 t + a t^2 / 2 (exact for the constant load of the step), so the gap
    // n.x(t) - offset - r to each plane is a quadratic whose first root is the time of impact.
    T done = 0;
    for (int k = 0; k <= settings_.max_impacts_per_step; ++k) {
      const T rest = h - done;
      const Vec3<T> a = b.mass.inverse_mass() * load.load.force;
      const Vec3<T> v0 = s.p_world * b.mass.inverse_mass();
      T best = std::numeric_limits<T>::infinity();
      BodyId hit = 0;
      Vec3<T> hit_n = Vec3<T>::Zero();
      for (const BodyId hs : half_spaces_) {
        if (bodies_[hs].type != BodyType::fixed) continue;
        const auto& plane = std::get<HalfSpace<T>>(*bodies_[hs].shape);
        const Vec3<T> nw = states_[hs].orientation * plane.normal;
        const T off = plane.offset + nw.dot(states_[hs].x_world);
        const T tau = first_root(T(0.5) * nw.dot(a), nw.dot(v0), nw.dot(s.x_world) - off - b.radius);
        if (tau <= rest && tau < best) best = tau, hit = hs, hit_n = nw;
      }
      if (!(best <= rest) || k == settings_.max_impacts_per_step) {
        if (rest > T(0)) integrator_.step(s, b.mass, t0 + done, rest, load);
        return;
      }
      if (best > T(0)) integrator_.step(s, b.mass, t0 + done, best, load);
      done += best;
      // The impulse of DESIGN.md §2 (B static: 1/m_b = 0, I_b^-1 = 0) at the contact point.
      ImpulseBody<T> A, B;
      A.inv_mass = b.mass.inverse_mass();
      A.inv_inertia = inverse_inertia_world(b.mass, s);
      A.v = s.p_world * A.inv_mass;
      A.w = rigid::angular_velocity(b.mass, s);
      const Vec3<T> ra = -b.radius * hit_n, rb = Vec3<T>::Zero();
      const T vn = hit_n.dot(relative_velocity(A, ra, B, rb));
      const T e = -vn > settings_.solver.restitution_threshold
                      ? combine_restitution(b.material, bodies_[hit].material) : T(0);
      resolve_impact(A, ra, B, rb, hit_n, e, combine_friction(b.material, bodies_[hit].material));
      s.p_world = b.mass.mass() * A.v;
      s.L_world = inertia_world(b.mass, s) * A.w;
      impacts_scratch_.push_back({id, hit, t0 + done, -vn});
      if (e == T(0)) {  // a plastic touch-down: the contact solver takes over next step
        if (h - done > T(0)) integrator_.step(s, b.mass, t0 + done, h - done, load);
        return;
      }
    }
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

  void update_sleep(T h) {
    const std::size_t n = bodies_.size();
    const T lin2 = settings_.sleep_linear_speed * settings_.sleep_linear_speed;
    const T ang2 = settings_.sleep_angular_speed * settings_.sleep_angular_speed;
    parent_.resize(n);
    for (std::size_t i = 0; i < n; ++i) parent_[i] = static_cast<BodyId>(i);
    auto find = [&](BodyId x) {
      while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
      return x;
    };
    for (std::size_t i = 0; i < n; ++i) {
      Body& b = bodies_[i];
      if (b.type != BodyType::dynamic || b.sleeping) continue;
      const Vec3<T> v = states_[i].p_world * b.mass.inverse_mass();
      const Vec3<T> w = rigid::angular_velocity(b.mass, states_[i]);
      b.sleep_time = (v.squaredNorm() < lin2 && w.squaredNorm() < ang2) ? b.sleep_time + h : T(0);
    }
    for (const auto& c : cache_) {
      Body& ba = bodies_[c.a];
      Body& bb = bodies_[c.b];
      const BodyState& sa = states_[c.a];
      const BodyState& sb = states_[c.b];
      const T sep = c.n.dot(sa.orientation * c.local_a + sa.x_world - sb.orientation * c.local_b - sb.x_world);
      if (-sep > settings_.sleep_max_penetration) ba.sleep_time = bb.sleep_time = T(0);
      if (ba.type == BodyType::dynamic && bb.type == BodyType::dynamic) {
        const BodyId ra = find(c.a), rb = find(c.b);
        if (ra != rb) parent_[std::max(ra, rb)] = std::min(ra, rb);
      } else if (ba.type == BodyType::kinematic || bb.type == BodyType::kinematic) {
        // A moving kinematic body keeps what it touches awake.
        const BodyId k = ba.type == BodyType::kinematic ? c.a : c.b, d = k == c.a ? c.b : c.a;
        if (active(k) && bodies_[d].type == BodyType::dynamic) bodies_[d].sleep_time = T(0);
      }
    }
    island_min_.assign(n, std::numeric_limits<T>::infinity());
    for (std::size_t i = 0; i < n; ++i)
      if (bodies_[i].type == BodyType::dynamic) {
        const BodyId r = find(static_cast<BodyId>(i));
        island_min_[r] = std::min(island_min_[r], bodies_[i].sleep_time);
      }
    for (std::size_t i = 0; i < n; ++i) {
      Body& b = bodies_[i];
      if (b.type != BodyType::dynamic || b.sleeping) continue;
      if (island_min_[find(static_cast<BodyId>(i))] >= settings_.time_to_sleep) {
        b.sleeping = true;
        states_[i].p_world.setZero();
        states_[i].L_world.setZero();
      }
    }
  }

  void fill_diagnostics() {
    StepDiagnostics<T> d;
    d.time = time_;
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      const Body& b = bodies_[i];
      if (b.type != BodyType::dynamic) continue;
      const BodyState& s = states_[i];
      d.kinetic_energy += rigid::kinetic_energy(b.mass, s);
      d.potential_energy -= b.mass.mass() * settings_.gravity.dot(s.x_world);
      d.linear_momentum += s.p_world;
      d.angular_momentum += s.x_world.cross(s.p_world) + s.L_world;
      if (!b.sleeping) ++d.awake_bodies;
    }
    d.contact_count = 0;
    for (const auto& c : contacts_) {
      d.max_penetration = std::max(d.max_penetration, c.depth);
      d.contact_count += touching(c);
    }
    d.max_penetration_after = diagnostics_scratch_after_;
    d.impacts = impacts_.size();
    diagnostics_ = d;
  }

  WorldSettings<T> settings_;
  I integrator_;
  D detector_;
  T time_ = 0;
  std::vector<Body> bodies_;
  std::vector<BodyState> states_, backup_;
  std::vector<std::pair<bool, T>> sleep_backup_;
  std::vector<SolverBody<T>> solver_bodies_;
  std::vector<Aabb<T>> boxes_;
  std::vector<BodyId> bounded_, half_spaces_, parent_;
  std::vector<T> island_min_;
  SweepAndPrune<T> broad_;
  std::vector<CandidatePair> pairs_;
  std::vector<Contact<T>> contacts_, found_;
  std::vector<ContactConstraint<T>> constraints_, cache_;
  std::vector<unsigned char> used_;
  std::vector<int> level_;
  std::vector<std::uint32_t> adj_start_, adj_fill_, order_scratch_;
  std::vector<BodyId> adj_, queue_;
  std::vector<std::uint32_t> manifold_starts_;
  std::vector<typename ContactSolver<T>::Mat4> block_inverses_, shock_blocks_;
  std::vector<Impact<T>> impacts_, impacts_scratch_;
  StepDiagnostics<T> diagnostics_{};
  T diagnostics_scratch_after_ = 0;
};

}  // namespace rigid
