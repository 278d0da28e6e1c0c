#pragma once
/// @file
/// World<T, I, D>: bodies, forces, contacts and the step loop.
///
///   T  the scalar (float, double, long double)
///   I  the integrator (rigid/integrate/): it advances every body that has no contact in the
///      step (free flight, the whole step or the pieces between exact impacts); bodies in
///      contact take the solver's split velocity / position update, which is semi-implicit
///      Euler (the only scheme the sequential-impulse velocity solve fits).
///   D  the detector: NoContacts (default, rigid::core only) or FclDetector (fcl_detector.hpp,
///      rigid::collision).
///
/// THE STEP ORDER (step(h)) is that of Guendelman, Bridson and Fedkiw 2003 ("Nonconvex rigid
/// bodies with stacking", SIGGRAPH): collisions, velocity update, contact, position update —
/// with the contact step done as the sequential-impulse velocity-level loop of Catto
/// ("Iterative Dynamics with Temporal Coherence", GDC 2005; Box2D's b2World::Step):
///   0. check the input (h, forces were checked when applied); keep a copy of every state
///   1. detect contacts at the positions x_n (broad phase, narrow phase); wake sleeping bodies
///      hit by moving ones; match last step's contacts (warm starting)
///   2. collisions, with the velocities v_n (before forces): every contact approaching faster
///      than the restitution threshold gets the collision impulse (docs/conventions.md, "The collision impulse") with its e, sweeping
///      until none does (GBF 2003 §3: using the old velocities means the gravity kick of one
///      step can never turn a resting contact into a bounce)
///   3. velocity update v* = v + h (g + F/m), w* = w + h I^-1 tau, for bodies in contact
///   4. contact: warm start, then the velocity iterations with e = 0 (normal impulse clamped >= 0,
///      Coulomb friction in the disc mu lambda_n)
///   5. position update x_{n+1} = x_n + h v_{n+1}, R_{n+1} = cay(h w_{n+1}) R_n for bodies in
///      contact; the integrator I for free bodies (with exact impacts if enabled); kinematic
///      bodies move at their set velocity; static and sleeping bodies are not touched
///   6. position projection (NGS) of the contacts, positions only: no energy added
///   7. check every state is finite (else restore the copy and throw, naming the body);
///      commit: warm-start cache, sleeping, diagnostics, clear the applied forces, t += h
/// The velocity-first order (3 before 5) is what makes resting contact exact: gravity's kick is
/// cancelled by the contact impulse before it can move the body into the ground (GBF 2003 §3).
///
/// Bodies are referred to by ids, indices that stay valid for the life of the world.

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
#include "rigid/collision/aabb_tree.hpp"
#include "rigid/collision/manifold.hpp"
#include "rigid/collision/pose.hpp"
#include "rigid/error.hpp"
#include "rigid/integrate/exact_free.hpp"
#include "rigid/integrate/integrator.hpp"
#include "rigid/integrate/semi_implicit_euler.hpp"
#include "rigid/math/so3.hpp"
#include "rigid/response/contact_solver.hpp"
#include "rigid/world/body.hpp"
#include "rigid/world/broad_phase.hpp"
#include "rigid/world/no_contacts.hpp"

namespace rigid {

/// What a World is built with: gravity, the contact solver's settings, and the switches and
/// tolerances of warm starting, friction anchors, speculative contacts, exact impact times and
/// sleeping. The defaults are the exact settings; fast() gives the first-order ones.
template <Scalar T>
struct WorldSettings {
  Vec3<T> gravity = Vec3<T>(T(0), T(0), T(-9.81));  ///< world frame (m/s^2)
  SolverSettings<T> solver{};                         ///< the contact solver's iterations and tolerances
  bool warm_starting = true;  ///< start each contact solve from the matching contacts' impulses of the last step
  T warm_start_distance = T(0.02);  ///< m: a new contact inherits the normal impulse of last
                                    ///< step's contact of the same pair whose anchor on A was this
                                    ///< close; friction is the pair's and goes to its first contact
  /// Static friction anchors (PhysX's patch friction keeps anchors for the same reason): while
  /// a pair sticks (its friction impulse inside the Coulomb disc), the material points of both
  /// bodies that met when it began to stick are kept, and the friction rows aim to close their
  /// tangential offset d at the rate baumgarte / h instead of aiming at zero relative velocity.
  /// Iterated friction leaves a residual slip every step, and in a pyramid those slips add up
  /// (10 layers, 30 s: the boxes end 0.52 mm from where they started without anchors, within
  /// 42 um with them). The anchor is dropped when the pair slides (friction at the disc's edge),
  /// when |d| exceeds this distance (a box that tips), when a single contact point travels
  /// further than this over either surface (a body that rolls), and when a body is moved, its
  /// velocity set or its material changed by hand; 0 turns anchoring off. Needs warm_starting
  /// (the anchors live in its cache).
  T friction_anchor_distance = T(1e-3);  ///< m
  T broad_phase_margin = T(1e-6);   ///< m: as the narrow phase's contact margin
  /// A cylinder's cap facing another body is this regular polygon of rim points (3 to 32); the
  /// world's detector uses it whatever ContactOptions it was built with.
  int cylinder_rim_points = 8;
  /// Speculative contacts (Catto, "Speculative contacts", 2013; Box2D v3's speculative
  /// distance): a plastic pair (combined restitution 0) reports its contacts from this gap on,
  /// and each contact lets the bodies approach by at most its gap within the step (target
  /// v_n >= -gap / h), so a fast body stops at the surface instead of one step's travel inside
  /// it, and a box that a solver iteration lifted off its support is caught where it lands
  /// instead of falling a step (g h^2 = 2.7 mm at 1/60 s) and striking it. A pair in contact
  /// also keeps every point of its touching features (faces, edges) within this gap, so a box
  /// tilted by round-off on another keeps its whole face in the manifold, not the one edge
  /// that touches (with only that edge, a 10-layer pyramid rocked on its edges and crept).
  /// An elastic pair gets them too, but a speculative point of one that approaches faster than
  /// the restitution threshold is not solved (it must meet, or reach its exact impact time, to
  /// bounce at the speed it had), nor one that cannot close its gap within the step; below the
  /// threshold every impact is plastic, so there a restitution of 0.01 rests as 0 does. A pair
  /// of a triangle mesh and a body other than a sphere or a half-space keeps the touching
  /// margin (the mesh path has no clipped manifold for surfaces apart); such a pair still
  /// reports a touching face's far points, through ContactOptions::manifold_reach. A body
  /// resting on a fixed one stays in contact through these contacts, with or without
  /// exact_toi, and a plastic body landing on a fixed one lands through them.
  bool speculative_contacts = true;
  T speculative_distance = T(0.02);  ///< m, at least; a fast sphere's reach in the step if larger
  /// Exact collision times (Mirtich 1996 ch. 2; the issue's --toi exact). A dynamic body in free
  /// flight this step (no contact at its start) is advanced to its first impact with a STATIC
  /// body, the collision impulse (docs/conventions.md) is applied there, and the rest of the step is integrated,
  /// up to max_impacts_per_step times:
  ///   - a sphere against a half-space: the root of its ballistic quadratic (analytic);
  ///   - any bounded shape against any other fixed body (half-spaces included for non-spheres):
  ///     conservative advancement (Mirtich 1996 §2.3) along the integrator's own trajectory,
  ///     refined by a secant on the separation (to ~1e-13 m on a smooth approach), tested only
  ///     against the fixed bodies whose box meets the body's swept box. Several contact points
  ///     (a face landing on a face) share the impact by sequential impulses. A pair with a mesh
  ///     is sampled at the thicker body's inner radius and bisected (mesh against mesh: none).
  /// Not covered: impacts between two MOVING bodies (dynamic or kinematic) — the contact solver
  /// handles them at the start of the next step (plastic pairs get speculative contacts); a
  /// second impact of the same pair within the step after a bounce (left to the
  /// next step's contacts); and bodies already in contact at the step's start.
  bool exact_toi = true;
  int max_impacts_per_step = 8;  ///< exact-time impacts of one body within one step, at most
  /// Sleeping (Box2D: b2_linearSleepTolerance, b2_angularSleepTolerance, b2_timeToSleep).
  bool sleeping = true;  ///< bodies slower than the speeds below for time_to_sleep fall asleep until woken
  T sleep_linear_speed = T(0.01);   ///< m/s
  T sleep_angular_speed = T(0.035);  ///< rad/s (2 degrees/s)
  T time_to_sleep = T(0.5);         ///< s
  T sleep_max_penetration = T(1e-4);  ///< m: a body deeper than this in a contact stays awake
                                      ///< (the position projection is still removing it)

