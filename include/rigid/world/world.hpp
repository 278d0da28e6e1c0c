#pragma once
/// @file
/// World<T, I, D>: the facade over the bodies and the step, whose stages live one a header in
/// rigid/world/stages/ (docs/conventions.md, "The step").
///
///   T  the scalar (float, double, long double)
///   I  the integrator (rigid/integrate/): it advances every body that has no contact in the
///      step (free flight, the whole step or the pieces between exact impacts); bodies in
///      contact take the solver's split velocity / position update, which is semi-implicit
///      Euler (the only scheme the sequential-impulse velocity solve fits).
///   D  the detector: NoContacts (default, rigid::core only) or FclDetector (fcl_detector.hpp,
///      rigid::collision).
///
/// THE STEP (step(h)) is the order of Guendelman, Bridson and Fedkiw 2003 ("Nonconvex rigid
/// bodies with stacking", SIGGRAPH): collisions, velocity update, contact, position update,
/// with the contact step done as Catto's sequential impulses (GDC 2005; Box2D):
///   0. check the input; keep a copy of every state (a failed step restores it)
///   1. broad phase (stages/find_pairs.hpp), narrow phase at x_n and the sleeping bodies a
///      moving one touches woken (stages/narrow_phase.hpp)
///   2. constraints from the contacts, warm-started from last step's (stages/build_constraints.hpp)
///   3. collisions with the velocities v_n, before forces (GBF 2003 §3: the gravity kick of
///      one step can never turn a resting contact into a bounce); velocity update of the
///      bodies in contact                                           (stages/solve_contacts.hpp)
///   4. contact: warm start, velocity iterations, shock propagation (stages/solve_contacts.hpp)
///   5. position update: semi-implicit Euler for bodies in contact, the integrator I for free
///      bodies, with exact impacts if enabled (stages/integrate.hpp, stages/free_flight.hpp)
///   6. position projection (NGS), positions only: no energy added (stages/solve_contacts.hpp);
///      then continuous collision: each swept body's first impact with a moving body resolved at
///      its time (stages/continuous_collision.hpp; which bodies are swept is decided at the
///      step's start, before the contacts are prepared)
///   7. every state finite (else restore the copy and throw, naming the body); commit the
///      warm-start cache, clear the applied loads, t += h
///   8. sleeping (stages/sleep.hpp); 9. diagnostics (stages/diagnostics.hpp)
/// The velocity-first order (3 before 5) is what makes resting contact exact: gravity's kick is
/// cancelled by the contact impulse before it can move the body into the ground (GBF 2003 §3).
///
/// Stages 1-6 share their work out on the world's executor (set_executor, world/executor.hpp);
/// the state a step leaves is bit-identical for every executor and thread count
/// (docs/conventions.md, "Threads"). WorldSettings::time_stages keeps each stage's wall time.
///
/// Bodies are referred to by ids (world/body_id.hpp) that know when they are stale: a removed
/// body's id is refused, even once its slot holds a new body.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <variant>
#include <string>
#include <utility>
#include <vector>

#include "rigid/body/derived.hpp"
#include "rigid/body/state.hpp"
#include "rigid/collision/pose.hpp"
#include "rigid/error.hpp"
#include "rigid/integrate/exact_free.hpp"
#include "rigid/integrate/integrator.hpp"
#include "rigid/integrate/semi_implicit_euler.hpp"
#include "rigid/response/contact_solver.hpp"
#include "rigid/world/body.hpp"
#include "rigid/world/body_id.hpp"
#include "rigid/world/body_store.hpp"
#include "rigid/world/joint_store.hpp"
#include "rigid/world/no_contacts.hpp"
#include "rigid/world/settings.hpp"
#include "rigid/world/executor.hpp"
#include "rigid/world/stages/build_constraints.hpp"
#include "rigid/world/stages/diagnostics.hpp"
#include "rigid/world/stages/find_pairs.hpp"
#include "rigid/world/stages/continuous_collision.hpp"
#include "rigid/world/stages/free_flight.hpp"
#include "rigid/world/stages/integrate.hpp"
#include "rigid/world/stages/margins.hpp"
#include "rigid/world/stages/narrow_phase.hpp"
#include "rigid/world/stages/sleep.hpp"
#include "rigid/world/stages/solve_contacts.hpp"
#include "rigid/world/stages/solve_joints.hpp"
#include "rigid/world/stages/solver_bodies.hpp"

