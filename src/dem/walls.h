#pragma once
// Rigid walls for particles: the geometry of a sphere's contact with them. The contact
// laws are those of particle pairs (contact/), with the wall as a body of infinite radius
// and mass (and of the wall material's moduli, -dem_wall_young / -dem_wall_poisson).
//
// Each shape answers one question, contact(x, r): does a sphere of radius r centred at x
// overlap it, by how much (δ > 0, m), and along which unit normal n (from the wall towards
// the sphere's centre: the direction of the repulsive force on the sphere). The contact
// point is x - (r - δ/2) n, the middle of the overlap, as for particle pairs.
//   Plane through p with unit normal n̂ (towards the particle side):
//     gap = (x - p)·n̂ - r;  contact when gap < 0: δ = -gap, n = n̂. Infinite in extent.
//   Solid axis-aligned box [lo, hi] (an obstacle; particles stay outside):
//     q = clamp(x, lo, hi) the nearest point of the box; d = |x - q|;
//     centre outside (d > 0): contact when d < r: δ = r - d, n = (x - q)/d (faces, edges
//     and corners alike);
//     centre inside (d = 0, a deep overlap): pushed out through the nearest face a,
//     δ = r + depth_a, n = ±e_a.
//   Cylinder with axis point p, unit axis â, radius R and length L along â from p, turning
//   at ω (rad/s) about â (right-handed). With s = (x - p)·â and the radial part ρ = (x - p) - s â:
//     inside (a drum: the particles move inside it, its ends open: add planes as lids):
//       for 0 <= s <= L, contact when |ρ| + r > R: δ = |ρ| + r - R, n = -ρ/|ρ| (inwards);
//     outside (a solid rod or pipe, ends closed by flat discs): q the nearest point of the
//       solid (s clamped to [0, L], ρ shortened to R), then as the box: δ = r - |x - q|,
//       n = (x - q)/|x - q|; a centre inside the solid goes out through the nearer of the
//       mantle and an end.
//     The wall moves at ω â × (c - p) at the contact point c (0 when ω = 0).
//   Solid sphere (a body of -body<N>_shape sphere) with centre c and radius R: d = |x - c|,
//     contact when d < R + r: δ = R + r - d, n = (x - c)/d (any direction at d = 0).
// In 2D (particles in the x-y plane) a cylinder's axis is z: a circle, of any length.
// Planes are at rest; boxes, cylinders and spheres may translate (`velocity`: a -body<N>_* body that
// moves, its geometry updated by the DEM each step), so their velocityAt includes it.
#include <algorithm>
#include <array>
#include <cmath>

namespace tsunagi::dem {

namespace detail {
// A sphere (centre x, radius r) against a solid whose nearest point to x is q, x outside it
// (x != q): contact when |x - q| < r, δ = r - |x - q|, n = (x - q)/|x - q|. False when the
// centre is inside (x == q: the caller pushes it out) or clear of the solid; `inside` says which.
inline bool contactWithNearestPoint(const double x[3], const double q[3], double r, double *overlap, double n[3],
                                    bool *inside) {
  double e[3], e2 = 0;
  for (int c = 0; c < 3; ++c) {
    e[c] = x[c] - q[c];
    e2 += e[c] * e[c];
  }
  *inside = !(e2 > 0);
  if (*inside || !(e2 < r * r)) return false;
  const double distance = std::sqrt(e2);
  *overlap = r - distance;
  for (int c = 0; c < 3; ++c) n[c] = e[c] / distance;
  return true;
}
} // namespace detail

struct PlaneWall {
  static constexpr bool moves = false;
  void velocityAt(const double *, double v[3]) const { v[0] = v[1] = v[2] = 0; }
  void angularVelocity(double w[3]) const { w[0] = w[1] = w[2] = 0; }
  std::array<double, 3> point, normal; // a point of the plane; unit normal into the domain
  int body = -1; // the index of its -body<N>_* body among the DEM's body walls, or -1

  bool contact(const double x[3], double r, double *overlap, double n[3]) const {
    const double gap = (x[0] - point[0]) * normal[0] + (x[1] - point[1]) * normal[1] +
                       (x[2] - point[2]) * normal[2] - r;
    if (!(gap < 0)) return false;
    *overlap = -gap;
    for (int c = 0; c < 3; ++c) n[c] = normal[c];
    return true;
  }
};

// What a wall that may translate without turning (a box, a sphere) adds to its shape.
struct TranslatingWall {
  std::array<double, 3> velocity = {0, 0, 0}; // translation, m/s
  int body = -1;                              // as PlaneWall::body
  static constexpr bool moves = true;
  void velocityAt(const double *, double v[3]) const {
    for (int c = 0; c < 3; ++c) v[c] = velocity[(size_t)c];
  }
  void angularVelocity(double w[3]) const { w[0] = w[1] = w[2] = 0; }
};

struct BoxWall : TranslatingWall {
  std::array<double, 3> lo, hi; // corners, m