  /// The fast first-order settings: no exact impact times (a body meets a fixed one at the
  /// start of the step after it passed into it). Pair with FastCollisionWorld (semi-implicit
  /// Euler in free flight) for the cheapest step.
  [[nodiscard]] static WorldSettings fast() {
    WorldSettings s;
    s.exact_toi = false;
    return s;
  }
};

/// What the last step did (World::diagnostics): energies and momenta after it, contacts and
/// penetration, awake bodies, impacts.
template <Scalar T>
struct StepDiagnostics {
  T time{};                 ///< after the step (s)
  T kinetic_energy{};       ///< J: sum 1/2 m v.v + 1/2 w.L over dynamic bodies
  T potential_energy{};     ///< J: - sum m g.x over dynamic bodies (zero at the origin)
  Vec3<T> linear_momentum = Vec3<T>::Zero();    ///< sum p over dynamic bodies (world, kg m/s)
  Vec3<T> angular_momentum = Vec3<T>::Zero();   ///< sum x x p + L about the origin (world, kg m^2/s)
  /// Contacts at the start of the step that hold something: those whose surfaces touch, and
  /// the speculative ones (surfaces still apart) that carried a normal impulse in the solve,
  /// such as a box's far corners the solve keeps from falling onto its support.
  std::size_t contact_count = 0;
  std::size_t touching_contacts = 0;     ///< of those, surfaces touching (within the touching margin)
  std::size_t speculative_contacts = 0;  ///< speculative contacts solved (loaded or not)
  T max_penetration{};      ///< deepest of those contacts (at x_n, before correction), m
  T max_penetration_after{};  ///< deepest left at the same contacts after the step (x_{n+1}), m
  std::size_t awake_bodies = 0;     ///< dynamic bodies integrated
  std::size_t impacts = 0;          ///< exact-time impacts resolved in the step
  /// kinetic_energy + potential_energy (J).
  [[nodiscard]] T total_energy() const { return kinetic_energy + potential_energy; }
};

/// One exact-time impact (settings.exact_toi).
template <Scalar T>
struct Impact {
  BodyId body{};       ///< the dynamic body in free flight
  BodyId other{};      ///< the fixed body it hit
  T time{};            ///< world time of the impact (s)
  T normal_speed{};    ///< m/s: -v_rel- (> 0), the approach speed along the normal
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

/// A world of rigid bodies: the bodies, their loads, contacts and the step loop (the file
/// comment has the template parameters and the step order). Every function that takes a BodyId
/// throws InvalidArgument for an id the world does not have.
///
/// The default integrator is the exact one: ExactFreeKick moves a torque-free body along its
/// closed-form flow and a body under gravity along its parabola, both to round-off, and is
/// second order with bounded energy error under torques. SemiImplicitEuler is the fast
/// first-order choice (FastCollisionWorld, with WorldSettings::fast()).
template <Scalar T, typename I = ExactFreeKick, typename D = NoContacts<T>>
  requires Integrator<I, MatrixOrientation<T>>
class World {
 public:
  using Scalar = T;                ///< the scalar type
  using O = MatrixOrientation<T>;  ///< the orientation every body's state carries: R_wb as a matrix
  using BodyState = State<O>;      ///< a body's state: x_world, R_wb, p_world, L_world

  /// A world with these settings (checked: InvalidArgument names a bad one), integrator and
  /// detector, and no bodies.
  explicit World(WorldSettings<T> settings = {}, I integrator = {}, D detector = {})
      : settings_(std::move(settings)), integrator_(std::move(integrator)), detector_(std::move(detector)) {
    check_settings(settings_);
    if constexpr (requires { detector_.set_cylinder_rim_points(3); })
      detector_.set_cylinder_rim_points(settings_.cylinder_rim_points);
  }

  // ---- bodies -------------------------------------------------------------------------

  /// Room for this many bodies and contacts_per_body contacts each, so that steps do not allocate.
  void reserve(std::size_t bodies, std::size_t contacts_per_body = 8) {
    bodies_.reserve(bodies);
    states_.reserve(bodies);
    backup_.reserve(bodies);
    solver_bodies_.reserve(bodies);
    boxes_.reserve(bodies);
    bounded_.reserve(bodies);
    parent_.reserve(bodies);
    island_min_.reserve(bodies);
    tree_.reserve(bodies, contacts_per_body * bodies);
    pairs_.reserve(contacts_per_body * bodies);
    contacts_.reserve(contacts_per_body * bodies);
    found_.reserve(contacts_per_body * bodies);
    constraints_.reserve(contacts_per_body * bodies);
    cache_.reserve(contacts_per_body * bodies);
    toi_targets_.reserve(bodies);
  }

