// Jolt Physics (5.x, built from its source with DOUBLE_PRECISION=ON: positions in double, the
// rest in float, as Jolt's double build is). One PhysicsSystem at Jolt's defaults (10 velocity
// and 2 position iterations, its sleeping, linear and angular damping 0.05, discrete motion
// quality), stepped once per step with one collision step on JobSystemSingleThreaded: one
// thread, as the other peers run.
//
// Materials: Jolt combines friction as sqrt(mu_a mu_b) and restitution as max(e_a, e_b) by
// default, as rigid does, so every body gets its own material unchanged.
//
// Shapes: spheres (SphereShape), boxes (BoxShape with Jolt's default convex radius of 5 cm, or
// the smallest half extent where that is less) and half-spaces (PlaneShape, 2 km across, static).
// Mass and inertia are rigid's own (MassAndInertiaProvided). Joints and kinematic bodies are
// refused: the scenes this engine runs are the piles, stacks and bounces.
//
// Jolt is not a Debian package. Built from its repository (tag v5.5.0) as the figures of
// benchmarks/RESULTS.md were:
//   cmake -S JoltPhysics/Build -B jolt-build -G Ninja -DCMAKE_BUILD_TYPE=Distribution
//         -DDOUBLE_PRECISION=ON -DTARGET_UNIT_TESTS=OFF -DTARGET_HELLO_WORLD=OFF
//         -DTARGET_PERFORMANCE_TEST=OFF -DTARGET_SAMPLES=OFF -DTARGET_VIEWER=OFF
//         -DPROFILER_IN_DEBUG_AND_RELEASE=OFF -DDEBUG_RENDERER_IN_DEBUG_AND_RELEASE=OFF
//         -DENABLE_ALL_WARNINGS=OFF -DGENERATE_DEBUG_SYMBOLS=OFF
//         -DCMAKE_POSITION_INDEPENDENT_CODE=ON -DCMAKE_INSTALL_PREFIX=<prefix>
//   ninja -C jolt-build install
// then rigid configured with -DRIGID_BENCH_PEERS=ON -DRIGID_BENCH_JOLT=ON
// -DCMAKE_PREFIX_PATH=<prefix>. The two profiler and renderer options matter: Jolt's exported
// target defines JPH_PROFILE_ENABLED for a consumer's Release configuration, which a
// Distribution library does not provide. Jolt's own defaults otherwise (AVX2, FMA, LTO).

#include <Jolt/Jolt.h>

#include <Jolt/Core/Factory.h>
#include <Jolt/Core/JobSystemSingleThreaded.h>
#include <Jolt/Core/TempAllocator.h>
#include <Jolt/Physics/Body/BodyCreationSettings.h>
#include <Jolt/Physics/Collision/Shape/BoxShape.h>
#include <Jolt/Physics/Collision/Shape/PlaneShape.h>
#include <Jolt/Physics/Collision/Shape/SphereShape.h>
#include <Jolt/Physics/PhysicsSystem.h>
#include <Jolt/RegisterTypes.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "peer_engine.hpp"
#include "rigid/error.hpp"

#ifndef JPH_DOUBLE_PRECISION
#error "peer_jolt expects Jolt built with DOUBLE_PRECISION=ON (JPH_DOUBLE_PRECISION)"
#endif

