#pragma once
// What a peer engine (Bullet, ODE, MuJoCo, Jolt) must offer the shared driver: build a scene from
// rigid's own body descriptions (the scenes of scenes/scenes.hpp, recorded), step it, and
// report every body's motion. The driver runs the same scenes and measures the same figures
// for every engine; an engine file only translates bodies and calls its own step.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rigid/world/body.hpp"

namespace rigid::peers {

// A joint of the scenes of scenes/joints.hpp, as the engines are given it: bodies by their
// index in PeerScene::bodies, anchors and axes in each body's frame (from its centre of mass),
// or in the world frame for the static world. No limits, motors or springs: the scenes that run
// on the peers have none.
enum class PeerJointKind { hinge, ball, distance };

struct PeerJoint {
  PeerJointKind kind = PeerJointKind::ball;
  std::size_t body_a = 0;
  std::optional<std::size_t> body_b;  // none: the static world
  Vec3<double> anchor_a = Vec3<double>::Zero(), anchor_b = Vec3<double>::Zero();
  Vec3<double> axis_a = Vec3<double>::UnitZ(), axis_b = Vec3<double>::UnitZ();  // hinge: unit, parallel where added
  double length = 0;  // distance: between the anchors (m)
};

struct PeerScene {
  std::vector<BodyDesc<double>> bodies;  // in the order scenes:: added them (ground first)
  Vec3<double> gravity = Vec3<double>(0, 0, -9.81);
  double dt = 1.0 / 240.0;
  bool sleeping = true;  // the engine's own deactivation, where it has one
  std::vector<PeerJoint> joints;  // in the order scenes:: added them
};

// World frame, the centre of mass.
struct BodyMotion {
  Vec3<double> x;
  Mat3<double> R;  // body to world
  Vec3<double> v;
  Vec3<double> w;
};

class PeerEngine {
 public:
  virtual ~PeerEngine() = default;
  // Throws rigid::InvalidArgument for a body or joint the engine cannot represent.
  virtual void build(const PeerScene& scene) = 0;
  virtual void step() = 0;
  [[nodiscard]] virtual BodyMotion motion(std::size_t body) const = 0;
  // What went wrong inside the engine during the run (buffers overflowed, resets), if anything.
  [[nodiscard]] virtual std::string warnings() const { return {}; }
};

struct PeerDescription {
  std::string engine;                 // "bullet", "ode", "mujoco", "jolt"
  std::string version;                // as the library reports it, or its Debian package's
  std::vector<std::string> variants;  // the settings the program can run, first = default
  std::string precision;              // the scalar the library was built with
};

// Each engine's translation unit defines these two.
[[nodiscard]] PeerDescription describe_peer();
// The settings of `variant` (one of describe_peer().variants, checked by the driver) and a
// one-line description of them for the JSON output.
[[nodiscard]] std::unique_ptr<PeerEngine> make_peer_engine(const std::string& variant);
[[nodiscard]] std::string variant_settings(const std::string& variant);

}  // namespace rigid::peers
