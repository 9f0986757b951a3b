// Particle -> grid projection weights (src/coupling/projection.h): they conserve the
// particle's volume exactly, the divided kernel reproduces the exact split of a sphere by one
// grid plane, and kernels that would reach beyond the ghost cells are refused.
#include "coupling/projection.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace tsunagi::coupling;

namespace {
CellGrid grid3(bool periodic_x) {
  CellGrid g;
  g.dim = 3;
  g.origin = {0, 0, 0};
  g.h = {0.01, 0.01, 0.01};
  g.cells = {10, 8, 6};
  g.periodic = {periodic_x, false, false};
  return g;
}

ProjectionKernel kernel(const std::string &name, double sigma, const CellGrid &g, double r_max) {
  std::string message;
  auto k = ProjectionKernel::create(name, sigma, g, r_max, 2, &message);
  INFO(message);
  REQUIRE(k);
  return *k;
}

// Fraction of the sphere (x, r) inside the box [lo, hi), by the midpoint rule on an n³
// lattice over the sphere's bounding cube (error ~ 1/n of the surface shell: about 1e-3 at
// n = 400).
double sphereInBox(const double x[3], double r, const double lo[3], const double hi[3], int n) {
  long inside = 0, in_box = 0;
  const double step = 2 * r / n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const double p[3] = {x[0] - r + (i + 0.5) * step, x[1] - r + (j + 0.5) * step, x[2] - r + (k + 0.5) * step};
        const double d2 = (p[0] - x[0]) * (p[0] - x[0]) + (p[1] - x[1]) * (p[1] - x[1]) + (p[2] - x[2]) * (p[2] - x[2]);
        if (d2 > r * r) continue;
        ++inside;
        bool box = true;
        for (int a = 0; a < 3; ++a) box = box && p[a] >= lo[a] && p[a] < hi[a];
        in_box += box;
      }
  return (double)in_box / (double)inside;
}
} // namespace

TEST_CASE("Projection kernels conserve the particle volume", "[unit][projection]") {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<CellWeight> w;
  for (bool periodic : {false, true}) {
    const CellGrid g = grid3(periodic);
    for (const char *name : {"pcm", "divided", "gaussian"}) {
      const ProjectionKernel k = kernel(name, 0.006, g, 0.004);
      for (int n = 0; n < 500; ++n) {
        // Anywhere in the box, also straddling the walls and the periodic faces.
        const double x[3] = {u(rng) * 0.1, u(rng) * 0.08, u(rng) * 0.06};
        const double r = 0.001 + 0.003 * u(rng);
        k.weights(g, x, r, &w);
        double sum = 0;
        bool inside = true;
        for (const CellWeight &c : w) {
          sum += c.weight;
          CHECK(c.weight >= 0);
          for (int a = 0; a < 3; ++a)
            if (!g.periodic[a]) inside = inside && c.cell[a] >= 0 && c.cell[a] < g.cells[a];
          // Never further than the reach the kernel was accepted for (2 cells).
          const int centre[3] = {(int)std::floor(x[0] / 0.01), (int)std::floor(x[1] / 0.01),
                                 (int)std::floor(x[2] / 0.01)};
          for (int a = 0; a < 3; ++a) CHECK(std::abs(c.cell[a] - centre[a]) <= 2);
        }
        CHECK(sum == Approx(1.0).epsilon(1e-14));
        CHECK(inside); // walls keep the volume in the domain
      }
    }
  }
}

TEST_CASE("Divided kernel: exact split by one grid plane", "[unit][projection]") {
  const CellGrid g = grid3(false);
  const ProjectionKernel k = kernel("divided", 0, g, 0.004);
  std::vector<CellWeight> w;
  // Centre 1 mm below the plane x = 0.05, well inside the cell in y and z.
  const double r = 0.003, x[3] = {0.049, 0.035, 0.025};
  k.weights(g, x, r, &w);
  REQUIRE(w.size() == 2);
  // Cap of height r - 1 mm = 2 mm above the plane: V = pi h^2 (3r - h) / 3.
  const double h = 0.002, pi = 3.14159265358979323846;
  const double above = pi * h * h * (3 * r - h) / 3 / (4.0 / 3.0 * pi * r * r * r);
  for (const CellWeight &c : w) CHECK(c.weight == Approx(c.cell[0] == 5 ? above : 1 - above).epsilon(1e-13));
}

