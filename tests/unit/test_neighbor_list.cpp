// Linked-cell neighbour list against an O(n²) minimum-image reference.
//
// The reference tests every pair i < j with the definition in neighbor_list.h: along a
// periodic axis the image m = -lround((x_j - x_i) / L), shift = m L, and the pair is listed
// when |(x_j - x_i) + shift|² < (r_i + r_j + skin)². The cell search must give the same set of
// (i, j, shift), bit for bit, on random configurations in 2D and 3D with polydisperse radii
// (ratio up to 3), every combination of periodic axes, boxes with 1, 2, 3 and many cells
// along an axis, particles exactly on cell and box boundaries and outside the box, and
// n = 0, 1, 2, 500, 5000. A few closed-form cases fix the shift convention, the strict
// cutoff and the tie at half a box length; needsRebuild is checked for the Verlet criterion
// and across periodic boundaries. A timing print for 1e5 particles at solid fraction 0.5
// closes the file (a print, not an assertion).
#include "dem/neighbor_list.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

using namespace tsunagi::dem;

namespace {

struct Pair {
  int i, j;
  double shift[3];
  bool operator<(const Pair &o) const {
    return std::tie(i, j, shift[0], shift[1], shift[2]) <
           std::tie(o.i, o.j, o.shift[0], o.shift[1], o.shift[2]);
  }
  bool operator==(const Pair &o) const {
    return i == o.i && j == o.j && shift[0] == o.shift[0] && shift[1] == o.shift[1] &&
           shift[2] == o.shift[2];
  }
};

std::vector<Pair> bruteForcePairs(const std::vector<double> &x, const std::vector<double> &r,
                                  const SearchBox &box, double skin) {
  const int n = static_cast<int>(r.size());
  const int dim = box.dim;
  double r_max = 0;
  for (double ri : r)
    r_max = std::max(r_max, ri);
  // No pair is closer along one axis than in all (partial sums of squares only grow), and
  // none has a cutoff above this: a pair is dropped as soon as one axis exceeds it.
  const double cutoff_max = (r_max + r_max) + skin;
  double length[3];
  for (int a = 0; a < 3; ++a)
    length[a] = box.hi[a] - box.lo[a];
  std::vector<Pair> pairs;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      Pair p{i, j, {0, 0, 0}};
      double d2 = 0;
      for (int a = 0; a < dim && d2 < cutoff_max * cutoff_max; ++a) {
        const double dx = x[3 * j + a] - x[3 * i + a];
        if (box.periodic[a] && !(std::abs(dx) < 0.49 * length[a])) { // else m = 0 (faster)
          const long m = -std::lround(dx / length[a]);
          p.shift[a] = static_cast<double>(m) * length[a];
        }
        const double d = dx + p.shift[a];
        d2 += d * d;
      }
      const double cutoff = (r[i] + r[j]) + skin;
      if (d2 < cutoff * cutoff)
        pairs.push_back(p);
    }
  }
  return pairs;
}

std::string show(const Pair &p) {
  std::ostringstream out;
  out << "(" << p.i << ", " << p.j << ") shift (" << p.shift[0] << ", " << p.shift[1] << ", "
      << p.shift[2] << ")";
  return out.str();
}

// The pairs of a list, checking its structure on the way: row bounds, j > i, rows in
// strictly ascending order (so no pair twice), shifts only with a periodic axis.
std::vector<Pair> listedPairs(const NeighborList &list, int n, const SearchBox &box) {
  REQUIRE(list.offsets.size() == static_cast<size_t>(n) + 1);
  REQUIRE(list.offsets[0] == 0);
  REQUIRE(list.offsets[n] == static_cast<int>(list.partners.size()));
  const bool periodic = box.periodic[0] || box.periodic[1] || (box.dim == 3 && box.periodic[2]);
  REQUIRE(list.shift.size() == (periodic ? 3 * list.partners.size() : 0));
  REQUIRE(list.size() == static_cast<int>(list.partners.size()));
  bool monotone = true;
  for (int i = 0; i < n; ++i)
    monotone = monotone && list.offsets[i] <= list.offsets[i + 1];
  REQUIRE(monotone);
  std::vector<Pair> pairs;
  bool ordered = true;
  for (int i = 0; i < n; ++i) {
    for (int p = list.offsets[i]; p < list.offsets[i + 1]; ++p) {
      const int j = list.partners[p];
      if (!(j > i && j < n) || (p > list.offsets[i] && !(list.partners[p - 1] < j)))
        ordered = false;
      if (periodic)
        pairs.push_back({i, j, {list.shift[3 * p], list.shift[3 * p + 1], list.shift[3 * p + 2]}});
      else
        pairs.push_back({i, j, {0, 0, 0}});
    }
  }
  CHECK(ordered);
  return pairs;
}

