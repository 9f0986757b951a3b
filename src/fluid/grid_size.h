#pragma once
// Refuses a gas grid that should not be made, before PETSc tries: more than 1e9 cells, cells
// more than 1000 times longer than wide, index counts that do not fit PetscInt, or data that
// would not fit in this machine's memory.
#include "fluid/mac_grid.h"

namespace tsunagi::fluid {

// Bytes a gas cell takes at least: measured on 2026-12-24 (peak resident set against the cell
// count, lid-driven cavity with the default pressure solver), 1.2 kB a cell in 2D and 1.9 kB
// in 3D; heat, LES and particles add more. A lower bound, so that only a grid that surely
// does not fit is refused.
constexpr double kMinBytesPerCell = 1000;

// Collective. Refuses (PETSC_ERR_USER_INPUT, naming -fluid_grid, the count and the limit) the
// shapes above: a grid whose largest PETSc count, the pressure matrix's (2 dim + 1) entries per
// cell (faces included), exceeds PetscInt, or whose kMinBytesPerCell per cell on the ranks of
// one machine exceeds that machine's physical memory.
PetscErrorCode checkGridSize(MPI_Comm comm, const GridSpec &spec);

// `spec` with its `ranks` laid out across the axes other than `uncut` (one rank along it):
// the factorization with the fewest cut faces whose blocks keep at least 3 cells along every
// cut axis (of equal ones, that with fewer ranks along the lower axis); `spec` unchanged, for
// PETSc to decide, when there is none or with one rank.
GridSpec layoutAcross(GridSpec spec, int uncut, int ranks);

} // namespace tsunagi::fluid
