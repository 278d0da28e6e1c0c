// MuJoCo (libmujoco-dev 2.2.2, mjtNum = double). The scene becomes one MJCF model (compiled
// from memory through a virtual file system), each dynamic body a free joint with rigid's
// mass and principal moments given as <inertial>; mj_step advances it. Variants are MuJoCo's
// three integrators (mjOption.integrator): euler (semi-implicit Euler, MuJoCo's default), rk4
// (classic Runge-Kutta) and implicit (implicit in velocity, 2.2's name for it).
//
// Contacts are MuJoCo's soft constraints with its default Newton solver, elliptic friction
// cones (MuJoCo's documentation: closer to Coulomb's law than its default pyramidal ones) and
// solref (0.02 s, damping ratio 1): critically damped, so e = 0. A restitution e > 0 has no
// direct setting; it is mapped to the damping ratio of the contact's spring-damper,
// zeta = -ln e / sqrt(pi^2 + ln^2 e), the ratio whose free oscillation loses the fraction e of
// its speed in one half-period (a damped harmonic oscillator, e = exp(-zeta pi / sqrt(1 - zeta^2))).
// Friction: MuJoCo takes the larger of the two geoms' coefficients; the scenes use one value.
//
// Joints are MuJoCo's own: reduced coordinates of a kinematic tree (a hinge is one angle, a ball
// a quaternion), so they hold by construction; a body and its parent do not collide (MuJoCo's
// default). MuJoCo 2.2 has no rod between two points as a joint: distance joints are refused.

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>

#include "peer_engine.hpp"
#include "rigid/error.hpp"

