// Grid -> particle interpolation on the staggered lattices (src/coupling/interpolation.h):
// exact for linear fields inside the lattice, weights summing to one, values held beyond
// the outer nodes at walls, indices running into the ghost layer on periodic axes.
#include "coupling/interpolation.h"

#include <catch2/catch.hpp>

#include <random>

using namespace tsunagi::coupling;

namespace {
const std::array<double, 3> origin = {0.1, -0.2, 0.0}, h = {0.01, 0.02, 0.015};
const std::array<int, 3> cells = {10, 6, 8};
double linear(double x, double y, double z) { return 1.0 + 2.0 * x - 3.0 * y + 4.0 * z; }
} // namespace

TEST_CASE("Staggered interpolation is exact for linear fields", "[unit][interpolation]") {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int lattice = -1; lattice < 3; ++lattice) { // -1: cell centres; d: faces of component d
    const std::array<bool, 3> walls = {false, false, false};
    const StaggeredLattice l = lattice < 0 ? StaggeredLattice::cellCentres(3, origin, h, cells, walls)
                                           : StaggeredLattice::faces(lattice, 3, origin, h, cells, walls);
    auto node = [&](int a, int n) { return l.origin[a] + (n + l.offset[a]) * l.h[a]; };
    for (int trial = 0; trial < 200; ++trial) {
      // Anywhere between the first and the last node along every axis.
      double x[3];
      for (int a = 0; a < 3; ++a) x[a] = node(a, 0) + u(rng) * (node(a, l.nodes[a] - 1) - node(a, 0));
      double weights = 0;
      forEachInterpolationNode(l, x, [&](int i, int j, int k, double w) {
        weights += w;
        CHECK(i >= 0);
        CHECK(i < l.nodes[0]);
        CHECK(j < l.nodes[1]);
        CHECK(k < l.nodes[2]);
      });
      CHECK(weights == Approx(1.0).epsilon(1e-14));
      const double value =
          interpolate(l, x, [&](int i, int j, int k) { return linear(node(0, i), node(1, j), node(2, k)); });
      CHECK(value == Approx(linear(x[0], x[1], x[2])).epsilon(1e-13));
    }
  }
}

TEST_CASE("Staggered interpolation near walls and across periodic faces", "[unit][interpolation]") {
  // Cell centres with walls: within half a cell of a wall the value of the first centre is held.
  const StaggeredLattice walls = StaggeredLattice::cellCentres(3, origin, h, cells, {false, false, false});
  const double near_wall[3] = {origin[0] + 0.2 * h[0], origin[1] + 3.5 * h[1], origin[2] + 4.5 * h[2]};
  const double held = interpolate(walls, near_wall, [&](int i, int j, int k) { return (double)(100 * i + 10 * j + k); });
  CHECK(held == Approx(0 * 100 + 3 * 10 + 4)); // i = 0 held, j and k on nodes
  // Periodic x: a point in the first half cell uses the node at index -1 (the ghost of the last).
  const StaggeredLattice periodic = StaggeredLattice::cellCentres(3, origin, h, cells, {true, false, false});
  int lowest = 1000;
  forEachInterpolationNode(periodic, near_wall, [&](int i, int, int, double) { lowest = std::min(lowest, i); });
  CHECK(lowest == -1);
  // 2D uses 4 nodes.
  const StaggeredLattice flat = StaggeredLattice::faces(0, 2, origin, h, cells, {false, false, false});
  int count = 0;
  const double x[3] = {origin[0] + 3.3 * h[0], origin[1] + 2.7 * h[1], 0.0};
  forEachInterpolationNode(flat, x, [&](int, int, int k, double) {
    ++count;
    CHECK(k == 0);
  });
  CHECK(count == 4);
}

TEST_CASE("Face lattices without their fixed boundary faces", "[unit][interpolation]") {
  // Faces of component 1 with both boundary faces left out (first = 1, nodes = N): no weight
  // ever lands on face 0 or N; between a boundary and the first interior face the interior
  // face's value is held (weight 1); inside, the weights are the full lattice's.
  const std::array<bool, 3> walls = {false, false, false};
  StaggeredLattice full = StaggeredLattice::faces(1, 3, origin, h, cells, walls), inner = full;
  inner.first[1] = 1;
  inner.nodes[1] = cells[1];
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  int near_boundary = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double x[3] = {origin[0] + u(rng) * cells[0] * h[0], origin[1] + u(rng) * cells[1] * h[1],
                         origin[2] + u(rng) * cells[2] * h[2]};
    double weights = 0, on_boundary = 0;
    forEachInterpolationNode(inner, x, [&](int, int j, int, double w) {
      weights += w;
      if (j == 0 || j == cells[1]) on_boundary += w;
    });
    CHECK(weights == Approx(1.0).epsilon(1e-14));
    CHECK(on_boundary == 0.0);
    // The value along y: held at the interior face next to a boundary, as the full lattice inside.
    auto value = [](int, int j, int) { return (double)j; };
    const double s = (x[1] - origin[1]) / h[1];
    if (s < 1.0 || s > cells[1] - 1.0) {
      ++near_boundary;
      CHECK(interpolate(inner, x, value) == Approx(s < 1.0 ? 1.0 : cells[1] - 1.0).epsilon(1e-14));
    } else {
      CHECK(interpolate(inner, x, value) == Approx(interpolate(full, x, value)).epsilon(1e-14));
    }
  }
  CHECK(near_boundary > 50);
}
