#pragma once
// What a peer engine (Bullet, ODE, MuJoCo) must offer the shared driver: build a scene from
// rigid's own body descriptions (the scenes of scenes/scenes.hpp, recorded), step it, and
// report every body's motion. The driver runs the same scenes and measures the same figures
// for every engine; an engine file only translates bodies and calls its own step.

#include <memory>
#include <string>
#include <vector>

#include "rigid/world/body.hpp"

namespace rigid::peers {

struct PeerScene {
  std::vector<BodyDesc<double>> bodies;  // in the order scenes:: added them (ground first)
  Vec3<double> gravity = Vec3<double>(0, 0, -9.81);
  double dt = 1.0 / 240.0;
  bool sleeping = true;  // the engine's own deactivation, where it has one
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
  // Throws rigid::InvalidArgument for a body the engine cannot represent.
  virtual void build(const PeerScene& scene) = 0;
  virtual void step() = 0;
  [[nodiscard]] virtual BodyMotion motion(std::size_t body) const = 0;
  // What went wrong inside the engine during the run (buffers overflowed, resets), if anything.
  [[nodiscard]] virtual std::string warnings() const { return {}; }
};

struct PeerDescription {
  std::string engine;                 // "bullet", "ode", "mujoco"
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
