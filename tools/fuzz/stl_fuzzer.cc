// libFuzzer entry of the stl target (tools/fuzz/README.md); the work is in fuzz_targets.cc.
#include "tools/fuzz/fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return haystack::fuzz::fuzzStl(data, size);
}
