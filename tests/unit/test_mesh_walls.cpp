// Mesh walls: the triangle's nearest point in each Voronoi region (triangle_wall.h) against
// points placed by hand, the STL reader (core/stl_reader.h) on files written here, and a closed
// mesh's signed distance (core/closed_mesh.h) against the box body's.
#include "core/bodies.h"
#include "core/closed_mesh.h"
#include "core/stl_reader.h"
#include "dem/triangle_wall.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

using namespace tsunagi;
using namespace tsunagi::dem;

namespace {
// The right triangle (0,0,0), (1,0,0), (0,1,0) in z = 0.
TriangleWall unitTriangle() {
  TriangleWall w;
  w.a = {0, 0, 0};
  w.b = {1, 0, 0};
  w.c = {0, 1, 0};
  return w;
}

std::string temporaryPath(const char *name) { return std::string("/tmp/tsunagi_test_") + name; }
} // namespace

TEST_CASE("Triangle wall: the nearest point in each region", "[unit][walls]") {
  const TriangleWall w = unitTriangle();
  double q[3];
  struct Case {
    double x[3], q[3];
    TriangleRegion region;
  };
  const Case cases[] = {
      {{0.2, 0.3, 0.5}, {0.2, 0.3, 0}, TriangleRegion::Face},    // above the face
      {{0.2, 0.3, -0.5}, {0.2, 0.3, 0}, TriangleRegion::Face},   // below: a shell has two sides
      {{-1, -1, 0.1}, {0, 0, 0}, TriangleRegion::VertexA},       // beyond a
      {{2, -0.5, 0}, {1, 0, 0}, TriangleRegion::VertexB},        // beyond b
      {{-0.2, 3, 1}, {0, 1, 0}, TriangleRegion::VertexC},        // beyond c
      {{0.4, -2, 0.3}, {0.4, 0, 0}, TriangleRegion::EdgeAB},     // outside ab
      {{-2, 0.7, -0.3}, {0, 0.7, 0}, TriangleRegion::EdgeAC},    // outside ac
      {{1, 1, 0.2}, {0.5, 0.5, 0}, TriangleRegion::EdgeBC},      // outside bc
  };
  for (const Case &c : cases) {
    CHECK(w.nearest(c.x, q) == c.region);
    for (int k = 0; k < 3; ++k) CHECK(q[k] == Approx(c.q[k]).margin(1e-15));
  }
}

TEST_CASE("Triangle wall: overlap and normal, moving mesh velocity", "[unit][walls]") {
  TriangleWall w = unitTriangle();
  double overlap, n[3];
  const double above[3] = {0.2, 0.2, 0.05};
  REQUIRE(w.contact(above, 0.1, &overlap, n));
  CHECK(overlap == Approx(0.05).epsilon(1e-12));
  CHECK(n[2] == Approx(1));
  const double below[3] = {0.2, 0.2, -0.05};
  REQUIRE(w.contact(below, 0.1, &overlap, n));
  CHECK(n[2] == Approx(-1));
  // Past the edge bc: the normal from the edge's nearest point to the centre.
  const double beyond[3] = {0.55, 0.55, 0};
  REQUIRE(w.contact(beyond, 0.1, &overlap, n));
  CHECK(overlap == Approx(0.1 - 0.05 * std::sqrt(2.0)).epsilon(1e-12));
  CHECK(n[0] == Approx(std::sqrt(0.5)));
  CHECK(n[1] == Approx(std::sqrt(0.5)));
  const double far[3] = {0.2, 0.2, 0.2};
  CHECK_FALSE(w.contact(far, 0.1, &overlap, n));
  // A centre on the triangle: the face normal, the whole radius.
  const double on[3] = {0.2, 0.2, 0};
  REQUIRE(w.contact(on, 0.1, &overlap, n));
  CHECK(overlap == Approx(0.1));
  CHECK(std::fabs(n[2]) == Approx(1));
  // v + ω × (c - p): turning at 2 rad/s about z through (1, 0, 0), moving at (0, 0, 3).
  w.omega = {0, 0, 2};
  w.axis_point = {1, 0, 0};
  w.velocity = {0, 0, 3};
  double v[3];
  const double point[3] = {1, 0.5, 0};
  w.velocityAt(point, v);
  CHECK(v[0] == Approx(-1));
  CHECK(v[1] == Approx(0).margin(1e-15));
  CHECK(v[2] == Approx(3));
}

