#include "core/closed_mesh.h"

#include "core/triangle_geometry.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>

namespace tsunagi {

namespace {
using Point = std::array<double, 3>;
Point corner(const std::array<double, 9> &t, int v) { return {t[3 * v], t[3 * v + 1], t[3 * v + 2]}; }
Point minus(const Point &u, const Point &v) { return {u[0] - v[0], u[1] - v[1], u[2] - v[2]}; }
Point cross(const Point &u, const Point &v) {
  return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
}
double dot(const Point &u, const Point &v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; }
double norm(const Point &u) { return std::sqrt(dot(u, u)); }
} // namespace

std::string ClosedMesh::build(const std::vector<std::array<double, 9>> &triangles) {
  triangles_ = triangles;
  const size_t n = triangles_.size();
  std::map<Point, int> ids;
  vertex_.assign(n, {0, 0, 0});
  for (size_t t = 0; t < n; ++t)
    for (int v = 0; v < 3; ++v) {
      const auto found = ids.emplace(corner(triangles_[t], v), (int)ids.size());
      vertex_[t][(size_t)v] = found.first->second;
    }
  volume_ = 0;
  for (const auto &t : triangles_) volume_ += dot(corner(t, 0), cross(corner(t, 1), corner(t, 2))) / 6.0;
  if (!(std::fabs(volume_) > 0)) return "it encloses no volume";
  if (volume_ < 0) { // inside out: turn every triangle round (b and c swapped)
    for (size_t t = 0; t < n; ++t) {
      for (int k = 0; k < 3; ++k) std::swap(triangles_[t][(size_t)(3 + k)], triangles_[t][(size_t)(6 + k)]);
      std::swap(vertex_[t][1], vertex_[t][2]);
    }
    volume_ = -volume_;
  }
  // Edges: each (lower id, higher id) once, used by two triangles in opposite directions.
  std::map<std::pair<int, int>, std::array<int, 3>> edges; // id, triangles seen, direction sum
  edge_.assign(n, {0, 0, 0});
  const int ends[3][2] = {{0, 1}, {0, 2}, {1, 2}}; // ab, ac, bc
  for (size_t t = 0; t < n; ++t)
    for (int e = 0; e < 3; ++e) {
      const int p = vertex_[t][(size_t)ends[e][0]], q = vertex_[t][(size_t)ends[e][1]];
      // Along the triangle's loop a -> b -> c -> a, ac runs from c to a.
      const int from = e == 1 ? q : p, to = e == 1 ? p : q;
      auto found = edges.emplace(std::make_pair(std::min(p, q), std::max(p, q)),
                                 std::array<int, 3>{(int)edges.size(), 0, 0});
      std::array<int, 3> &edge = found.first->second;
      ++edge[1];
      edge[2] += from < to ? 1 : -1;
      edge_[t][(size_t)e] = edge[0];
    }
  for (const auto &[key, edge] : edges) {
    if (edge[1] != 2)
      return "an edge is shared by " + std::to_string(edge[1]) + " triangle(s), not 2: the surface is not closed";
    if (edge[2] != 0) return "two triangles run along an edge in the same direction: the surface is not consistently oriented";
  }
  face_normal_.assign(n, {0, 0, 0});
  vertex_normal_.assign(ids.size(), {0, 0, 0});
  edge_normal_.assign(edges.size(), {0, 0, 0});
  box_.assign(n, {0, 0, 0, 0, 0, 0});
  lo_ = {INFINITY, INFINITY, INFINITY};
  hi_ = {-INFINITY, -INFINITY, -INFINITY};
  for (size_t t = 0; t < n; ++t) {
    const Point a = corner(triangles_[t], 0), b = corner(triangles_[t], 1), c = corner(triangles_[t], 2);
    Point normal = cross(minus(b, a), minus(c, a));
    const double length = norm(normal);
    for (double &x : normal) x /= length;
    face_normal_[t] = normal;
    const Point p[3] = {a, b, c};
    for (int v = 0; v < 3; ++v) { // the angle at each corner
      const Point u = minus(p[(v + 1) % 3], p[v]), w = minus(p[(v + 2) % 3], p[v]);
      const double angle = std::acos(std::clamp(dot(u, w) / (norm(u) * norm(w)), -1.0, 1.0));
      for (size_t k = 0; k < 3; ++k) vertex_normal_[(size_t)vertex_[t][(size_t)v]][k] += angle * normal[k];
    }
    for (int e = 0; e < 3; ++e)
      for (size_t k = 0; k < 3; ++k) edge_normal_[(size_t)edge_[t][(size_t)e]][k] += normal[k];
    for (size_t k = 0; k < 3; ++k) {
      box_[t][k] = std::min({a[k], b[k], c[k]});
      box_[t][3 + k] = std::max({a[k], b[k], c[k]});
      lo_[k] = std::min(lo_[k], box_[t][k]);
      hi_[k] = std::max(hi_[k], box_[t][3 + k]);
    }
  }
  makeClusters();
  return "";
}

void ClosedMesh::makeClusters() {
  // Morton codes of the centres, 10 bits per axis over the bounding box.
  auto spread = [](uint64_t v) { // the 10 bits of v to every third bit
    uint64_t r = 0;
    for (int b = 0; b < 10; ++b) r |= ((v >> b) & 1u) << (3 * b);
    return r;
  };
  std::vector<std::pair<uint64_t, int>> keys(triangles_.size());
  for (size_t t = 0; t < triangles_.size(); ++t) {
    uint64_t code = 0;
    for (size_t k = 0; k < 3; ++k) {
      const double centre = (triangles_[t][k] + triangles_[t][3 + k] + triangles_[t][6 + k]) / 3;
      const double extent = hi_[k] - lo_[k];
      const uint64_t cell = extent > 0 ? (uint64_t)std::clamp((centre - lo_[k]) / extent * 1023.0, 0.0, 1023.0) : 0;
      code |= spread(cell) << k;
    }
    keys[t] = {code, (int)t};
  }
  std::sort(keys.begin(), keys.end());
  order_.resize(keys.size());
  for (size_t t = 0; t < keys.size(); ++t) order_[t] = keys[t].second;
  cluster_box_.clear();
  for (size_t first = 0; first < order_.size(); first += kCluster) {
    std::array<double, 6> box = {INFINITY, INFINITY, INFINITY, -INFINITY, -INFINITY, -INFINITY};
    for (size_t e = first; e < std::min(first + kCluster, order_.size()); ++e)
      for (size_t k = 0; k < 3; ++k) {
        box[k] = std::min(box[k], box_[(size_t)order_[e]][k]);
        box[3 + k] = std::max(box[3 + k], box_[(size_t)order_[e]][3 + k]);
      }
    cluster_box_.push_back(box);
  }
}

void ClosedMesh::test(size_t t, const double x[3], double *best2, size_t *nearest, int *region, double q[3]) const {
  double bound2 = 0;
  for (size_t k = 0; k < 3; ++k) {
    const double gap = std::max({box_[t][k] - x[k], x[k] - box_[t][3 + k], 0.0});
    bound2 += gap * gap;
  }
  if (bound2 >= *best2) return;
  double p[3];
  const TriangleRegion r =
      nearestOnTriangle(corner(triangles_[t], 0), corner(triangles_[t], 1), corner(triangles_[t], 2), x, p);
  const double d2 = (x[0] - p[0]) * (x[0] - p[0]) + (x[1] - p[1]) * (x[1] - p[1]) + (x[2] - p[2]) * (x[2] - p[2]);
  if (d2 >= *best2) return;
  *best2 = d2, *nearest = t, *region = (int)r;
  q[0] = p[0], q[1] = p[1], q[2] = p[2];
}

double ClosedMesh::signedDistance(const double x[3]) const {
  // The nearest triangle: first the cluster whose box is nearest, then every other cluster
  // whose box is nearer than the best so far, and in it each triangle likewise.
  double best2 = INFINITY, q[3] = {0, 0, 0};
  size_t nearest = 0;
  int region_index = 0;
  auto gap2 = [&](const std::array<double, 6> &box) {
    double sum = 0;
    for (size_t k = 0; k < 3; ++k) {
      const double gap = std::max({box[k] - x[k], x[k] - box[3 + k], 0.0});
      sum += gap * gap;
    }
    return sum;
  };
  size_t first = 0;
  double closest = INFINITY;
  for (size_t c = 0; c < cluster_box_.size(); ++c) {
    const double g = gap2(cluster_box_[c]);
    if (g < closest) closest = g, first = c;
  }
  auto search = [&](size_t c) {
    for (size_t e = c * kCluster; e < std::min((c + 1) * kCluster, order_.size()); ++e)
      test((size_t)order_[e], x, &best2, &nearest, &region_index, q);
  };
  search(first);
  for (size_t c = 0; c < cluster_box_.size(); ++c)
    if (c != first && gap2(cluster_box_[c]) < best2) search(c);
  const TriangleRegion region = (TriangleRegion)region_index;
  const std::array<int, 3> &v = vertex_[nearest], &e = edge_[nearest];
  const Point &normal = region == TriangleRegion::Face      ? face_normal_[nearest]
                        : region == TriangleRegion::VertexA ? vertex_normal_[(size_t)v[0]]
                        : region == TriangleRegion::VertexB ? vertex_normal_[(size_t)v[1]]
                        : region == TriangleRegion::VertexC ? vertex_normal_[(size_t)v[2]]
                        : region == TriangleRegion::EdgeAB  ? edge_normal_[(size_t)e[0]]
                        : region == TriangleRegion::EdgeAC  ? edge_normal_[(size_t)e[1]]
                                                            : edge_normal_[(size_t)e[2]];
  const double side = (x[0] - q[0]) * normal[0] + (x[1] - q[1]) * normal[1] + (x[2] - q[2]) * normal[2];
  const double distance = std::sqrt(best2);
  return side < 0 ? -distance : distance;
}

} // namespace tsunagi
