// libFuzzer harness for the particle CSV reader (tsunagi::dem::csvSource, src/dem/sources.h).
// A finding is a crash, a sanitizer report, a timeout, an out-of-memory, or a broken promise
// of the interface, checked here with abort():
//  - a refusal leaves the output as it was and gives a message naming the file, with no
//    control bytes (a NUL would cut it short where it is printed as a C string);
//  - an accepted file gives at least one particle, every value finite, every radius > 0 and
//    every species a whole number >= 0.
#include "dem/sources.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char *>(data), size));
  std::vector<tsunagi::dem::ParticleSeed> out(1);
  std::string error;
  if (!tsunagi::dem::csvSource(in, "fuzz.csv", &out, &error)) {
    if (out.size() != 1 || error.find("particle file 'fuzz.csv'") != 0)
      std::abort();
    for (const char c : error)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
        std::abort();
    return 0;
  }
  if (out.empty())
    std::abort();
  for (const auto &p : out) {
    bool ok = std::isfinite(p.radius) && p.radius > 0 && p.species >= 0;
    for (int a = 0; a < 3; ++a)
      ok = ok && std::isfinite(p.x[a]) && std::isfinite(p.v[a]) && std::isfinite(p.w[a]);
    if (!ok)
      std::abort();
  }
  return 0;
}
