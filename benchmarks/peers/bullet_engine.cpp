// Bullet (libbullet-dev 3.24, the float64 build: BT_USE_DOUBLE_PRECISION, btScalar = double).
// One btDiscreteDynamicsWorld with the default dbvt broad phase and sequential-impulse solver
// (10 iterations, split impulse on: Bullet's defaults), fixed steps (stepSimulation(dt, 0): no
// sub-stepping, no interpolation). Every body has Bullet's implicit gyroscopic force
// (BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY, "the most stable" per btRigidBody.h; also Bullet's
// default since 2.83).
//
// Materials: Bullet multiplies the two bodies' friction and restitution at a contact
// (btManifoldResult::calculateCombinedFriction / Restitution); rigid takes sqrt(mu_a mu_b) and
// max(e_a, e_b). Each body gets friction sqrt(mu) and the static ground friction sqrt(mu) as well,
// so every pair in the scenes (all of one friction) sees mu; restitution goes on the dynamic body
// with the ground at 1, so that the product is the scene's e.
//
// Joints: btHingeConstraint and btPoint2PointConstraint (ball) at Bullet's defaults (the same
// sequential-impulse solver and its ERP), added with collisions between the two bodies off.
// Bullet has no rigid distance constraint (a rod between two points): such a scene is refused.

#include <btBulletDynamicsCommon.h>

#include <cmath>

#include "peer_engine.hpp"
#include "rigid/error.hpp"

#ifndef BT_USE_DOUBLE_PRECISION
#error "peer_bullet expects Bullet's double-precision build (pkg-config bullet-float64)"
#endif

namespace rigid::peers {
namespace {

btVector3 bt(const Vec3<double>& v) { return {v.x(), v.y(), v.z()}; }
Vec3<double> eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

class BulletEngine final : public PeerEngine {
 public:
  BulletEngine()
      : dispatcher_(&configuration_), world_(&dispatcher_, &broadphase_, &solver_, &configuration_) {}
  ~BulletEngine() override { clear(); }
  BulletEngine(const BulletEngine&) = delete;
  BulletEngine& operator=(const BulletEngine&) = delete;

  void build(const PeerScene& scene) override {
    clear();
    dt_ = scene.dt;
    world_.setGravity(bt(scene.gravity));
    for (const BodyDesc<double>& d : scene.bodies) add(d, scene.sleeping);
    for (const PeerJoint& j : scene.joints) add(j);
  }

  void step() override { world_.stepSimulation(btScalar(dt_), 0); }

  [[nodiscard]] BodyMotion motion(std::size_t i) const override {
    const btRigidBody* b = bodies_.at(i);
    const btTransform& t = b->getWorldTransform();
    BodyMotion m;
    m.x = eig(t.getOrigin());
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m.R(r, c) = t.getBasis()[r][c];
    m.v = eig(b->getLinearVelocity());
    m.w = eig(b->getAngularVelocity());
    return m;
  }

