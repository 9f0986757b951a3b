#pragma once
// What each particle sees of the gas, and the drag it gives back: plain kernels over the
// particles' arrays and the gas's ghosted arrays, one instantiation per dimension (the
// stencils' loops then have constant bounds and strides). They run at every gas step for
// every particle: the coupling's hottest loops.
//
// Gas velocity component d lives on the faces normal to d and ε at the cell centres
// (interpolation.h); every lattice of the grid shares its origin and spacing, so a
// particle's position in cells is computed once for all of them.
#include "coupling/interpolation.h"
#include "coupling/projection.h"
#include "fluid/mac_grid.h"

#include <algorithm>
#include <cmath>

namespace tsunagi::coupling {

// The gas a particle sees, and where it sits on the face lattices.
struct GasSample {
  const StaggeredLattice *cells = nullptr;   // the cell centres
  const StaggeredLattice *faces = nullptr;   // [Dim]: the faces of each component
  const CellGrid *cell_grid = nullptr;       // for ε of the particle's own cell
  fluid::ArrayView eps;                      // ghosted ε
  fluid::ArrayView density;                  // ghosted gas density; data null: constant
  const fluid::ArrayView *velocity = nullptr; // [Dim]: ghosted gas velocity
  bool eps_of_cell = false;                  // ε of the cell, not interpolated
  double eps_min = 0;                        // ε is bounded below by it
};

template <int Dim, class F>
inline void forEachNodeOf(const fluid::ArrayView &v, const InterpolationStencil &st, F &&f) {
  forEachStencilOffsetOf<Dim>(st, v.offset(st.base[0], st.base[1], st.base[2]), v.stride(1), v.stride(2), f);
}

template <int Dim> inline double interpolateOf(const fluid::ArrayView &v, const InterpolationStencil &st) {
  double sum = 0;
  forEachNodeOf<Dim>(v, st, [&](long at, double w) { sum += w * v.data[at]; });
  return sum;
}

// For particles 0..n-1 at x (3 per particle) moving at v: ε (bounded), the gas density
// (written only where the density varies) and the slip |u_g - v| at each, and the face
// stencils (Dim per particle) that the drag's spread and the forcing use again.
template <int Dim>
void sampleGas(const GasSample &gas, size_t n, const double *x, const double *v, double *eps_p,
               double *density_p, double *slip, InterpolationStencil *stencils) {
  for (size_t p = 0; p < n; ++p) {
    const double *xp = &x[3 * p], *vp = &v[3 * p];
    double scaled[3] = {0, 0, 0};
    scaledPosition(*gas.cells, xp, scaled);
    double void_fraction;
    if (gas.eps_of_cell) {
      int c[3];
      gas.cell_grid->cellContaining(xp, c);
      void_fraction = gas.eps(c[0], c[1], c[2]); // periodic indices beyond the box are ghosts
    } else {
      InterpolationStencil st;
      stencilOfScaled(*gas.cells, scaled, &st);
      void_fraction = interpolateOf<Dim>(gas.eps, st);
    }
    eps_p[p] = std::max(gas.eps_min, void_fraction);
    if (gas.density.data) {
      int c[3];
      gas.cell_grid->cellContaining(xp, c);
      density_p[p] = gas.density(c[0], c[1], c[2]);
    }
    double slip2 = 0;
    InterpolationStencil *faces = &stencils[Dim * p];
    for (int d = 0; d < Dim; ++d) {
      stencilOfScaled(gas.faces[d], scaled, &faces[d]);
      const double w = interpolateOf<Dim>(gas.velocity[d], faces[d]) - vp[d];
      slip2 += w * w;
    }
    slip[p] = slip2;
  }
  // Apart, so that the square roots vectorize and leave the chain above.
  for (size_t p = 0; p < n; ++p) slip[p] = std::sqrt(slip[p]);
}

// The transpose of the interpolation: what particle p takes from a face's gas, the face
// gives, so that the exchange conserves momentum. Adds w β_p / V_cell to beta and
// w β_p v_p,d / V_cell to beta_v (ghosted face arrays of one layout per component) at each
// node of weight w. (β_p / V_cell once per particle: a division per node was half the cost.)
template <int Dim>
void spreadDrag(size_t n, const double *v, const double *beta_p, const InterpolationStencil *stencils,
                double cell_volume, const fluid::ArrayView *beta, const fluid::ArrayView *beta_v) {
  for (size_t p = 0; p < n; ++p) {
    const double b = beta_p[p] / cell_volume;
    for (int d = 0; d < Dim; ++d) {
      const double bv = b * v[3 * p + (size_t)d];
      // beta and beta_v share the faces' layout, and so the offsets.
      forEachNodeOf<Dim>(beta[d], stencils[Dim * p + (size_t)d], [&](long at, double w) {
        beta[d].data[at] += w * b;
        beta_v[d].data[at] += w * bv;
      });
    }
  }
}

} // namespace tsunagi::coupling
