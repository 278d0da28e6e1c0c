// The STL and raw-mesh fuzz targets (harness.hpp).
#include <cstring>
#include <string_view>

#include "harness.hpp"
#include "harness_common.hpp"
#include "rigid/io/stl_reader.hpp"

namespace rigid::fuzz {

namespace {

template <Scalar T>
void stl_as(std::string_view bytes) {
  for (const T weld : {T(1e-7), T(0), T(-1)}) {
    io::ReadOptions<T> options;
    options.weld_relative_tolerance = weld;
    TriangleMesh<T> m;
    if (!detail::accepted([&] { m = io::parse_stl<T>(bytes, options, "fuzz"); })) continue;
    RIGID_FUZZ_REQUIRE(!m.triangles.empty());
    for (const auto& t : m.triangles)
      for (const auto i : t) RIGID_FUZZ_REQUIRE(i < m.vertices.size());
    detail::check_mesh(m);
  }
}

// Reads the input front to back; past its end every read is zero.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v |= std::uint32_t(u8()) << (8 * k);
    return v;
  }
  std::uint64_t u64() { return std::uint64_t(u32()) | (std::uint64_t(u32()) << 32); }

 private:
  const std::uint8_t* data_;
  std::size_t size_, pos_ = 0;
};

// Layout: flags, vertex count, triangle count, then per vertex three coordinates and per
// triangle three indices. flags bit 0: coordinates as raw IEEE bits of T (NaN, infinities,
// subnormals, huge values) instead of small integers (which make closed meshes likely);
// bit 1: weld with a relative tolerance from the next byte; bit 2: indices modulo the
// vertex count + 2, so that a few are out of range.
template <Scalar T>
void mesh_as(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const std::uint8_t flags = in.u8();
  const std::size_t nv = in.u8() % 64 + 1, nt = in.u8() % 128 + 1;
  TriangleMesh<T> m;
  for (std::size_t i = 0; i < nv; ++i) {
    Vec3<T> v;
    for (int c = 0; c < 3; ++c) {
      if (flags & 1) {
        if constexpr (sizeof(T) == 4) {
          const std::uint32_t bits = in.u32();
          std::memcpy(&v[c], &bits, 4);
        } else if constexpr (sizeof(T) == 8) {
          const std::uint64_t bits = in.u64();
          std::memcpy(&v[c], &bits, 8);
        }
      } else {
        v[c] = T(static_cast<std::int8_t>(in.u8()));
      }
    }
    m.vertices.push_back(v);
  }
  const std::uint32_t modulus = std::uint32_t(nv) + ((flags & 4) ? 2u : 0u);
  for (std::size_t t = 0; t < nt; ++t) m.triangles.push_back({in.u8() % modulus, in.u8() % modulus, in.u8() % modulus});
  if (flags & 2) {
    const T relative = T(in.u8()) / T(256);
    T tolerance{};
    if (detail::accepted([&] { tolerance = relative_weld_tolerance(m, relative); }))
      detail::accepted([&] { m = weld_vertices(m, tolerance); });
  }
  detail::check_mesh(m);
}

}  // namespace

int stl(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  stl_as<float>(bytes);
  stl_as<double>(bytes);
  return 0;
}

int mesh(const std::uint8_t* data, std::size_t size) {
  mesh_as<float>(data, size);
  mesh_as<double>(data, size);
  return 0;
}

}  // namespace rigid::fuzz
