// Writes valid messages of every haystack_msgs type into a folder: the lcm target's seeds
// (tools/fuzz/run.sh). Usage: fuzz_lcm_seeds DIR
#include <cstdio>
#include <fstream>
#include <string>

#include "tools/fuzz/fuzz_targets.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  for (const auto& [name, bytes] : haystack::fuzz::lcmSeedMessages()) {
    const std::string path = std::string(argv[1]) + "/" + name;
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      std::fprintf(stderr, "cannot write %s\n", path.c_str());
      return 1;
    }
  }
  return 0;
}
