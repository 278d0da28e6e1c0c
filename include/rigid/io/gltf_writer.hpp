#pragma once
/// @file
/// write_glb(recording, path): a Recording (rigid/io/recording.hpp) as an animated glTF 2.0
/// binary (.glb), through tinygltf (target rigid::io, built when libtinygltf-dev is found).
///
/// What the file holds (glTF 2.0 specification, Khronos 2021):
/// - Units are metres. glTF is y-up, rigid is z-up: one root node "world (z up)" turns z up
///   into y up (-90 degrees about x), and each body is a child node of it, so every body node's
///   translation and rotation are exactly the world's x_world and R_wb (in float).
/// - One node per body, named as recorded, extras {"rigid_body_id", "rigid_body_type"} (and
///   "rigid_half_space": true on a half-space's), with
///   its mesh (bodies with one shared mesh share its accessors; no normals, so viewers shade it
///   flat as the specification asks). A shapeless body is a node without a mesh.
/// - A half-space is a double-sided square in its plane, centred on the plane point nearest the
///   body origin, with side max(min_plane_size, 3 x the largest distance, within the plane,
///   from that centre to any recorded body position plus that body's bounding radius): every
///   recorded body stays over it.
/// - One animation "simulation" with LINEAR translation and rotation channels for every body
///   that is not static, keyed at the recorded times (one shared time accessor). Fixed bodies
///   are placed by their node's translation and rotation alone. Node transforms hold the first
///   frame, so a viewer that ignores the animation shows the initial state.

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <tiny_gltf.h>

#include "rigid/error.hpp"
#include "rigid/io/recording.hpp"
#include "rigid/io/write_error.hpp"

namespace rigid::io {

/// How write_glb() draws what has no finite mesh.
struct GltfWriteOptions {
  double min_plane_size = 10.0;  ///< m: the smallest square a half-space is drawn as
};

namespace detail {

// Numbers that name glTF enumerations (glTF 2.0 specification, section 5).
inline constexpr int gltf_array_buffer = 34962;
inline constexpr int gltf_element_array_buffer = 34963;

template <typename V>
void append_bytes(std::vector<unsigned char>& out, const V* data, std::size_t count) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(data);
  out.insert(out.end(), bytes, bytes + count * sizeof(V));
}

// The side of the square a half-space body is drawn as (see the header comment).
inline double plane_size(const Recording& rec, std::size_t plane_body, const GltfWriteOptions& options) {
  const RecordedBody& pb = rec.bodies()[plane_body];
  const Quat<double> q = rec.frame_count() ? rec.rotation(0, plane_body) : pb.initial_rotation;
  const Vec3<double> x = rec.frame_count() ? rec.position(0, plane_body) : pb.initial_position;
  const Vec3<double> n = q * pb.half_space->normal;
  const Vec3<double> centre = x + q * (pb.half_space->offset * pb.half_space->normal);
  double reach = 0;
  auto cover = [&](const Vec3<double>& p, double radius) {
    const Vec3<double> d = p - centre;
    reach = std::max(reach, (d - n * n.dot(d)).norm() + radius);
  };
  for (std::size_t b = 0; b < rec.bodies().size(); ++b) {
    if (rec.bodies()[b].half_space) continue;
    if (rec.frame_count() == 0) cover(rec.bodies()[b].initial_position, rec.bodies()[b].bounding_radius);
    for (std::size_t f = 0; f < rec.frame_count(); ++f) cover(rec.position(f, b), rec.bodies()[b].bounding_radius);
  }
  return std::max(options.min_plane_size, 3.0 * reach);
}

inline tinygltf::Material material(const std::string& name, std::array<double, 3> rgb, bool double_sided) {
  tinygltf::Material m;
  m.name = name;
  m.pbrMetallicRoughness.baseColorFactor = {rgb[0], rgb[1], rgb[2], 1.0};
  m.pbrMetallicRoughness.metallicFactor = 0.0;
  m.pbrMetallicRoughness.roughnessFactor = 0.8;
  m.doubleSided = double_sided;
  return m;
}

inline tinygltf::Model gltf_model(const Recording& rec, const GltfWriteOptions& options) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "rigid io/gltf_writer.hpp";
  std::vector<unsigned char> bytes;