 private:
  void add(const BodyDesc<double>& d, bool sleeping) {
    if (!d.shape) throw InvalidArgument("bullet: every body needs a shape");
    btCollisionShape* shape = nullptr;
    bool ground = false;
    if (const auto* s = std::get_if<Sphere<double>>(&*d.shape)) {
      shape = new btSphereShape(s->radius);
    } else if (const auto* b = std::get_if<Box<double>>(&*d.shape)) {
      shape = new btBoxShape(bt(b->half_extents()));
    } else if (const auto* c = std::get_if<Capsule<double>>(&*d.shape)) {
      shape = new btCapsuleShapeZ(c->radius, c->cylinder_height);  // rigid's capsules lie along body z
    } else if (const auto* h = std::get_if<HalfSpace<double>>(&*d.shape)) {
      shape = new btStaticPlaneShape(bt(h->normal), h->offset);
      ground = true;
    } else {
      throw InvalidArgument("bullet: only spheres, boxes, capsules and half-spaces are translated");
    }
    shapes_.push_back(shape);
    const bool dynamic = d.type == BodyType::dynamic;
    const double mass = dynamic ? d.mass->mass() : 0.0;
    // rigid's own inertia (a solid box's is Bullet's calculateLocalInertia as well).
    const btVector3 inertia = dynamic ? bt(d.mass->I_body().diagonal()) : btVector3(0, 0, 0);
    btMatrix3x3 basis(d.orientation(0, 0), d.orientation(0, 1), d.orientation(0, 2), d.orientation(1, 0),
                      d.orientation(1, 1), d.orientation(1, 2), d.orientation(2, 0), d.orientation(2, 1),
                      d.orientation(2, 2));
    btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape, inertia);
    info.m_startWorldTransform = btTransform(basis, bt(d.position));
    info.m_friction = std::sqrt(d.material.friction);
    info.m_restitution = ground ? 1.0 : d.material.restitution;
    auto* body = new btRigidBody(info);
    body->setFlags(body->getFlags() | BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
    if (dynamic) {
      body->setLinearVelocity(bt(d.velocity));
      body->setAngularVelocity(bt(d.angular_velocity_world));
      if (!sleeping) body->setActivationState(DISABLE_DEACTIVATION);
    }
    world_.addRigidBody(body);
    bodies_.push_back(body);
  }

  void add(const PeerJoint& j) {
    btRigidBody& a = *bodies_.at(j.body_a);
    btTypedConstraint* c = nullptr;
    switch (j.kind) {
      case PeerJointKind::hinge:
        c = j.body_b ? new btHingeConstraint(a, *bodies_.at(*j.body_b), bt(j.anchor_a), bt(j.anchor_b), bt(j.axis_a), bt(j.axis_b))
                     : new btHingeConstraint(a, bt(j.anchor_a), bt(j.axis_a));
        break;
      case PeerJointKind::ball:
        c = j.body_b ? new btPoint2PointConstraint(a, *bodies_.at(*j.body_b), bt(j.anchor_a), bt(j.anchor_b))
                     : new btPoint2PointConstraint(a, bt(j.anchor_a));
        break;
      case PeerJointKind::distance:
        throw InvalidArgument("bullet: has no rigid distance joint (btPoint2PointConstraint is a ball joint)");
    }
    constraints_.push_back(c);
    world_.addConstraint(c, /*disableCollisionsBetweenLinkedBodies=*/true);
  }

  void clear() {
    for (btTypedConstraint* c : constraints_) {
      world_.removeConstraint(c);
      delete c;
    }
    constraints_.clear();
    for (btRigidBody* b : bodies_) {
      world_.removeRigidBody(b);
      delete b;
    }
    for (btCollisionShape* s : shapes_) delete s;
    bodies_.clear();
    shapes_.clear();
    // A fresh broad phase cache and solver state for the next scene.
    broadphase_.resetPool(&dispatcher_);
    solver_.reset();
  }

  btDefaultCollisionConfiguration configuration_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_;
  std::vector<btRigidBody*> bodies_;
  std::vector<btCollisionShape*> shapes_;
  std::vector<btTypedConstraint*> constraints_;
  double dt_ = 1.0 / 240.0;
};

}  // namespace

PeerDescription describe_peer() {
  return {"bullet", "3.24 (btGetVersion " + std::to_string(btGetVersion()) + ")", {"default"},
          "double (BT_USE_DOUBLE_PRECISION, libBullet*-float64)"};
}

std::unique_ptr<PeerEngine> make_peer_engine(const std::string&) { return std::make_unique<BulletEngine>(); }

std::string variant_settings(const std::string&) {
  return "btDiscreteDynamicsWorld, dbvt broad phase, sequential impulses (10 iterations, split impulse), "
         "implicit gyroscopic force (body), fixed step; btHingeConstraint, btPoint2PointConstraint at their defaults";
}

}  // namespace rigid::peers
