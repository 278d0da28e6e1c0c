// The examples' glTF writing, compiled once for all of them (examples/CMakeLists.txt).
#include "common/recording_options.hpp"

#include <fstream>
#include <stdexcept>

#if defined(RIGID_HAS_GLTF)
#include "rigid/io/gltf_writer.hpp"
#endif

namespace rigid::examples {

void require_gltf_writable(const std::string& path) {
  if (path.empty()) return;
#if !defined(RIGID_HAS_GLTF)
  throw std::runtime_error("--gltf: this build has no glTF export (libtinygltf-dev was not found when it was configured)");
#else
  std::ofstream probe(path, std::ios::binary | std::ios::trunc);
  if (!probe) throw std::runtime_error("--gltf: cannot write '" + path + "'");
#endif
}

void write_gltf([[maybe_unused]] const io::Recording& recording, const std::string& path) {
  if (path.empty()) return;
#if defined(RIGID_HAS_GLTF)
  io::write_glb(recording, path);
#else
  throw std::runtime_error("--gltf: this build has no glTF export");
#endif
}

}  // namespace rigid::examples
