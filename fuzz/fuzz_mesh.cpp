// libFuzzer entry point for the mesh target (harness.hpp); built by fuzz/CMakeLists.txt.
#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return rigid::fuzz::mesh(data, size);
}