struct Config {
  SearchBox box;
  std::vector<double> x, r;
  double skin = 0;
  std::string name;
};

// A random configuration. cells_along[a] is the box length along axis a in units of the
// largest cutoff (2 r_max + skin); 0 sizes that axis for about 8 neighbours per particle.
// About one coordinate in six is put exactly on a fraction k/q of the box (cell and box
// boundaries, hi included), and a few particles lie outside the box, by up to 2 box
// lengths on periodic axes and by up to one cutoff on the others.
Config randomConfig(int dim, int periodic_mask, const double *cells_along, int n,
                    std::mt19937 &rng) {
  std::uniform_real_distribution<double> u(0, 1);
  Config c;
  c.box.dim = dim;
  const double r_max = 0.5;
  const double ratio = 1 + 2 * u(rng); // up to 3
  c.skin = r_max * 0.4 * u(rng);
  const double cutoff = 2 * r_max + c.skin;
  double fixed_volume = 1;
  int free_axes = 0;
  for (int a = 0; a < dim; ++a) {
    if (cells_along[a] > 0)
      fixed_volume *= cells_along[a] * cutoff;
    else
      ++free_axes;
  }
  // Mean number of neighbours ~ n v_c / V with v_c the volume of a sphere (disc) of cutoff.
  const double v_c = dim == 3 ? 4.19 * std::pow(0.8 * cutoff, 3) : 3.14 * std::pow(0.8 * cutoff, 2);
  const double volume = std::max(n, 1) * v_c / 8.0;
  const double free_length =
      free_axes ? std::max(3.3 * cutoff, std::pow(volume / fixed_volume, 1.0 / free_axes)) : 0;
  std::ostringstream name;
  name << dim << "D periodic mask " << periodic_mask << " n " << n << " lengths";
  for (int a = 0; a < 3; ++a) {
    const bool used = a < dim;
    c.box.periodic[a] = (periodic_mask >> a) & 1;
    c.box.lo[a] = used ? -3.7 + 2 * u(rng) : 0;
    const double length = !used ? 0 : cells_along[a] > 0 ? cells_along[a] * cutoff : free_length;
    c.box.hi[a] = c.box.lo[a] + length;
    if (used)
      name << " " << length / cutoff;
  }
  name << " (cutoffs) skin " << c.skin << " radius ratio " << ratio;
  c.name = name.str();

  c.x.resize(3 * n);
  c.r.resize(n);
  std::uniform_int_distribution<int> q_of(1, 12);
  const double z_2d = u(rng);
  for (int i = 0; i < n; ++i) {
    c.r[i] = r_max / ratio + (r_max - r_max / ratio) * u(rng);
    for (int a = 0; a < 3; ++a) {
      const double lo = c.box.lo[a], length = c.box.hi[a] - c.box.lo[a];
      double xa = lo + length * u(rng);
      const double kind = u(rng);
      if (kind < 1.0 / 6) { // exactly on a boundary k/q of the box
        const int q = q_of(rng);
        xa = lo + length * std::uniform_int_distribution<int>(0, q)(rng) / q;
      } else if (kind < 0.2) { // outside the box
        const bool periodic = c.box.periodic[a];
        const double out = periodic ? 2 * length * u(rng) : cutoff * u(rng);
        xa = u(rng) < 0.5 ? lo - out : lo + length + out;
      }
      // In 2D z is ignored: half the 2D cases give every particle the same z, the other
      // half random z, which must change nothing.
      if (a == 2 && dim == 2)
        xa = (periodic_mask & 1) ? z_2d : 10 * u(rng);
      c.x[3 * i + a] = xa;
    }
  }
  return c;
}

