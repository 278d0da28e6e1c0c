// The OBJ fuzz target (harness.hpp). tinyobjloader is compiled into the fuzz programs from its
// header (tinyobj_impl.cpp) rather than linked, so that the sanitizers and the fuzzer's
// coverage see inside it too.
#include <string>

#include "harness.hpp"
#include "harness_common.hpp"
#include "rigid/io/obj_reader.hpp"

namespace rigid::fuzz {

int obj(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const double weld : {1e-7, 0.0, -1.0}) {
    io::ReadOptions<double> options;
    options.weld_relative_tolerance = weld;
    TriangleMesh<double> m;
    if (!detail::accepted([&] { m = io::parse_obj<double>(text, options, "fuzz"); })) continue;
    RIGID_FUZZ_REQUIRE(!m.triangles.empty());
    for (const auto& t : m.triangles)
      for (const auto i : t) RIGID_FUZZ_REQUIRE(i < m.vertices.size());
    detail::check_mesh(m);
  }
  return 0;
}

}  // namespace rigid::fuzz
