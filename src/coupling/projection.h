#pragma once
// Particle -> grid projection weights: how one particle's volume (and with it its momentum
// and heat sources) is shared among the gas cells. Plain kernels: no MPI, no PETSc.
//
// Every kernel returns weights w_c >= 0 over a few cells with sum w_c = 1 (to round-off):
// the projected total equals the particle's volume exactly, whatever the kernel, so the
// solid volume (and momentum) on the grid is conserved. The caller accumulates w_c V_p in a
// ghosted cell vector and sums the ghost contributions into their owners (conservation
// across ranks); the kernels therefore never reach further than `max_reach` cells from the
// cell of the centre, which must not exceed the DMDA's stencil width.
//
//   pcm       all in the cell that holds the centre (particle centroid method; Hoomans et
//             al. 1996, Tsuji et al. 1993).
//   divided   the sphere's volume split by the grid planes, axis by axis: the fraction of a
//             sphere of radius r on the low side of a plane at signed distance s from its
//             centre is the spherical cap fraction
//               F(s) = (r + s)² (2 r − s) / (4 r³),   −r <= s <= r
//             (0 below, 1 above), so the share of cell interval [a, b) along one axis is
//             F(b − x) − F(a − x), and the weight of a cell is the product over the axes.
//             Exact for a sphere cut by one plane; across an edge or a corner the product
//             approximates the true split (the volume of a sphere cut by two orthogonal
//             planes is not the product of the caps) but still sums to one. (Kawaguchi,
//             Sakamoto, Tanaka & Tsuji 2000 use the same idea with sub-volumes.)
//   gaussian  w_c ∝ exp(−|x_c − x|² / (2 σ²)) over the cells whose centres lie within 3 σ of
//             the particle, normalised to sum 1 (a smoothed kernel, as in Sun & Xiao 2015 or
//             CFDEM's "big particle" void fraction; σ an option, in m).
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace tsunagi::coupling {

// The uniform cell grid: cell (i, j, k) spans origin + (i, j, k) h .. + h, for
// 0 <= i < cells[0] etc. Periodic axes wrap; on the others a particle centre outside the
// grid is clamped into the edge cells (its volume stays in the domain).
struct CellGrid {
  int dim = 3;
  std::array<double, 3> origin = {0, 0, 0}, h = {1, 1, 1};
  std::array<int, 3> cells = {1, 1, 1};
  std::array<bool, 3> periodic = {false, false, false};

  // The cell holding the point x (0 along the axes beyond dim); clamped into the edge cells
  // on a non-periodic axis, possibly outside [0, cells) on a periodic one (a ghost).
  void cellContaining(const double x[3], int cell[3]) const {
    for (int a = 0; a < 3; ++a) {
      if (a >= dim) {
        cell[a] = 0;
        continue;
      }
      cell[a] = (int)std::floor((x[a] - origin[a]) / h[a]);
      if (!periodic[a]) cell[a] = std::clamp(cell[a], 0, cells[a] - 1);
    }
  }
};

struct CellWeight {
  int cell[3]; // may lie outside [0, cells) on a periodic axis (the caller wraps: ghosts)
  double weight;
};

enum class ProjectionKind { pcm, divided, gaussian };

inline const std::vector<std::string> &projectionNames() {
  static const std::vector<std::string> names = {"pcm", "divided", "gaussian"};
  return names;
}

// The cells one particle touches along one axis and its shares of them. create() limits a
// kernel's reach to kMaxReach cells on each side of the centre's cell, so that no axis
// touches more than 2 kMaxReach + 1 cells.
struct AxisShares {
  static constexpr int kMaxReach = 3;
  int n = 0;
  int cell[2 * kMaxReach + 1];
  double share[2 * kMaxReach + 1];
  void add(int c, double s) {
    cell[n] = c;
    share[n] = s;
    ++n;
  }
};

// The kernel chosen by name, with its parameter and its reach in cells.
struct ProjectionKernel {
  ProjectionKind kind = ProjectionKind::divided;
  double sigma = 0; // m, gaussian only
  // Divided, with no particle wider than a cell (2 r_max <= h on every axis): a particle then
  // touches at most two cells along an axis, and a short path without loops serves it.
  bool at_most_two_cells = false;

  // Checks the kernel against the grid and the largest particle: false with a message when
  // it would reach further than max_reach cells from the cell of the centre.
  static std::optional<ProjectionKernel> create(const std::string &name, double sigma, const CellGrid &grid,
                                                double r_max, int max_reach, std::string *message) {
    ProjectionKernel k;
    const auto &names = projectionNames();
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      if (message) *message = "projection kernel '" + name + "' is unknown; use one of: pcm, divided, gaussian";
      return std::nullopt;
    }
    k.kind = static_cast<ProjectionKind>(it - names.begin());
    k.sigma = sigma;
    double h_min = INFINITY;
    for (int a = 0; a < grid.dim; ++a) h_min = std::min(h_min, grid.h[a]);
    double reach = 0; // m, from the centre
    if (k.kind == ProjectionKind::divided) reach = r_max;
    k.at_most_two_cells = k.kind == ProjectionKind::divided && 2 * r_max <= h_min;
    if (k.kind == ProjectionKind::gaussian) {
      if (!(sigma > 0) || !std::isfinite(sigma)) {
        if (message) *message = "gaussian projection: the width sigma must be > 0 (m)";
        return std::nullopt;
      }
      reach = 3 * sigma;
    }
    // From anywhere in its cell, the centre reaches ceil(reach / h) cells on each side.
    // (Never beyond what the per-axis share arrays hold, whatever the ghost layer allows.)
    max_reach = std::min(max_reach, AxisShares::kMaxReach);
    if (std::ceil(reach / h_min) > max_reach) {
      if (message) {
        char text[256];
        std::snprintf(text, sizeof text,
                      "projection kernel '%s' reaches %.3g m from a particle centre, more than %d cells of "
                      "%.3g m: use larger cells%s",
                      name.c_str(), reach, max_reach, h_min,
                      k.kind == ProjectionKind::gaussian ? " or a smaller sigma" : " or the pcm kernel");
        *message = text;
      }
      return std::nullopt;
    }
    return k;
  }

  // The weights of a particle at x with radius r into `out` (cleared first).
  void weights(const CellGrid &grid, const double x[3], double r, std::vector<CellWeight> *out) const {
    out->clear();
    append(grid, x, r, out);
  }

  // The same, appended to `out`.
  void append(const CellGrid &grid, const double x[3], double r, std::vector<CellWeight> *out) const {
    if (at_most_two_cells) {
      appendDividedTwoCells(grid, x, r, out);
      return;
    }
    int centre[3] = {0, 0, 0};
    if (kind != ProjectionKind::divided) grid.cellContaining(x, centre);
    if (kind == ProjectionKind::pcm) {
      out->push_back({{centre[0], centre[1], centre[2]}, 1.0});
      return;
    }
    // Per axis: the cells touched and their 1D shares, in fixed arrays (this runs for every
    // particle at every gas step: a heap allocation per axis cost more than the shares).
    AxisShares axis[3];
    for (int a = 0; a < 3; ++a) {
      if (a >= grid.dim) {
        axis[a].add(0, 1.0);
        continue;
      }
      if (kind == ProjectionKind::divided) {
        const int lo = (int)std::floor((x[a] - r - grid.origin[a]) / grid.h[a]);
        const int hi = (int)std::floor((x[a] + r - grid.origin[a]) / grid.h[a]);
        for (int c = lo; c <= hi; ++c) {
          const double a0 = grid.origin[a] + c * grid.h[a], a1 = a0 + grid.h[a];
          const double share = capFraction(a1 - x[a], r) - capFraction(a0 - x[a], r);
          if (share > 0) axis[a].add(c, share);
        }
      } else {
        const int reach = (int)std::ceil(3 * sigma / grid.h[a]);
        for (int c = centre[a] - reach; c <= centre[a] + reach; ++c) {
          const double d = grid.origin[a] + (c + 0.5) * grid.h[a] - x[a];
          if (std::fabs(d) <= 3 * sigma) axis[a].add(c, std::exp(-d * d / (2 * sigma * sigma)));
        }
        if (axis[a].n == 0) axis[a].add(centre[a], 1.0); // sigma much below h
      }
      if (!grid.periodic[a]) {
        // Shares that fall outside a wall go to the edge cell: the volume stays inside. (In
        // place: the merged list is never longer than the part of the list read so far.)
        AxisShares &shares = axis[a];
        int kept = 0;
        for (int m = 0; m < shares.n; ++m) {
          const int c = std::clamp(shares.cell[m], 0, grid.cells[a] - 1);
          if (kept > 0 && shares.cell[kept - 1] == c) {
            shares.share[kept - 1] += shares.share[m];
          } else {
            shares.cell[kept] = c;
            shares.share[kept] = shares.share[m];
            ++kept;
          }
        }
        shares.n = kept;
      }
    }
    const size_t first = out->size();
    out->resize(first + (size_t)(axis[0].n * axis[1].n * axis[2].n));
    CellWeight *w = out->data() + first;
    double total = 0;
    for (int mi = 0; mi < axis[0].n; ++mi)
      for (int mj = 0; mj < axis[1].n; ++mj)
        for (int mk = 0; mk < axis[2].n; ++mk, ++w) {
          const double weight = axis[0].share[mi] * axis[1].share[mj] * axis[2].share[mk];
          *w = {{axis[0].cell[mi], axis[1].cell[mj], axis[2].cell[mk]}, weight};
          total += weight;
        }
    for (size_t m = first; m < out->size(); ++m) (*out)[m].weight /= total; // the caps sum to 1 up to rounding
  }

  // The divided kernel of a sphere no wider than a cell (2 r <= h): along each axis its cell
  // lo (that of its lowest point) and lo + 1, split by the plane between them; at a wall both
  // shares go to the edge cell. The same shares as the general path, up to rounding (the
  // upper share is 1 - F here, F(b) - F(a) there). Written without data-dependent loops: the
  // cell counts change from particle to particle, and mispredicted branches cost more than
  // the arithmetic.
  // Writes at most 8 entries (2D: 4) at out and returns their count.
  int writeDividedTwoCells(const CellGrid &grid, const double x[3], double r, CellWeight *out) const {
    int cell[3][2] = {{0, 0}, {0, 0}, {0, 0}};
    double share[3][2] = {{1, 0}, {1, 0}, {1, 0}};
    const double cap_denominator = 4 * r * r * r;
    for (int a = 0; a < grid.dim; ++a) {
      const int lo = (int)std::floor((x[a] - r - grid.origin[a]) / grid.h[a]);
      const double plane = grid.origin[a] + lo * grid.h[a] + grid.h[a];
      const double s = std::min(std::max(plane - x[a], -r), r); // F is 0 and 1 beyond ±r
      // At s = r numerator and denominator round alike: exactly 1 (with a reciprocal it would
      // need a test, a branch that mispredicts for most particles).
      const double below = (r + s) * (r + s) * (2 * r - s) / cap_denominator;
      cell[a][0] = lo;
      cell[a][1] = lo + 1;
      share[a][0] = below;
      share[a][1] = 1.0 - below;
      if (!grid.periodic[a] && (lo < 0 || lo + 1 > grid.cells[a] - 1)) {
        cell[a][0] = cell[a][1] = std::clamp(lo, 0, grid.cells[a] - 1);
        share[a][0] = 1.0;
        share[a][1] = 0.0;
      }
    }
    const int nk = grid.dim == 3 ? 2 : 1;
    CellWeight *next = out;
    double total = 0;
    for (int c = 0; c < nk; ++c)
      for (int b = 0; b < 2; ++b)
        for (int a = 0; a < 2; ++a) {
          const double weight = share[0][a] * share[1][b] * share[2][c];
          *next = {{cell[0][a], cell[1][b], cell[2][c]}, weight};
          next += weight > 0; // an entry of no weight is overwritten by the next
          total += weight;
        }
    const double scale = 1.0 / total; // 1 up to rounding
    for (CellWeight *m = out; m != next; ++m) m->weight *= scale;
    return (int)(next - out);
  }
  void appendDividedTwoCells(const CellGrid &grid, const double x[3], double r, std::vector<CellWeight> *out) const {
    const size_t first = out->size();
    out->resize(first + 8);
    out->resize(first + (size_t)writeDividedTwoCells(grid, x, r, out->data() + first));
  }

  // F(s): the fraction of a sphere of radius r below a plane at signed distance s from its
  // centre.
  static double capFraction(double s, double r) {
    if (s <= -r) return 0.0;
    if (s >= r) return 1.0;
    return (r + s) * (r + s) * (2 * r - s) / (4 * r * r * r);
  }
};

