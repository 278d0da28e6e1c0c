// ODE (libode-dev 0.16, built with dDOUBLE). Every body with ODE's gyroscopic term on
// (dBodySetGyroscopicMode) and the finite rotation mode (dBodySetFiniteRotationMode 1: the
// orientation is advanced by the exact rotation for the step's angular velocity, which the ODE
// manual recommends for fast-spinning bodies). Two variants:
//   step       dWorldStep: the direct (Dantzig LCP) solver, ODE's accurate one; its cost is cubic
//              in the constraints of an island, so it is for small scenes
//   quickstep  dWorldQuickStep: successive over-relaxation, 20 iterations (ODE's default), the
//              one ODE recommends for large scenes (the piles)
// Contacts: up to 4 points a pair (dCollide), a hash space, friction by dContactApprox1 (the
// friction pyramid scaled by the normal force, the closest ODE has to Coulomb's law) with
// mu = sqrt(mu_a mu_b) and restitution max(e_a, e_b) above 0.1 m/s (rigid's combine rule and
// restitution threshold); ERP and CFM at ODE's defaults (0.2 and 1e-10 in double).
// Joints: dJointCreateHinge, dJointCreateBall and dJointCreateDBall (a rigid rod between two
// points: the distance joint) at the same ERP and CFM; jointed bodies do not collide.

#include <ode/ode.h>

#include <algorithm>
#include <cmath>

#include "peer_engine.hpp"
#include "rigid/error.hpp"

namespace rigid::peers {
namespace {

constexpr int max_contacts_per_pair = 4;

// dInitODE2 / dCloseODE once per process.
struct OdeLibrary {
  OdeLibrary() { dInitODE2(0); }
  ~OdeLibrary() { dCloseODE(); }
  OdeLibrary(const OdeLibrary&) = delete;
  OdeLibrary& operator=(const OdeLibrary&) = delete;
};

class OdeEngine final : public PeerEngine {
 public:
  explicit OdeEngine(bool quick) : quick_(quick) {
    static OdeLibrary library;
  }
  ~OdeEngine() override { clear(); }
  OdeEngine(const OdeEngine&) = delete;
  OdeEngine& operator=(const OdeEngine&) = delete;

  void build(const PeerScene& scene) override {
    clear();
    dt_ = scene.dt;
    world_ = dWorldCreate();
    space_ = dHashSpaceCreate(nullptr);
    contacts_ = dJointGroupCreate(0);
    dWorldSetGravity(world_, scene.gravity.x(), scene.gravity.y(), scene.gravity.z());
    dWorldSetAutoDisableFlag(world_, scene.sleeping ? 1 : 0);
    materials_.clear();
    bodies_.clear();
    for (const BodyDesc<double>& d : scene.bodies) add(d);
    for (const PeerJoint& j : scene.joints) add(j);
  }

  void step() override {
    dSpaceCollide(space_, this, &OdeEngine::near_callback);
    if (quick_) dWorldQuickStep(world_, dt_);
    else dWorldStep(world_, dt_);
    dJointGroupEmpty(contacts_);
  }

  [[nodiscard]] BodyMotion motion(std::size_t i) const override {
    const dBodyID b = bodies_.at(i);
    BodyMotion m;
    if (!b) {  // static
      m.x.setZero();
      m.R.setIdentity();
      m.v.setZero();
      m.w.setZero();
      return m;
    }
    const dReal* p = dBodyGetPosition(b);
    const dReal* r = dBodyGetRotation(b);  // row-major 3x4
    const dReal* v = dBodyGetLinearVel(b);
    const dReal* w = dBodyGetAngularVel(b);
    m.x = Vec3<double>(p[0], p[1], p[2]);
    for (int row = 0; row < 3; ++row)
      for (int c = 0; c < 3; ++c) m.R(row, c) = r[4 * row + c];
    m.v = Vec3<double>(v[0], v[1], v[2]);
    m.w = Vec3<double>(w[0], w[1], w[2]);
    return m;
  }

