#pragma once
// The axis of a vector's largest component in magnitude: gravity's, for the vertical of a bed
// and for the rank layouts that avoid cutting along it.
#include <cmath>

namespace tsunagi {

// Among the first n components of v, the index of the largest |v_a| (the first of equal ones);
// -1 when all are zero.
inline int strongestAxis(const double *v, int n) {
  int axis = -1;
  double strongest = 0;
  for (int a = 0; a < n; ++a)
    if (std::fabs(v[a]) > strongest) strongest = std::fabs(v[a]), axis = a;
  return axis;
}

} // namespace tsunagi