// The kernel weights of n particles at their positions: particle p's are
// entries[offset[p]] .. entries[offset[p + 1] - 1] (entries may be longer than offset[n]:
// room kept from earlier steps). Computed once, they serve every projection and gather
// while the particles stay where they are (a gas step's).
struct ParticleWeights {
  std::vector<int> offset;
  std::vector<CellWeight> entries;
  size_t particles() const { return offset.empty() ? 0 : offset.size() - 1; }
  void compute(const ProjectionKernel &kernel, const CellGrid &grid, size_t n, const double *x, const double *r) {
    offset.resize(n + 1);
    offset[0] = 0;
    if (kernel.at_most_two_cells) { // written in place, without a size check per entry
      // Room for the most a particle can touch; never shrunk, since growing it again would
      // zero it (a fifth of this pass), so entries may run past offset[n].
      if (entries.size() < 8 * n) entries.resize(8 * n);
      for (size_t p = 0; p < n; ++p)
        offset[p + 1] = offset[p] + kernel.writeDividedTwoCells(grid, &x[3 * p], r[p], &entries[(size_t)offset[p]]);
      return;
    }
    entries.clear();
    for (size_t p = 0; p < n; ++p) {
      kernel.append(grid, &x[3 * p], r[p], &entries);
      offset[p + 1] = (int)entries.size();
    }
  }
};

} // namespace tsunagi::coupling
