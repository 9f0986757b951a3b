#include "fluid/advection.h"

#include "fluid/stencil.h"

#include <algorithm>
#include <cmath>

namespace tsunagi::fluid {

double MinmodLimiter::operator()(double s_up, double s_down) const {
  if (s_up * s_down <= 0.0) return 0.0;
  return std::fabs(s_up) < std::fabs(s_down) ? s_up : s_down;
}

double VanLeerLimiter::operator()(double s_up, double s_down) const {
  const double product = s_up * s_down;
  if (product <= 0.0) return 0.0;
  return 2.0 * product / (s_up + s_down);
}

double McLimiter::operator()(double s_up, double s_down) const {
  if (s_up * s_down <= 0.0) return 0.0;
  const double sign = s_down > 0 ? 1.0 : -1.0;
  const double a = std::fabs(s_up), b = std::fabs(s_down);
  return sign * std::fmin(std::fmin(2.0 * a, 0.5 * (a + b)), 2.0 * b);
}

double SuperbeeLimiter::operator()(double s_up, double s_down) const {
  if (s_up * s_down <= 0.0) return 0.0;
  const double sign = s_down > 0 ? 1.0 : -1.0;
  const double a = std::fabs(s_up), b = std::fabs(s_down);
  return sign * std::fmax(std::fmin(2.0 * a, b), std::fmin(a, 2.0 * b));
}

namespace {

// Value at the face between q_m1 and q_p1 (in the advection direction), upwinded by u_adv.
template <class Limiter>
inline double reconstruct(const Limiter &limit, double q_m2, double q_m1, double q_p1, double q_p2,
                          double u_adv) {
  if (u_adv >= 0.0) return q_m1 + 0.5 * limit(q_m1 - q_m2, q_p1 - q_m1);
  return q_p1 - 0.5 * limit(q_p2 - q_p1, q_p1 - q_m1);
}

// Faces of component d with a fixed value lie at index 0 or N[d] of a non-periodic axis.
struct FixedFaces {
  bool low = false, high = false;
  PetscInt last = 0;
  FixedFaces(const MacGrid &grid, const bool fixes_normal[6], int d)
      : low(!grid.spec().periodic[d] && fixes_normal[2 * d]),
        high(!grid.spec().periodic[d] && fixes_normal[2 * d + 1]), last(grid.spec().cells[d]) {}
  bool contains(PetscInt index) const { return (index == 0 && low) || (index == last && high); }
};

// The loop of advection.h written with flat offsets: U points at u_d(p), A at u_a(p), E at
// the cell p; neighbours are reached by adding strides.
template <class Limiter> void momentumTendency(const TendencyInput &in, int d, const ArrayView &out) {
  const Limiter limit{};
  const MacGrid &grid = *in.grid;
  const int dim = grid.dim();
  const ArrayView &ud = in.velocity[d];
  const ArrayView &eps = in.void_fraction;
  const IndexBox box = grid.ownedFaces(d);
  const FixedFaces fixed(grid, in.fixes_normal, d);
  PetscInt su[3], se[3], sa[3][3];
  double inv_h[3];
  for (int a = 0; a < 3; ++a) {
    su[a] = ud.stride(a);
    se[a] = eps.stride(a);
    inv_h[a] = 1.0 / grid.spacing(a);
    for (int b = 0; b < dim; ++b) sa[b][a] = in.velocity[b].stride(a);
  }
  forEachIndex(box, [&](PetscInt i, PetscInt j, PetscInt k) {
    const PetscInt index[3] = {i, j, k};
    if (fixed.contains(index[d])) {
      out(i, j, k) = 0.0;
      return;
    }
    const PetscScalar *U = ud.data + ud.offset(i, j, k);
    const PetscScalar *E = eps.data + eps.offset(i, j, k);
    const PetscInt ed = se[d];
    const double eps_face = 0.5 * (E[-ed] + E[0]);
    double flux_divergence = 0.0;
    for (int a = 0; a < dim; ++a) {
      const PetscInt s = su[a];
      // Mass fluxes (ε u)_a through the low and high faces of the momentum cell: the mean of
      // the two pressure-cell face fluxes they lie between, so that their divergence is the
      // mean of the two cells' continuity residuals (free-stream preserving) and the flux
      // leaving one momentum cell is the one entering the next (conservative).
      double m_low, m_high;
      if (a == d) {
        // Momentum-cell faces in direction d are the centres of cells p - e_d and p.
        const double eps_m = 0.5 * (E[-2 * ed] + E[-ed]), eps_0 = 0.5 * (E[-ed] + E[0]),
                     eps_p = 0.5 * (E[0] + E[ed]);
        m_low = 0.5 * (eps_m * U[-s] + eps_0 * U[0]);
        m_high = 0.5 * (eps_0 * U[0] + eps_p * U[s]);
      } else {
        // Edges between u_d(p - e_a), u_d(p) and u_d(p), u_d(p + e_a): the a-faces of cells
        // p - e_d and p, below and above.
        const ArrayView &ua = in.velocity[a];
        const PetscScalar *A = ua.data + ua.offset(i, j, k);
        const PetscInt ad = sa[a][d], aa = sa[a][a], ea = se[a];
        m_low = 0.25 * ((E[-ed - ea] + E[-ed]) * A[-ad] + (E[-ea] + E[0]) * A[0]);
        m_high = 0.25 * ((E[-ed] + E[ea - ed]) * A[aa - ad] + (E[0] + E[ea]) * A[aa]);
      }
      const double q_low = reconstruct(limit, U[-2 * s], U[-s], U[0], U[s], m_low);
      const double q_high = reconstruct(limit, U[-s], U[0], U[s], U[2 * s], m_high);
      flux_divergence += (m_high * q_high - m_low * q_low) * inv_h[a];
    }
    const double advection = flux_divergence / eps_face;
    out(i, j, k) = -advection + in.body_force[d];
  });
}

// The diffusive flux in +a through boundary face f (axis a, side `high`) of a wall side's rule,
// or a patch's: `diffusion` the face's ε D, `inside` the cell's q.
inline double wallDiffusiveFlux(ScalarSide::Diffusion kind, double value, double flux, bool high, double inside,
                                double diffusion, double h) {
  if (kind == ScalarSide::Diffusion::Value) return -diffusion * (high ? value - inside : inside - value) / (0.5 * h);
  if (kind == ScalarSide::Diffusion::Flux) return high ? -flux : flux;
  return 0.0;
}

// The side's wall flux of boundary face f corrected on the share of the face each patch covers;
// adds each patch's part (into the domain, times the face's area) to in.patch_in.
inline double patchedWallFlux(const ScalarInput &in, int a, bool high, const Index &f, double inside,
                              double diffusion, double side_flux) {
  const MacGrid &grid = *in.grid;
  double flux = side_flux, area = 1.0;
  for (int b = 0; b < grid.dim(); ++b)
    if (b != a) area *= grid.spacing(b);
  for (int k = 0; k < in.patch_count; ++k) {
    const ScalarPatch &patch = in.patches[k];
    if (patch.side != 2 * a + (high ? 1 : 0)) continue;
    double coverage = 1.0;
    for (int b = 0; b < grid.dim() && coverage > 0; ++b) {
      if (b == a) continue;
      const double lo = grid.spec().origin[b] + (double)f[b] * grid.spacing(b), hi = lo + grid.spacing(b);
      coverage *= std::max(0.0, std::min(hi, patch.hi[b]) - std::max(lo, patch.lo[b])) / grid.spacing(b);
    }
    if (!(coverage > 0)) continue;
    const double own = wallDiffusiveFlux(patch.diffusion, patch.value, patch.flux, high, inside, diffusion,
                                         grid.spacing(a));
    flux += coverage * (own - side_flux);
    in.patch_in[k] += (high ? -1.0 : 1.0) * coverage * own * area;
  }
  return flux;
}

// The scalar flux of advection.h through the low face f of cell f along axis a, in +a
// (q m/s): boundary faces by their side's rule, interior faces by MUSCL and central
// differences.
template <class Limiter>
inline double scalarFaceFlux(const Limiter &limit, const ScalarInput &in, int a, const Index &f) {
  const MacGrid &grid = *in.grid;
  const double h = grid.spacing(a);
  const ArrayView &q = in.scalar;
  const double mass = faceVoidFraction(in.void_fraction, f, a) * in.velocity[a](f); // ε_f u_f
  const bool on_boundary = !grid.spec().periodic[a] && (f[a] == 0 || f[a] == grid.spec().cells[a]);
  double face_diffusivity = in.diffusivity;
  if (in.diffusivity_field) {
    const ArrayView &d = *in.diffusivity_field;
    face_diffusivity = on_boundary ? d(f[a] == 0 ? f : shifted(f, a, -1)) : 0.5 * (d(f) + d(shifted(f, a, -1)));
  }
  const double diffusion = face_diffusivity * faceVoidFraction(in.void_fraction, f, a);
  if (on_boundary) {
    const bool high = f[a] != 0;
    const ScalarSide &side = in.sides[2 * a + (high ? 1 : 0)];
    const double inside = q(high ? shifted(f, a, -1) : f);
    const bool inflow = high ? mass < 0 : mass > 0;
    const double flux = mass * (inflow ? side.inflow_value : inside);
    // Outward normal -a on the low side, +a on the high side.
    double wall = wallDiffusiveFlux(side.diffusion, side.value, side.flux, high, inside, diffusion, h);
    if (in.patch_count > 0) wall = patchedWallFlux(in, a, high, f, inside, diffusion, wall);
    return flux + wall;
  }
  const Index m1 = shifted(f, a, -1);
  const double q_face = reconstruct(limit, q(shifted(f, a, -2)), q(m1), q(f), q(shifted(f, a, 1)), mass);
  return mass * q_face - diffusion * (q(f) - q(m1)) / h;
}

template <class Limiter> void scalarTendency(const ScalarInput &in, const ArrayView &out, double boundary_in[6]) {
  const Limiter limit{};
  const MacGrid &grid = *in.grid;
  const int dim = grid.dim();
  double area[3];
  for (int a = 0; a < 3; ++a) {
    area[a] = 1.0;
    for (int b = 0; b < dim; ++b)
      if (b != a) area[a] *= grid.spacing(b);
  }
  // Every interior face is evaluated by both its cells, from the same ghosted values in the
  // same order, so the two see the same flux to the last bit.
  forEachIndex(grid.ownedCells(), [&](PetscInt i, PetscInt j, PetscInt k) {
    const Index c = {i, j, k};
    double rate = 0.0;
    for (int a = 0; a < dim; ++a) {
      const Index high = shifted(c, a, 1);
      const double low_flux = scalarFaceFlux(limit, in, a, c), high_flux = scalarFaceFlux(limit, in, a, high);
      rate += (low_flux - high_flux) / grid.spacing(a);
      if (!grid.spec().periodic[a]) {
        if (c[a] == 0) boundary_in[2 * a] += low_flux * area[a];
        if (high[a] == grid.spec().cells[a]) boundary_in[2 * a + 1] -= high_flux * area[a];
      }
    }
    out(c) = rate;
  });
}

} // namespace

void addViscousTendency(const TendencyInput &in, int d, const ArrayView &out) {
  const MacGrid &grid = *in.grid;
  const int dim = grid.dim();
  const ArrayView &ud = in.velocity[d];
  const ArrayView &eps = in.void_fraction;
  const IndexBox box = grid.ownedFaces(d);
  const FixedFaces fixed(grid, in.fixes_normal, d);
  PetscInt su[3], se[3];
  double inv_h2[3];
  for (int a = 0; a < 3; ++a) {
    su[a] = ud.stride(a);
    se[a] = eps.stride(a);
    inv_h2[a] = 1.0 / (grid.spacing(a) * grid.spacing(a));
  }
  const PetscInt ed = se[d];
  forEachIndex(box, [&](PetscInt i, PetscInt j, PetscInt k) {
    const PetscInt index[3] = {i, j, k};
    if (fixed.contains(index[d])) return;
    const PetscScalar *U = ud.data + ud.offset(i, j, k);
    const PetscScalar *E = eps.data + eps.offset(i, j, k);
    double laplacian = 0.0;
    for (int a = 0; a < dim; ++a) {
      const PetscInt s = su[a], ea = se[a];
      double eps_low, eps_high; // as momentumFluxVoidFraction (stencil.h)
      if (a == d) {
        eps_low = E[-ed];
        eps_high = E[0];
      } else {
        eps_low = 0.25 * (E[0] + E[-ed] + E[-ea] + E[-ea - ed]);
        eps_high = 0.25 * (E[ea] + E[ea - ed] + E[0] + E[-ed]);
      }
      laplacian += (eps_high * (U[s] - U[0]) - eps_low * (U[0] - U[-s])) * inv_h2[a];
    }
    out(i, j, k) += in.viscosity * laplacian / (0.5 * (E[-ed] + E[0]));
  });
}

void subtractPressureGradient(const MacGrid &grid, const bool fixes_normal[6], int d,
                              const ArrayView &pressure, double scale, const ArrayView &out,
                              const ArrayView *divide_by, const ArrayView *face_scale) {
  const IndexBox box = grid.ownedFaces(d);
  const FixedFaces fixed(grid, fixes_normal, d);
  const PetscInt sp = pressure.stride(d);
  const double factor = scale / grid.spacing(d);
  forEachIndex(box, [&](PetscInt i, PetscInt j, PetscInt k) {
    const PetscInt index[3] = {i, j, k};
    if (fixed.contains(index[d])) return;
    const PetscScalar *P = pressure.data + pressure.offset(i, j, k);
    const double gradient = factor * (P[0] - P[-sp]);
    if (face_scale) out(i, j, k) -= gradient * (*face_scale)(i, j, k);
    else out(i, j, k) -= divide_by ? gradient / faceVoidFraction(*divide_by, {i, j, k}, d) : gradient;
  });
}

const std::vector<LimiterEntry> &advectionLimiters() {
  // One line per limiter: the name users give to -fluid_advection_limiter, and the loop.
  static const std::vector<LimiterEntry> entries = {
      {"vanleer", &momentumTendency<VanLeerLimiter>, &scalarTendency<VanLeerLimiter>},
      {"minmod", &momentumTendency<MinmodLimiter>, &scalarTendency<MinmodLimiter>},
      {"mc", &momentumTendency<McLimiter>, &scalarTendency<McLimiter>},
      {"superbee", &momentumTendency<SuperbeeLimiter>, &scalarTendency<SuperbeeLimiter>},
      {"upwind", &momentumTendency<UpwindLimiter>, &scalarTendency<UpwindLimiter>},
      {"central", &momentumTendency<CentralLimiter>, &scalarTendency<CentralLimiter>},
  };
  return entries;
}

} // namespace tsunagi::fluid
