#pragma once
/// @file
/// A recording of a simulation for playback: the bodies (a name, the motion type, a triangle
/// mesh in body coordinates) and keyframes (a time and every body's pose), subsampled to a
/// frame rate. Eigen only, no file format: rigid/io/gltf_writer.hpp writes it as an animated
/// glTF 2.0 binary. Meshes and poses are kept in float for meshes (what glTF stores) and in
/// double for poses and times (so the writer rounds once).
///
/// Frame rate: the first frame is always kept; after it, a frame is due at the first state at
/// or past each multiple of 1/fps after the first frame's time. The keyframe times are the
/// simulated times of the states themselves (no interpolation), so a decoded keyframe is the
/// simulated pose to float round-off. With steps longer than 1/fps every state is kept.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "rigid/debug/draw_world.hpp"
#include "rigid/debug/shape_mesh.hpp"
#include "rigid/error.hpp"

namespace rigid::io {

/// One body of a Recording: its name, motion type and what it is drawn as.
struct RecordedBody {
  /// The mesh index of a body without a mesh.
  static constexpr std::uint32_t no_mesh = std::numeric_limits<std::uint32_t>::max();
  std::string name;                   ///< as given to add_body (the glTF node's name)
  BodyType type = BodyType::dynamic;  ///< dynamic, kinematic or fixed (static)
  std::uint32_t mesh = no_mesh;  ///< index into Recording::meshes(), no_mesh for a shapeless body
  /// A half-space has no finite mesh: the writer draws a square in this plane (body frame) large
  /// enough to hold everything recorded, so its mesh is made then.
  std::optional<HalfSpace<double>> half_space;
  double bounding_radius = 0;  ///< m: of the mesh about the body origin (0 without one)
  Vec3<double> initial_position = Vec3<double>::Zero();  ///< x_world (m) given to add_body
  Quat<double> initial_rotation = Quat<double>::Identity();  ///< R_wb given to add_body, unit
};

/// Bodies and keyframes of a simulation, subsampled to a frame rate (the file comment says how).
class Recording {
 public:
  /// An empty recording at fps frames per second (finite, > 0).
  explicit Recording(double fps = 60.0) : fps_(fps) {
    if (!(fps > 0) || !std::isfinite(fps)) throw InvalidArgument(rigid::detail::concat("frame rate must be finite and > 0, got ", fps));
  }

  /// Frames per second (1/s).
  [[nodiscard]] double fps() const { return fps_; }

  // ---- bodies (all of them before the first frame) ------------------------------------

  /// A body with a collision shape (or none: shape == nullptr), drawn as shape_mesh() makes it
  /// at `detail`, at the initial pose (world frame); returns its index.
  template <Scalar T>
  std::size_t add_body(std::string name, BodyType type, const Shape<T>* shape, const Pose<T>& initial = {},
                       const ShapeMeshDetail<T>& detail = {}) {
    require_no_frames("add_body");
    RecordedBody b = describe(std::move(name), type, initial);
    if (shape) {
      if (const auto* plane = std::get_if<HalfSpace<T>>(shape))
        b.half_space = HalfSpace<double>(plane->normal.template cast<double>(), double(plane->offset));
      else
        set_mesh(b, shape_mesh(*shape, detail));
    }
    bodies_.push_back(std::move(b));
    return bodies_.size() - 1;
  }

  /// A body drawn as a given closed or open triangle mesh (body coordinates, m); returns its index.
  template <Scalar T>
  std::size_t add_body(std::string name, BodyType type, const TriangleMesh<T>& mesh, const Pose<T>& initial = {}) {
    require_no_frames("add_body");
    RecordedBody b = describe(std::move(name), type, initial);
    set_mesh(b, mesh);
    bodies_.push_back(std::move(b));
    return bodies_.size() - 1;
  }

  // ---- frames -------------------------------------------------------------------------

  /// Whether a state at time t (s) is due under the frame rate (and later than the last frame
  /// in float, the precision glTF stores times in).
  [[nodiscard]] bool due(double t) const {
    if (times_.empty()) return true;
    if (!(float(t) > float(times_.back()))) return false;
    return (t - times_.front()) * fps_ >= double(next_frame_) - 1e-9;
  }

