#pragma once
// Grid -> particle interpolation on the staggered (MAC) gas grid. Plain kernels.
//
// Component d of the gas velocity lives at the faces normal to d: at origin + (i, j+½, k+½) h
// for d = x (and likewise for y, z); cell quantities (ε, p) at the centres origin + (i+½,
// j+½, k+½) h. A value at a point x is the trilinear interpolation from the 8 (4 in 2D)
// nearest nodes of its own lattice,
//   f(x) = Σ_{corners} Π_a (1 - |s_a - n_a|) f_n,   s_a = (x_a - origin_a)/h_a - offset_a,
// offset_a = 0 along d for the faces of d and ½ otherwise. It is exact for fields linear in
// each coordinate, and the weights are those of the cloud-in-cell projection, so a force
// interpolated and a momentum source spread with the same weights conserve momentum.
// Near a wall the lattice index is clamped so that only nodes inside the domain are used
// (a face on the wall itself is a node, unless the lattice leaves it out: first/last); along
// a periodic axis the indices run into the ghost layer (the caller's array view must cover
// it: DMDA stencil width >= 1).
#include <array>
#include <cmath>

namespace tsunagi::coupling {

struct StaggeredLattice {
  int dim = 3;
  std::array<double, 3> origin = {0, 0, 0}, h = {1, 1, 1};
  std::array<int, 3> nodes = {1, 1, 1};   // nodes along each axis (N cells: N+1 faces or N centres)
  std::array<double, 3> offset = {0.5, 0.5, 0.5}; // node n sits at origin + (n + offset) h
  std::array<bool, 3> periodic = {false, false, false};
  // Nodes first..nodes-1 are used (beyond them the value is held): a lattice of faces whose
  // boundary faces a condition fixes leaves them out (first = 1, nodes = N), so that a drag
  // spread with these weights never lands on a face the gas does not update.
  std::array<int, 3> first = {0, 0, 0};