namespace rigid {

/// A world of rigid bodies: the bodies, their loads, contacts and the step loop (the file
/// comment has the template parameters and the step order). Every function that takes a BodyId
/// throws InvalidArgument for an id the world does not have, or a stale one (a removed body).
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
    require_valid(settings_);
    if constexpr (requires { detector_.set_cylinder_rim_points(3); })
      detector_.set_cylinder_rim_points(settings_.cylinder_rim_points);
  }

  // ---- bodies -------------------------------------------------------------------------

  /// Room for this many bodies and contacts_per_body contacts each, so that steps do not allocate.
  void reserve(std::size_t bodies, std::size_t contacts_per_body = 8) {
    const std::size_t contacts = contacts_per_body * bodies;
    store_.reserve(bodies);
    backup_.reserve(bodies);
    pairs_.reserve(bodies, contacts);
    contacts_.reserve(contacts);
    found_.reserve(contacts);
    solver_bodies_.reserve(bodies);
    solve_.reserve(bodies, contacts);
    flight_.reserve(bodies);
    sweep_.reserve(bodies);
    sleep_.reserve(bodies);
  }

  /// Adds the body d describes and returns its id. Throws InvalidArgument, naming the body,
  /// for a non-finite or invalid pose or velocity, an angular velocity given in both frames,
  /// an invalid material, a dynamic body without mass properties or with a half-space, or a
  /// fixed body that moves; the world is then unchanged. Bodies may be added between any two
  /// steps; a new body takes the slot of the last one removed, with a new generation.
  BodyId add_body(const BodyDesc<T>& d);

  /// Removes body id between steps, with its contacts and their warm-start impulses; the
  /// bodies it slept with, or that touched it, wake (an island that loses a body wakes as a
  /// whole). Its id is stale from now on: every function refuses it. Throws InvalidArgument
  /// for an id the world does not have, before anything changes.
  void remove_body(BodyId id);

  /// The number of bodies in the world (added and not removed).
  [[nodiscard]] std::size_t body_count() const { return store_.count(); }
  /// Every body's id, in slot order (the order of state_hash and of the contacts' indices).
  [[nodiscard]] std::vector<BodyId> body_ids() const {
    std::vector<BodyId> ids;
    ids.reserve(store_.count());
    for (std::size_t i = 0; i < store_.size(); ++i)
      if (store_.alive(static_cast<BodyIndex>(i))) ids.push_back(store_.id(static_cast<BodyIndex>(i)));
    return ids;
  }
  /// Calls f(BodyId) for every body, in slot order (as body_ids(), without allocating).
  template <typename F>
  void for_each_body(F&& f) const {
    for (std::size_t i = 0; i < store_.size(); ++i)
      if (store_.alive(static_cast<BodyIndex>(i))) f(store_.id(static_cast<BodyIndex>(i)));
  }
  /// Whether the world has body id (false once it was removed).
  [[nodiscard]] bool contains(BodyId id) const {
    return store_.alive(id.index) && store_.id(id.index) == id;
  }
  /// The id of the body in slot `index` (Contact::body_a, ContactConstraint::a ...); throws
  /// InvalidArgument for an empty slot.
  [[nodiscard]] BodyId id(BodyIndex index) const {
    if (!store_.alive(index)) throw InvalidArgument(detail::concat("no body in slot ", index));
    return store_.id(index);
  }
  /// Body id's state: x_world (m), orientation R_wb, p_world (kg m/s), L_world (kg m^2/s).
  [[nodiscard]] const BodyState& state(BodyId id) const { return store_.states[checked(id)]; }
  /// How body id moves.
  [[nodiscard]] BodyType type(BodyId id) const { return store_.records[checked(id)].type; }
  /// Body id's mass (kg) and body-frame inertia (kg m^2); unit ones for a fixed or kinematic body.
  [[nodiscard]] const MassProperties<T>& mass_properties(BodyId id) const { return store_.records[checked(id)].mass; }
  /// Body id's collision shape (body frame), none if it never collides.
  [[nodiscard]] const std::optional<Shape<T>>& shape(BodyId id) const { return store_.records[checked(id)].shape; }
  /// Body id's surface material.
  [[nodiscard]] const Material<T>& material(BodyId id) const { return store_.records[checked(id)].material; }
  /// Velocity of body id's centre of mass, world frame (m/s).
  [[nodiscard]] Vec3<T> velocity(BodyId id) const {
    const BodyIndex i = checked(id);
    return store_.states[i].p_world * store_.records[i].mass.inverse_mass();
  }
  /// Body id's angular velocity, world frame (rad/s).
  [[nodiscard]] Vec3<T> angular_velocity(BodyId id) const {
    const BodyIndex i = checked(id);
    return rigid::angular_velocity(store_.records[i].mass, store_.states[i]);
  }
  /// Body id's pose: its centre of mass (world, m) and R_wb.
  [[nodiscard]] Pose<T> pose(BodyId id) const { return store_.pose(checked(id)); }
  /// Whether body id is asleep (not integrated until something wakes it).
  [[nodiscard]] bool sleeping(BodyId id) const { return store_.records[checked(id)].sleeping; }
  /// World time (s): the sum of the steps taken.
  [[nodiscard]] T time() const { return time_; }
  /// The settings the world runs with (gravity as set_gravity left it).
  [[nodiscard]] const WorldSettings<T>& settings() const { return settings_; }
  /// What the last step did.
  [[nodiscard]] const StepDiagnostics<T>& diagnostics() const { return diagnostics_; }
  /// The contacts detected at the start of the last step (n from body_b towards body_a; the
  /// bodies by index: id(index) gives their ids).
  [[nodiscard]] const std::vector<Contact<T>>& contacts() const { return contacts_; }
  /// The solver's constraints of the last step, with their accumulated impulses (bodies by
  /// index, as contacts()).
  [[nodiscard]] const std::vector<ContactConstraint<T>>& constraints() const { return solve_.cache().cache(); }
  /// The broad phase's tree of the bounded bodies (half-spaces are not in it: half_spaces());
  /// every leaf's fat box holds its body's shape at its current pose. For the scene queries
  /// (world/queries.hpp); leaves are labelled by slot (id(index) gives the body's id).
  [[nodiscard]] const AabbTree<T>& broad_phase_tree() const { return pairs_.tree(); }
  /// The slots of the bodies whose shape is a half-space, ascending (not in broad_phase_tree()).
  [[nodiscard]] const std::vector<BodyIndex>& half_spaces() const { return store_.half_spaces(); }
  /// Body id's collision filter.
  [[nodiscard]] CollisionFilter filter(BodyId id) const { return store_.records[checked(id)].filter; }
  /// The exact-time impacts of the last step, in the order they were resolved.
  [[nodiscard]] const std::vector<Impact<T>>& impacts() const { return impacts_; }

  /// Sets gravity (world frame, m/s^2); throws InvalidArgument unless it is finite.
  void set_gravity(const Vec3<T>& g) {
    if (!g.allFinite()) throw InvalidArgument(detail::concat("gravity must be finite, got ", g.transpose()));
    settings_.gravity = g;
  }
  /// Gives body id the material m (validated: require_valid); drops its static friction anchors.
  void set_material(BodyId id, const Material<T>& m) {
    const BodyIndex i = checked(id);
    require_valid(m);
    store_.records[i].material = m;
    solve_.cache().drop_anchors(i);
  }
  /// World-frame velocities: v of the centre of mass (m/s) and w (rad/s); wakes the body. For a
  /// kinematic body this is its prescribed motion. Throws InvalidArgument for a fixed body or
  /// a non-finite velocity.
  void set_velocity(BodyId id, const Vec3<T>& v, const Vec3<T>& w) {
    const BodyIndex i = checked(id);
    const BodyRecord<T>& b = store_.records[i];
    if (!v.allFinite() || !w.allFinite())
      throw InvalidArgument(detail::concat("body ", id, ": non-finite velocity ", v.transpose(), " / ", w.transpose()));
    if (b.type == BodyType::fixed) throw InvalidArgument(detail::concat("body ", id, " is fixed: it cannot move"));
    store_.wake_island(i);
    store_.states[i].p_world = b.mass.mass() * v;
    store_.states[i].L_world = inertia_world(b.mass, store_.states[i]) * w;
    solve_.cache().drop_anchors(i);
  }
  /// Moves body id's centre of mass to x (world, m) and its orientation to R (R_wb), keeping
  /// its velocities; wakes it. Throws InvalidArgument for a fixed body or an invalid pose.
  void set_pose(BodyId id, const Vec3<T>& x, const Mat3<T>& R) {
    const BodyIndex i = checked(id);
    require_valid_pose(Pose<T>{x, R}, detail::concat("pose of body ", id));
    if (store_.records[i].type == BodyType::fixed)
      throw InvalidArgument(detail::concat("body ", id, " is fixed: it cannot move"));
    // L = I w must keep w: re-express it with the new orientation.
    const Vec3<T> w = angular_velocity(id);
    store_.wake_island(i);
    store_.states[i].x_world = x;
    store_.states[i].orientation = R;
    store_.states[i].L_world = inertia_world(store_.records[i].mass, store_.states[i]) * w;
    solve_.cache().drop_anchors(i);
    pairs_.cover(store_, i, D::enabled);
  }

  /// The force f (N) at the centre of mass. Loads for the next step only (cleared after it),
  /// world frame; each wakes the body, and each throws InvalidArgument for a non-finite load or
  /// a body that is not dynamic.
  void apply_force(BodyId id, const Vec3<T>& f) { apply_force_at_point(id, f, store_.states[checked(id)].x_world); }
  /// The force f (N) at point_world (world, m): f on the centre of mass and the torque
  /// (point_world - x_world) x f.
  void apply_force_at_point(BodyId id, const Vec3<T>& f, const Vec3<T>& point_world) {
    const BodyIndex i = checked(id);
    BodyRecord<T>& b = store_.records[i];
    if (!f.allFinite() || !point_world.allFinite())
      throw InvalidArgument(detail::concat("body ", id, ": non-finite force ", f.transpose(), " at ", point_world.transpose()));
    if (b.type != BodyType::dynamic) throw InvalidArgument(detail::concat("body ", id, " is ", name(b.type), ": forces do not move it"));
    store_.wake_island(i);
    b.force += f;
    b.torque += (point_world - store_.states[i].x_world).cross(f);
  }
  /// The torque tau (N m, world frame) about the centre of mass.
  void apply_torque(BodyId id, const Vec3<T>& tau) {
    const BodyIndex i = checked(id);
    BodyRecord<T>& b = store_.records[i];
    if (!tau.allFinite()) throw InvalidArgument(detail::concat("body ", id, ": non-finite torque ", tau.transpose()));
    if (b.type != BodyType::dynamic) throw InvalidArgument(detail::concat("body ", id, " is ", name(b.type), ": torques do not move it"));
    store_.wake_island(i);
    b.torque += tau;
  }
  /// Wakes body id with its whole island (every body it slept with) and restarts their time
  /// to sleep; restarts an awake body's time to sleep.
  void wake(BodyId id) { store_.wake_island(checked(id)); }

  // ---- threads (world/executor.hpp) ---------------------------------------------------

  /// The executor the step's parallel stages run on from the next step on: the application's
  /// pool (any type of the Executor concept; rigid/parallel/tbb_executor.hpp adapts oneTBB), or
  /// an ExecutorRef. e must outlive the world's use of it: set another, or the serial one,
  /// before it goes. The states a step leaves are bit-identical for every executor and
  /// thread count, the serial one included.
  template <Executor E>
  void set_executor(E& e) {
    if constexpr (std::same_as<E, ExecutorRef>) executor_ = e;
    else executor_ = ExecutorRef(e);
  }
  /// Back to the default: every stage on the calling thread.
  void use_serial_executor() { executor_ = ExecutorRef{}; }
  /// The executor the step runs on.
  [[nodiscard]] const ExecutorRef& executor() const { return executor_; }

  // ---- joints (rigid/joints/, stages/solve_joints.hpp) --------------------------------

  /// Adds the joint j (BallJoint, HingeJoint, SliderJoint, FixedJoint, DistanceJoint) between
  /// its bodies as they are posed now, and wakes them. Throws InvalidArgument, before anything
  /// changes, for a body id the world does not have or a stale one, a joint between a body and
  /// itself, one with no dynamic body, and what the joint type refuses (a non-finite anchor, a
  /// zero axis, axes not parallel, limits with lower > upper, a bad motor or spring).
  template <typename J>
    requires requires(const J& j) { j.body_a; j.body_b; j.collide; }
  JointId add_joint(const J& j) {
    const BodyIndex a = checked(j.body_a);
    const BodyIndex b = j.body_b ? checked(*j.body_b) : static_world;
    using Model = decltype(model_of(j));
    if (a == b) throw InvalidArgument(detail::concat(Model::name, " between body ", j.body_a, " and itself"));
    if (store_.records[a].type != BodyType::dynamic && (b == static_world || store_.records[b].type != BodyType::dynamic))
      throw InvalidArgument(detail::concat(Model::name, ": neither body ", j.body_a, " nor ",
                                           j.body_b ? detail::concat("body ", *j.body_b) : std::string("the static world"),
                                           " is dynamic; a joint moves a dynamic body"));
    Model model(j, store_.pose(a), b == static_world ? Pose<T>{} : store_.pose(b));
    const JointId id = joints_.joints().add(JointRecord<T>{.model = std::move(model), .a = a, .b = b, .collide = j.collide});
    store_.wake_island(a);
    if (b != static_world) store_.wake_island(b);
    return id;
  }
  /// Removes joint id and wakes its bodies; the id is stale from now on. Throws
  /// InvalidArgument for an id the world does not have, or a stale one.
  void remove_joint(JointId id) {
    JointStore<T>& joints = joints_.joints();
    const std::uint32_t j = joints.index(id);
    store_.wake_island(joints[j].a);
    if (joints[j].b != static_world) store_.wake_island(joints[j].b);
    joints.remove(j);
  }
  /// Whether the world has joint id (false once it was removed, or its body was).
  [[nodiscard]] bool contains(JointId id) const {
    return joints_.joints().alive(id.index) && joints_.joints().id(id.index) == id;
  }
  /// The number of joints in the world.
  [[nodiscard]] std::size_t joint_count() const { return joints_.joints().count(); }
  /// The force and torque joint id applied to its body a over the last step it was solved in
  /// (world frame; N, and N m about body a's anchor).
  [[nodiscard]] const JointReaction<T>& joint_reaction(JointId id) const {
    return joints_.joints()[joints_.joints().index(id)].reaction;
  }
  /// How far joint id is from its position constraint now: the largest |C| of its position
  /// rows (m; limits count when passed); angle rows are left out (see joint_angle_error).
  [[nodiscard]] T joint_error(JointId id) const { return joint_errors(id).first; }
  /// The same for its angle rows (rad).
  [[nodiscard]] T joint_angle_error(JointId id) const { return joint_errors(id).second; }
  /// A hinge's angle (rad, 0 where it was added) or a slider's translation (m) now; throws
  /// InvalidArgument for another joint type.
  [[nodiscard]] T joint_coordinate(JointId id) const {
    const JointRecord<T>& r = joints_.joints()[joints_.joints().index(id)];
    const Pose<T> A = store_.pose(r.a), B = r.b == static_world ? Pose<T>{} : store_.pose(r.b);
    if (const auto* h = std::get_if<HingeModel<T>>(&r.model)) return h->angle(A, B);
    if (const auto* s = std::get_if<SliderModel<T>>(&r.model)) return s->translation(A, B);
    throw InvalidArgument(detail::concat(id, " is neither a hinge nor a slider: it has no coordinate"));
  }
  /// Replaces the motor of hinge or slider id (none: off) and wakes its bodies; throws
  /// InvalidArgument for another joint type or a bad motor.
  void set_joint_motor(JointId id, const std::optional<JointMotor<T>>& motor) {
    JointRecord<T>& r = joints_.joints()[joints_.joints().index(id)];
    if (auto* h = std::get_if<HingeModel<T>>(&r.model)) h->set_motor(motor);
    else if (auto* s = std::get_if<SliderModel<T>>(&r.model)) s->set_motor(motor);
    else throw InvalidArgument(detail::concat(id, " is neither a hinge nor a slider: it has no motor"));
    store_.wake_island(r.a);
    if (r.b != static_world) store_.wake_island(r.b);
  }

  // ---- energy and momentum now --------------------------------------------------------

  /// sum 1/2 m v.v + 1/2 w.L over dynamic bodies now (J).
  [[nodiscard]] T kinetic_energy() const {
    T e = 0;
    for (std::size_t i = 0; i < store_.size(); ++i)
      if (store_.alive(BodyIndex(i)) && store_.records[i].type == BodyType::dynamic)
        e += rigid::kinetic_energy(store_.records[i].mass, store_.states[i]);
    return e;
  }
  /// Gravity's potential energy now, the sum of -m g.x over dynamic bodies (J; zero at the origin).
  [[nodiscard]] T potential_energy() const {
    T e = 0;
    for (std::size_t i = 0; i < store_.size(); ++i)
      if (store_.alive(BodyIndex(i)) && store_.records[i].type == BodyType::dynamic)
        e -= store_.records[i].mass.mass() * settings_.gravity.dot(store_.states[i].x_world);
    return e;
  }

  // ---- the step -----------------------------------------------------------------------

  /// Advances the world by h (s) in the step order of the file comment. Throws InvalidArgument
  /// for h that is not finite and > 0, NumericalError for loads that sum to a non-finite value or
  /// a result that is not finite (naming the body); either way the world is left as it was.
  void step(T h);

  /// What measure_contacts() finds.
  struct Measurement {
    std::size_t contacts = 0;  ///< contacts whose surfaces touch (within the touching margin)
    T max_penetration = 0;     ///< the deepest contact's depth (m), 0 if none
  };
  /// The contacts at the current positions, every pair tested (also sleeping ones): runs the
  /// detector and changes nothing else. The geometric figures the examples report at the end.
  /// Zero without a detector (NoContacts).
  [[nodiscard]] Measurement measure_contacts();
  /// measure_contacts().max_penetration (m).
  [[nodiscard]] T measure_max_penetration() { return measure_contacts().max_penetration; }

 private:
  // The slot of body id; InvalidArgument names an id the world does not have, or a stale one.
  BodyIndex checked(BodyId id) const { return store_.index(id); }

  // Each joint description's model type.
  static BallModel<T> model_of(const BallJoint<T>&);
  static HingeModel<T> model_of(const HingeJoint<T>&);
  static SliderModel<T> model_of(const SliderJoint<T>&);
  static FixedModel<T> model_of(const FixedJoint<T>&);
  static DistanceModel<T> model_of(const DistanceJoint<T>&);

  // Joint id's largest position-row and angle-row violations now (m, rad).
  std::pair<T, T> joint_errors(JointId id) const {
    const JointRecord<T>& r = joints_.joints()[joints_.joints().index(id)];
    const Pose<T> A = store_.pose(r.a), B = r.b == static_world ? Pose<T>{} : store_.pose(r.b);
    JointRow<T> rows[max_joint_rows];
    const int n = std::visit([&](const auto& m) { return m.rows(A, B, rows); }, r.model);
    std::pair<T, T> worst{T(0), T(0)};
    for (int k = 0; k < n; ++k) {
      const T e = rows[k].kind == RowKind::equality ? std::abs(rows[k].error)
                  : rows[k].kind == RowKind::limit  ? std::max(-rows[k].error, T(0))
                                                     : T(0);
      T& w = rows[k].angular ? worst.second : worst.first;
      w = std::max(w, e);
    }
    return worst;
  }

  // Stages 1-9 of the file comment. A throw leaves step() to restore the states. Defined out
  // of the class, in world/step.hpp, as is measure_contacts() (that file says why).
  void advance(T h);

  // f(batch) for every constraint batch, in the order the step solves them.
  template <typename F>
  void for_each_batch(F&& f) {
    f(solve_);
    f(joints_);
  }

  WorldSettings<T> settings_;
  ExecutorRef executor_;  // the serial one unless set_executor()
  I integrator_;
  D detector_;
  T time_ = 0;
  BodyStore<T> store_;
  std::vector<std::pair<BodyIndex, BodyState>> backup_;  // step 0's copy of the moving bodies
  stages::PairFinder<T> pairs_;
  std::vector<Contact<T>> contacts_, found_;       // last step's, this step's
  stages::ContactParts<T> contact_parts_;          // the narrow phase's lists, one a task
  std::vector<BodyIndex> woken_;                     // the bodies stage 1 woke
  stages::SolverBodies<T> solver_bodies_;
  stages::ContactSolve<T> solve_;                    // the contact batch, with its warm-start cache
  stages::JointSolve<T> joints_;                     // the joint batch, with the joints
  stages::FreeFlight<T, I, D> flight_;
  stages::ContinuousCollision<T, I, D> sweep_;
  stages::Sleep<T> sleep_;
  stages::Diagnostics<T> diagnose_;
  std::vector<Impact<T>> impacts_, impacts_scratch_;
  StepDiagnostics<T> diagnostics_{};
};

}  // namespace rigid

#include "rigid/world/body_edits.hpp"
#include "rigid/world/step.hpp"