TEST_CASE("Divided kernel: edge and corner splits against the true sphere-cell overlap", "[unit][projection]") {
  // The product of the axis caps is exact for one plane and for a centre on an edge or
  // corner (by symmetry); elsewhere it approximates the true overlap. Measured here: the
  // largest error at these off-symmetric corner positions is below 0.02 of the volume.
  const CellGrid g = grid3(false);
  const ProjectionKernel k = kernel("divided", 0, g, 0.004);
  std::vector<CellWeight> w;
  const double r = 0.003;
  double worst = 0;
  for (const auto &offset : {std::array<double, 3>{0.0, 0.0, 0.0}, std::array<double, 3>{0.001, 0.0005, -0.001},
                             std::array<double, 3>{-0.0015, 0.001, 0.0008}}) {
    const double x[3] = {0.05 + offset[0], 0.04 + offset[1], 0.03 + offset[2]};
    k.weights(g, x, r, &w);
    for (const CellWeight &c : w) {
      const double lo[3] = {c.cell[0] * 0.01, c.cell[1] * 0.01, c.cell[2] * 0.01};
      const double hi[3] = {lo[0] + 0.01, lo[1] + 0.01, lo[2] + 0.01};
      worst = std::max(worst, std::fabs(c.weight - sphereInBox(x, r, lo, hi, 200)));
    }
  }
  INFO("largest |divided weight - true overlap| = " << worst);
  CHECK(worst < 0.02);
}

TEST_CASE("Projection kernels that reach past the ghost cells are refused", "[unit][projection]") {
  const CellGrid g = grid3(false);
  std::string message;
  CHECK_FALSE(ProjectionKernel::create("divided", 0, g, 0.025, 2, &message));
  CHECK(message.find("larger cells") != std::string::npos);
  CHECK_FALSE(ProjectionKernel::create("gaussian", 0.01, g, 0.001, 2, &message));
  CHECK(message.find("smaller sigma") != std::string::npos);
  CHECK_FALSE(ProjectionKernel::create("gaussian", 0, g, 0.001, 2, &message));
  CHECK_FALSE(ProjectionKernel::create("nearest", 0, g, 0.001, 2, &message));
  CHECK(message.find("pcm, divided, gaussian") != std::string::npos);
  CHECK(ProjectionKernel::create("pcm", 0, g, 0.5, 2, &message)); // pcm never reaches out
}

TEST_CASE("ParticleWeights holds each particle's kernel weights, in order", "[unit][projection]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  const CellGrid g = grid3(true);
  // pcm and divided (particles up to 4 mm in 10 mm cells) are separable: a stencil per
  // particle; divided accepted for 6 mm particles and gaussian keep lists.
  struct Case {
    const char *name;
    double r_max;
    bool separable;
  };
  for (const Case &c : {Case{"pcm", 0.004, true}, Case{"divided", 0.004, true}, Case{"divided", 0.006, false},
                        Case{"gaussian", 0.004, false}}) {
    INFO(c.name << " r_max " << c.r_max);
    const ProjectionKernel k = kernel(c.name, 0.006, g, c.r_max);
    CHECK(k.separable() == c.separable);
    const size_t n = 200;
    std::vector<double> x(3 * n), r(n);
    for (size_t p = 0; p < n; ++p) {
      x[3 * p] = u(rng) * 0.1, x[3 * p + 1] = u(rng) * 0.08, x[3 * p + 2] = u(rng) * 0.06;
      r[p] = 0.001 + 0.003 * u(rng);
    }
    ParticleWeights all;
    all.compute(k, g, n, x.data(), r.data());
    REQUIRE(all.particles() == n);
    // A flat array over cells -2..11, -2..9, -2..7 (the grid and two ghost layers).
    const int lo[3] = {-2, -2, -2}, hi[3] = {12, 10, 8};
    const long sy = hi[0] - lo[0], sz = sy * (hi[1] - lo[1]);
    auto offsetOf = [&](int i, int j, int kk) { return (long)(i - lo[0]) + (j - lo[1]) * sy + (kk - lo[2]) * sz; };
    std::vector<CellWeight> one;
    for (size_t p = 0; p < n; ++p) {
      k.weights(g, &x[3 * p], r[p], &one);
      std::vector<CellWeight> visited;
      all.forEachCell(p, [&](int i, int j, int kk, double w) { visited.push_back({{i, j, kk}, w}); });
      REQUIRE(visited.size() == one.size());
      for (size_t m = 0; m < one.size(); ++m) {
        for (int a = 0; a < 3; ++a) CHECK(visited[m].cell[a] == one[m].cell[a]);
        // Lists: the same arithmetic, equal; a stencil's shares are not renormalised.
        if (c.separable) CHECK(visited[m].weight == Approx(one[m].weight).epsilon(1e-14).margin(1e-15));
        else CHECK(visited[m].weight == one[m].weight);
      }
      // By offsets: the same cells and weights (and cells of no weight only at the base's).
      double by_cells = 0, by_offsets = 0, weight = 0;
      for (const CellWeight &v : visited) by_cells += v.weight * (double)offsetOf(v.cell[0], v.cell[1], v.cell[2]);
      all.forEachCellOffset(p, offsetOf, sy, sz, [&](long at, double w) {
        CHECK(w >= 0);
        bool of_a_weighted_cell = false; // even a node of no weight: never a cell beyond them
        for (const CellWeight &v : visited) of_a_weighted_cell = of_a_weighted_cell || at == offsetOf(v.cell[0], v.cell[1], v.cell[2]);
        CHECK(of_a_weighted_cell);
        by_offsets += w * (double)at;
        weight += w;
      });
      CHECK(by_offsets == Approx(by_cells).epsilon(1e-13));
      CHECK(weight == Approx(1.0).epsilon(1e-14));
      CHECK(all.within(p, lo, hi));
      const int tight_lo[3] = {visited[0].cell[0] + 1, lo[1], lo[2]};
      bool reaches_below = false;
      for (const CellWeight &v : visited) reaches_below = reaches_below || v.cell[0] < tight_lo[0];
      CHECK(all.within(p, tight_lo, hi) == !reaches_below);
      int top = lo[0];
      for (const CellWeight &v : visited) top = std::max(top, v.cell[0]);
      const int below_top[3] = {top, hi[1], hi[2]}, above_top[3] = {top + 1, hi[1], hi[2]};
      CHECK_FALSE(all.within(p, lo, below_top));
      CHECK(all.within(p, lo, above_top));
    }
  }
}