  // The lattice of cell centres of a grid of `cells`, and of the faces of component d.
  static StaggeredLattice cellCentres(int dim, const std::array<double, 3> &origin, const std::array<double, 3> &h,
                                      const std::array<int, 3> &cells, const std::array<bool, 3> &periodic) {
    StaggeredLattice l;
    l.dim = dim;
    l.origin = origin;
    l.h = h;
    l.nodes = cells;
    l.periodic = periodic;
    return l;
  }
  static StaggeredLattice faces(int d, int dim, const std::array<double, 3> &origin, const std::array<double, 3> &h,
                                const std::array<int, 3> &cells, const std::array<bool, 3> &periodic) {
    StaggeredLattice l = cellCentres(dim, origin, h, cells, periodic);
    l.offset[d] = 0.0;
    if (!periodic[d]) l.nodes[d] = cells[d] + 1; // both walls carry a face
    return l;
  }
};

// Where x sits on a lattice: the lowest of its 8 (2D: 4) nodes and the fractions along the
// axes. Computed once, it serves both an interpolation and the transpose spread of the same
// particle (the drag: the gas velocity in, the momentum source out).
struct InterpolationStencil {
  int dim = 3;
  int base[3] = {0, 0, 0};
  double frac[3] = {0, 0, 0};
};

// Written in place: this runs for every particle and face component at every gas step, and a
// stencil returned by value was built on the stack and copied, a store the copy could not
// forward from. `scaled` is x in cells, (x_a - origin_a)/h_a: the lattices of one grid (its
// centres and the faces of each component) share it, so a caller that needs several computes
// it once.
inline void stencilOfScaled(const StaggeredLattice &l, const double scaled[3], InterpolationStencil *st) {
  st->dim = l.dim;
  for (int a = 0; a < l.dim; ++a) {
    const double s = scaled[a] - l.offset[a];
    int n = (int)std::floor(s);
    double t = s - n;
    if (!l.periodic[a]) {
      // Keep both nodes inside [first, nodes - 1]; beyond the outer nodes the value is held.
      const int lo = l.first[a];
      if (n < lo) n = lo, t = 0.0;
      if (n > l.nodes[a] - 2) {
        n = l.nodes[a] - 2;
        t = 1.0;
        if (n < lo) n = lo, t = 0.0; // a single node
      }
    }
    st->base[a] = n;
    st->frac[a] = t;
  }
}

// x in cells of the lattice's grid.
inline void scaledPosition(const StaggeredLattice &l, const double x[3], double scaled[3]) {
  for (int a = 0; a < l.dim; ++a) scaled[a] = (x[a] - l.origin[a]) / l.h[a];
}

inline void stencilInto(const StaggeredLattice &l, const double x[3], InterpolationStencil *st) {
  double scaled[3];
  scaledPosition(l, x, scaled);
  stencilOfScaled(l, scaled, st);
}

inline InterpolationStencil stencilAt(const StaggeredLattice &l, const double x[3]) {
  InterpolationStencil st;
  stencilInto(l, x, &st);
  return st;
}

// Calls f(i, j, k, weight) for the 8 (2D: 4) nodes of the stencil with their trilinear
// weights (summing to one).
// A node of weight 0 is skipped: at a clamped edge it may lie outside the field's array.
// The loops have constant bounds (the compiler unrolls them): this runs several times per
// particle at every gas step.
template <class F> inline void forEachStencilNode(const InterpolationStencil &st, F &&f) {
  const double wx[2] = {1.0 - st.frac[0], st.frac[0]}, wy[2] = {1.0 - st.frac[1], st.frac[1]};
  if (st.dim == 3) {
    const double wz[2] = {1.0 - st.frac[2], st.frac[2]};
    for (int c = 0; c < 2; ++c)
      for (int b = 0; b < 2; ++b)
        for (int a = 0; a < 2; ++a) {
          const double w = wx[a] * wy[b] * wz[c];
          if (w != 0.0) f(st.base[0] + a, st.base[1] + b, st.base[2] + c, w);
        }
  } else {
    for (int b = 0; b < 2; ++b)
      for (int a = 0; a < 2; ++a) {
        const double w = wx[a] * wy[b];
        if (w != 0.0) f(st.base[0] + a, st.base[1] + b, 0, w);
      }
  }
}

// The same with the nodes as flat offsets into an array of strides 1, stride_y, stride_z
// along x, y, z, `base` the offset of the stencil's lowest node (its base): for the hot
// loops, which would otherwise recompute the index of every node from (i, j, k). The nodes
// come in the same order as above.
template <int Dim, class F>
inline void forEachStencilOffsetOf(const InterpolationStencil &st, long base, long stride_y, long stride_z, F &&f) {
  const double wx[2] = {1.0 - st.frac[0], st.frac[0]}, wy[2] = {1.0 - st.frac[1], st.frac[1]};
  if constexpr (Dim == 3) {
    const double wz[2] = {1.0 - st.frac[2], st.frac[2]};
    for (int c = 0; c < 2; ++c)
      for (int b = 0; b < 2; ++b)
        for (int a = 0; a < 2; ++a) {
          const double w = wx[a] * wy[b] * wz[c];
          if (w != 0.0) f(base + a + b * stride_y + c * stride_z, w);
        }
  } else {
    for (int b = 0; b < 2; ++b)
      for (int a = 0; a < 2; ++a) {
        const double w = wx[a] * wy[b];
        if (w != 0.0) f(base + a + b * stride_y, w);
      }
  }
}

// The same for the nodes around x.
template <class F> inline void forEachInterpolationNode(const StaggeredLattice &l, const double x[3], F &&f) {
  forEachStencilNode(stencilAt(l, x), f);
}

// The interpolated value of a field given by value(i, j, k) at the stencil's nodes.
template <class Value> inline double interpolateAt(const InterpolationStencil &st, Value &&value) {
  double sum = 0;
  forEachStencilNode(st, [&](int i, int j, int k, double w) { sum += w * value(i, j, k); });
  return sum;
}

// The interpolated value of a field given by value(i, j, k) at the lattice nodes.
template <class Value> inline double interpolate(const StaggeredLattice &l, const double x[3], Value &&value) {
  return interpolateAt(stencilAt(l, x), value);
}

} // namespace tsunagi::coupling
