#pragma once
/// @file
/// STL, binary and ASCII, read by rigid itself (the format is a list of triangles; no library
/// is needed). STL stores every triangle's corners separately, so the corners are welded
/// (ReadOptions). The stored facet normals are ignored: orientation comes from the corner
/// order, which validation checks. Attribute bytes of binary files are ignored.
///
/// Binary or ASCII: a file whose size is 84 + 50 n with n the count in bytes 80-83 is binary
/// (some binary files start with "solid" too); otherwise it must start with "solid".

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "rigid/io/read_options.hpp"
#include "rigid/mesh/triangle_mesh.hpp"
#include "rigid/mesh/weld.hpp"

namespace rigid::io {

namespace detail {

[[nodiscard]] inline std::string read_file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ReadError(rigid::detail::concat("cannot open mesh file '", path.string(), "'"));
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw ReadError(rigid::detail::concat("error reading mesh file '", path.string(), "'"));
  return bytes;
}

[[nodiscard]] inline std::uint32_t little_u32(const char* p) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | std::uint32_t(static_cast<unsigned char>(p[k]));
  return v;
}

// Welds in.mesh as the options say; in.numbering numbers its vertices before welding, and
// each welded vertex takes the number of the first input vertex merged into it.
template <Scalar T>
NumberedMesh<T> weld(NumberedMesh<T> in, const ReadOptions<T>& options) {
  if (options.weld_relative_tolerance < T(0)) return in;
  const T relative = options.weld_relative_tolerance > T(0)
                         ? relative_weld_tolerance(in.mesh, options.weld_relative_tolerance)
                         : T(0);
  std::vector<std::uint32_t> first;
  NumberedMesh<T> out;
  out.mesh = weld_vertices(in.mesh, std::max(options.weld_tolerance, relative), &first);
  out.numbering.triangle_noun = std::move(in.numbering.triangle_noun);
  out.numbering.triangle = std::move(in.numbering.triangle);
  out.numbering.vertex.reserve(first.size());
  for (const std::uint32_t i : first) out.numbering.vertex.push_back(in.numbering.vertex[i]);
  return out;
}

// STL numbering: facets in file order, and vertices as the corners appear in the file
// (facet f has corners 3f - 2, 3f - 1, 3f), all from 1.
template <Scalar T>
NumberedMesh<T> numbered_soup(TriangleMesh<T> soup) {
  NumberedMesh<T> out;
  out.numbering.triangle_noun = "facet";
  out.numbering.triangle.resize(soup.triangles.size());
  for (std::size_t t = 0; t < soup.triangles.size(); ++t) out.numbering.triangle[t] = std::uint32_t(t + 1);
  out.numbering.vertex.resize(soup.vertices.size());
  for (std::size_t v = 0; v < soup.vertices.size(); ++v) out.numbering.vertex[v] = std::uint32_t(v + 1);
  out.mesh = std::move(soup);
  return out;
}

[[nodiscard]] inline bool is_binary_stl(std::string_view bytes) {
  if (bytes.size() < 84) return false;
  const std::uint64_t n = little_u32(bytes.data() + 80);
  return bytes.size() == 84 + 50 * n;
}

template <Scalar T>
TriangleMesh<T> parse_binary_stl(std::string_view bytes, std::string_view name) {
  const std::uint32_t n = little_u32(bytes.data() + 80);
  TriangleMesh<T> soup;
  soup.vertices.reserve(3 * std::size_t(n));
  soup.triangles.reserve(n);
  for (std::uint32_t t = 0; t < n; ++t) {
    const char* record = bytes.data() + 84 + 50 * std::size_t(t);
    for (int k = 0; k < 3; ++k) {
      Vec3<T> v;
      // Corners follow the 12-byte normal; little-endian IEEE float32 whatever the host.
      for (int c = 0; c < 3; ++c) v[c] = T(std::bit_cast<float>(little_u32(record + 12 + 12 * k + 4 * c)));
      soup.vertices.push_back(v);
    }
    const auto base = std::uint32_t(3 * t);
    soup.triangles.push_back({base, base + 1, base + 2});
  }
  if (n == 0) throw ReadError(rigid::detail::concat("binary STL '", name, "' has no triangles"));
  return soup;
}

// A whitespace tokenizer that knows its line number, for messages.
class StlTokens {
 public:
  StlTokens(std::string_view text, std::string_view name) : text_(text), name_(name) {}