 private:
  void add(const BodyDesc<double>& d) {
    if (!d.shape) throw InvalidArgument("ode: every body needs a shape");
    const std::size_t index = bodies_.size();
    materials_.push_back(d.material);
    dGeomID geom = nullptr;
    dMass mass;
    if (const auto* s = std::get_if<Sphere<double>>(&*d.shape)) {
      geom = dCreateSphere(space_, s->radius);
    } else if (const auto* b = std::get_if<Box<double>>(&*d.shape)) {
      geom = dCreateBox(space_, b->sides.x(), b->sides.y(), b->sides.z());
    } else if (const auto* c = std::get_if<Capsule<double>>(&*d.shape)) {
      geom = dCreateCapsule(space_, c->radius, c->cylinder_height);  // along body z, as rigid's
    } else if (const auto* h = std::get_if<HalfSpace<double>>(&*d.shape)) {
      geom = dCreatePlane(space_, h->normal.x(), h->normal.y(), h->normal.z(), h->offset);
    } else {
      throw InvalidArgument("ode: only spheres, boxes, capsules and half-spaces are translated");
    }
    dGeomSetData(geom, reinterpret_cast<void*>(index));
    if (d.type != BodyType::dynamic) {
      bodies_.push_back(nullptr);
      return;
    }
    const dBodyID body = dBodyCreate(world_);
    // rigid's mass properties, given directly: mass, centre at the origin, I_body.
    const Mat3<double>& I = d.mass->I_body();
    dMassSetParameters(&mass, d.mass->mass(), 0, 0, 0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
    dBodySetMass(body, &mass);
    dBodySetPosition(body, d.position.x(), d.position.y(), d.position.z());
    dMatrix3 R;
    for (int row = 0; row < 3; ++row) {
      for (int c = 0; c < 3; ++c) R[4 * row + c] = d.orientation(row, c);
      R[4 * row + 3] = 0;
    }
    dBodySetRotation(body, R);
    dBodySetLinearVel(body, d.velocity.x(), d.velocity.y(), d.velocity.z());
    dBodySetAngularVel(body, d.angular_velocity_world.x(), d.angular_velocity_world.y(), d.angular_velocity_world.z());
    dBodySetGyroscopicMode(body, 1);
    dBodySetFiniteRotationMode(body, 1);
    dGeomSetBody(geom, body);
    bodies_.push_back(body);
  }

  // ODE takes anchors and axes in the world frame, at the bodies' current poses.
  void add(const PeerJoint& j) {
    const dBodyID a = bodies_.at(j.body_a);
    const dBodyID b = j.body_b ? bodies_.at(*j.body_b) : nullptr;
    if (!a || (j.body_b && !b)) throw InvalidArgument("ode: a joint's bodies must be dynamic");
    const auto world_point = [](dBodyID body, const Vec3<double>& p) {
      if (!body) return p;
      dVector3 out;
      dBodyGetRelPointPos(body, p.x(), p.y(), p.z(), out);
      return Vec3<double>(out[0], out[1], out[2]);
    };
    const Vec3<double> pa = world_point(a, j.anchor_a), pb = world_point(b, j.anchor_b);
    dJointID joint = nullptr;
    switch (j.kind) {
      case PeerJointKind::hinge: {
        joint = dJointCreateHinge(world_, nullptr);
        dJointAttach(joint, a, b);
        dVector3 axis;
        dBodyVectorToWorld(a, j.axis_a.x(), j.axis_a.y(), j.axis_a.z(), axis);
        dJointSetHingeAnchor(joint, pa.x(), pa.y(), pa.z());
        dJointSetHingeAxis(joint, axis[0], axis[1], axis[2]);
        break;
      }
      case PeerJointKind::ball:
        joint = dJointCreateBall(world_, nullptr);
        dJointAttach(joint, a, b);
        dJointSetBallAnchor(joint, pa.x(), pa.y(), pa.z());
        break;
      case PeerJointKind::distance:
        joint = dJointCreateDBall(world_, nullptr);
        dJointAttach(joint, a, b);
        dJointSetDBallAnchor1(joint, pa.x(), pa.y(), pa.z());
        dJointSetDBallAnchor2(joint, pb.x(), pb.y(), pb.z());
        dJointSetDBallDistance(joint, j.length);
        break;
    }
  }

  static void near_callback(void* data, dGeomID a, dGeomID b) {
    auto* self = static_cast<OdeEngine*>(data);
    const dBodyID ba = dGeomGetBody(a), bb = dGeomGetBody(b);
    if (!ba && !bb) return;
    if (ba && bb && dAreConnectedExcluding(ba, bb, dJointTypeContact)) return;
    dContactGeom found[max_contacts_per_pair];
    const int n = dCollide(a, b, max_contacts_per_pair, found, sizeof(dContactGeom));
    if (n == 0) return;
    const auto& ma = self->materials_[reinterpret_cast<std::size_t>(dGeomGetData(a))];
    const auto& mb = self->materials_[reinterpret_cast<std::size_t>(dGeomGetData(b))];
    const double e = std::max(ma.restitution, mb.restitution);
    for (int i = 0; i < n; ++i) {
      dContact c{};
      c.surface.mode = dContactApprox1 | (e > 0 ? dContactBounce : 0);
      c.surface.mu = std::sqrt(ma.friction * mb.friction);
      c.surface.bounce = e;
      c.surface.bounce_vel = 0.1;
      c.geom = found[i];
      const dJointID j = dJointCreateContact(self->world_, self->contacts_, &c);
      dJointAttach(j, ba, bb);
    }
  }

  void clear() {
    if (contacts_) dJointGroupDestroy(contacts_);
    if (space_) dSpaceDestroy(space_);  // destroys its geoms
    if (world_) dWorldDestroy(world_);  // and its bodies
    contacts_ = nullptr;
    space_ = nullptr;
    world_ = nullptr;
  }

  bool quick_;
  double dt_ = 1.0 / 240.0;
  dWorldID world_ = nullptr;
  dSpaceID space_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  std::vector<dBodyID> bodies_;
  std::vector<Material<double>> materials_;
};

}  // namespace

PeerDescription describe_peer() {
  const char* precision = dCheckConfiguration("ODE_double_precision") ? "double (dDOUBLE)" : "single (dSINGLE)";
  return {"ode", "0.16 (libode-dev 0.16.2)", {"step", "quickstep"}, precision};
}

std::unique_ptr<PeerEngine> make_peer_engine(const std::string& variant) {
  return std::make_unique<OdeEngine>(variant == "quickstep");
}

std::string variant_settings(const std::string& variant) {
  return std::string(variant == "quickstep" ? "dWorldQuickStep (20 SOR iterations)" : "dWorldStep (direct LCP)") +
         ", gyroscopic mode, finite rotation mode, dContactApprox1, ERP 0.2, CFM 1e-10; "
         "hinge, ball and DBall joints";
}

}  // namespace rigid::peers
