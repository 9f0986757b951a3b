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
// exact coordinates, as STL files repeat them. The nearest triangle is found through clusters
// of 16 triangles near each other (in the order of their centres' Morton codes): a cluster
// whose bounding box is farther than the best so far is passed over whole.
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
  // Clusters: the triangles in Morton order (order_), 16 per cluster, each cluster's bounding box.
  static constexpr size_t kCluster = 16;
  std::vector<int> order_;
  std::vector<std::array<double, 6>> cluster_box_;
  void makeClusters();
  // The nearest point q of triangle t to x, its region, and |x - q|²; `best2` updated.
  void test(size_t t, const double x[3], double *best2, size_t *nearest, int *region, double q[3]) const;
};

} // namespace tsunagi
