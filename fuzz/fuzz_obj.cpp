// libFuzzer entry point for the obj target (harness.hpp); built by fuzz/CMakeLists.txt.
#include "harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return rigid::fuzz::obj(data, size);
}