  /// Adds the body d describes and returns its id (0, 1, ... in order). Throws InvalidArgument,
  /// naming the body, for a non-finite or invalid pose or velocity, an angular velocity given in
  /// both frames, an invalid material, a dynamic body without mass properties or with a
  /// half-space, or a fixed body that moves.
  BodyId add_body(const BodyDesc<T>& d) {
    if (!d.position.allFinite() || !d.orientation.allFinite() || !d.velocity.allFinite() ||
        !d.angular_velocity_world.allFinite() || !d.angular_velocity_body.allFinite())
      throw InvalidArgument(detail::concat("body ", bodies_.size(), ": non-finite initial pose or velocity"));
    if (d.angular_velocity_world != Vec3<T>::Zero() && d.angular_velocity_body != Vec3<T>::Zero())
      throw InvalidArgument(detail::concat("body ", bodies_.size(), ": angular velocity given in both frames (world ",
                                           d.angular_velocity_world.transpose(), ", body ",
                                           d.angular_velocity_body.transpose(), "): give one"));
    require_valid_pose(Pose<T>{d.position, d.orientation}, "initial pose");
    require_valid(d.material);
    if (d.type == BodyType::dynamic && !d.mass)
      throw InvalidArgument(detail::concat("body ", bodies_.size(), ": a dynamic body needs mass properties"));
    if (d.shape && d.type == BodyType::dynamic && !is_bounded(*d.shape))
      throw InvalidArgument(detail::concat("body ", bodies_.size(), ": a half-space can only be fixed or kinematic"));
    const Vec3<T> w_world = d.angular_velocity_world + d.orientation * d.angular_velocity_body;
    if (d.type == BodyType::fixed && (d.velocity != Vec3<T>::Zero() || w_world != Vec3<T>::Zero()))
      throw InvalidArgument(detail::concat("body ", bodies_.size(), ": a fixed body cannot move"));
    const auto id = static_cast<BodyId>(bodies_.size());
    Body b;
    b.type = d.type;
    b.material = d.material;
    b.filter = d.filter;
    // Fixed and kinematic bodies carry unit mass properties so that their state stores the
    // velocities as p = v and L = w; contacts see them as infinitely heavy.
    b.mass = d.type == BodyType::dynamic ? *d.mass : MassProperties<T>::from_principal(T(1), Vec3<T>::Ones());
    b.shape = d.shape;
    if (d.shape) {
      b.half_space = !is_bounded(*d.shape);
      b.radius = std::holds_alternative<Sphere<T>>(*d.shape) ? std::get<Sphere<T>>(*d.shape).radius : T(0);
      b.mesh = std::holds_alternative<Mesh<T>>(*d.shape);
    }
    BodyState s;
    s.x_world = d.position;
    s.orientation = d.orientation;
    s.p_world = b.mass.mass() * d.velocity;
    s.L_world = inertia_world(b.mass, s) * w_world;
    if constexpr (D::enabled) {
      if (d.shape) detector_.add(id, *d.shape);
    }
    bodies_.push_back(std::move(b));
    states_.push_back(s);
    boxes_.emplace_back();
    if (d.shape && !bodies_.back().half_space) {
      boxes_.back() = world_aabb(*d.shape, pose_of(id), settings_.broad_phase_margin);
      bodies_.back().proxy = tree_.insert(boxes_.back(), id, d.filter);
    }
    return id;
  }

  /// The number of bodies added (ids are 0 to body_count() - 1).
  [[nodiscard]] std::size_t body_count() const { return bodies_.size(); }
  /// Body id's state: x_world (m), orientation R_wb, p_world (kg m/s), L_world (kg m^2/s).
  [[nodiscard]] const BodyState& state(BodyId id) const { return states_[checked(id)]; }
  /// How body id moves.
  [[nodiscard]] BodyType type(BodyId id) const { return bodies_[checked(id)].type; }
  /// Body id's mass (kg) and body-frame inertia (kg m^2); unit ones for a fixed or kinematic body.
  [[nodiscard]] const MassProperties<T>& mass_properties(BodyId id) const { return bodies_[checked(id)].mass; }
  /// Body id's collision shape (body frame), none if it never collides.
  [[nodiscard]] const std::optional<Shape<T>>& shape(BodyId id) const { return bodies_[checked(id)].shape; }
  /// Body id's surface material.
  [[nodiscard]] const Material<T>& material(BodyId id) const { return bodies_[checked(id)].material; }
  /// Velocity of body id's centre of mass, world frame (m/s).
  [[nodiscard]] Vec3<T> velocity(BodyId id) const {
    const Body& b = bodies_[checked(id)];
    return states_[id].p_world * b.mass.inverse_mass();
  }
  /// Body id's angular velocity, world frame (rad/s).
  [[nodiscard]] Vec3<T> angular_velocity(BodyId id) const {
    return rigid::angular_velocity(bodies_[checked(id)].mass, states_[id]);
  }
  /// Body id's pose: its centre of mass (world, m) and R_wb.
  [[nodiscard]] Pose<T> pose(BodyId id) const { return pose_of(checked(id)); }
  /// Whether body id is asleep (not integrated until something wakes it).
  [[nodiscard]] bool sleeping(BodyId id) const { return bodies_[checked(id)].sleeping; }
  /// World time (s): the sum of the steps taken.
  [[nodiscard]] T time() const { return time_; }
  /// The settings the world runs with (gravity as set_gravity left it).
  [[nodiscard]] const WorldSettings<T>& settings() const { return settings_; }
  /// What the last step did.
  [[nodiscard]] const StepDiagnostics<T>& diagnostics() const { return diagnostics_; }
  /// The contacts detected at the start of the last step (n from body_b towards body_a).
  [[nodiscard]] const std::vector<Contact<T>>& contacts() const { return contacts_; }
  /// The solver's constraints of the last step, with their accumulated impulses.
  [[nodiscard]] const std::vector<ContactConstraint<T>>& constraints() const { return cache_; }
  /// The exact-time impacts of the last step, in the order they were resolved.
  [[nodiscard]] const std::vector<Impact<T>>& impacts() const { return impacts_; }

  /// Sets gravity (world frame, m/s^2); throws InvalidArgument unless it is finite.
  void set_gravity(const Vec3<T>& g) {
    if (!g.allFinite()) throw InvalidArgument(detail::concat("gravity must be finite, got ", g.transpose()));
    settings_.gravity = g;
  }
  /// Gives body id the material m (validated: require_valid); drops its static friction anchors.
  void set_material(BodyId id, const Material<T>& m) {
    checked(id);
    require_valid(m);
    bodies_[id].material = m;
    drop_anchors(id);
  }
  /// World-frame velocities: v of the centre of mass (m/s) and w (rad/s); wakes the body. For a
  /// kinematic body this is its prescribed motion. Throws InvalidArgument for a fixed body or
  /// a non-finite velocity.
  void set_velocity(BodyId id, const Vec3<T>& v, const Vec3<T>& w) {
    Body& b = bodies_[checked(id)];
    if (!v.allFinite() || !w.allFinite())
      throw InvalidArgument(detail::concat("body ", id, ": non-finite velocity ", v.transpose(), " / ", w.transpose()));
    if (b.type == BodyType::fixed) throw InvalidArgument(detail::concat("body ", id, " is fixed: it cannot move"));
    states_[id].p_world = b.mass.mass() * v;
    states_[id].L_world = inertia_world(b.mass, states_[id]) * w;
    drop_anchors(id);
    wake(id);
  }
  /// Moves body id's centre of mass to x (world, m) and its orientation to R (R_wb), keeping
  /// its velocities; wakes it. Throws InvalidArgument for a fixed body or an invalid pose.
  void set_pose(BodyId id, const Vec3<T>& x, const Mat3<T>& R) {
    checked(id);
    require_valid_pose(Pose<T>{x, R}, detail::concat("pose of body ", id));
    if (bodies_[id].type == BodyType::fixed)
      throw InvalidArgument(detail::concat("body ", id, " is fixed: it cannot move"));
    // L = I w must keep w: re-express it with the new orientation.
    const Vec3<T> w = angular_velocity(id);
    states_[id].x_world = x;
    states_[id].orientation = R;
    states_[id].L_world = inertia_world(bodies_[id].mass, states_[id]) * w;
    drop_anchors(id);
    wake(id);
  }