  [[nodiscard]] bool done() {
    skip_space();
    return pos_ == text_.size();
  }
  std::string_view next() {
    skip_space();
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
    return text_.substr(start, pos_ - start);
  }
  void skip_line() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  }
  void expect(std::string_view keyword) {
    const std::size_t line = line_;
    const std::string_view got = next();
    if (got != keyword) fail(line, rigid::detail::concat("expected '", keyword, "', got '", got, "'"));
  }
  template <Scalar T>
  T number() {
    const std::size_t line = line_;
    std::string_view s = next();
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);  // from_chars takes no '+'
    T value{};
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty())
      fail(line, rigid::detail::concat("expected a number, got '", s, "'"));
    return value;
  }
  [[noreturn]] void fail(std::size_t line, const std::string& what) const {
    throw ReadError(rigid::detail::concat("ASCII STL '", name_, "', line ", line, ": ", what));
  }
  [[nodiscard]] std::size_t line() const { return line_; }

 private:
  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  std::string_view text_;
  std::string_view name_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

// solid [name] { facet normal x y z  outer loop  vertex x y z (x3)  endloop  endfacet }
// endsolid [name], possibly several solids in a row.
template <Scalar T>
TriangleMesh<T> parse_ascii_stl(std::string_view text, std::string_view name) {
  StlTokens tokens(text, name);
  TriangleMesh<T> soup;
  if (tokens.done()) tokens.fail(1, "empty file");
  while (!tokens.done()) {
    tokens.expect("solid");
    tokens.skip_line();  // the solid's name, if any
    for (;;) {
      const std::size_t line = tokens.line();
      if (tokens.done()) tokens.fail(line, "unexpected end of file: missing 'endsolid'");
      const std::string_view word = tokens.next();
      if (word == "endsolid") {
        tokens.skip_line();
        break;
      }
      if (word != "facet") tokens.fail(line, rigid::detail::concat("expected 'facet' or 'endsolid', got '", word, "'"));
      tokens.expect("normal");
      for (int c = 0; c < 3; ++c) (void)tokens.number<T>();
      tokens.expect("outer");
      tokens.expect("loop");
      const auto base = std::uint32_t(soup.vertices.size());
      for (int k = 0; k < 3; ++k) {
        tokens.expect("vertex");
        Vec3<T> v;
        for (int c = 0; c < 3; ++c) v[c] = tokens.number<T>();
        soup.vertices.push_back(v);
      }
      tokens.expect("endloop");
      tokens.expect("endfacet");
      soup.triangles.push_back({base, base + 1, base + 2});
    }
  }
  if (soup.triangles.empty()) tokens.fail(tokens.line(), "no facets");
  return soup;
}

}  // namespace detail

/// Parses STL already in memory, with the file's numbering; `name` only labels error messages.
template <Scalar T>
[[nodiscard]] NumberedMesh<T> parse_stl_numbered(std::string_view bytes, const ReadOptions<T>& options = {},
                                                 std::string_view name = "<memory>") {
  require_valid(options);
  if (detail::is_binary_stl(bytes))
    return detail::weld(detail::numbered_soup(detail::parse_binary_stl<T>(bytes, name)), options);
  std::size_t start = 0;
  while (start < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[start]))) ++start;
  if (bytes.substr(start, 5) != "solid") {
    if (bytes.size() >= 84)
      throw ReadError(rigid::detail::concat(
          "'", name, "' is not STL: as binary, its header announces ", detail::little_u32(bytes.data() + 80),
          " triangles, which needs 84 + 50 * that bytes, but it has ", bytes.size(),
          "; as ASCII, it does not start with 'solid'"));
    throw ReadError(rigid::detail::concat("'", name, "' is not STL: ", bytes.size(),
                                          " bytes is too short for binary, and it does not start with 'solid'"));
  }
  return detail::weld(detail::numbered_soup(detail::parse_ascii_stl<T>(bytes, name)), options);
}

/// Parses STL already in memory (parse_stl_numbered() without the numbering).
template <Scalar T>
[[nodiscard]] TriangleMesh<T> parse_stl(std::string_view bytes, const ReadOptions<T>& options = {},
                                        std::string_view name = "<memory>") {
  return parse_stl_numbered<T>(bytes, options, name).mesh;
}

/// The mesh in an STL file, binary or ASCII, with the file's numbering (facets and corners
/// from 1); throws ReadError for a file that cannot be opened or parsed.
template <Scalar T>
[[nodiscard]] NumberedMesh<T> read_stl_numbered(const std::filesystem::path& path, const ReadOptions<T>& options = {}) {
  require_valid(options);
  const std::string bytes = detail::read_file_bytes(path);
  return parse_stl_numbered<T>(bytes, options, path.string());
}

/// The mesh in an STL file (read_stl_numbered() without the numbering).
template <Scalar T>
[[nodiscard]] TriangleMesh<T> read_stl(const std::filesystem::path& path, const ReadOptions<T>& options = {}) {
  return read_stl_numbered<T>(path, options).mesh;
}

}  // namespace rigid::io