  /// A frame at time t (s): one pose per body (world frame), in the order they were added.
  /// Throws (and records nothing) if the count is wrong, a pose is not finite, or t does not
  /// come after the last frame in float.
  template <Scalar T>
  void add_frame(double t, const std::vector<Pose<T>>& poses) {
    check_frame(t, poses);
    push_frame(t, poses);
  }

  /// The frame at t (also when not due), replacing the last one if t is not later in float:
  /// the recording then ends on this state. For the final state of a run.
  template <Scalar T>
  void add_final_frame(double t, const std::vector<Pose<T>>& poses) {
    if (!times_.empty() && std::isfinite(t) && t >= times_.back() && !(float(t) > float(times_.back()))) {
      check_poses(poses);
      times_.pop_back();
      positions_.resize(positions_.size() - bodies_.size());
      rotations_.resize(rotations_.size() - bodies_.size());
      push_frame(t, poses);
      return;
    }
    add_frame(t, poses);
  }

  // ---- a rigid::World -----------------------------------------------------------------

  /// Every body of the world, named `body <id>: <type> <shape>`.
  template <typename W>
  void add_bodies(const W& world, const ShapeMeshDetail<typename W::Scalar>& detail = {}) {
    using T = typename W::Scalar;
    struct Describe : NullDebugDrawer<T> {
      Recording* rec = nullptr;
      const ShapeMeshDetail<T>* how = nullptr;
      void draw_body(const DrawnBody<T>& b) {
        const std::string shape = b.shape ? name(kind(*b.shape)) : "without shape";
        rec->add_body(rigid::detail::concat("body ", b.id, ": ", name(b.type), " ", shape), b.type, b.shape, b.pose, *how);
      }
    } describe;
    describe.rec = this;
    describe.how = &detail;
    debug_draw(world, describe, DebugDrawOptions{true, false, false, true});
  }

  /// A frame of the world's poses if one is due; returns whether it was taken.
  template <typename W>
  bool record(const W& world) {
    if (!due(double(world.time()))) return false;
    add_frame(double(world.time()), poses_of(world));
    return true;
  }

  /// The world's current state as the last frame (see add_final_frame).
  template <typename W>
  void record_final(const W& world) {
    add_final_frame(double(world.time()), poses_of(world));
  }

  // ---- what was recorded --------------------------------------------------------------

  /// The bodies, in the order they were added.
  [[nodiscard]] const std::vector<RecordedBody>& bodies() const { return bodies_; }
  /// The distinct meshes (body coordinates, m, in float); RecordedBody::mesh indexes them.
  [[nodiscard]] const std::vector<TriangleMesh<float>>& meshes() const { return meshes_; }
  /// The keyframe times (s), increasing.
  [[nodiscard]] const std::vector<double>& times() const { return times_; }
  /// How many keyframes there are.
  [[nodiscard]] std::size_t frame_count() const { return times_.size(); }
  /// A body's position x_world (m, its body frame's origin) at a keyframe.
  [[nodiscard]] const Vec3<double>& position(std::size_t frame, std::size_t body) const {
    return positions_[frame * bodies_.size() + body];
  }
  /// A body's orientation R_wb at a keyframe, as a quaternion.
  /// Unit, and on the same side as the previous frame's (q and -q are one rotation; keeping
  /// consecutive ones within 90 degrees of each other in R^4 makes interpolation take the short way).
  [[nodiscard]] const Quat<double>& rotation(std::size_t frame, std::size_t body) const {
    return rotations_[frame * bodies_.size() + body];
  }

 private:
  void require_no_frames(const char* what) const {
    if (!times_.empty()) throw InvalidArgument(rigid::detail::concat(what, ": every body must be added before the first frame"));
  }

  template <Scalar T>
  static RecordedBody describe(std::string name, BodyType type, const Pose<T>& initial) {
    require_valid_pose(initial, "initial pose of recorded body '" + name + "'");
    RecordedBody b;
    b.name = std::move(name);
    b.type = type;
    b.initial_position = initial.position.template cast<double>();
    b.initial_rotation = Quat<double>(initial.rotation.template cast<double>()).normalized();
    return b;
  }

