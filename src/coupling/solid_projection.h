#pragma once
// Solid volume of the particles on the gas grid, and the void fraction from it.
//
// Each owned particle spreads its volume V_p = (4/3) π r³ over cells with the weights of
// its projection kernel (projection.h, sum one); the weights land in a ghosted local vector
// of the cell DMDA, and DMLocalToGlobal(ADD_VALUES) sums the ghost-cell contributions into
// the owning ranks, so the total on the grid is the particles' volume to round-off on any
// number of ranks. The particles must be distributed by the cell DMDA's ownership (the
// DEM's Decomposition built from its ranges) and may have drifted up to half a skin out of
// their block since the last migration: every cell a kernel touches must be in the
// ghosted region, which is checked (a particle too far out is an error, not a lost volume).
//
// Any other per-particle quantity (a heat or mass source, the solid momentum V_p v_p) goes
// through the same kernel weights and the same ghost summation (project), so its total on
// the grid is the particles' total to round-off as well.
//
//   ε = 1 - V_solid / V_cell, bounded below by ε_min (a cell packed beyond it, e.g. by
//   overlapping particles or the kernel's split, keeps ε_min; bounded() counts them).
#include "coupling/projection.h"
#include "dem/particle_store.h"
#include "fluid/mac_grid.h"

#include <functional>

namespace tsunagi::coupling {

// The gas grid's cells as the projection kernels see them.
CellGrid cellGridOf(const fluid::MacGrid &grid);

class SolidProjection {
public:
  SolidProjection() = default;
  SolidProjection(const SolidProjection &) = delete;
  SolidProjection &operator=(const SolidProjection &) = delete;
  ~SolidProjection();

  // `kernel` must have been created for this grid with a reach of at most the DMDA's
  // stencil width less one cell (room for the drift between migrations). In 2D the cells
  // are `depth` deep (a quasi-2D bed of spheres: one particle diameter, say).
  PetscErrorCode setUp(const fluid::MacGrid &grid, const ProjectionKernel &kernel, double depth = 1.0);
  // Σ_p w_pc q_p into the global cell vector `out` (per cell, not per volume), q_p =
  // quantity(p) for the owned particles p. `weights`: the particles' kernel weights at their
  // present positions (ParticleWeights); null: computed here.
  PetscErrorCode project(const dem::ParticleSet &particles, const std::function<double(PetscInt)> &quantity,
                         Vec out, const ParticleWeights *weights = nullptr);
  // Σ_p w_pc V_p into the global cell vector `solid` (m³ per cell).
  PetscErrorCode projectVolume(const dem::ParticleSet &particles, Vec solid, const ParticleWeights *weights = nullptr);
  // The owned particles' kernel weights at their present positions.
  void weigh(const dem::ParticleSet &particles, ParticleWeights *weights) const;
  // The solid velocity of each cell, Σ_p w_pc V_p v_p / Σ_p w_pc V_p (0 in cells without
  // solid), component d into velocity[d] (global cell vectors, d < grid dim); `solid` is
  // projectVolume's result for the same particles.
  PetscErrorCode solidVelocity(const dem::ParticleSet &particles, Vec solid, Vec velocity[3]);
  // ε from `solid`, bounded below by eps_min; `bounded` = cells where the bound acted.
  PetscErrorCode voidFraction(Vec solid, double eps_min, Vec eps, PetscInt *bounded) const;
  // m³: the cells' volume, `depth` deep in 2D.
  double cellVolume() const;

private:
  const fluid::MacGrid *grid_ = nullptr;
  ProjectionKernel kernel_;
  CellGrid cells_;
  double depth_ = 1.0;
  Vec local_ = nullptr;
  ParticleWeights weights_; // project's when it is given none
};

} // namespace tsunagi::coupling
