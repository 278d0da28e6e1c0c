#pragma once
// The fuzz targets, one function each, shared by the libFuzzer programs (fuzz_<target>.cpp,
// built with clang by fuzz/CMakeLists.txt) and by the seeded random-input driver that runs in
// ctest under g++ (driver.cpp). Each takes arbitrary bytes, feeds them to a public entry point
// and checks what comes back:
//   - the library may reject the input, but only with InvalidArgument (ReadError and
//     InvalidMesh are InvalidArgument) or NumericalError;
//   - anything else thrown (LogicError: an internal check failed; std::bad_alloc, a standard
//     exception, ...) and any broken invariant of an accepted input abort the process, which
//     is what a fuzzer reports as a crash (with the input that caused it).

#include <cstddef>
#include <cstdint>

namespace rigid::fuzz {

// OBJ text through io::parse_obj (tinyobjloader), then validation and mass properties.
int obj(const std::uint8_t* data, std::size_t size);
// STL bytes (binary or ASCII) through io::parse_stl in float and double, then as obj().
int stl(const std::uint8_t* data, std::size_t size);
// A triangle mesh decoded from the bytes (vertex coordinates as raw IEEE bits or small
// integers, indices possibly out of range), through welding, validation, mass properties and
// the principal frame, in float and double.
int mesh(const std::uint8_t* data, std::size_t size);

}  // namespace rigid::fuzz