void checkAgainstBruteForce(const Config &c, NeighborList *list) {
  INFO(c.name);
  const int n = static_cast<int>(c.r.size());
  buildNeighborList(c.x.data(), c.r.data(), n, c.box, c.skin, list);
  std::vector<Pair> found = listedPairs(*list, n, c.box);
  std::vector<Pair> expected = bruteForcePairs(c.x, c.r, c.box, c.skin);
  std::sort(found.begin(), found.end());
  std::sort(expected.begin(), expected.end());
  std::vector<Pair> missing, extra;
  std::set_difference(expected.begin(), expected.end(), found.begin(), found.end(),
                      std::back_inserter(missing));
  std::set_difference(found.begin(), found.end(), expected.begin(), expected.end(),
                      std::back_inserter(extra));
  INFO("listed " << found.size() << ", expected " << expected.size() << "; missing "
                 << missing.size() << (missing.empty() ? "" : ", first " + show(missing[0]))
                 << "; extra " << extra.size()
                 << (extra.empty() ? "" : ", first " + show(extra[0])));
  CHECK(found.size() == expected.size());
  CHECK(missing.empty());
  CHECK(extra.empty());
  CHECK(list->skin == c.skin);
  CHECK(list->reference_positions == c.x);
  CHECK_FALSE(needsRebuild(c.x.data(), n, c.box, *list));
  // Without the reference positions: the same list.
  NeighborList bare;
  bare.keep_reference_positions = false;
  buildNeighborList(c.x.data(), c.r.data(), n, c.box, c.skin, &bare);
  CHECK(bare.reference_positions.empty());
  CHECK(bare.offsets == list->offsets);
  CHECK(bare.partners == list->partners);
  CHECK(bare.shift == list->shift);
}

} // namespace

TEST_CASE("Linked-cell neighbour list equals the brute-force minimum-image pairs", "[unit]") {
  std::mt19937 rng(20240611);
  NeighborList list; // one list for every case: a rebuild must not keep anything stale
  // Box lengths along each axis in cutoffs: 1.5 gives 1 cell, 2.5 gives 2, 3.5 gives 3 (once
  // the largest radius drawn is near r_max; a few small particles get more cells), 0 a box
  // sized for the particle count.
  const std::vector<std::vector<double>> shapes = {
      {0, 0, 0},   {1.5, 0, 0},   {2.5, 0, 0},     {0, 1.5, 0},     {0, 2.5, 0},    {0, 0, 1.5},
      {0, 0, 2.5}, {3.5, 2.5, 0}, {1.5, 2.5, 3.5}, {2.5, 2.5, 2.5}, {1.5, 1.5, 1.5}};
  int cases = 0;
  for (int dim : {2, 3}) {
    for (int mask = 0; mask < 8; ++mask) {
      for (const auto &shape : shapes) {
        if (dim == 2 && shape[2] > 0)
          continue; // z has no length in 2D
        for (int n : {0, 1, 2, 500, 5000}) {
          // The largest size in every periodic combination with the box sized for the count,
          // and with 2 or 3 cells along x for fully periodic and fully walled boxes only, to
          // keep the O(n²) reference quick.
          if (n == 5000 &&
              !(shape == shapes[0] || ((mask == 0 || mask == 7) &&
                                       (shape == shapes[2] || (dim == 3 && shape == shapes[7])))))
            continue;
          checkAgainstBruteForce(randomConfig(dim, mask, shape.data(), n, rng), &list);
          ++cases;
        }
      }
    }
  }
  CHECK(cases > 300);
}