  bool contact(const double x[3], double r, double *overlap, double n[3]) const {
    double q[3];
    for (int c = 0; c < 3; ++c) q[c] = std::clamp(x[c], lo[c], hi[c]);
    bool inside;
    if (detail::contactWithNearestPoint(x, q, r, overlap, n, &inside)) return true;
    if (!inside) return false;
    // Centre inside: out through the nearest face.
    int axis = 0;
    double depth = INFINITY, side = 1;
    for (int c = 0; c < 3; ++c) {
      if (x[c] - lo[c] < depth) depth = x[c] - lo[c], axis = c, side = -1;
      if (hi[c] - x[c] < depth) depth = hi[c] - x[c], axis = c, side = 1;
    }
    *overlap = r + depth;
    n[0] = n[1] = n[2] = 0;
    n[axis] = side;
    return true;
  }
};

struct CylinderWall {
  std::array<double, 3> point, axis; // a point on the axis (the start), unit axis direction
  double radius = 0, length = 0;     // m
  bool inside = true;                // the particles are inside (a drum) or outside (a rod)
  double omega = 0;                  // rad/s about the axis
  std::array<double, 3> velocity = {0, 0, 0}; // translation, m/s
  int body = -1;                     // as PlaneWall::body
  static constexpr bool moves = true;

  bool contact(const double x[3], double r, double *overlap, double n[3]) const {
    double d[3], s = 0;
    for (int c = 0; c < 3; ++c) d[c] = x[c] - point[c], s += d[c] * axis[c];
    double rho[3], rho2 = 0;
    for (int c = 0; c < 3; ++c) rho[c] = d[c] - s * axis[c], rho2 += rho[c] * rho[c];
    const double rho_len = std::sqrt(rho2);
    if (inside) {
      if (s < 0 || s > length || !(rho_len + r > radius) || !(rho_len > 0)) return false;
      *overlap = rho_len + r - radius;
      for (int c = 0; c < 3; ++c) n[c] = -rho[c] / rho_len;
      return true;
    }
    // Outside: the nearest point of the solid cylinder.
    const double s_q = std::clamp(s, 0.0, length), rho_q = std::min(rho_len, radius);
    double q[3];
    for (int c = 0; c < 3; ++c) q[c] = point[c] + s_q * axis[c] + (rho_len > 0 ? rho_q / rho_len : 0.0) * rho[c];
    bool in_solid;
    if (detail::contactWithNearestPoint(x, q, r, overlap, n, &in_solid)) return true;
    if (!in_solid) return false;
    // Centre inside the solid: out through the mantle or the nearer end.
    const double to_mantle = radius - rho_len, to_start = s, to_end = length - s;
    if (to_mantle <= std::min(to_start, to_end) && rho_len > 0) {
      *overlap = r + to_mantle;
      for (int c = 0; c < 3; ++c) n[c] = rho[c] / rho_len;
    } else {
      const double side = to_start < to_end ? -1.0 : 1.0;
      *overlap = r + std::min(to_start, to_end);
      for (int c = 0; c < 3; ++c) n[c] = side * axis[c];
    }
    return true;
  }
  // The wall's velocity at point c, ω â × (c - p) plus its translation, m/s.
  void velocityAt(const double c[3], double v[3]) const {
    const double w[3] = {omega * axis[0], omega * axis[1], omega * axis[2]};
    const double r[3] = {c[0] - point[0], c[1] - point[1], c[2] - point[2]};
    v[0] = w[1] * r[2] - w[2] * r[1] + velocity[0];
    v[1] = w[2] * r[0] - w[0] * r[2] + velocity[1];
    v[2] = w[0] * r[1] - w[1] * r[0] + velocity[2];
  }
  void angularVelocity(double w[3]) const {
    for (int c = 0; c < 3; ++c) w[c] = omega * axis[c];
  }
};

struct SphereWall : TranslatingWall {
  std::array<double, 3> centre = {0, 0, 0}; // m
  double radius = 0;                        // m

  bool contact(const double x[3], double r, double *overlap, double n[3]) const {
    const double e[3] = {x[0] - centre[0], x[1] - centre[1], x[2] - centre[2]};
    const double d2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2], reach = radius + r;
    if (!(d2 < reach * reach)) return false;
    const double d = std::sqrt(d2);
    *overlap = reach - d;
    if (d > 0) {
      for (int c = 0; c < 3; ++c) n[c] = e[c] / d;
    } else {
      n[0] = 0, n[1] = 1, n[2] = 0;
    }
    return true;
  }
};

} // namespace tsunagi::dem