namespace rigid::peers {
namespace {

JPH::Vec3 jf(const Vec3<double>& v) { return {float(v.x()), float(v.y()), float(v.z())}; }
JPH::RVec3 jr(const Vec3<double>& v) { return {v.x(), v.y(), v.z()}; }
Vec3<double> eig(JPH::Vec3Arg v) { return {v.GetX(), v.GetY(), v.GetZ()}; }
Vec3<double> eig(JPH::DVec3Arg v) { return {v.GetX(), v.GetY(), v.GetZ()}; }

// Two object layers, as Jolt's own examples use: static bodies test only against moving ones.
constexpr JPH::ObjectLayer still_layer = 0, moving_layer = 1;

class Layers final : public JPH::BroadPhaseLayerInterface,
                     public JPH::ObjectVsBroadPhaseLayerFilter,
                     public JPH::ObjectLayerPairFilter {
 public:
  [[nodiscard]] JPH::uint GetNumBroadPhaseLayers() const override { return 2; }
  [[nodiscard]] JPH::BroadPhaseLayer GetBroadPhaseLayer(JPH::ObjectLayer layer) const override {
    return JPH::BroadPhaseLayer(JPH::BroadPhaseLayer::Type(layer));
  }
#if defined(JPH_EXTERNAL_PROFILE) || defined(JPH_PROFILE_ENABLED)
  [[nodiscard]] const char* GetBroadPhaseLayerName(JPH::BroadPhaseLayer layer) const override {
    return JPH::BroadPhaseLayer::Type(layer) == still_layer ? "still" : "moving";
  }
#endif
  [[nodiscard]] bool ShouldCollide(JPH::ObjectLayer a, JPH::BroadPhaseLayer b) const override {
    return a == moving_layer || JPH::BroadPhaseLayer::Type(b) == moving_layer;
  }
  [[nodiscard]] bool ShouldCollide(JPH::ObjectLayer a, JPH::ObjectLayer b) const override {
    return a == moving_layer || b == moving_layer;
  }
};

// Jolt's allocator, factory and type registry are process-wide: set up once, before any engine.
void register_jolt_once() {
  [[maybe_unused]] static const bool registered = [] {
    JPH::RegisterDefaultAllocator();
    JPH::Factory::sInstance = new JPH::Factory();
    JPH::RegisterTypes();
    return true;
  }();
}

class JoltEngine final : public PeerEngine {
 public:
  JoltEngine() : jobs_(JPH::cMaxPhysicsJobs) {}

  void build(const PeerScene& scene) override {
    dt_ = scene.dt;
    errors_ = JPH::EPhysicsUpdateError::None;
    ids_.clear();
    // Room for every body and generous pair and contact buffers (a full buffer drops contacts,
    // which warnings() reports).
    const auto n = JPH::uint(scene.bodies.size());
    system_ = std::make_unique<JPH::PhysicsSystem>();
    system_->Init(n + 16, 0, std::max(JPH::uint(65536), 16 * n), std::max(JPH::uint(65536), 16 * n), layers_, layers_, layers_);
    system_->SetGravity(jf(scene.gravity));
    if (!scene.joints.empty()) throw InvalidArgument("jolt: joints are not translated");
    JPH::BodyInterface& bodies = system_->GetBodyInterfaceNoLock();
    for (const BodyDesc<double>& d : scene.bodies) ids_.push_back(add(bodies, d, scene.sleeping));
    system_->OptimizeBroadPhase();
  }

  void step() override { errors_ |= system_->Update(float(dt_), 1, &temp_, &jobs_); }

  [[nodiscard]] BodyMotion motion(std::size_t i) const override {
    const JPH::BodyInterface& bodies = system_->GetBodyInterfaceNoLock();
    const JPH::BodyID id = ids_.at(i);
    BodyMotion m;
    m.x = eig(bodies.GetCenterOfMassPosition(id));
    const JPH::Quat q = bodies.GetRotation(id);
    m.R = Eigen::Quaterniond(q.GetW(), q.GetX(), q.GetY(), q.GetZ()).toRotationMatrix();
    m.v = eig(bodies.GetLinearVelocity(id));
    m.w = eig(bodies.GetAngularVelocity(id));
    return m;
  }

  [[nodiscard]] std::string warnings() const override {
    std::string w;
    using E = JPH::EPhysicsUpdateError;
    if ((errors_ & E::ManifoldCacheFull) != E::None) w += "manifold cache full (contacts ignored); ";
    if ((errors_ & E::BodyPairCacheFull) != E::None) w += "body pair cache full (contacts ignored); ";
    if ((errors_ & E::ContactConstraintsFull) != E::None) w += "contact constraint buffer full (contacts ignored); ";
    return w;
  }

