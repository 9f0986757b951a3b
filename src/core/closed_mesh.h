#pragma once
// A closed triangle surface (an STL file, core/stl_reader.h) as a solid body: its signed
// distance φ(x), negative inside, for the gas's volume penalization (-body<N>_shape mesh).
//   |φ| = the distance to the nearest triangle's nearest point q (core/triangle_geometry.h);
//   its sign = that of (x - q)·N, N the angle-weighted pseudonormal of the feature q lies on
//   (Bærentzen & Aanæs, IEEE TVCG 11:243, 2005): the face's normal, the sum of the two faces'
//   normals for an edge, and for a vertex the sum of its faces' normals each weighted by the
//   face's angle there. It is exact for a closed, consistently oriented surface, and the same
//   whichever of the triangles sharing q is found.
// build() refuses a surface that is not closed (an edge not shared by exactly two triangles),
// nor consistently oriented (two triangles running along an edge in the same direction); an
// inside-out surface (negative enclosed volume) is turned round. Vertices are matched by their
// exact coordinates, as STL files repeat them.
#include <array>
#include <string>
#include <vector>

namespace tsunagi {

class ClosedMesh {
public:
  // Returns "" or what is wrong with the surface.
  std::string build(const std::vector<std::array<double, 9>> &triangles);
  double signedDistance(const double x[3]) const;
  const std::vector<std::array<double, 9>> &triangles() const { return triangles_; }
  double volume() const { return volume_; }                  // enclosed, m³
  const std::array<double, 3> &lo() const { return lo_; }    // bounding box
  const std::array<double, 3> &hi() const { return hi_; }

private:
  std::vector<std::array<double, 9>> triangles_;
  std::vector<std::array<double, 3>> face_normal_;   // unit, outwards
  std::vector<std::array<int, 3>> vertex_;           // per triangle: a, b, c
  std::vector<std::array<int, 3>> edge_;             // per triangle: ab, ac, bc
  std::vector<std::array<double, 3>> vertex_normal_; // angle-weighted
  std::vector<std::array<double, 3>> edge_normal_;   // the sum of the two faces'
  std::vector<std::array<double, 6>> box_;           // per triangle: lo, hi
  std::array<double, 3> lo_ = {0, 0, 0}, hi_ = {0, 0, 0};
  double volume_ = 0;
};

} // namespace tsunagi
