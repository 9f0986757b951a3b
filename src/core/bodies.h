#pragma once
// Solid bodies of a scene (docs/physics.md §7): objects that the gas sees (volume
// penalization, fluid/body_penalization.h), described once, read from the indexed options
//   -body<N>_shape box|cylinder|sphere|mesh
//   -body<N>_box x0,y0[,z0],x1,y1[,z1]      corners of a box (2D: 4 numbers)
//   -body<N>_centre x,y[,z]                 a sphere's centre, a cylinder's axis point
//   -body<N>_radius R                       sphere, cylinder
//   -body<N>_axis ax,ay,az                  a cylinder's axis (default z: a circle in 2D)
//   -body<N>_length L                       a cylinder's length along its axis from the
//                                           axis point (0, the default: endless)
//   -body<N>_file PATH                      a mesh's closed STL surface (3D; core/closed_mesh.h)
//   -body<N>_scale S, -body<N>_offset x,y,z a mesh's units to metres, then its shift
//   -body<N>_velocity ux,uy[,uz]            translation velocity (m/s; default at rest)
//   -body<N>_velocity_profile EXPR          of t, multiplying the velocity (default 1)
//   -body<N>_spin RATE                      a cylinder turning about its axis (rad/s,
//                                           right-handed; its shape does not change)
//   -body<N>_temperature T                  held at T (K) with -heat: the gas in it, and
//                                           its wall for the particles (default: neither)
//   -body<N>_name LABEL                     its monitor columns' prefix (default bodyN)
// numbered from 1 without gaps. A body moves by translation only: its displacement at t
// is velocity × ∫₀ᵗ profile dt', so the shape's position is a function of t (no state to
// keep across a restart).
//
// Each shape answers with its signed distance φ(x, t) (m): negative inside the solid,
// positive outside, |∇φ| = 1 away from edges. Box: the distance to the nearest face
// (outside, the distance to the box, edges and corners included). Sphere: |x - c| - R.
// Cylinder: with s = (x - p)·â and the radial distance ρ = |(x - p) - s â|, the solid
// 0 ≤ s ≤ L, ρ ≤ R (closed flat ends); endless (L = 0): φ = ρ - R. Mesh: the distance to the
// nearest triangle, signed by the pseudonormal there (core/closed_mesh.h).
#include "core/closed_mesh.h"
#include "core/expression.h"
#include "core/options.h"

#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace tsunagi {

struct BodySpec {
  enum class Shape { Box, Cylinder, Sphere, Mesh };
  int number = 0;
  std::string name;
  Shape shape = Shape::Box;
  std::array<double, 3> lo = {0, 0, 0}, hi = {0, 0, 0}; // box corners, m (2D: z endless)
  std::array<double, 3> centre = {0, 0, 0};             // m
  std::array<double, 3> axis = {0, 0, 1};               // unit
  double radius = 0, length = 0;                        // m (length 0: endless)
  std::array<double, 3> velocity = {0, 0, 0};           // m/s
  Expression profile;                                   // of t; empty: 1
  double temperature = NAN;                             // K; NaN: not held
  double spin = 0;                                      // rad/s about a cylinder's axis
  std::string file;                                     // a mesh's STL file
  std::shared_ptr<const ClosedMesh> mesh;               // its surface, in m (shared by the copies)

  std::string option(const std::string &suffix) const { return "-body" + std::to_string(number) + "_" + suffix; }
  bool heated() const { return !std::isnan(temperature); }
  bool moves() const { return velocity[0] != 0 || velocity[1] != 0 || velocity[2] != 0; }
  // ∫₀ᵗ profile dt' (s): t for a body without a profile.
  double travelTime(double t) const;
  // The body's velocity at t (m/s).
  std::array<double, 3> velocityAt(double t) const;
  // φ at x for a body displaced by `shift` (m) from its given position.
  double signedDistance(const double x[3], const std::array<double, 3> &shift) const;
  // The shift of the body at t: velocity × travelTime(t).
  std::array<double, 3> shiftAt(double t) const;
  // The velocity of the body's material at x (m) at t: its translation plus, for a spinning
  // cylinder, spin â × (x - p), p the axis point where the body is at t.
  std::array<double, 3> velocityAt(const double x[3], double t) const;
};

// Reads every -body<N>_* (with -help, declares those of N = 1 for the reference). `dim` is
// the gas grid's (2 or 3): a box then takes 2 dim numbers, a centre dim.
PetscErrorCode readBodies(OptionRegistry &options, MPI_Comm comm, int dim, std::vector<BodySpec> *bodies);

} // namespace tsunagi