namespace rigid::peers {
namespace {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// MuJoCo prints its warnings (unstable simulation, full buffers) on stdout, where the JSON
// goes; they go to stderr instead, and warnings() reports them in the JSON.
void warn_on_stderr(const char* message) { std::fprintf(stderr, "mujoco: %s\n", message); }

double damping_ratio_for(double restitution) {
  if (restitution <= 0) return 1.0;
  const double l = std::log(restitution);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

// MuJoCo 2.2 pre-allocates its contact buffer (nconmax, default 100) and its constraint rows
// (njmax; 3 a contact with an elliptic cone and condim 3) and drops what does not fit, which
// lets bodies fall through the ground. It sizes its whole mjData arena by them, and with the
// 6 000 degrees of freedom of a 1 000-body pile mj_makeData fails above about njmax = 8 500
// (measured here): 8 400 rows, 2 800 contacts, is the most it can be given. The 1 000-sphere
// pile needs about that many; the box pile (up to 4 contacts per face) needs more. Overflows
// are reported (engine_warnings), never hidden.
int contact_capacity(const PeerScene& scene) { return std::min(8 * int(scene.bodies.size()) + 100, 2800); }
constexpr int rows_per_contact = 3;

class MujocoEngine final : public PeerEngine {
 public:
  explicit MujocoEngine(int integrator) : integrator_(integrator) { mju_user_warning = warn_on_stderr; }

  void build(const PeerScene& scene) override {
    const std::size_t n = scene.bodies.size();
    // MuJoCo's joints make a kinematic tree: a jointed body is a child of its joint's body b (of
    // the world for the static world or a fixed body b), its joint given in its own frame.
    joint_of_.assign(n, std::nullopt);
    children_.assign(n, {});
    for (std::size_t k = 0; k < scene.joints.size(); ++k) {
      const PeerJoint& j = scene.joints[k];
      if (j.kind == PeerJointKind::distance)
        throw InvalidArgument("mujoco: a distance joint (a rod between two points) has no joint of MuJoCo's tree");
      if (scene.bodies.at(j.body_a).type != BodyType::dynamic) throw InvalidArgument("mujoco: a joint's body a must be dynamic");
      if (joint_of_[j.body_a])
        throw InvalidArgument("mujoco: a body held by two joints is not a tree (it would need MuJoCo's equality constraints)");
      joint_of_[j.body_a] = k;
    }
    for (std::size_t i = 0; i < n; ++i)
      if (joint_of_[i] && (scene.bodies[i].velocity.norm() > 0 || scene.bodies[i].angular_velocity_world.norm() > 0))
        throw InvalidArgument("mujoco: a jointed body must start at rest here (its velocity is not translated)");
    std::vector<std::size_t> roots;
    for (std::size_t i = 0; i < n; ++i) {
      const auto parent = parent_of(scene, i);
      if (parent) children_[*parent].push_back(i);
      else roots.push_back(i);
    }
    std::ostringstream xml;
    xml.precision(17);
    const char* integrator = integrator_ == mjINT_RK4 ? "RK4" : integrator_ == mjINT_IMPLICIT ? "implicit" : "Euler";
    xml << "<mujoco model=\"rigid_peer\">\n<option timestep=\"" << scene.dt << "\" integrator=\"" << integrator
        << "\" cone=\"elliptic\" gravity=\"" << scene.gravity.x() << ' ' << scene.gravity.y() << ' ' << scene.gravity.z() << "\"/>\n"
        << "<size nconmax=\"" << contact_capacity(scene) << "\" njmax=\"" << rows_per_contact * contact_capacity(scene) << "\"/>\n"
        << "<worldbody>\n";
    body_of_.assign(n, -1);
    int next_body = 1;  // 0 is the world
    std::size_t emitted = 0;
    for (const std::size_t i : roots) emit(scene, i, xml, next_body, emitted);
    if (emitted != n) throw InvalidArgument("mujoco: the joints make a loop, which MuJoCo's kinematic tree cannot hold");
    xml << "</worldbody>\n</mujoco>\n";
    compile(xml.str());
    // Initial velocities: a free joint's qvel is the world linear velocity, then the angular
    // velocity in the body frame. A jointed body starts at rest (its joint's qvel is zero).
    for (std::size_t i = 0; i < n; ++i) {
      if (body_of_[i] < 0 || joint_of_[i]) continue;
      const BodyDesc<double>& d = scene.bodies[i];
      const int dof = model_->jnt_dofadr[model_->body_jntadr[body_of_[i]]];
      const Vec3<double> w_body = d.orientation.transpose() * d.angular_velocity_world;
      for (int k = 0; k < 3; ++k) {
        data_->qvel[dof + k] = d.velocity[k];
        data_->qvel[dof + 3 + k] = w_body[k];
      }
    }
    mj_forward(model_.get(), data_.get());
  }

  void step() override {
    mj_step(model_.get(), data_.get());
    poses_stale_ = true;
  }

  [[nodiscard]] std::string warnings() const override {
    std::string out;
    if (data_->warning[mjWARN_CONTACTFULL].number > 0)
      out += "contact buffer full " + std::to_string(data_->warning[mjWARN_CONTACTFULL].number) + " times (nconmax " +
             std::to_string(model_->nconmax) + "); ";
    if (data_->warning[mjWARN_CNSTRFULL].number > 0)
      out += "constraint buffer full " + std::to_string(data_->warning[mjWARN_CNSTRFULL].number) + " times (njmax " +
             std::to_string(model_->njmax) + "); ";
    if (data_->warning[mjWARN_BADQACC].number > 0) out += "bad qacc (simulation reset); ";
    return out;
  }

  [[nodiscard]] BodyMotion motion(std::size_t i) const override {
    BodyMotion m;
    const int b = body_of_.at(i);
    if (b < 0) {
      m.x.setZero();
      m.R.setIdentity();
      m.v.setZero();
      m.w.setZero();
      return m;
    }
    if (joint_of_.at(i)) {
      // A jointed body's pose is derived from the joint angles: MuJoCo's forward kinematics at
      // the current qpos (computed here, outside the timed step; mj_step recomputes them itself).
      if (poses_stale_) {
        mj_kinematics(model_.get(), data_.get());
        mj_comPos(model_.get(), data_.get());
        mj_comVel(model_.get(), data_.get());
        poses_stale_ = false;
      }
      m.x = Vec3<double>(data_->xpos[3 * b], data_->xpos[3 * b + 1], data_->xpos[3 * b + 2]);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) m.R(r, c) = data_->xmat[9 * b + 3 * r + c];
      mjtNum velocity[6];  // angular, then linear, at the body's origin (its centre), world frame
      mj_objectVelocity(model_.get(), data_.get(), mjOBJ_BODY, b, velocity, 0);
      m.w = Vec3<double>(velocity[0], velocity[1], velocity[2]);
      m.v = Vec3<double>(velocity[3], velocity[4], velocity[5]);
      return m;
    }
    // qpos of a free joint: position, then the quaternion (w, x, y, z); exact state, not the
    // derived xpos / xmat of the last forward pass.
    const int adr = model_->jnt_qposadr[model_->body_jntadr[b]];
    const mjtNum* q = data_->qpos + adr;
    m.x = Vec3<double>(q[0], q[1], q[2]);
    m.R = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized().toRotationMatrix();
    const int dof = model_->jnt_dofadr[model_->body_jntadr[b]];
    const mjtNum* v = data_->qvel + dof;
    m.v = Vec3<double>(v[0], v[1], v[2]);
    m.w = m.R * Vec3<double>(v[3], v[4], v[5]);
    return m;
  }

 private:
  // The body a jointed body hangs from in the tree; none for a root (the world's child).
  [[nodiscard]] std::optional<std::size_t> parent_of(const PeerScene& scene, std::size_t i) const {
    if (!joint_of_[i]) return std::nullopt;
    const PeerJoint& j = scene.joints[*joint_of_[i]];
    if (!j.body_b || scene.bodies.at(*j.body_b).type != BodyType::dynamic) return std::nullopt;
    return j.body_b;
  }

  // Body i and its subtree; pos and quat are in the parent's frame.
  void emit(const PeerScene& scene, std::size_t i, std::ostringstream& xml, int& next_body, std::size_t& emitted) {
    ++emitted;
    const BodyDesc<double>& d = scene.bodies[i];
    if (!d.shape) throw InvalidArgument("mujoco: every body needs a shape");
    const bool dynamic = d.type == BodyType::dynamic;
    if (dynamic) {
      Vec3<double> x = d.position;
      Mat3<double> R = d.orientation;
      if (const auto parent = parent_of(scene, i)) {
        const BodyDesc<double>& p = scene.bodies[*parent];
        x = p.orientation.transpose() * (d.position - p.position);
        R = p.orientation.transpose() * d.orientation;
      }
      const Eigen::Quaterniond q(R);
      const Vec3<double> I = d.mass->I_body().diagonal();
      if (!d.mass->I_body().isDiagonal())
        throw InvalidArgument("mujoco: the body axes must be principal (a diagonal I_body)");
      xml << "<body pos=\"" << x.x() << ' ' << x.y() << ' ' << x.z() << "\" quat=\"" << q.w() << ' ' << q.x() << ' ' << q.y()
          << ' ' << q.z() << "\">\n";
      if (joint_of_[i]) {
        const PeerJoint& j = scene.joints[*joint_of_[i]];
        xml << "<joint type=\"" << (j.kind == PeerJointKind::hinge ? "hinge" : "ball") << "\" pos=\"" << j.anchor_a.x() << ' '
            << j.anchor_a.y() << ' ' << j.anchor_a.z() << "\" axis=\"" << j.axis_a.x() << ' ' << j.axis_a.y() << ' '
            << j.axis_a.z() << "\"/>\n";
      } else {
        xml << "<freejoint/>\n";
      }
      xml << "<inertial pos=\"0 0 0\" mass=\"" << d.mass->mass() << "\" diaginertia=\"" << I.x() << ' ' << I.y() << ' '
          << I.z() << "\"/>\n";
      body_of_[i] = next_body++;
    }
    xml << "<geom " << geometry(*d.shape) << " friction=\"" << d.material.friction << " 0 0\" condim=\""
        << (d.material.friction > 0 ? 3 : 1) << "\" solref=\"0.02 " << damping_ratio_for(d.material.restitution) << "\"/>\n";
    for (const std::size_t c : children_[i]) emit(scene, c, xml, next_body, emitted);
    if (dynamic) xml << "</body>\n";
  }

  static std::string geometry(const Shape<double>& shape) {
    std::ostringstream g;
    g.precision(17);
    if (const auto* s = std::get_if<Sphere<double>>(&shape)) {
      g << "type=\"sphere\" size=\"" << s->radius << "\"";
    } else if (const auto* b = std::get_if<Box<double>>(&shape)) {
      const Vec3<double> h = b->half_extents();
      g << "type=\"box\" size=\"" << h.x() << ' ' << h.y() << ' ' << h.z() << "\"";
    } else if (const auto* c = std::get_if<Capsule<double>>(&shape)) {
      g << "type=\"capsule\" size=\"" << c->radius << ' ' << c->cylinder_height / 2 << "\"";  // along body z, as rigid's
    } else if (const auto* p = std::get_if<HalfSpace<double>>(&shape)) {
      if (p->normal != Vec3<double>::UnitZ() || p->offset != 0)
        throw InvalidArgument("mujoco: only the ground plane z = 0 is translated");
      g << "type=\"plane\" size=\"0 0 1\"";
    } else {
      throw InvalidArgument("mujoco: only spheres, boxes, capsules and the ground plane are translated");
    }
    // The bodies' own inertial elements define the mass; geoms only collide.
    g << " mass=\"0\"";
    return g.str();
  }

  void compile(const std::string& xml) {
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const char* name = "scene.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, int(xml.size())) != 0) throw LogicError("mujoco: virtual file system full");
    const int index = mj_findFileVFS(vfs.get(), name);
    std::memcpy(vfs->filedata[index], xml.data(), xml.size());
    char error[1000] = "";
    model_.reset(mj_loadXML(name, vfs.get(), error, sizeof(error)));
    mj_deleteVFS(vfs.get());
    if (!model_) throw InvalidArgument(std::string("mujoco: the generated model did not compile: ") + error);
    data_.reset(mj_makeData(model_.get()));
  }

  int integrator_;
  std::unique_ptr<mjModel, ModelDeleter> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  std::vector<int> body_of_;
  std::vector<std::optional<std::size_t>> joint_of_;  // the joint holding each body to its parent
  std::vector<std::vector<std::size_t>> children_;
  mutable bool poses_stale_ = false;  // xpos / xmat / velocities behind qpos since the last step
};

}  // namespace

PeerDescription describe_peer() {
  return {"mujoco", mj_versionString(), {"euler", "rk4", "implicit"}, "double (mjtNum)"};
}

std::unique_ptr<PeerEngine> make_peer_engine(const std::string& variant) {
  return std::make_unique<MujocoEngine>(variant == "rk4" ? mjINT_RK4 : variant == "implicit" ? mjINT_IMPLICIT : mjINT_EULER);
}

std::string variant_settings(const std::string& variant) {
  return "integrator " + variant +
         ", Newton solver, elliptic cones, solref 0.02 s (damping ratio from e), hinge and ball joints of a kinematic tree, "
         "defaults otherwise";
}

}  // namespace rigid::peers
