#pragma once
// One triangle of a mesh wall (-dem_wall_mesh<N>_file, an STL surface): its contact with a
// sphere, as the other walls' (walls.h). A mesh is a thin shell: both sides repel.
//   q = the point of the triangle nearest to the centre x, found in the Voronoi regions of
//   the triangle (its face, three edges, three vertices); d = |x - q|; contact when d < r:
//   δ = r - d, n = (x - q)/d (the face's normal when x lies on the triangle).
// A sphere touching a mesh near a shared edge or vertex finds that point on every triangle
// that has it. The loop over a particle's triangles (DemSolver::forEachTriangleContact)
// keeps one contact per point: a contact is dropped when another triangle of the particle
// contains its point and is nearer there (the face of a concave or convex fold next to an
// edge), or as near with a lower index (a flat joint: one of the equal contacts).
// The mesh moves as a rigid body: at velocity v plus a turn ω about an axis through p (the
// axis point moving with v), so the wall's velocity at c is v + ω × (c - p).
#include "core/triangle_geometry.h"

#include <array>
#include <cmath>

namespace tsunagi::dem {

struct TriangleWall {
  std::array<double, 3> a = {0, 0, 0}, b = {0, 0, 0}, c = {0, 0, 0}; // the vertices, m
  std::array<double, 3> velocity = {0, 0, 0};   // the mesh's translation, m/s
  std::array<double, 3> omega = {0, 0, 0};      // its angular velocity, rad/s
  std::array<double, 3> axis_point = {0, 0, 0}; // a point of the axis now, m
  int mesh = 0;  // which mesh (0 for -dem_wall_mesh1_*)
  int body = -1; // as PlaneWall::body (meshes are not bodies)
  static constexpr bool moves = true;

  // The nearest point q of the triangle to x, and the region of x (core/triangle_geometry.h).
  TriangleRegion nearest(const double x[3], double q[3]) const { return nearestOnTriangle(a, b, c, x, q); }

  bool contact(const double x[3], double r, double *overlap, double n[3]) const {
    double q[3];
    nearest(x, q);
    return contactFrom(x, q, r, overlap, n);
  }
  // The contact of a sphere (x, r) whose nearest point on the triangle is q.
  bool contactFrom(const double x[3], const double q[3], double r, double *overlap, double n[3]) const {
    double e[3];
    for (int k = 0; k < 3; ++k) e[k] = x[k] - q[k];
    const double d2 = dot(e, e);
    if (!(d2 < r * r)) return false;
    if (d2 > 1e-24 * r * r) { // else on the triangle (to round-off): the face's normal
      const double d = std::sqrt(d2);
      *overlap = r - d;
      for (int k = 0; k < 3; ++k) n[k] = e[k] / d;
      return true;
    }
    double ab[3], ac[3];
    for (int k = 0; k < 3; ++k) ab[k] = b[k] - a[k], ac[k] = c[k] - a[k];
    n[0] = ab[1] * ac[2] - ab[2] * ac[1];
    n[1] = ab[2] * ac[0] - ab[0] * ac[2];
    n[2] = ab[0] * ac[1] - ab[1] * ac[0];
    const double length = std::sqrt(dot(n, n));
    for (int k = 0; k < 3; ++k) n[k] /= length;
    *overlap = r;
    return true;
  }

  void velocityAt(const double p[3], double v[3]) const {
    const double arm[3] = {p[0] - axis_point[0], p[1] - axis_point[1], p[2] - axis_point[2]};
    v[0] = velocity[0] + omega[1] * arm[2] - omega[2] * arm[1];
    v[1] = velocity[1] + omega[2] * arm[0] - omega[0] * arm[2];
    v[2] = velocity[2] + omega[0] * arm[1] - omega[1] * arm[0];
  }
  void angularVelocity(double w[3]) const {
    for (int k = 0; k < 3; ++k) w[k] = omega[(size_t)k];
  }

private:
  static double dot(const double u[3], const double v[3]) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; }
};

} // namespace tsunagi::dem