TEST_CASE("Neighbour list: shift convention, strict cutoff and the half-box tie", "[unit]") {
  NeighborList list;
  SearchBox box;
  for (int a = 0; a < 3; ++a)
    box.hi[a] = 10;
  box.periodic[0] = true;
  const std::vector<double> r = {0.5, 0.5};

  SECTION("a pair across a periodic boundary gets the image vector to add to x_j") {
    const std::vector<double> x = {0.1, 5, 5, 9.9, 5, 5};
    buildNeighborList(x.data(), r.data(), 2, box, 0.0, &list);
    REQUIRE(list.size() == 1);
    CHECK(list.offsets == std::vector<int>{0, 1, 1});
    CHECK(list.partners[0] == 1);
    CHECK(list.shift == std::vector<double>{-10, 0, 0});
    // Listed under the lower index whichever particle is on which side.
    const std::vector<double> y = {9.9, 5, 5, 0.1, 5, 5};
    buildNeighborList(y.data(), r.data(), 2, box, 0.0, &list);
    REQUIRE(list.size() == 1);
    CHECK(list.shift == std::vector<double>{10, 0, 0});
    // Not across a non-periodic boundary.
    box.periodic[0] = false;
    buildNeighborList(x.data(), r.data(), 2, box, 0.0, &list);
    CHECK(list.size() == 0);
  }
  SECTION("a pair exactly at its cutoff is not listed; just inside it is") {
    // r_i + r_j + skin = 0.25 + 0.25 + 0.5 = 1, separations exact in binary.
    const std::vector<double> small = {0.25, 0.25};
    const std::vector<double> at = {4, 5, 5, 5, 5, 5};
    buildNeighborList(at.data(), small.data(), 2, box, 0.5, &list);
    CHECK(list.size() == 0);
    const std::vector<double> inside = {4.0625, 5, 5, 5, 5, 5};
    buildNeighborList(inside.data(), small.data(), 2, box, 0.5, &list);
    CHECK(list.size() == 1);
  }
  SECTION("a tie at half a box length (one cell) is listed once, rounded half away from 0") {
    SearchBox unit;
    for (int a = 0; a < 3; ++a)
      unit.hi[a] = 1;
    unit.periodic[0] = unit.periodic[1] = unit.periodic[2] = true;
    const std::vector<double> x = {0.25, 0.5, 0.5, 0.75, 0.5, 0.5};
    const std::vector<double> big = {0.3, 0.3};
    buildNeighborList(x.data(), big.data(), 2, unit, 0.0, &list);
    REQUIRE(list.size() == 1);
    CHECK(list.shift == std::vector<double>{-1, 0, 0});
  }
  SECTION("n = 0 and a cleared list") {
    buildNeighborList(nullptr, nullptr, 0, box, 0.1, &list);
    CHECK(list.offsets == std::vector<int>{0});
    CHECK(list.size() == 0);
    CHECK_FALSE(needsRebuild(nullptr, 0, box, list));
    list.clear();
    CHECK(needsRebuild(nullptr, 0, box, list));
  }
}

TEST_CASE("needsRebuild: Verlet criterion with the minimum image", "[unit]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  SearchBox box;
  box.dim = 3;
  for (int a = 0; a < 3; ++a) {
    box.lo[a] = -1;
    box.hi[a] = 9;
  }
  box.periodic[0] = box.periodic[2] = true; // y is a wall axis
  const int n = 400;
  const double skin = 0.2;
  std::vector<double> x(3 * n), r(n, 0.3);
  for (auto &v : x)
    v = -1 + 10 * u(rng);
  NeighborList list;
  buildNeighborList(x.data(), r.data(), n, box, skin, &list);
  CHECK_FALSE(needsRebuild(x.data(), n, box, list));

  // Every particle moves by just under skin/2 in a random direction.
  std::vector<double> moved = x;
  for (int i = 0; i < n; ++i) {
    double d[3], norm = 0;
    for (double &v : d) {
      v = u(rng) - 0.5;
      norm += v * v;
    }
    norm = std::sqrt(norm);
    for (int a = 0; a < 3; ++a)
      moved[3 * i + a] += 0.49 * skin * d[a] / norm;
  }
  CHECK_FALSE(needsRebuild(moved.data(), n, box, list));

  // One particle moves by just over skin/2.
  std::vector<double> one = moved;
  one[3 * 123 + 1] = x[3 * 123 + 1] + 0.51 * skin;
  CHECK(needsRebuild(one.data(), n, box, list));

  // Wrapping by exactly one box length (or two) along a periodic axis is not a move.
  std::vector<double> wrapped = moved;
  wrapped[3 * 5 + 0] += 10;
  wrapped[3 * 6 + 2] -= 10;
  wrapped[3 * 7 + 0] -= 20;
  CHECK_FALSE(needsRebuild(wrapped.data(), n, box, list));
  // ... but along the wall axis it is.
  wrapped[3 * 8 + 1] += 10;
  CHECK(needsRebuild(wrapped.data(), n, box, list));

  // A particle just below hi crosses it and is wrapped to just above lo: it moved by the
  // small step, not by a box length.
  std::vector<double> crossing = x;
  crossing[3 * 9 + 0] = 9 - 0.01;
  buildNeighborList(crossing.data(), r.data(), n, box, skin, &list);
  crossing[3 * 9 + 0] = -1 + 0.05; // moved +0.06 < skin/2 through the boundary
  CHECK_FALSE(needsRebuild(crossing.data(), n, box, list));
  crossing[3 * 9 + 0] = -1 + 0.1; // moved +0.11 > skin/2
  CHECK(needsRebuild(crossing.data(), n, box, list));

  // 2D ignores z.
  SearchBox flat = box;
  flat.dim = 2;
  buildNeighborList(x.data(), r.data(), n, flat, skin, &list);
  std::vector<double> z_moved = x;
  for (int i = 0; i < n; ++i)
    z_moved[3 * i + 2] += 5;
  CHECK_FALSE(needsRebuild(z_moved.data(), n, flat, list));

  // A different particle count always needs a rebuild.
  CHECK(needsRebuild(x.data(), n - 1, flat, list));
}