TEST_CASE("Divided kernel: the two-cell path gives the general path's weights", "[unit][projection]") {
  // A particle no wider than a cell takes the short path; it must split the sphere as the
  // general one does (cells and shares, to round-off), in 2D and 3D, at walls and across
  // periodic faces.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (int dim : {2, 3}) {
    CellGrid g = grid3(true);
    g.dim = dim;
    if (dim == 2) g.cells[2] = 1;
    ProjectionKernel fast = kernel("divided", 0, g, 0.005);
    REQUIRE(fast.at_most_two_cells);
    ProjectionKernel general = fast;
    general.at_most_two_cells = false;
    CHECK_FALSE(kernel("divided", 0, g, 0.0051).at_most_two_cells); // wider than half a cell
    std::vector<CellWeight> a, b;
    for (int n = 0; n < 2000; ++n) {
      // Anywhere in the box and a little beyond its walls and periodic faces.
      const double x[3] = {-0.004 + u(rng) * 0.108, -0.004 + u(rng) * 0.088, dim == 3 ? -0.004 + u(rng) * 0.068 : 0.005};
      const double r = 0.0005 + 0.0045 * u(rng);
      fast.weights(g, x, r, &a);
      general.weights(g, x, r, &b);
      // The two compute a plane's position by different sums (an ulp of 0.1 m apart), and a
      // share changes by 3/(4 r) per metre of it: round-off, amplified by 1/r.
      const double tolerance = 1e-14 + 8 * 2.2e-16 * 0.1 * 3 / (4 * r);
      // The general path keeps a share that rounds to a tiny positive value where the short
      // one gives exactly zero (and so leaves the cell out): compare the cells of weight.
      auto key = [](const CellWeight &c) { return std::array<int, 3>{c.cell[0], c.cell[1], c.cell[2]}; };
      for (const CellWeight &c : b) {
        double other = 0;
        for (const CellWeight &d : a)
          if (key(d) == key(c)) other += d.weight;
        INFO("dim " << dim << " x " << x[0] << " " << x[1] << " " << x[2] << " r " << r << " cell " << c.cell[0]
                    << " " << c.cell[1] << " " << c.cell[2] << " general " << c.weight << " two-cell " << other);
        CHECK(std::fabs(other - c.weight) <= tolerance);
      }
      for (const CellWeight &d : a) {
        bool found = false;
        for (const CellWeight &c : b) found = found || key(c) == key(d);
        CHECK(found);
      }
    }
  }
}
