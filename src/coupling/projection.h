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
#include "coupling/interpolation.h"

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
    if (separable()) { // the cells of weight of its stencil
      InterpolationStencil st;
      separableStencil(grid, x, r, &st);
      forEachStencilNode(st, [&](int i, int j, int k, double w) { out->push_back({{i, j, k}, w}); });
      return;
    }
    int centre[3] = {0, 0, 0};
    if (kind == ProjectionKind::gaussian) grid.cellContaining(x, centre);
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

  // A kernel whose weights are a product of two shares per axis over a cell and the next
  // (pcm; divided with no particle wider than a cell): a particle's weights are then a cell
  // stencil (interpolation.h: base cell, upper share per axis), no list of entries.
  bool separable() const { return kind == ProjectionKind::pcm || at_most_two_cells; }

  // That stencil: node (base + a) of axis d takes share 1 - frac for a = 0 and frac for a = 1.
  // For the divided kernel, along each axis the cell lo of the sphere's lowest point and
  // lo + 1, split by the plane between them (frac = 1 - F there, the general path's
  // F(b) - F(a) up to rounding); at a wall both shares go to the edge cell. Not
  // renormalised: the products sum to 1 up to rounding. Without loops over cells: the cell
  // counts change from particle to particle, and mispredicted branches cost more than the
  // arithmetic.
  void separableStencil(const CellGrid &grid, const double x[3], double r, InterpolationStencil *st) const {
    st->dim = grid.dim;
    for (int a = 0; a < 3; ++a) {
      st->base[a] = 0;
      st->frac[a] = 0.0;
    }
    if (kind == ProjectionKind::pcm) {
      grid.cellContaining(x, st->base);
      return;
    }
    const double cap_scale = 1.0 / (4 * r * r * r);
    for (int a = 0; a < grid.dim; ++a) {
      const int lo = (int)std::floor((x[a] - r - grid.origin[a]) / grid.h[a]);
      const double plane = grid.origin[a] + lo * grid.h[a] + grid.h[a];
      const double s = std::min(std::max(plane - x[a], -r), r);
      const double below = (r + s) * (r + s) * (2 * r - s) * cap_scale;
      st->base[a] = lo;
      st->frac[a] = s < r ? 1.0 - below : 0.0; // exactly 0 where the sphere ends below the plane
      if (!grid.periodic[a] && (lo < 0 || lo + 1 > grid.cells[a] - 1)) {
        st->base[a] = std::clamp(lo, 0, grid.cells[a] - 1);
        st->frac[a] = 0.0;
      }
    }
  }

  // F(s): the fraction of a sphere of radius r below a plane at signed distance s from its
  // centre.
  static double capFraction(double s, double r) {
    if (s <= -r) return 0.0;
    if (s >= r) return 1.0;
    return (r + s) * (r + s) * (2 * r - s) / (4 * r * r * r);
  }
};

// The kernel weights of n particles at their positions, visited by forEachCell. A separable
// kernel keeps one cell stencil per particle; the others a list, particle p's entries being
// entries[offset[p]] .. entries[offset[p + 1] - 1]. Computed once, they serve every
// projection and gather while the particles stay where they are (a gas step's).
struct ParticleWeights {
  bool separable = false;
  std::vector<InterpolationStencil> stencils; // separable: one per particle
  std::vector<int> offset;                    // the others
  std::vector<CellWeight> entries;
  size_t n = 0;
  size_t particles() const { return n; }

  // Calls f(i, j, k, w) for each cell of particle p with its weight (w > 0 for a separable
  // kernel, whose cells of no weight are skipped; they may lie outside the grid's ghosts).
  template <class F> void forEachCell(size_t p, F &&f) const {
    if (separable) {
      forEachStencilNode(stencils[p], f);
      return;
    }
    for (int m = offset[p]; m < offset[p + 1]; ++m) {
      const CellWeight &w = entries[(size_t)m];
      f(w.cell[0], w.cell[1], w.cell[2], w.weight);
    }
  }

  // The same with the cells as flat offsets into an array of strides 1, stride_y, stride_z,
  // offset_of(i, j, k) giving a cell's: f(offset, w), w >= 0.
  template <class OffsetOf, class F>
  void forEachCellOffset(size_t p, OffsetOf &&offset_of, long stride_y, long stride_z, F &&f) const {
    if (separable) {
      // Every node, those of no weight too (f must accept w = 0), but a node of no weight is
      // its axis's base cell again, never beyond: most particles lie in one cell along an
      // axis, and a test of each weight would mispredict for them.
      const InterpolationStencil &st = stencils[p];
      const long base = offset_of(st.base[0], st.base[1], st.base[2]);
      const double wx[2] = {1.0 - st.frac[0], st.frac[0]}, wy[2] = {1.0 - st.frac[1], st.frac[1]};
      const long step_x = st.frac[0] != 0.0, step_y = st.frac[1] != 0.0 ? stride_y : 0;
      if (st.dim == 3) {
        const double wz[2] = {1.0 - st.frac[2], st.frac[2]};
        const long step_z = st.frac[2] != 0.0 ? stride_z : 0;
        for (int c = 0; c < 2; ++c)
          for (int b = 0; b < 2; ++b)
            for (int a = 0; a < 2; ++a) f(base + a * step_x + b * step_y + c * step_z, wx[a] * wy[b] * wz[c]);
      } else {
        for (int b = 0; b < 2; ++b)
          for (int a = 0; a < 2; ++a) f(base + a * step_x + b * step_y, wx[a] * wy[b]);
      }
      return;
    }
    for (int m = offset[p]; m < offset[p + 1]; ++m) {
      const CellWeight &w = entries[(size_t)m];
      f(offset_of(w.cell[0], w.cell[1], w.cell[2]), w.weight);
    }
  }

  // Whether every cell of particle p with a weight lies in lo <= cell < hi (per axis).
  bool within(size_t p, const int lo[3], const int hi[3]) const {
    bool in = true;
    if (separable) {
      const InterpolationStencil &st = stencils[p];
      for (int a = 0; a < 3; ++a)
        in &= st.base[a] >= lo[a] && (st.frac[a] == 0.0 ? st.base[a] : st.base[a] + 1) < hi[a];
      return in;
    }
    for (int m = offset[p]; m < offset[p + 1]; ++m)
      for (int a = 0; a < 3; ++a) in &= entries[(size_t)m].cell[a] >= lo[a] && entries[(size_t)m].cell[a] < hi[a];
    return in;
  }

  void compute(const ProjectionKernel &kernel, const CellGrid &grid, size_t count, const double *x, const double *r) {
    n = count;
    separable = kernel.separable();
    if (separable) {
      stencils.resize(n);
      for (size_t p = 0; p < n; ++p) kernel.separableStencil(grid, &x[3 * p], r[p], &stencils[p]);
      return;
    }
    offset.resize(n + 1);
    offset[0] = 0;
    entries.clear();
    for (size_t p = 0; p < n; ++p) {
      kernel.append(grid, &x[3 * p], r[p], &entries);
      offset[p + 1] = (int)entries.size();
    }
  }
};

} // namespace tsunagi::coupling
