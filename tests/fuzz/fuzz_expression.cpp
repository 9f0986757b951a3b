// libFuzzer harness for the expression compiler and evaluator (src/core/expression.h).
// A finding is a crash, a sanitizer report, a timeout, an out-of-memory, or a broken promise
// of the interface, checked here with abort():
//  - a failed compile leaves the expression empty and gives a message that names a position;
//  - a compiled expression evaluates without touching memory outside its stack, and one that
//    says it does not depend on t gives the same value (bit for bit, or NaN both) at any t.
#include "core/expression.h"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {
bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  const std::string text(reinterpret_cast<const char *>(data), size);
  tsunagi::Expression e;
  std::string error;
  if (!tsunagi::Expression::compile(text, e, error)) {
    if (!e.empty() || error.find(" at position ") == std::string::npos)
      std::abort();
    return 0;
  }
  if (e.empty() || e.text() != text)
    std::abort();
  // Points inside a box, on its faces, far away and not finite: evaluate() cannot fail.
  static const double points[][4] = {{0, 0, 0, 0},       {0.5, -0.25, 1e-3, 1},  {-1, 2, -3, 1e9},
                                     {1e300, -1e300, 0, 4.9e-324}, {NAN, 0, INFINITY, -0.0}};
  for (const auto &p : points) {
    const double v = e.evaluate(p[0], p[1], p[2], p[3]);
    if (e.isTimeIndependent() && !same(v, e.evaluate(p[0], p[1], p[2], 12345.0)))
      std::abort();
  }
  return 0;
}