  // Bodies with the same mesh (a pile of equal spheres) share one copy.
  template <Scalar T>
  void set_mesh(RecordedBody& b, const TriangleMesh<T>& mesh) {
    if (mesh.vertices.empty() || mesh.triangles.empty())
      throw InvalidArgument(rigid::detail::concat("recorded body '", b.name, "': the mesh is empty"));
    TriangleMesh<float> m;
    m.triangles = mesh.triangles;
    m.vertices.reserve(mesh.vertices.size());
    double radius = 0;
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      if (!mesh.vertices[i].allFinite())
        throw InvalidArgument(rigid::detail::concat("recorded body '", b.name, "': mesh vertex ", i, " is not finite"));
      m.vertices.push_back(mesh.vertices[i].template cast<float>());
      radius = std::max(radius, double(mesh.vertices[i].norm()));
    }
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
      for (const auto v : m.triangles[t])
        if (v >= m.vertices.size())
          throw InvalidArgument(rigid::detail::concat("recorded body '", b.name, "': triangle ", t, " has vertex index ", v,
                                               " but the mesh has ", m.vertices.size(), " vertices"));
    b.bounding_radius = radius;
    for (std::size_t k = 0; k < meshes_.size(); ++k)
      if (meshes_[k].triangles == m.triangles && meshes_[k].vertices == m.vertices) {
        b.mesh = static_cast<std::uint32_t>(k);
        return;
      }
    b.mesh = static_cast<std::uint32_t>(meshes_.size());
    meshes_.push_back(std::move(m));
  }

  template <Scalar T>
  void check_poses(const std::vector<Pose<T>>& poses) const {
    if (poses.size() != bodies_.size())
      throw InvalidArgument(rigid::detail::concat("a frame needs one pose per recorded body: got ", poses.size(), " for ",
                                           bodies_.size(), " bodies"));
    for (std::size_t i = 0; i < poses.size(); ++i)
      require_valid_pose(poses[i], rigid::detail::concat("pose of recorded body ", i));
  }

  template <Scalar T>
  void check_frame(double t, const std::vector<Pose<T>>& poses) const {
    if (!std::isfinite(t)) throw InvalidArgument(rigid::detail::concat("frame time must be finite, got ", t));
    if (!times_.empty() && !(float(t) > float(times_.back())))
      throw InvalidArgument(rigid::detail::concat("frame time ", t, " does not come after the last frame's ", times_.back(),
                                           " in float (the precision glTF stores times in)"));
    check_poses(poses);
  }

  template <Scalar T>
  void push_frame(double t, const std::vector<Pose<T>>& poses) {
    const std::size_t n = bodies_.size();
    const bool first = times_.empty();
    for (std::size_t i = 0; i < n; ++i) {
      positions_.push_back(poses[i].position.template cast<double>());
      Quat<double> q = Quat<double>(poses[i].rotation.template cast<double>()).normalized();
      if (!first && q.dot(rotations_[rotations_.size() - n]) < 0) q.coeffs() = -q.coeffs();
      rotations_.push_back(q);
    }
    times_.push_back(t);
    next_frame_ = static_cast<long long>(std::floor((t - times_.front()) * fps_ + 1e-9)) + 1;
  }

  template <typename W>
  static std::vector<Pose<typename W::Scalar>> poses_of(const W& world) {
    using T = typename W::Scalar;
    struct Collect : NullDebugDrawer<T> {
      std::vector<Pose<T>> poses;
      void draw_body(const DrawnBody<T>& b) { poses.push_back(b.pose); }
    } collect;
    collect.poses.reserve(world.body_count());
    debug_draw(world, collect, DebugDrawOptions{true, false, false, true});
    return std::move(collect.poses);
  }

  double fps_;
  long long next_frame_ = 0;
  std::vector<RecordedBody> bodies_;
  std::vector<TriangleMesh<float>> meshes_;
  std::vector<double> times_;
  std::vector<Vec3<double>> positions_;
  std::vector<Quat<double>> rotations_;
};

}  // namespace rigid::io