  /// The force f (N) at the centre of mass. Loads for the next step only (cleared after it),
  /// world frame; each wakes the body, and each throws InvalidArgument for a non-finite load or
  /// a body that is not dynamic.
  void apply_force(BodyId id, const Vec3<T>& f) { apply_force_at_point(id, f, states_[checked(id)].x_world); }
  /// The force f (N) at point_world (world, m): f on the centre of mass and the torque
  /// (point_world - x_world) x f.
  void apply_force_at_point(BodyId id, const Vec3<T>& f, const Vec3<T>& point_world) {
    Body& b = bodies_[checked(id)];
    if (!f.allFinite() || !point_world.allFinite())
      throw InvalidArgument(detail::concat("body ", id, ": non-finite force ", f.transpose(), " at ", point_world.transpose()));
    if (b.type != BodyType::dynamic) throw InvalidArgument(detail::concat("body ", id, " is ", name(b.type), ": forces do not move it"));
    b.force += f;
    b.torque += (point_world - states_[id].x_world).cross(f);
    wake(id);
  }
  /// The torque tau (N m, world frame) about the centre of mass.
  void apply_torque(BodyId id, const Vec3<T>& tau) {
    Body& b = bodies_[checked(id)];
    if (!tau.allFinite()) throw InvalidArgument(detail::concat("body ", id, ": non-finite torque ", tau.transpose()));
    if (b.type != BodyType::dynamic) throw InvalidArgument(detail::concat("body ", id, " is ", name(b.type), ": torques do not move it"));
    b.torque += tau;
    wake(id);
  }
  /// Wakes body id and restarts its time to sleep.
  void wake(BodyId id) {
    Body& b = bodies_[checked(id)];
    b.sleeping = false;
    b.sleep_time = T(0);
  }

  // ---- energy and momentum now --------------------------------------------------------

  /// sum 1/2 m v.v + 1/2 w.L over dynamic bodies now (J).
  [[nodiscard]] T kinetic_energy() const {
    T e = 0;
    for (std::size_t i = 0; i < bodies_.size(); ++i)
      if (bodies_[i].type == BodyType::dynamic) e += rigid::kinetic_energy(bodies_[i].mass, states_[i]);
    return e;
  }
  /// Gravity's potential energy now, the sum of -m g.x over dynamic bodies (J; zero at the origin).
  [[nodiscard]] T potential_energy() const {
    T e = 0;
    for (std::size_t i = 0; i < bodies_.size(); ++i)
      if (bodies_[i].type == BodyType::dynamic) e -= bodies_[i].mass.mass() * settings_.gravity.dot(states_[i].x_world);
    return e;
  }

  // ---- the step -----------------------------------------------------------------------

  /// Advances the world by h (s) in the step order of the file comment. Throws InvalidArgument
  /// for h that is not finite and > 0, NumericalError for loads that sum to a non-finite value or
  /// a result that is not finite (naming the body); either way the world is left as it was.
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

  /// What measure_contacts() finds.
  struct Measurement {
    std::size_t contacts = 0;  ///< contacts whose surfaces touch (within the touching margin)
    T max_penetration = 0;     ///< the deepest contact's depth (m), 0 if none
  };
  /// The contacts at the current positions, every pair tested (also sleeping ones): runs the
  /// detector and changes nothing else. The geometric figures the examples report at the end.
  /// Zero without a detector (NoContacts).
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
  /// measure_contacts().max_penetration (m).
  [[nodiscard]] T measure_max_penetration() { return measure_contacts().max_penetration; }

 private:
  struct Body {
    BodyType type = BodyType::dynamic;
    MassProperties<T> mass = MassProperties<T>::from_principal(T(1), Vec3<T>::Ones());
    std::optional<Shape<T>> shape;
    Material<T> material{};
    bool half_space = false;
    T radius = 0;  // a sphere's radius, 0 for other shapes
    bool mesh = false;  // a triangle mesh (possibly non-convex)
    CollisionFilter filter{};  // groups and masks (BodyDesc::filter)
    ProxyId proxy{};           // its leaf in the broad phase (bounded shapes only)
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
    if (s.cylinder_rim_points < 3 || s.cylinder_rim_points > 32)
      throw InvalidArgument(detail::concat("cylinder_rim_points must be in [3, 32], got ", s.cylinder_rim_points));
    length(v.restitution_threshold, "restitution_threshold");
    length(v.linear_slop, "linear_slop");
    length(v.max_correction, "max_correction");
    length(v.shock_mass_ratio, "shock_mass_ratio");
    length(s.warm_start_distance, "warm_start_distance");
    length(s.broad_phase_margin, "broad_phase_margin");
    length(s.friction_anchor_distance, "friction_anchor_distance");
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
      // Fixed and sleeping bodies keep the box computed when they last moved, and their leaf.
      if (b.type != BodyType::fixed && (!b.sleeping || measure_only)) {
        boxes_[i] = world_aabb(*b.shape, pose_of(id), margin_of(id, h));
        tree_.move(b.proxy, boxes_[i], Vec3<T>(h * b.mass.inverse_mass() * states_[i].p_world));
      }
      bounded_.push_back(id);
    }
    auto keep = [&](BodyId p, BodyId q) {
      const bool dyn = bodies_[p].type == BodyType::dynamic || bodies_[q].type == BodyType::dynamic;
      return dyn && (measure_only || active(p) || active(q));
    };
    // The tree's pairs are those of fat boxes (sorted by id); the world's candidates are the
    // pairs whose boxes of this step overlap, so the narrow phase sees the pairs it always saw.
    const std::vector<CandidatePair>& fat_pairs = tree_.update_pairs();
    pairs_.clear();
    for (const CandidatePair& pr : fat_pairs)
      if (overlap(boxes_[pr.a], boxes_[pr.b]) && keep(pr.a, pr.b)) pairs_.push_back(pr);
    for (const BodyId hs : half_spaces_) {
      const Pose<T> ph = pose_of(hs);
      const auto& plane = std::get<HalfSpace<T>>(*bodies_[hs].shape);
      const Vec3<T> nw = ph.rotation * plane.normal;
      const T off = plane.offset + nw.dot(ph.position);
      for (const BodyId i : bounded_)
        if (keep(i, hs) && filters_accept(bodies_[i].filter, bodies_[hs].filter) &&
            touches_half_space(boxes_[i], nw, off))
          pairs_.push_back(i < hs ? CandidatePair{i, hs} : CandidatePair{hs, i});
    }
    std::sort(pairs_.begin(), pairs_.end());
    found_.clear();
    for (const auto& pr : pairs_)
      detector_.append(pr.a, pose_of(pr.a), pr.b, pose_of(pr.b), found_, pair_margin(pr.a, pr.b, h),
                       speculative_pair(pr.a, pr.b) ? settings_.speculative_distance : T(0));
  }

