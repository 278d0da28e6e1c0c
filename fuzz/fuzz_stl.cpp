// libFuzzer entry point for the stl target (harness.hpp); built by fuzz/CMakeLists.txt.
#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return rigid::fuzz::stl(data, size);
}