TEST_CASE("STL reader: ASCII and binary, degenerate triangles, bad files", "[unit][stl]") {
  const std::string ascii = temporaryPath("ascii.stl");
  {
    std::ofstream f(ascii);
    f << "solid part\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n"
         "  endloop\n endfacet\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 1 1\n"
         "   vertex 2 2 2\n  endloop\n endfacet\nendsolid part\n";
  }
  StlSurface surface;
  CHECK(parseStl(ascii, &surface).empty());
  REQUIRE(surface.triangles.size() == 1);
  CHECK(surface.degenerate == 1); // the second: three points on a line
  CHECK(surface.triangles[0][3] == 1);
  CHECK(surface.triangles[0][7] == 1);

  const std::string binary = temporaryPath("binary.stl");
  {
    std::ofstream f(binary, std::ios::binary);
    char header[80] = "solid but binary"; // a binary header may start with "solid"
    f.write(header, 80);
    const uint32_t count = 1;
    f.write(reinterpret_cast<const char *>(&count), 4); // the test machine is little-endian
    const float record[12] = {0, 0, 1, 0.5f, 0, 0, 1.5f, 0, 0, 0.5f, 2, 0};
    f.write(reinterpret_cast<const char *>(record), sizeof record);
    const uint16_t attribute = 0;
    f.write(reinterpret_cast<const char *>(&attribute), 2);
  }
  CHECK(parseStl(binary, &surface).empty());
  REQUIRE(surface.triangles.size() == 1);
  CHECK(surface.triangles[0][0] == 0.5);
  CHECK(surface.triangles[0][7] == 2);

  const std::string truncated = temporaryPath("truncated.stl");
  {
    std::ofstream f(truncated);
    f << "solid part\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0\n";
  }
  CHECK(parseStl(truncated, &surface).find("vertex 2 in triangle 1") != std::string::npos);
  const std::string text = temporaryPath("text.stl");
  {
    std::ofstream f(text);
    f << "this is not a mesh\n";
  }
  CHECK(parseStl(text, &surface).find("neither binary STL") != std::string::npos);
  CHECK(parseStl(temporaryPath("missing.stl"), &surface) == "it cannot be opened");
  const std::string flat = temporaryPath("flat.stl");
  {
    std::ofstream f(flat);
    f << "solid part\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 0 0 0\n   vertex 1 0 0\n"
         "  endloop\n endfacet\nendsolid\n";
  }
  CHECK(parseStl(flat, &surface) == "it has no triangle of non-zero area");
  for (const std::string &p : {ascii, binary, truncated, text, flat}) std::remove(p.c_str());
}

namespace {
// The 12 triangles of the box [lo, hi], outward, as a closed surface.
std::vector<std::array<double, 9>> boxTriangles(const std::array<double, 3> &lo, const std::array<double, 3> &hi) {
  auto corner = [&](int i, int j, int k) {
    return std::array<double, 3>{i ? hi[0] : lo[0], j ? hi[1] : lo[1], k ? hi[2] : lo[2]};
  };
  std::vector<std::array<double, 9>> triangles;
  auto quad = [&](std::array<double, 3> a, std::array<double, 3> b, std::array<double, 3> c, std::array<double, 3> d) {
    triangles.push_back({a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]});
    triangles.push_back({a[0], a[1], a[2], c[0], c[1], c[2], d[0], d[1], d[2]});
  };
  quad(corner(0, 0, 0), corner(0, 1, 0), corner(1, 1, 0), corner(1, 0, 0)); // z = lo, normal -z
  quad(corner(0, 0, 1), corner(1, 0, 1), corner(1, 1, 1), corner(0, 1, 1)); // z = hi
  quad(corner(0, 0, 0), corner(1, 0, 0), corner(1, 0, 1), corner(0, 0, 1)); // y = lo
  quad(corner(0, 1, 0), corner(0, 1, 1), corner(1, 1, 1), corner(1, 1, 0)); // y = hi
  quad(corner(0, 0, 0), corner(0, 0, 1), corner(0, 1, 1), corner(0, 1, 0)); // x = lo
  quad(corner(1, 0, 0), corner(1, 1, 0), corner(1, 1, 1), corner(1, 0, 1)); // x = hi
  return triangles;
}
} // namespace

TEST_CASE("Closed mesh: a box's signed distance, inside out too, and open surfaces refused", "[unit][bodies]") {
  const std::array<double, 3> lo = {0.1, -0.2, 0.3}, hi = {0.6, 0.4, 0.5};
  BodySpec box;
  box.shape = BodySpec::Shape::Box;
  box.lo = lo;
  box.hi = hi;
  const std::vector<std::array<double, 9>> triangles = boxTriangles(lo, hi);
  std::vector<std::array<double, 9>> inverted = triangles;
  for (std::array<double, 9> &t : inverted)
    for (int k = 0; k < 3; ++k) std::swap(t[(size_t)(3 + k)], t[(size_t)(6 + k)]);
  for (const std::vector<std::array<double, 9>> *surface : {&triangles, (const std::vector<std::array<double, 9>> *)&inverted}) {
    ClosedMesh mesh;
    REQUIRE(mesh.build(*surface).empty());
    CHECK(mesh.volume() == Approx(0.5 * 0.6 * 0.2).epsilon(1e-12));
    // Points on a grid through the box and around it: faces, edges, corners and the inside.
    double worst = 0;
    for (int i = -3; i <= 13; ++i)
      for (int j = -3; j <= 13; ++j)
        for (int k = -3; k <= 13; ++k) {
          const double x[3] = {lo[0] + (hi[0] - lo[0]) * (i + 0.37) / 10, lo[1] + (hi[1] - lo[1]) * (j + 0.21) / 10,
                               lo[2] + (hi[2] - lo[2]) * (k + 0.53) / 10};
          worst = std::max(worst, std::fabs(mesh.signedDistance(x) - box.signedDistance(x, {0, 0, 0})));
        }
    CHECK(worst < 1e-12);
  }
  ClosedMesh open;
  std::vector<std::array<double, 9>> lidless(triangles.begin() + 2, triangles.end());
  CHECK(open.build(lidless).find("not closed") != std::string::npos);
  std::vector<std::array<double, 9>> flipped = triangles;
  for (int k = 0; k < 3; ++k) std::swap(flipped[0][(size_t)(3 + k)], flipped[0][(size_t)(6 + k)]);
  CHECK(open.build(flipped).find("not consistently oriented") != std::string::npos);
}