  // Materials, made when first used: fixed bodies grey and double-sided (the ground square
  // is open), kinematic orange, dynamic bodies a palette by their index so that neighbours
  // differ.
  const std::array<std::array<double, 3>, 6> palette{{{0.85, 0.25, 0.2}, {0.2, 0.45, 0.85}, {0.25, 0.7, 0.3},
                                                      {0.9, 0.75, 0.15}, {0.6, 0.3, 0.75}, {0.15, 0.7, 0.75}}};
  std::map<std::size_t, int> material_index;  // 0 static, 1 kinematic, 2 + k palette entry k
  auto material_of = [&](std::size_t body) {
    const BodyType t = rec.bodies()[body].type;
    const std::size_t key = t == BodyType::fixed ? 0 : t == BodyType::kinematic ? 1 : 2 + body % palette.size();
    if (const auto it = material_index.find(key); it != material_index.end()) return it->second;
    model.materials.push_back(key == 0   ? material("fixed", {0.55, 0.57, 0.6}, true)
                              : key == 1 ? material("kinematic", {0.9, 0.5, 0.1}, false)
                                         : material("dynamic " + std::to_string(key - 2), palette[key - 2], false));
    return material_index[key] = int(model.materials.size() - 1);
  };

  // Geometry: every distinct mesh once (the planes' squares made now), positions in one view
  // with a stride (several accessors share it), indices in another.
  std::vector<TriangleMesh<float>> meshes = rec.meshes();
  std::vector<std::uint32_t> mesh_of(rec.bodies().size(), RecordedBody::no_mesh);
  for (std::size_t b = 0; b < rec.bodies().size(); ++b) {
    const RecordedBody& body = rec.bodies()[b];
    if (body.half_space) {
      ShapeMeshDetail<double> how;
      how.half_space_size = plane_size(rec, b, options);
      const TriangleMesh<double> square = shape_mesh(Shape<double>{*body.half_space}, how);
      TriangleMesh<float> m;
      for (const auto& v : square.vertices) m.vertices.push_back(v.cast<float>());
      m.triangles = square.triangles;
      mesh_of[b] = static_cast<std::uint32_t>(meshes.size());
      meshes.push_back(std::move(m));
    } else {
      mesh_of[b] = body.mesh;
    }
  }
  std::vector<std::pair<int, int>> mesh_accessors;  // (POSITION, indices) per distinct mesh
  if (!meshes.empty()) {
    const std::size_t positions_start = bytes.size();
    std::vector<std::size_t> offsets;
    for (const auto& m : meshes) {
      offsets.push_back(bytes.size() - positions_start);
      append_bytes(bytes, m.vertices.data(), m.vertices.size());  // Vec3<float>: 3 packed floats
    }
    tinygltf::BufferView positions;
    positions.buffer = 0;
    positions.byteOffset = positions_start;
    positions.byteLength = bytes.size() - positions_start;
    positions.byteStride = 3 * sizeof(float);
    positions.target = gltf_array_buffer;
    const std::size_t indices_start = bytes.size();
    std::vector<std::size_t> index_offsets;
    for (const auto& m : meshes) {
      index_offsets.push_back(bytes.size() - indices_start);
      append_bytes(bytes, m.triangles.data(), m.triangles.size());  // 3 packed uint32
    }
    tinygltf::BufferView indices;
    indices.buffer = 0;
    indices.byteOffset = indices_start;
    indices.byteLength = bytes.size() - indices_start;
    indices.target = gltf_element_array_buffer;
    model.bufferViews.push_back(positions);
    model.bufferViews.push_back(indices);
    for (std::size_t k = 0; k < meshes.size(); ++k) {
      Vec3<float> lo = meshes[k].vertices[0], hi = lo;
      for (const auto& v : meshes[k].vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
      tinygltf::Accessor p;
      p.bufferView = 0;
      p.byteOffset = offsets[k];
      p.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
      p.type = TINYGLTF_TYPE_VEC3;
      p.count = meshes[k].vertices.size();
      p.minValues = {lo.x(), lo.y(), lo.z()};
      p.maxValues = {hi.x(), hi.y(), hi.z()};
      tinygltf::Accessor i;
      i.bufferView = 1;
      i.byteOffset = index_offsets[k];
      i.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
      i.type = TINYGLTF_TYPE_SCALAR;
      i.count = 3 * meshes[k].triangles.size();
      model.accessors.push_back(p);
      model.accessors.push_back(i);
      mesh_accessors.emplace_back(int(model.accessors.size() - 2), int(model.accessors.size() - 1));
    }
  }
  std::map<std::pair<std::uint32_t, int>, int> gltf_mesh;  // (mesh, material) -> glTF mesh
  auto mesh_index = [&](std::size_t body) {
    const std::uint32_t m = mesh_of[body];
    if (m == RecordedBody::no_mesh) return -1;
    const auto key = std::pair{m, material_of(body)};
    if (const auto it = gltf_mesh.find(key); it != gltf_mesh.end()) return it->second;
    tinygltf::Primitive prim;
    prim.attributes["POSITION"] = mesh_accessors[m].first;
    prim.indices = mesh_accessors[m].second;
    prim.material = key.second;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Mesh mesh;
    mesh.name = rec.bodies()[body].half_space ? "half-space square" : "mesh " + std::to_string(m);
    mesh.primitives.push_back(prim);
    model.meshes.push_back(mesh);
    return gltf_mesh[key] = int(model.meshes.size() - 1);
  };

  // Nodes: the z-up root, then one per body.
  tinygltf::Node root;
  root.name = "world (z up)";
  root.rotation = {-std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5)};  // x, y, z, w: -90 degrees about x
  model.nodes.push_back(root);
  for (std::size_t b = 0; b < rec.bodies().size(); ++b) {
    const RecordedBody& body = rec.bodies()[b];
    tinygltf::Node node;
    node.name = body.name;
    node.mesh = mesh_index(b);
    const Vec3<double> x = rec.frame_count() ? rec.position(0, b) : body.initial_position;
    const Quat<double> q = rec.frame_count() ? rec.rotation(0, b) : body.initial_rotation;
    const Vec3<float> xf = x.cast<float>();
    const Eigen::Vector4f qf = q.coeffs().cast<float>();  // x, y, z, w
    node.translation = {xf.x(), xf.y(), xf.z()};
    node.rotation = {qf.x(), qf.y(), qf.z(), qf.w()};
    tinygltf::Value::Object extras;
    extras["rigid_body_id"] = tinygltf::Value(int(b));
    extras["rigid_body_type"] = tinygltf::Value(std::string(name(body.type)));
    if (body.half_space) extras["rigid_half_space"] = tinygltf::Value(true);
    node.extras = tinygltf::Value(std::move(extras));
    model.nodes.push_back(node);
    model.nodes[0].children.push_back(int(model.nodes.size() - 1));
  }