 private:
  static JPH::BodyID add(JPH::BodyInterface& bodies, const BodyDesc<double>& d, bool sleeping) {
    if (!d.shape) throw InvalidArgument("jolt: every body needs a shape");
    JPH::ShapeRefC shape;
    if (const auto* s = std::get_if<Sphere<double>>(&*d.shape)) {
      shape = new JPH::SphereShape(float(s->radius));
    } else if (const auto* b = std::get_if<Box<double>>(&*d.shape)) {
      const JPH::Vec3 half = jf(b->half_extents());
      shape = new JPH::BoxShape(half, std::min(JPH::cDefaultConvexRadius, half.ReduceMin()));
    } else if (const auto* h = std::get_if<HalfSpace<double>>(&*d.shape)) {
      if (d.type == BodyType::dynamic) throw InvalidArgument("jolt: a half-space must be static");
      // Jolt's plane: n . x + c = 0; rigid's boundary: n . x = offset.
      shape = new JPH::PlaneShape(JPH::Plane(jf(h->normal), float(-h->offset)));
    } else {
      throw InvalidArgument("jolt: only spheres, boxes and half-spaces are translated");
    }
    if (d.type == BodyType::kinematic) throw InvalidArgument("jolt: kinematic bodies are not translated");
    const bool dynamic = d.type == BodyType::dynamic;
    const Eigen::Quaterniond q(d.orientation);
    JPH::BodyCreationSettings settings(shape, jr(d.position), JPH::Quat(float(q.x()), float(q.y()), float(q.z()), float(q.w())).Normalized(),
                                       dynamic ? JPH::EMotionType::Dynamic : JPH::EMotionType::Static,
                                       dynamic ? moving_layer : still_layer);
    settings.mFriction = float(d.material.friction);
    settings.mRestitution = float(d.material.restitution);
    if (dynamic) {
      settings.mOverrideMassProperties = JPH::EOverrideMassProperties::MassAndInertiaProvided;
      settings.mMassPropertiesOverride.mMass = float(d.mass->mass());
      const Mat3<double> I = d.mass->I_body();
      JPH::Mat44 inertia = JPH::Mat44::sIdentity();
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) inertia(JPH::uint(r), JPH::uint(c)) = float(I(r, c));
      settings.mMassPropertiesOverride.mInertia = inertia;
      settings.mLinearVelocity = jf(d.velocity);
      settings.mAngularVelocity = jf(d.angular_velocity_world + d.orientation * d.angular_velocity_body);
      settings.mAllowSleeping = sleeping;
    }
    const JPH::BodyID id = bodies.CreateAndAddBody(settings, dynamic ? JPH::EActivation::Activate : JPH::EActivation::DontActivate);
    if (id.IsInvalid()) throw InvalidArgument("jolt: could not create a body (the body limit)");
    return id;
  }

  // Registered before the members below use Jolt's allocator.
  [[maybe_unused]] bool registered_ = (register_jolt_once(), true);
  Layers layers_;
  // The step's scratch, Jolt's bump allocator, which aborts when full: 1 GiB of address space
  // (pages are committed as they are used), enough for the 27 000-body piles.
  JPH::TempAllocatorImpl temp_{JPH::uint(1) << 30};
  JPH::JobSystemSingleThreaded jobs_;
  std::unique_ptr<JPH::PhysicsSystem> system_;
  std::vector<JPH::BodyID> ids_;
  JPH::EPhysicsUpdateError errors_ = JPH::EPhysicsUpdateError::None;
  double dt_ = 1.0 / 240.0;
};

}  // namespace

PeerDescription describe_peer() {
  return {"jolt",
          std::to_string(JPH_VERSION_MAJOR) + "." + std::to_string(JPH_VERSION_MINOR) + "." + std::to_string(JPH_VERSION_PATCH),
          {"default"},
          "positions double, the rest float (JPH_DOUBLE_PRECISION)"};
}

std::unique_ptr<PeerEngine> make_peer_engine(const std::string&) { return std::make_unique<JoltEngine>(); }

std::string variant_settings(const std::string&) {
  return "PhysicsSystem at its defaults (10 velocity, 2 position iterations, sleeping, damping 0.05), "
         "one collision step a step, JobSystemSingleThreaded";
}

}  // namespace rigid::peers
