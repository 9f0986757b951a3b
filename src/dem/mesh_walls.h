#pragma once
// Mesh walls (-dem_wall_mesh<N>_*): triangulated surfaces from STL files (core/stl_reader.h)
// as walls for the particles, each triangle a TriangleWall (triangle_wall.h). A mesh may move
// as a rigid body: at a constant velocity v and turning at a constant rate ω about an axis
// through a point p that moves with v, so that at time t a vertex x0 of the file is at
//   x(t) = p + v t + R(ω t) (x0 - p),
// (a mesh body, -body<N>_shape mesh, translates as the body does: v t is its shift),
// R(θ) the rotation by θ about the axis (Rodrigues' formula). The place is a function of t
// alone: a restart needs no state. The triangles near a particle are found through bins over
// the search box, each holding the triangles within the reach of its cells.
// Each mesh sums the impulse its contacts give it and their angular impulse about its axis
// point (N s, N m s), for the monitor's mesh<N>_* columns (the mean force and torque over a
// window are their differences over its length).
#include "core/bodies.h"
#include "core/options.h"

#include "dem/triangle_wall.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace tsunagi::dem {

struct MeshSpec {
  std::string name; // meshN, or the label of the -body<N>_* it is
  bool body = false;
  std::string file;
  std::vector<std::array<double, 9>> vertices; // of each triangle at t = 0, m
  std::array<double, 3> velocity = {0, 0, 0};   // m/s
  std::array<double, 3> axis = {0, 0, 1};       // unit
  double rate = 0;                              // rad/s about the axis
  std::array<double, 3> axis_point = {0, 0, 0}; // at t = 0, m
  double arm = 0;                               // the farthest vertex from the axis, m
  BodySpec spec; // a body's (when `body`): its translation, velocity × ∫ profile, replaces v t
  bool moves() const {
    return rate != 0 || velocity[0] != 0 || velocity[1] != 0 || velocity[2] != 0 || (body && spec.moves());
  }
  std::array<double, 3> shiftAt(double t) const {
    return body ? spec.shiftAt(t) : std::array<double, 3>{velocity[0] * t, velocity[1] * t, velocity[2] * t};
  }
  std::array<double, 3> velocityAt(double t) const { return body ? spec.velocityAt(t) : velocity; }
};

class MeshWalls {
public:
  // The -dem_wall_mesh<N>_* options and their files, then the mesh bodies (-body<N>_shape
  // mesh, core/bodies.h) as meshes after them; refuses them in 2D.
  PetscErrorCode read(OptionRegistry &options, MPI_Comm comm, int dim, const std::vector<BodySpec> &bodies);
  bool empty() const { return meshes_.empty(); }
  size_t count() const { return meshes_.size(); }
  bool moves() const { return moves_; }
  const MeshSpec &mesh(size_t k) const { return meshes_[k]; }
  std::vector<TriangleWall> &triangles() { return triangles_; }
  const std::vector<TriangleWall> &triangles() const { return triangles_; }
  // The triangles where they are at time t, with their velocities.
  void place(double time);
  // How far any vertex may have moved since the last bins were made, at the last list build (m).
  double movedSinceBins() const;
  double time() const { return time_; }          // where the triangles are (s)
  double binsTime() const { return bins_time_; } // where they were at the last bins (s)
  // Bins over [lo, hi] for particles reaching `reach` (radius + range + skin at most) beyond
  // their centres; made anew when the meshes moved or the reach grew.
  void makeBins(const std::array<double, 3> &lo, const std::array<double, 3> &hi, double reach);
  // f(t) for each triangle t (in increasing order) that may lie within the bins' reach of x.
  template <class F> void forEachNearTriangle(const double x[3], F &&f) const {
    if (start_.empty()) return; // no bins yet
    size_t cell = 0;
    for (int a = 2; a >= 0; --a) {
      const double s = (x[a] - lo_[(size_t)a]) / width_[(size_t)a];
      const int i = s < 0 ? 0 : s >= cells_[(size_t)a] ? cells_[(size_t)a] - 1 : (int)s;
      cell = cell * (size_t)cells_[(size_t)a] + (size_t)i;
    }
    for (int k = start_[cell]; k < start_[cell + 1]; ++k) f((size_t)entries_[(size_t)k]);
  }
  // The impulse (3) and angular impulse about the axis point (3) of mesh k, this rank's.
  double *impulse(size_t k) { return &impulses_[6 * k]; }
  std::vector<double> &impulses() { return impulses_; }
  const std::vector<double> &impulses() const { return impulses_; }
  // The axis point of mesh k now (m).
  const std::array<double, 3> &axisPoint(size_t k) const { return axis_now_[k]; }
  std::size_t bytes() const;
  // The fastest any point of a mesh moves now, |v| + |ω| times its farthest vertex from the axis (m/s).
  double fastestPoint() const {
    double most = 0;
    for (const MeshSpec &m : meshes_)
      most = std::max(most, length(m.velocityAt(time_)) + std::fabs(m.rate) * m.arm);
    return most;
  }

private:
  static double length(const std::array<double, 3> &v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
  std::vector<MeshSpec> meshes_;
  std::vector<TriangleWall> triangles_;
  std::vector<size_t> first_; // each mesh's first triangle
  std::vector<std::array<double, 3>> axis_now_;
  std::vector<double> impulses_;
  bool moves_ = false;
  double time_ = 0, bins_time_ = -1, bins_reach_ = 0;
  // Bins: cells_ per axis of width width_ from lo_, and the triangles of each (CSR, x fastest).
  std::array<int, 3> cells_ = {0, 0, 0};
  std::array<double, 3> lo_ = {0, 0, 0}, width_ = {1, 1, 1};
  std::vector<int> start_, entries_;
};

} // namespace tsunagi::dem
