#pragma once
// The point of a triangle (a, b, c) nearest to a point x, and which of its seven Voronoi
// regions x lies in (Ericson, Real-Time Collision Detection, 2005, §5.1.5: the barycentric
// tests of the face, the three edges and the three vertices). The particles' mesh walls
// (dem/triangle_wall.h) and the gas's mesh bodies (core/closed_mesh.h) share it.
#include <array>

namespace tsunagi {

enum class TriangleRegion { Face, VertexA, VertexB, VertexC, EdgeAB, EdgeAC, EdgeBC };

inline TriangleRegion nearestOnTriangle(const std::array<double, 3> &a, const std::array<double, 3> &b,
                                        const std::array<double, 3> &c, const double x[3], double q[3]) {
  auto dot = [](const double u[3], const double v[3]) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; };
  auto set = [&](const std::array<double, 3> &p, const double *e, double t, TriangleRegion region) {
    for (int k = 0; k < 3; ++k) q[k] = p[(size_t)k] + (e ? t * e[k] : 0.0);
    return region;
  };
  double ab[3], ac[3], ap[3], bp[3], cp[3];
  for (int k = 0; k < 3; ++k) {
    ab[k] = b[(size_t)k] - a[(size_t)k], ac[k] = c[(size_t)k] - a[(size_t)k];
    ap[k] = x[k] - a[(size_t)k], bp[k] = x[k] - b[(size_t)k], cp[k] = x[k] - c[(size_t)k];
  }
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return set(a, nullptr, 0, TriangleRegion::VertexA);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return set(b, nullptr, 0, TriangleRegion::VertexB);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return set(a, ab, d1 / (d1 - d3), TriangleRegion::EdgeAB);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return set(c, nullptr, 0, TriangleRegion::VertexC);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return set(a, ac, d2 / (d2 - d6), TriangleRegion::EdgeAC);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double bc[3] = {c[0] - b[0], c[1] - b[1], c[2] - b[2]};
    return set(b, bc, (d4 - d3) / ((d4 - d3) + (d5 - d6)), TriangleRegion::EdgeBC);
  }
  const double denominator = 1.0 / (va + vb + vc), v = vb * denominator, w = vc * denominator;
  for (int k = 0; k < 3; ++k) q[k] = a[(size_t)k] + ab[k] * v + ac[k] * w;
  return TriangleRegion::Face;
}

} // namespace tsunagi
