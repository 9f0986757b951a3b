#include "fluid/grid_size.h"

#include "core/block_layout.h"
#include "core/options.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unistd.h>

namespace tsunagi::fluid {
namespace {

std::string gridText(const GridSpec &spec) {
  std::string text;
  for (int a = 0; a < spec.dim; ++a) text += (a ? "," : "") + std::to_string(spec.cells[(size_t)a]);
  return text;
}

// Physical memory of this machine, bytes (0 when the system does not say).
double physicalMemory() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? (double)pages * (double)page : 0;
}

// The ranks of `comm` on this machine.
PetscErrorCode ranksOnMachine(MPI_Comm comm, PetscMPIInt *ranks) {
  MPI_Comm machine;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &machine));
  PetscCallMPI(MPI_Comm_size(machine, ranks));
  PetscCallMPI(MPI_Comm_free(&machine));
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode checkGridSize(MPI_Comm comm, const GridSpec &spec) {
  constexpr double kMaxCells = 1e9, kMaxAspect = 1000;
  PetscFunctionBeginUser;
  double cells = 1, points = 1; // points: cells with the faces past the last cell
  double h_min = INFINITY, h_max = 0;
  for (int a = 0; a < spec.dim; ++a) {
    cells *= (double)spec.cells[(size_t)a];
    points *= (double)spec.cells[(size_t)a] + 1;
    const double h = spec.extent[(size_t)a] / (double)spec.cells[(size_t)a];
    h_min = std::min(h_min, h), h_max = std::max(h_max, h);
  }
  PetscCheck(cells <= kMaxCells, comm, PETSC_ERR_USER_INPUT,
             "-fluid_grid gives %.4g gas cells, more than the %.0e a run can index: use fewer cells", cells,
             kMaxCells);
  PetscCheck(h_max <= kMaxAspect * h_min, comm, PETSC_ERR_USER_INPUT,
             "-fluid_extent / -fluid_grid give cells %.4g m long and %.4g m wide, an aspect ratio of %.4g: it must be "
             "at most %s; give the long axis more cells or the short one fewer",
             h_max, h_min, h_max / h_min, formatReal(kMaxAspect).c_str());
  const int per_cell = 2 * spec.dim + 1;
  const double most_points = (double)PETSC_MAX_INT / per_cell;
  PetscCheck(points <= most_points, comm, PETSC_ERR_USER_INPUT,
             "-fluid_grid %s has %.3g cells: too many for this PETSc, whose indices are %d-bit integers (at "
             "most %d): the pressure matrix has %d entries a cell, so a grid can have about %.3g cells (a "
             "PETSc built with --with-64-bit-indices takes more)",
             gridText(spec).c_str(), cells, (int)(8 * sizeof(PetscInt)), (int)PETSC_MAX_INT, per_cell, most_points);

  PetscMPIInt size, here;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(ranksOnMachine(comm, &here));
  // The grid is shared evenly among the ranks; this machine holds the share of its ranks.
  const double need = kMinBytesPerCell * cells * here / size, have = physicalMemory();
  int fits = have == 0 || need <= have;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &fits, 1, MPI_INT, MPI_MIN, comm));
  double largest = need, memory = have; // the figures of the fullest machine, for the message
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &largest, 1, MPI_DOUBLE, MPI_MAX, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &memory, 1, MPI_DOUBLE, MPI_MIN, comm));
  PetscCheck(fits, comm, PETSC_ERR_USER_INPUT,
             "-fluid_grid %s has %.3g cells, which take at least %.0f bytes each: %.3g GB on one machine, which "
             "has %.3g GB of memory; use fewer cells, or more machines",
             gridText(spec).c_str(), cells, kMinBytesPerCell, largest / 1e9, memory / 1e9);
  PetscFunctionReturn(0);
}

GridSpec layoutAcross(GridSpec spec, int uncut, int ranks) {
  if (ranks == 1) return spec;
  const std::array<double, 3> cells = {(double)spec.cells[0], (double)spec.cells[1], (double)spec.cells[2]};
  std::array<int, 3> best;
  const bool found = leastCutLayout(
      spec.dim, ranks, cells,
      [&](const std::array<int, 3> &p) {
        bool fits = p[(size_t)uncut] == 1;
        for (int a = 0; a < spec.dim; ++a) fits = fits && spec.cells[(size_t)a] >= 3 * p[(size_t)a];
        return fits;
      },
      [](const std::array<int, 3> &, const std::array<int, 3> &) { return false; }, &best);
  if (found)
    for (int a = 0; a < spec.dim; ++a) spec.processors[(size_t)a] = best[(size_t)a];
  return spec;
}

} // namespace tsunagi::fluid
