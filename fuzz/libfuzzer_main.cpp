// The libFuzzer entry point of one harness, chosen by MAGADCS_FUZZ_HARNESS (fuzz/CMakeLists.txt).
#include <cstddef>
#include <cstdint>

#include "harnesses.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return magadcs::fuzz::MAGADCS_FUZZ_HARNESS(data, size);
}
