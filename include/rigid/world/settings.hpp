#pragma once
/// @file
/// What a World is built with (WorldSettings, validated by require_valid) and what a step
/// reports (StepDiagnostics, Impact). Eigen only: the settings of a world without collision
/// need no FCL.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

#include "rigid/collision/contact.hpp"
#include "rigid/world/body_id.hpp"
#include "rigid/error.hpp"
#include "rigid/math/types.hpp"
#include "rigid/response/contact_solver.hpp"
#include "rigid/world/stage_times.hpp"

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
  /// Not covered here: impacts between two MOVING bodies (continuous_collision below, for swept
  /// bodies; otherwise the contact solver at the start of the next step); a second impact of the same pair within the step after a bounce (left to the
  /// next step's contacts); and bodies already in contact at the step's start.
  bool exact_toi = true;
  int max_impacts_per_step = 8;  ///< exact-time impacts of one body within one step, at most
  /// Continuous collision between moving bodies (the swept bodies of Box2D v3's bullets and
  /// Jolt's linear-cast motion quality; stages/continuous_collision.hpp). A body swept this step
  /// (one whose motion over the step, a point at its bounding radius included, exceeds
  /// continuous_fraction of its thickness, or a BodyDesc::bullet) is tested from its pose at the
  /// step's start to its pose at the end against every other body moving over the same step
  /// (sleeping ones standing still; fixed ones are exact_toi's), unless the contact solver held
  /// the pair this step: the first time the two touch, by conservative
  /// advancement along both motions, is the impact; the collision impulse is applied there with
  /// the pair's restitution and friction and both bodies take the rest of the step from it. At
  /// most one such impact per swept body per step (the earliest impacts first, each body in at
  /// most one). A moving pair with a swept body gets no speculative point that approaches faster
  /// than the restitution threshold: its impact is resolved at its time instead (exact_toi does
  /// the same against fixed bodies for a body in free flight). Not swept: a triangle mesh (on
  /// either side of the pair). A body that had an exact-time impact earlier in the step is swept
  /// along the chord between its two poses, not along its broken path.
  bool continuous_collision = true;
  T continuous_fraction = T(0.5);  ///< of a body's thickness (shapes.hpp inner_radius) it may move in a step unswept
  /// Sleeping (Box2D: b2_linearSleepTolerance, b2_angularSleepTolerance, b2_timeToSleep).
  bool sleeping = true;  ///< bodies slower than the speeds below for time_to_sleep fall asleep until woken
  /// Keep each stage's wall time of the last step in StepDiagnostics::stage_seconds (a profile
  /// of the step at some 40 ns a stage; off: nothing is timed).
  bool time_stages = false;
  T sleep_linear_speed = T(0.01);   ///< m/s
  T sleep_angular_speed = T(0.035);  ///< rad/s (2 degrees/s)
  T time_to_sleep = T(0.5);         ///< s
  T sleep_max_penetration = T(1e-4);  ///< m: a body deeper than this in a contact stays awake
                                      ///< (the position projection is still removing it)
  /// The joints' projection onto their position constraints (stages/solve_joints.hpp): Newton
  /// iterations at most, and the violation (m, rad) at which it stops.
  int joint_projection_iterations = 8;
  T joint_tolerance = std::max(T(1e-12), T(64) * std::numeric_limits<T>::epsilon());  ///< m or rad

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
  std::size_t joints = 0;           ///< joints solved in the step (those with an awake body)
  T max_joint_error{};              ///< largest violation of a joint's position constraint after the step (m)
  T max_joint_angle_error{};        ///< largest violation of a joint's angle constraint after the step (rad)
  StageTimes stage_seconds{};       ///< wall time of each stage (world/stage_times.hpp; zero unless time_stages)
  /// kinetic_energy + potential_energy (J).
  [[nodiscard]] T total_energy() const { return kinetic_energy + potential_energy; }
};

/// One exact-time impact (settings.exact_toi against a fixed body, settings.continuous_collision
/// between moving ones).
template <Scalar T>
struct Impact {
  BodyId body{};       ///< the body in free flight (exact_toi), or the swept one (continuous_collision)
  BodyId other{};      ///< the body it hit: fixed (exact_toi), or any other (continuous_collision)
  T time{};            ///< world time of the impact (s)
  T normal_speed{};    ///< m/s: -v_rel- (> 0), the approach speed along the normal
};

/// Throws InvalidArgument naming the first setting out of its range: a negative count or
/// length, a length that is not finite, baumgarte outside [0, 1], cylinder_rim_points outside
/// [3, 32], or non-finite gravity.
template <Scalar T>
void require_valid(const WorldSettings<T>& s) {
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
  count(v.colouring_min_manifolds, "colouring_min_manifolds");
  count(s.max_impacts_per_step, "max_impacts_per_step");
  count(s.joint_projection_iterations, "joint_projection_iterations");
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
  length(s.joint_tolerance, "joint_tolerance");
  length(s.continuous_fraction, "continuous_fraction");
  if (!(v.baumgarte >= T(0) && v.baumgarte <= T(1)))
    throw InvalidArgument(detail::concat("baumgarte must be in [0, 1], got ", v.baumgarte));
}

}  // namespace rigid
