#include "coupling/solid_projection.h"

#include <cmath>

namespace tsunagi::coupling {

SolidProjection::~SolidProjection() { VecDestroy(&local_); }

CellGrid cellGridOf(const fluid::MacGrid &grid) {
  const fluid::GridSpec &spec = grid.spec();
  CellGrid cells;
  cells.dim = spec.dim;
  for (int a = 0; a < 3; ++a) {
    cells.origin[a] = spec.origin[a];
    cells.h[a] = grid.spacing(a);
    cells.cells[a] = (int)spec.cells[a];
    cells.periodic[a] = spec.periodic[a];
  }
  return cells;
}

double SolidProjection::cellVolume() const {
  double volume = grid_->dim() == 2 ? depth_ : 1.0;
  for (int a = 0; a < grid_->dim(); ++a) volume *= grid_->spacing(a);
  return volume;
}

PetscErrorCode SolidProjection::setUp(const fluid::MacGrid &grid, const ProjectionKernel &kernel, double depth) {
  PetscFunctionBeginUser;
  grid_ = &grid;
  depth_ = depth;
  kernel_ = kernel;
  cells_ = cellGridOf(grid);
  PetscCall(VecDestroy(&local_));
  PetscCall(DMCreateLocalVector(grid.cellDM(), &local_));
  PetscFunctionReturn(0);
}

void SolidProjection::weigh(const dem::ParticleSet &particles, ParticleWeights *weights) const {
  weights->compute(kernel_, cells_, (size_t)particles.local, particles.position.data(), particles.radius.data());
}

static double sphereVolume(double r) { return 4.0 / 3.0 * 3.14159265358979323846 * r * r * r; }

// project() for any quantity: a lambda inlined (projectVolume at every gas step) or a
// std::function.
template <class Quantity>
static PetscErrorCode projectWith(const fluid::MacGrid &grid, Vec local, const dem::ParticleSet &particles,
                                  Quantity &&quantity, Vec out, const ParticleWeights &weights) {
  fluid::ArrayView view;
  PetscFunctionBeginUser;
  PetscCheck(weights.particles() == (size_t)particles.local, PETSC_COMM_SELF, PETSC_ERR_PLIB,
             "SolidProjection: the weights are of other particles");
  PetscCall(VecSet(local, 0.0));
  PetscCall(grid.getView(grid.cellDM(), local, true, &view));
  PetscInt outside = -1;
  const int lo[3] = {(int)view.start[0], (int)view.start[1], (int)view.start[2]},
            hi[3] = {(int)(view.start[0] + view.size[0]), (int)(view.start[1] + view.size[1]),
                     (int)(view.start[2] + view.size[2])};
  for (PetscInt p = 0; p < particles.local && outside < 0; ++p) {
    if (!weights.within((size_t)p, lo, hi)) {
      outside = p;
      break;
    }
    const double q = quantity(p);
    weights.forEachCellOffset(
        (size_t)p, [&](int i, int j, int k) { return (long)view.offset(i, j, k); }, view.stride(1), view.stride(2),
        [&](long at, double w) { view.data[at] += w * q; });
  }
  PetscCall(grid.restoreView(local, &view));
  PetscInt any = outside;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &any, 1, MPIU_INT, MPI_MAX, PetscObjectComm((PetscObject)out)));
  PetscCheck(any < 0, PetscObjectComm((PetscObject)out), PETSC_ERR_ARG_OUTOFRANGE,
             "A particle's projection reaches beyond the ghost cells of its rank (particle drifted too far "
             "from its block between migrations, or a kernel wider than the stencil): use larger gas cells, "
             "a smaller -dem_skin or the pcm kernel");
  PetscCall(VecSet(out, 0.0));
  PetscCall(DMLocalToGlobal(grid.cellDM(), local, ADD_VALUES, out));
  PetscFunctionReturn(0);
}

PetscErrorCode SolidProjection::project(const dem::ParticleSet &particles,
                                        const std::function<double(PetscInt)> &quantity, Vec out,
                                        const ParticleWeights *weights) {
  PetscFunctionBeginUser;
  if (!weights) {
    weigh(particles, &weights_);
    weights = &weights_;
  }
  PetscCall(projectWith(*grid_, local_, particles, quantity, out, *weights));
  PetscFunctionReturn(0);
}

PetscErrorCode SolidProjection::projectVolume(const dem::ParticleSet &particles, Vec solid,
                                              const ParticleWeights *weights) {
  PetscFunctionBeginUser;
  if (!weights) {
    weigh(particles, &weights_);
    weights = &weights_;
  }
  PetscCall(projectWith(*grid_, local_, particles, [&](PetscInt p) { return sphereVolume(particles.radius[p]); },
                        solid, *weights));
  PetscFunctionReturn(0);
}

PetscErrorCode SolidProjection::solidVelocity(const dem::ParticleSet &particles, Vec solid, Vec velocity[3]) {
  PetscFunctionBeginUser;
  weigh(particles, &weights_);
  for (int d = 0; d < grid_->dim(); ++d) {
    PetscCall(project(
        particles, [&](PetscInt p) { return sphereVolume(particles.radius[p]) * particles.velocity[3 * p + d]; },
        velocity[d], &weights_));
    // Momentum per solid volume where there is solid.
    PetscInt n;
    const PetscScalar *s;
    PetscScalar *v;
    PetscCall(VecGetLocalSize(solid, &n));
    PetscCall(VecGetArrayRead(solid, &s));
    PetscCall(VecGetArray(velocity[d], &v));
    for (PetscInt c = 0; c < n; ++c) v[c] = s[c] > 0 ? v[c] / s[c] : 0.0;
    PetscCall(VecRestoreArray(velocity[d], &v));
    PetscCall(VecRestoreArrayRead(solid, &s));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SolidProjection::voidFraction(Vec solid, double eps_min, Vec eps, PetscInt *bounded) const {
  PetscInt n, count = 0;
  const PetscScalar *s;
  PetscScalar *e;
  PetscFunctionBeginUser;
  const double cell_volume = cellVolume();
  PetscCall(VecGetLocalSize(solid, &n));
  PetscCall(VecGetArrayRead(solid, &s));
  PetscCall(VecGetArray(eps, &e));
  for (PetscInt c = 0; c < n; ++c) {
    const double value = 1.0 - s[c] / cell_volume;
    if (value < eps_min) ++count;
    e[c] = std::max(value, eps_min);
  }
  PetscCall(VecRestoreArray(eps, &e));
  PetscCall(VecRestoreArrayRead(solid, &s));
  PetscCallMPI(MPI_Allreduce(&count, bounded, 1, MPIU_INT, MPI_SUM, PetscObjectComm((PetscObject)solid)));
  PetscFunctionReturn(0);
}

} // namespace tsunagi::coupling