TEST_CASE("Neighbour list timing, 1e5 particles at solid fraction 0.5 (print only)",
          "[.][timing]") {
  // FCC lattice of monodisperse spheres (d = 1) with lattice constant a for solid fraction
  // 4 (π/6) / a³ = 0.5 (nearest neighbours 1.14 d apart), each jittered by up to 0.03 d per
  // axis (no overlaps), in a periodic box.
  const int nc[3] = {30, 30, 28};
  const double a = std::cbrt(4 * (3.14159265358979323846 / 6) / 0.5);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  SearchBox box;
  for (int k = 0; k < 3; ++k) {
    box.hi[k] = nc[k] * a;
    box.periodic[k] = true;
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.03, 0.03);
  std::vector<double> x;
  for (int i = 0; i < nc[0]; ++i)
    for (int j = 0; j < nc[1]; ++j)
      for (int k = 0; k < nc[2]; ++k)
        for (const auto &b : basis) {
          const int cell[3] = {i, j, k};
          for (int e = 0; e < 3; ++e) { // wrapped into the box, as a caller would keep them
            const double xe = (cell[e] + b[e]) * a + jitter(rng);
            x.push_back(xe < 0 ? xe + box.hi[e] : xe);
          }
        }
  const int n = static_cast<int>(x.size() / 3);
  const std::vector<double> r(n, 0.5);
  // The same particles in random index order (no spatial sorting by the caller).
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<double> shuffled(3 * n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      shuffled[3 * i + k] = x[3 * order[i] + k];

  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };
  std::ostringstream table;
  table << "neighbour list, n = " << n << ", solid fraction 0.5, d = 1, one core, best of 10\n"
        << "  skin/d  order     pairs/particle  build ms  ns/particle  needsRebuild ms\n";
  for (double skin : {0.1, 0.3}) {
    for (int shuffle = 0; shuffle < 2; ++shuffle) {
      const std::vector<double> &pos = shuffle ? shuffled : x;
      NeighborList list;
      buildNeighborList(pos.data(), r.data(), n, box, skin, &list); // warm-up, sizes settle
      // Best of a few repeats, as a shared machine adds noise.
      double build = 1e30, check = 1e30;
      bool stale = false;
      for (int k = 0; k < 10; ++k) {
        auto t0 = Clock::now();
        buildNeighborList(pos.data(), r.data(), n, box, skin, &list);
        build = std::min(build, seconds(t0));
        t0 = Clock::now();
        stale = stale || needsRebuild(pos.data(), n, box, list);
        check = std::min(check, seconds(t0));
      }
      CHECK_FALSE(stale);
      char line[160];
      std::snprintf(line, sizeof line, "  %5.2f   %-8s  %14.2f  %8.2f  %11.1f  %15.3f\n", skin,
                    shuffle ? "shuffled" : "lattice", double(list.size()) / n, 1e3 * build,
                    1e9 * build / n, 1e3 * check);
      table << line;
    }
  }
  WARN(table.str());
}
