#pragma once
// Rank layouts of a box: how many blocks along each axis. Both the gas grid and the DEM's
// particle blocks take the factorization of the rank count with the least cut area (what a
// halo exchange scales with), each with its own rule for which layouts fit.
#include <array>
#include <cmath>

namespace tsunagi {

// The internal face area of `blocks` over a box of `length` (cells or metres) along its dim
// axes: Σ_a (p_a - 1) Π_{b≠a} length_b.
inline double cutArea(int dim, const std::array<double, 3> &length, const std::array<int, 3> &blocks) {
  double area = 0;
  for (int a = 0; a < dim; ++a) {
    double face = 1;
    for (int b = 0; b < dim; ++b)
      if (b != a) face *= length[(size_t)b];
    area += (blocks[(size_t)a] - 1) * face;
  }
  return area;
}

// Of the layouts p_x p_y p_z = ranks (p = 1 beyond dim) that fits(p) accepts, the one of least
// cut area into *best; of equal areas (to 1e-12 relative) the first with p_x, then p_y,
// ascending, unless prefer(p, *best) takes the later one. False when none fits.
template <class Fits, class Prefer>
bool leastCutLayout(int dim, int ranks, const std::array<double, 3> &length, Fits &&fits, Prefer &&prefer,
                    std::array<int, 3> *best) {
  bool found = false;
  double best_area = 0;
  for (int px = 1; px <= ranks; ++px) {
    if (ranks % px) continue;
    for (int py = 1; py <= ranks / px; ++py) {
      if ((ranks / px) % py) continue;
      const std::array<int, 3> blocks = {px, py, ranks / (px * py)};
      if (dim < 3 && blocks[2] != 1) continue;
      if (!fits(blocks)) continue;
      const double area = cutArea(dim, length, blocks);
      const double tolerance = 1e-12 * std::fmax(area, best_area);
      bool better = !found || area < best_area - tolerance;
      if (found && !better && std::fabs(area - best_area) <= tolerance) better = prefer(blocks, *best);
      if (better) {
        *best = blocks;
        best_area = area;
        found = true;
      }
    }
  }
  return found;
}

} // namespace tsunagi