  // The animation: one time accessor, a translation and a rotation track per moving body.
  const std::size_t frames = rec.frame_count();
  bool any_moving = false;
  for (const auto& b : rec.bodies()) any_moving = any_moving || b.type != BodyType::fixed;
  if (frames > 0 && any_moving) {
    const std::size_t start = bytes.size();
    std::vector<float> times(frames);
    for (std::size_t f = 0; f < frames; ++f) times[f] = float(rec.times()[f]);
    for (std::size_t f = 1; f < frames; ++f)
      if (!(times[f] > times[f - 1]))
        throw InvalidArgument(rigid::detail::concat("keyframe times ", rec.times()[f - 1], " and ", rec.times()[f],
                                                    " are equal in float"));
    append_bytes(bytes, times.data(), frames);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = start;
    tinygltf::Accessor time;
    time.bufferView = int(model.bufferViews.size());
    time.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    time.type = TINYGLTF_TYPE_SCALAR;
    time.count = frames;
    time.minValues = {times.front()};
    time.maxValues = {times.back()};
    model.accessors.push_back(time);
    const int time_accessor = int(model.accessors.size() - 1);
    tinygltf::Animation anim;
    anim.name = "simulation";
    std::vector<float> track;
    for (std::size_t b = 0; b < rec.bodies().size(); ++b) {
      if (rec.bodies()[b].type == BodyType::fixed) continue;
      for (int path = 0; path < 2; ++path) {
        track.clear();
        for (std::size_t f = 0; f < frames; ++f) {
          if (path == 0) {
            const Vec3<float> x = rec.position(f, b).cast<float>();
            track.insert(track.end(), {x.x(), x.y(), x.z()});
          } else {
            const Eigen::Vector4f q = rec.rotation(f, b).coeffs().cast<float>();
            track.insert(track.end(), {q.x(), q.y(), q.z(), q.w()});
          }
        }
        tinygltf::Accessor out;
        out.bufferView = time.bufferView;
        out.byteOffset = bytes.size() - start;
        out.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
        out.type = path == 0 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC4;
        out.count = frames;
        append_bytes(bytes, track.data(), track.size());
        model.accessors.push_back(out);
        tinygltf::AnimationSampler sampler;
        sampler.input = time_accessor;
        sampler.output = int(model.accessors.size() - 1);
        sampler.interpolation = "LINEAR";
        anim.samplers.push_back(sampler);
        tinygltf::AnimationChannel channel;
        channel.sampler = int(anim.samplers.size() - 1);
        channel.target_node = int(b + 1);
        channel.target_path = path == 0 ? "translation" : "rotation";
        anim.channels.push_back(channel);
      }
    }
    view.byteLength = bytes.size() - start;
    model.bufferViews.push_back(view);
    model.animations.push_back(std::move(anim));
  }