  // How far a body can travel towards another within the step: |v| h plus gravity's g h^2.
  [[nodiscard]] T reach(BodyId i, T h) const {
    const T speed = bodies_[i].type == BodyType::fixed ? T(0) : states_[i].p_world.norm() * bodies_[i].mass.inverse_mass();
    return speed * h + settings_.gravity.norm() * h * h;
  }
  // The broad phase grows a body's box by the speculative distance, or its reach in the step
  // if larger, so that a fast body is caught a step before it would pass into another (the
  // other box of the pair may stay tight: one grown box suffices for the overlap test); a
  // mesh's box grows by the touching margin (see speculative_contacts).
  [[nodiscard]] T margin_of(BodyId i, T h) const {
    if (!settings_.speculative_contacts) return settings_.broad_phase_margin;
    return std::max({settings_.speculative_distance, settings_.broad_phase_margin, T(2) * reach(i, h)});
  }
  // Whether a pair gets speculative contacts (WorldSettings::speculative_contacts): every pair
  // but a triangle mesh against a body other than a sphere or a half-space (the mesh path has
  // no clipped manifold for surfaces apart; against a half-space every vertex is tested). Which
  // of an elastic pair's speculative points are solved: speculative_target.
  [[nodiscard]] bool speculative_pair(BodyId p, BodyId q) const {
    const Body& a = bodies_[p];
    const Body& b = bodies_[q];
    if (!settings_.speculative_contacts) return false;
    return a.radius != T(0) || b.radius != T(0) || a.half_space || b.half_space || (!a.mesh && !b.mesh);
  }
  // A body resting on a fixed one stays in contact through its speculative contacts, with or
  // without exact impact times: were the pair left at the touching margin, a body lifted a few
  // micrometres by the solve would fly the next step, strike by its exact impact time and be
  // lifted again (a torus mesh on the ground kept that 4-step cycle and never slept).
  [[nodiscard]] T pair_margin(BodyId p, BodyId q, T h) const {
    if (!speculative_pair(p, q)) return settings_.broad_phase_margin;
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
      // The two surface points, s/2 either side of the midpoint along n (s = -d when they
      // overlap: A's deepest point lies d/2 behind the midpoint). A detector that fills in only
      // the depth gets s = -depth.
      const T sep = k.depth > T(0) ? -k.depth : k.separation;
      c.separation = sep;
      const Vec3<T> pa = k.point_world + T(0.5) * sep * k.normal_world;
      const Vec3<T> pb = k.point_world - T(0.5) * sep * k.normal_world;
      anchor(c.a, pa, Vec3<T>(-k.normal_world), c.local_a, c.round_a, c.rim_a);
      anchor(c.b, pb, k.normal_world, c.local_b, c.round_b, c.rim_b);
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
            break;
          }
        }
        // Friction belongs to the pair, not to a point: a manifold carries it on whichever
        // constraint comes first in its run (prepare_friction), and the narrow phase need not
        // list the points in last step's order. The first constraint of the run inherits the
        // pair's whole friction impulse, the others none.
        const bool first_of_pair = constraints_.size() == 1 || constraints_[constraints_.size() - 2].a != c.a ||
                                   constraints_[constraints_.size() - 2].b != c.b;
        if (first_of_pair && c.friction > T(0)) {
          T normal_sum = 0;
          for (std::size_t j = old; j < cache_.size() && cache_[j].a == c.a && cache_[j].b == c.b; ++j) {
            normal_sum += cache_[j].impulse_n;
            if (cache_[j].n.dot(c.n) > T(0.9)) {
              c.impulse_t1 += cache_[j].impulse_t1;
              c.impulse_t2 += cache_[j].impulse_t2;
              c.impulse_twist += cache_[j].impulse_twist;
            }
          }
          // The anchor survives while the pair stuck last step: the friction of last step's
          // carrier (the pair's first constraint) inside the disc, with a 5 % band so that
          // round-off at the edge does not count as sticking.
          if (old < cache_.size() && cache_[old].a == c.a && cache_[old].b == c.b && cache_[old].anchored &&
              std::hypot(cache_[old].impulse_t1, cache_[old].impulse_t2) < T(0.95) * c.friction * normal_sum) {
            c.anchored = true;
            c.anchor_a = cache_[old].anchor_a;
            c.anchor_b = cache_[old].anchor_b;
          }
        }
      }
    }
  }

  // The friction rows' targets from the static friction anchors (WorldSettings::
  // friction_anchor_distance), on the constraint that carries each pair's friction; a pair
  // without a live anchor gets one at its friction point, target 0. Call after
  // prepare_friction.
  void anchor_friction(T h) {
    if (!(settings_.friction_anchor_distance > T(0))) return;
    const T rate = settings_.solver.baumgarte / h;
    for (std::size_t m = 0; m + 1 < manifold_starts_.size(); ++m) {
      ContactConstraint<T>& c = constraints_[manifold_starts_[m]];
      if (!(c.friction > T(0))) continue;
      const SolverBody<T>& A = solver_bodies_[c.a];
      const SolverBody<T>& B = solver_bodies_[c.b];
      const Vec3<T> p = A.x + (c.central ? c.rca : c.ra);
      const Vec3<T> on_a = A.R.transpose() * (p - A.x), on_b = B.R.transpose() * (p - B.x);
      // A single contact point (a round body) keeps its anchor while the material points stay
      // under it: a rolling body moves the contact across both surfaces without slip, and its
      // anchor must go. A manifold's friction point jumps when its points change (a point
      // turns speculative, the clipped polygon gains a vertex), so there only the offset
      // counts; a box that tips moves its anchor sideways and loses it that way.
      const T limit2 = settings_.friction_anchor_distance * settings_.friction_anchor_distance;
      // A round surface's manifold (a cylinder or a capsule lying on its side) rolls as a
      // single point does.
      const bool rolls = !c.central || c.round_a > T(0) || c.round_b > T(0);
      const bool rolled = rolls && ((on_a - c.anchor_a).squaredNorm() > limit2 ||
                                    (on_b - c.anchor_b).squaredNorm() > limit2);
      if (c.anchored && !rolled) {
        const Vec3<T> d = (A.x + A.R * c.anchor_a) - (B.x + B.R * c.anchor_b);
        const Vec3<T> dt = d - c.n.dot(d) * c.n;
        if (dt.squaredNorm() <= limit2) {
          c.bias_t1 = -rate * dt.dot(c.t1);
          c.bias_t2 = -rate * dt.dot(c.t2);
          continue;
        }
      }
      c.anchored = true;
      c.anchor_a = on_a;
      c.anchor_b = on_b;
      c.bias_t1 = c.bias_t2 = T(0);
    }
  }

  // After a body is moved, its velocity set or its material changed by hand, its pairs start
  // sticking afresh.
  void drop_anchors(BodyId id) {
    for (auto& c : cache_)
      if (c.a == id || c.b == id) c.anchored = false;
  }

  // A contact's anchor on body i (see ContactConstraint::local_a): the surface point itself,
  // or for a round surface, whose points under a rolling contact change every step, the core
  // point under it and the radius: a sphere's centre, a capsule's axis point; a cylinder's axis
  // point for a contact on its side (the outward normal `out`, from i towards the other body,
  // orthogonal to the axis) and a cap's centre for one on a rim (out tilted against the axis;
  // rim = true). A cap lying flat keeps its material points: a flat face does not roll.
  // Anchored on its material rim points a rolling cylinder measured the lift of the point that
  // had rolled up, r (1 - cos(w h)), and kept that much penetration under the point that had
  // rolled down.
  void anchor(BodyId i, const Vec3<T>& surface_world, const Vec3<T>& out, Vec3<T>& local, T& round, bool& rim) const {
    const BodyState& s = states_[i];
    local = s.orientation.transpose() * (surface_world - s.x_world);
    round = T(0);
    rim = false;
    const auto& shape = bodies_[i].shape;
    if (!shape) return;
    if (const auto* sphere = std::get_if<Sphere<T>>(&*shape)) {
      local.setZero();
      round = sphere->radius;
    } else if (const auto* capsule = std::get_if<Capsule<T>>(&*shape)) {
      const T half = T(0.5) * capsule->cylinder_height;  // the axis segment, body z
      local = Vec3<T>(T(0), T(0), std::clamp(local.z(), -half, half));
      round = capsule->radius;
    } else if (const auto* cylinder = std::get_if<Cylinder<T>>(&*shape)) {
      const Vec3<T> out_body = s.orientation.transpose() * out;
      const T half = T(0.5) * cylinder->height;
      const T radial = std::hypot(local.x(), local.y());
      // Only points on the round surface (within round-off of the radius) are re-anchored.
      const T tol = T(1e-6) * (cylinder->radius + half) + T(64) * std::numeric_limits<T>::epsilon() * s.x_world.norm();
      if (!(std::abs(radial - cylinder->radius) <= tol)) return;
      const T sin_tol = detail::feature_sin_tolerance<T>();  // the narrow phase's: a face or a side within it
      const T along = std::abs(out_body.z());
      const T out_radial = std::hypot(out_body.x(), out_body.y());
      const T cos_tol = T(1) - sin_tol * sin_tol / T(2);
      if (along >= cos_tol || !(out_radial > T(0))) return;  // a cap facing the other body
      // A point of the rim polygon the narrow phase adds for a cap (manifold.hpp) is a material
      // point of the cap: only the support point along `out` is the round surface's.
      if ((local.x() * out_body.x() + local.y() * out_body.y()) / (radial * out_radial) < cos_tol) return;
      if (along < sin_tol) {
        local = Vec3<T>(T(0), T(0), std::clamp(local.z(), -half, half));
        round = cylinder->radius;
      } else if (std::abs(std::abs(local.z()) - half) <= tol) {
        local = Vec3<T>(T(0), T(0), local.z() > T(0) ? half : -half);
        round = cylinder->radius;
        rim = true;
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
    ContactSolver<T>::prepare(constraints_, solver_bodies_, settings_.solver);
    {
      std::size_t kept = 0;
      for (std::size_t i = 0; i < constraints_.size(); ++i) {
        auto& c = constraints_[i];
        if (!(solver_bodies_[c.a].dyn.inv_mass > T(0) || solver_bodies_[c.b].dyn.inv_mass > T(0))) continue;
        if (!speculative_target(c, h)) continue;
        if (kept != i) constraints_[kept] = c;
        ++kept;
        bodies_[c.a].in_contact = bodies_[c.a].type == BodyType::dynamic || bodies_[c.a].in_contact;
        bodies_[c.b].in_contact = bodies_[c.b].type == BodyType::dynamic || bodies_[c.b].in_contact;
      }
      constraints_.resize(kept);
    }
    ContactSolver<T>::find_manifolds(constraints_, manifold_starts_);
    ContactSolver<T>::prepare_friction(constraints_, solver_bodies_, manifold_starts_);
    anchor_friction(h);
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
    if (settings_.exact_toi) collect_toi_targets();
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
    // With shock propagation on, the positions get its level-by-level pass too (levels and the
    // sorted manifolds are still in level_ and order_scratch_).
    const bool shock = settings_.solver.shock_iterations > 0 && !constraints_.empty();
    diagnostics_scratch_after_ = ContactSolver<T>::solve_positions(
        constraints_, solver_bodies_, settings_.solver, shock ? &level_ : nullptr, shock ? &order_scratch_ : nullptr,
        shock ? &manifold_starts_ : nullptr);
    for (std::size_t i = 0; i < n; ++i) {
      if (!bodies_[i].in_contact || bodies_[i].sleeping) continue;
      states_[i].L_world += solver_bodies_[i].L_correction;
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

  // The normal target of a contact (bias: the solve keeps v_n >= bias), with the velocities
  // before this step's forces; false for a speculative point the solve must not see.
  //   - touching (within the touching margin): 0, and the collision pass may bounce it;
  //   - speculative (surfaces gap > 0 apart): the point may close its gap within the step, no
  //     more. Its gap after the step is predicted along the path the position update gives
  //     the point (x += h v, R <- cay(h w) R), not along a straight line: gap + h v_n + c with
  //     c = n.((cay(h w_a) - E - h [w_a]x) q_a) - the same for B, q the anchor (a core point
  //     for a round surface). A point of a rolling rim turns towards the plane and away again
  //     within the step; on a straight line it was predicted to pass through it, and the
  //     impulse that stopped it braked the roll (a rolling cylinder lost 18 % of its speed in
  //     2 s). The target is -(gap + c) / h, never above 0 (a contact is never made to push);
  //   - an elastic pair's speculative point (combined restitution > 0) is dropped when it
  //     approaches faster than the restitution threshold (it must meet, or reach its exact
  //     impact time, to bounce at the speed it had) or when it cannot close its gap within
  //     the step (predicted with this step's gravity and loads): then the body flies on with
  //     the world's integrator. Below the threshold an impact is plastic for every pair, so
  //     there the elastic pair gets the plastic pair's speculative contact: a restitution of
  //     0.01 and one of 0 make the same resting contact.
  bool speculative_target(ContactConstraint<T>& c, T h) const {
    c.bias = T(0);
    if (!(c.separation > settings_.broad_phase_margin)) return true;
    const SolverBody<T>& A = solver_bodies_[c.a];
    const SolverBody<T>& B = solver_bodies_[c.b];
    const auto curvature = [h](const SolverBody<T>& body, const Vec3<T>& local) {
      if (body.dyn.w == Vec3<T>::Zero()) return Vec3<T>::Zero().eval();
      const Vec3<T> q = body.R * local;
      const Vec3<T> hw = h * body.dyn.w;
      return Vec3<T>(so3_cayley<T>(hw) * q - q - hw.cross(q));
    };
    const T bend = c.n.dot(curvature(A, c.local_a) - curvature(B, c.local_b));
    const T gap = c.separation + bend;
    if (c.restitution > T(0)) {
      const T vn = row_velocity(c.row_n, A.dyn, B.dyn);
      if (-vn > settings_.solver.restitution_threshold) return false;
      const auto accel = [&](BodyId i) {
        const Body& b = bodies_[i];
        if (b.type != BodyType::dynamic || b.sleeping) return Vec3<T>::Zero().eval();
        return Vec3<T>(settings_.gravity + b.mass.inverse_mass() * b.force);
      };
      if (gap + h * (vn + h * c.n.dot(accel(c.a) - accel(c.b))) > T(0)) return false;
    }
    c.bias = std::min(T(0), -gap / h);
    return true;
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
    const bool sphere_and_planes = b.radius != T(0) && !half_spaces_.empty();
    if (!settings_.exact_toi || !b.shape || (!sphere_and_planes && toi_targets_.empty())) {
      integrator_.step(s, b.mass, t0, h, load);
      return;
    }
    // Exact impacts of a sphere with fixed half-spaces: its centre follows
    // x(t) = x0 + v0 t + a t^2 / 2 (exact for the constant load of the step), so the gap
    // n.x(t) - offset - r to each plane is a quadratic whose first root is the time of impact.
    // Every other fixed body (and every half-space for any other shape) gets its first time of
    // impact by conservative advancement along the integrator's own trajectory (first_impact);
    // the earlier of the two wins, the analytic root on a tie.
    T done = 0;
    for (int k = 0; k <= settings_.max_impacts_per_step; ++k) {
      const T rest = h - done;
      const Vec3<T> a = b.mass.inverse_mass() * load.load.force;
      const Vec3<T> v0 = s.p_world * b.mass.inverse_mass();
      T best = std::numeric_limits<T>::infinity();
      BodyId hit = 0;
      Vec3<T> hit_n = Vec3<T>::Zero();
      if (b.radius != T(0)) {
        for (const BodyId hs : half_spaces_) {
          if (bodies_[hs].type != BodyType::fixed || !filters_accept(b.filter, bodies_[hs].filter)) continue;
          const auto& plane = std::get<HalfSpace<T>>(*bodies_[hs].shape);
          const Vec3<T> nw = states_[hs].orientation * plane.normal;
          const T off = plane.offset + nw.dot(states_[hs].x_world);
          const T tau = first_root(T(0.5) * nw.dot(a), nw.dot(v0), nw.dot(s.x_world) - off - b.radius);
          if (tau <= rest && tau < best) best = tau, hit = hs, hit_n = nw;
        }
      }
      ToiHit advanced;
      if constexpr (D::enabled) {
        if (toi_bounded_targets_ > 0 || (b.radius == T(0) && !toi_targets_.empty()))
          advanced = first_impact(id, t0 + done, std::min(rest, best), load);
      }
      const bool by_advancement = advanced.time < best;
      if (by_advancement) best = advanced.time, hit = advanced.other;
      if (!(best <= rest) || k == settings_.max_impacts_per_step) {
        if (rest > T(0)) integrator_.step(s, b.mass, t0 + done, rest, load);
        return;
      }
      if (best > T(0)) integrator_.step(s, b.mass, t0 + done, best, load);
      done += best;
      if (by_advancement) {
        // Not converged within its iteration guard: the body was moved to a time at which it is
        // still apart (safe), and the search starts again from there.
        if (!advanced.touching) continue;
        T e = T(-1);
        if constexpr (D::enabled) e = impact_at_contacts(id, hit, advanced.normal, t0 + done);
        if (e == T(0)) {  // plastic, as below
          if (h - done > T(0)) integrator_.step(s, b.mass, t0 + done, h - done, load);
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

  // ---- exact impacts against any fixed body (settings.exact_toi) -----------------------
  //
  // Conservative advancement (Mirtich 1996, PhD thesis §2.3) along the trajectory the
  // integrator itself gives: d(tau) is the signed separation of the body at the pose
  // integrator_.step(copy, tau) reaches against the fixed body, and no point of the body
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
    BodyId other = 0;
    bool touching = false;  // false: time is only a safe time (the iteration guard stopped it)
    Vec3<T> normal = Vec3<T>::UnitZ();  // from the fixed body towards the moving one
  };

  // The fixed bodies a free body may hit this step (filled at step 5 when exact_toi is on).
  void collect_toi_targets() {
    toi_targets_.clear();
    for (const BodyId i : bounded_)
      if (bodies_[i].type == BodyType::fixed) toi_targets_.push_back(i);
    toi_bounded_targets_ = toi_targets_.size();
    for (const BodyId i : half_spaces_)
      if (bodies_[i].type == BodyType::fixed) toi_targets_.push_back(i);
  }

  [[nodiscard]] static T separation_of(const Contact<T>& c) { return c.depth > T(0) ? -c.depth : c.separation; }

  // Signed separation of body id at state q from the fixed body `other`, from the detector
  // with contact margin `margin`: the smallest contact separation, or `margin` itself when
  // nothing is reported (the surfaces are then further apart than that, a valid lower bound for
  // the advancement). Callers ask with a margin of at least 2 tol, so that "nothing reported"
  // never reads as touching. The nearest contact's normal goes to *normal. The contacts stay in
  // toi_contacts_.
  T separation_at(BodyId id, const BodyState& q, BodyId other, T margin, Vec3<T>* normal) {
    toi_contacts_.clear();
    detector_.append(id, Pose<T>{q.x_world, q.orientation}, other, pose_of(other), toi_contacts_, margin);
    T d = margin;
    for (const auto& c : toi_contacts_) {
      const T sc = separation_of(c);
      if (sc < d || (sc == d && normal)) {
        d = sc;
        if (normal) *normal = c.normal_world;
      }
    }
    return d;
  }

  // The same for the state a step of tau from body id's current one reaches (left in q).
  T separation_after(BodyId id, T t, T tau, const detail::ConstantLoad<T>& load, BodyId other, T margin, BodyState& q,
                     Vec3<T>* normal) {
    q = states_[id];
    if (tau > T(0)) integrator_.step(q, bodies_[id].mass, t, tau, load);
    return separation_at(id, q, other, margin, normal);
  }

  // Whether the body, touching `other` now (contacts in toi_contacts_), moves into it at any of
  // the touching points: then the impact is now; otherwise the pair is leaving (e.g. it has just
  // bounced) and is skipped for the rest of the step.
  [[nodiscard]] bool approaching_now(BodyId id, const BodyState& q) const {
    const Body& b = bodies_[id];
    const Vec3<T> v = q.p_world * b.mass.inverse_mass();
    const Vec3<T> w = rigid::angular_velocity(b.mass, q);
    for (const auto& c : toi_contacts_) {
      const Vec3<T> r = c.point_world - q.x_world;
      if (separation_of(c) <= toi_distance_tolerance && c.normal_world.dot(v + w.cross(r)) < -round_off_speed(v, w, r))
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
  ToiHit first_impact(BodyId id, T t, T horizon, const detail::ConstantLoad<T>& load) {
    ToiHit first;
    if (!(horizon > T(0))) return first;
    const Body& b = bodies_[id];
    const BodyState& s = states_[id];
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
    BodyState end = s;
    integrator_.step(end, b.mass, t, horizon, load);
    const Aabb<T> box0 = world_aabb(shape, pose_of(id), T(0));
    const Aabb<T> box1 = world_aabb(shape, Pose<T>{end.x_world, end.orientation}, T(0));
    const T grow = accel * horizon * horizon / T(4) + std::min(T(2) * rho, omega_max * rho * horizon) +
                   toi_distance_tolerance + settings_.broad_phase_margin;
    Aabb<T> swept{box0.lo.cwiseMin(box1.lo), box0.hi.cwiseMax(box1.hi)};
    swept.lo.array() -= grow;
    swept.hi.array() += grow;
    for (const BodyId other : toi_targets_) {
      const Body& o = bodies_[other];
      if (!filters_accept(b.filter, o.filter)) continue;
      if (o.half_space) {
        if (b.radius != T(0)) continue;  // a sphere's planes have the analytic root
        const auto& plane = std::get<HalfSpace<T>>(*o.shape);
        const Vec3<T> nw = states_[other].orientation * plane.normal;
        if (!touches_half_space(swept, nw, plane.offset + nw.dot(states_[other].x_world))) continue;
      } else {
        const Aabb<T>& ob = boxes_[other];
        if (!overlap(swept, ob)) continue;
      }
      const T limit = std::min(horizon, first.time);
      // The detector reports separated surfaces (its margin) exactly for the analytic pairs and
      // by GJK for convex ones; a mesh may be non-convex, and FCL's BVH then reports only
      // crossing triangles, so a mesh pair is sampled instead (a half-space is analytic).
      const bool mesh_pair = !o.half_space && (std::holds_alternative<Mesh<T>>(shape) ||
                                               std::holds_alternative<Mesh<T>>(*o.shape));
      const ToiHit hit = mesh_pair ? sample_to_contact(id, other, t, limit, load, mu)
                                   : advance_to_contact(id, other, t, limit, load, mu, rho);
      if (hit.time < first.time) first = hit;
    }
    return first;
  }

  // Conservative advancement of body id towards the static `other` over [t, t + horizon].
  ToiHit advance_to_contact(BodyId id, BodyId other, T t, T horizon, const detail::ConstantLoad<T>& load, T mu,
                            T rho) {
    const BodyState& s = states_[id];
    const T tol = toi_distance_tolerance;
    BodyState q;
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
    T tau_prev = 0, d_prev = d;
    for (int it = 0; d > tol; ++it) {
      if (it == toi_max_advancement_iterations) return {tau, other, false, n};  // tau is safe
      const T next = tau + d / mu;
      if (!(next <= horizon)) return none;
      tau_prev = tau, d_prev = d;
      tau = next;
      d = d_at(tau, &n);
    }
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
  ToiHit sample_to_contact(BodyId id, BodyId other, T t, T horizon, const detail::ConstantLoad<T>& load, T mu) {
    const Body& b = bodies_[id];
    const T tol = toi_distance_tolerance;
    BodyState q;
    Vec3<T> n = Vec3<T>::UnitZ();
    auto d_at = [&](T tau, Vec3<T>* normal) { return separation_after(id, t, tau, load, other, T(2) * tol, q, normal); };
    ToiHit none;
    if (d_at(T(0), &n) <= tol) {
      if (!approaching_now(id, q)) return none;
      return {T(0), other, true, n};
    }
    const T thin = std::max(inner_radius(*b.shape), inner_radius(*bodies_[other].shape));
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
  // collision impulse (docs/conventions.md) with the pair's restitution and friction. One point: resolve_impact,
  // as for the analytic impacts. Several (a box landing flat): sequential impulses over the
  // points, the accumulated normal impulse of each clamped >= 0, sweeping until every point
  // leaves at -e times its approach speed (or toi_impulse_sweeps), then each point's Coulomb
  // friction within mu times its normal impulse. Records the Impact; returns e, or -1 if no
  // point approaches (a graze: nothing to do).
  T impact_at_contacts(BodyId id, BodyId other, const Vec3<T>& n, T when) {
    const Body& b = bodies_[id];
    BodyState& s = states_[id];
    const T tol = toi_distance_tolerance;
    const Vec3<T> x_probe = s.x_world - tol * n;
    toi_contacts_.clear();
    detector_.append(id, Pose<T>{x_probe, s.orientation}, other, pose_of(other), toi_contacts_, tol);
    ImpulseBody<T> A, B;
    A.inv_mass = b.mass.inverse_mass();
    A.inv_inertia = inverse_inertia_world(b.mass, s);
    A.v = s.p_world * A.inv_mass;
    A.w = rigid::angular_velocity(b.mass, s);
    const Vec3<T> rb = Vec3<T>::Zero();
    toi_points_.clear();
    T approach = 0;
    bool approaching = false;
    for (const auto& c : toi_contacts_) {
      ImpactPoint p;
      p.r = c.point_world - x_probe;
      p.n = c.normal_world;
      p.vn0 = p.n.dot(relative_velocity(A, p.r, B, rb));
      approach = std::max(approach, -p.vn0);
      approaching = approaching || -p.vn0 > round_off_speed(A.v, A.w, p.r);
      toi_points_.push_back(p);
    }
    if (!approaching) return T(-1);
    const T e = approach > settings_.solver.restitution_threshold
                    ? combine_restitution(b.material, bodies_[other].material) : T(0);
    const T friction = combine_friction(b.material, bodies_[other].material);
    if (toi_points_.size() == 1) {
      resolve_impact(A, toi_points_[0].r, B, rb, toi_points_[0].n, e, friction);
    } else {
      for (auto& p : toi_points_) {
        p.target = p.vn0 < T(0) ? -e * p.vn0 : T(0);
        p.k = inverse_effective_mass(A, p.r, B, rb, p.n);
      }
      const T met = T(64) * std::numeric_limits<T>::epsilon() * approach;
      for (int sweep = 0; sweep < toi_impulse_sweeps; ++sweep) {
        T worst = 0;
        for (auto& p : toi_points_) {
          if (!(p.k > T(0))) continue;
          const T vn = p.n.dot(relative_velocity(A, p.r, B, rb));
          const T j = std::max(p.j + (p.target - vn) / p.k, T(0));
          const T dj = j - p.j;
          p.j = j;
          apply_impulse(A, p.r, B, rb, Vec3<T>(dj * p.n));
          worst = std::max(worst, std::abs(dj) * p.k);
        }
        if (worst <= met) break;
      }
      if (friction > T(0)) {
        for (const auto& p : toi_points_) {
          if (!(p.j > T(0))) continue;
          const Vec3<T> dv = relative_velocity(A, p.r, B, rb);
          const Vec3<T> vt = dv - p.n.dot(dv) * p.n;
          const T slip = vt.norm();
          if (!(slip > T(0))) continue;
          const Vec3<T> tangent = vt / slip;
          const T kt = inverse_effective_mass(A, p.r, B, rb, tangent);
          if (kt > T(0)) apply_impulse(A, p.r, B, rb, Vec3<T>(-std::min(slip / kt, friction * p.j) * tangent));
        }
      }
    }
    s.p_world = b.mass.mass() * A.v;
    s.L_world = inertia_world(b.mass, s) * A.w;
    impacts_scratch_.push_back({id, other, when, approach});
    return e;
  }

  struct ImpactPoint {
    Vec3<T> r = Vec3<T>::Zero(), n = Vec3<T>::UnitZ();  // lever arm from the centre of mass; normal
    T vn0 = 0, target = 0, k = 0, j = 0;  // approach before, wanted normal speed, 1/effective mass, impulse
  };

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
      const T sep = c.n.dot(c.surface_a(sa.x_world, sa.orientation) - c.surface_b(sb.x_world, sb.orientation));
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
    for (const auto& c : contacts_) {
      d.max_penetration = std::max(d.max_penetration, c.depth);
      d.touching_contacts += touching(c);
    }
    std::size_t loaded = 0;
    for (const auto& c : cache_) {
      if (!(c.separation > settings_.broad_phase_margin)) continue;
      ++d.speculative_contacts;
      loaded += c.impulse_n > T(0);
    }
    d.contact_count = d.touching_contacts + loaded;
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
  AabbTree<T> tree_;  // the broad phase: every bounded body's fat box (half-spaces are tested apart)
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
  std::vector<BodyId> toi_targets_;         // exact_toi: the fixed bodies, this step (bounded first)
  std::size_t toi_bounded_targets_ = 0;     // ... of which bounded
  std::vector<Contact<T>> toi_contacts_;    // exact_toi: scratch of the separation queries
  std::vector<ImpactPoint> toi_points_;     // exact_toi: the points of one impact
  StepDiagnostics<T> diagnostics_{};
  T diagnostics_scratch_after_ = 0;
};

}  // namespace rigid