  if (!bytes.empty()) {
    tinygltf::Buffer buffer;
    buffer.data = std::move(bytes);
    model.buffers.push_back(std::move(buffer));
  }
  tinygltf::Scene scene;
  scene.name = "rigid";
  scene.nodes = {0};
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  return model;
}

}  // namespace detail

/// Writes the recording to `path` as a .glb. Throws WriteError if the file cannot be written
/// (nothing else is touched), InvalidArgument if two keyframe times round to one float.
inline void write_glb(const Recording& recording, const std::filesystem::path& path,
                      const GltfWriteOptions& options = {}) {
  if (!(options.min_plane_size > 0) || !std::isfinite(options.min_plane_size))
    throw InvalidArgument(rigid::detail::concat("min_plane_size must be finite and > 0, got ", options.min_plane_size));
  const tinygltf::Model model = detail::gltf_model(recording, options);
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw WriteError(rigid::detail::concat("cannot write '", path.string(), "': ", std::strerror(errno)));
  tinygltf::TinyGLTF gltf;
  // The stream variant writes the buffer as the .glb's BIN chunk; failures of the stream
  // itself are not reported by tinygltf 2.7, so they are checked here.
  if (!gltf.WriteGltfSceneToStream(&model, file, false, true))
    throw WriteError(rigid::detail::concat("tinygltf could not write '", path.string(), "'"));
  file.close();
  if (!file) throw WriteError(rigid::detail::concat("writing '", path.string(), "' failed: ", std::strerror(errno)));
}

}  // namespace rigid::io
