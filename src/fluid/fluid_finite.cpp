// FluidSolver::proposeNonFinite: where the gas state first holds a NaN or an infinity.
#include "fluid/fluid_solver.h"

#include <cstdio>

namespace tsunagi::fluid {
namespace {

// One field of the gas state on a DMDA of the grid; face = -1 for a cell field, else the
// velocity component it is on the faces of.
struct GasQuantity {
  const char *name;
  DM dm;
  Vec field;
  int face;
};

// "at cell (3,4,0) (x=0.35,0.45,0.05 m)", or "at face ..." with the face's centre.
std::string gridPlace(const MacGrid &grid, int face, const PetscInt index[3]) {
  const int dim = grid.dim();
  char ijk[64], x[128];
  double p[3];
  for (int a = 0; a < 3; ++a) p[a] = face < 0 ? grid.cellCentre(a, index[a]) : grid.facePosition(face, a, index[a]);
  if (dim == 2) {
    std::snprintf(ijk, sizeof ijk, "(%d,%d)", (int)index[0], (int)index[1]);
    std::snprintf(x, sizeof x, "(x=%.6g,%.6g m)", p[0], p[1]);
  } else {
    std::snprintf(ijk, sizeof ijk, "(%d,%d,%d)", (int)index[0], (int)index[1], (int)index[2]);
    std::snprintf(x, sizeof x, "(x=%.6g,%.6g,%.6g m)", p[0], p[1], p[2]);
  }
  return std::string(face < 0 ? "at cell " : "at face ") + ijk + " " + x;
}

// Keys of what a solve met rather than the state holds: after every value of the state.
constexpr std::int64_t kAfterState = std::int64_t(1) << 55;

} // namespace

PetscErrorCode FluidSolver::proposeNonFinite(int category, NonFiniteSearch *search) const {
  PetscFunctionBeginUser;
  const char *velocity_names[3] = {"the gas velocity u_x", "the gas velocity u_y", "the gas velocity u_z"};
  std::vector<GasQuantity> quantities;
  for (int d = 0; d < grid_.dim(); ++d) quantities.push_back({velocity_names[d], grid_.faceDM(d), velocity_[d], d});
  quantities.push_back({"the gas pressure", grid_.cellDM(), pressure_field_, -1});
  if (temperature_) quantities.push_back({"the gas temperature", grid_.cellDM(), temperature_->field(), -1});
  if (vapour_) quantities.push_back({"the gas vapour mass fraction", grid_.cellDM(), vapour_->field(), -1});
  if (low_mach_) quantities.push_back({"the gas density", grid_.cellDM(), low_mach_->density(), -1});
  // Grid points in one order for every field (a face index runs one past the cells).
  const std::int64_t nx = grid_.spec().cells[0] + 1, ny = grid_.spec().cells[1] + 1;
  for (size_t q = 0; q < quantities.size(); ++q) {
    const GasQuantity &quantity = quantities[q];
    const PetscScalar *values;
    PetscInt n, start[3], size[3];
    PetscCall(VecGetLocalSize(quantity.field, &n));
    PetscCall(VecGetArrayRead(quantity.field, &values));
    // Owned points in storage order, i fastest: the first is the lowest in the global order.
    const PetscInt first = firstNonFinite(values, n);
    const double value = first < n ? values[first] : 0;
    PetscCall(VecRestoreArrayRead(quantity.field, &values));
    if (first == n) continue;
    PetscCall(DMDAGetCorners(quantity.dm, &start[0], &start[1], &start[2], &size[0], &size[1], &size[2]));
    const PetscInt index[3] = {start[0] + first % size[0], start[1] + (first / size[0]) % size[1],
                               start[2] + first / (size[0] * size[1])};
    const std::int64_t point = index[0] + nx * (index[1] + ny * (std::int64_t)index[2]);
    search->propose(NonFiniteSearch::key(category, 8 * point + (std::int64_t)q), quantity.name,
                    gridPlace(grid_, quantity.face, index), value);
  }
  // Where a projection met a right-hand side it could not solve: after the state's own values.
  const PressureSolver::Unsolvable &unsolvable = pressure_.unsolvable();
  if (unsolvable.here) {
    const PetscInt *c = unsolvable.cell.data();
    const std::int64_t point = c[0] + nx * (c[1] + ny * (std::int64_t)c[2]);
    search->propose(NonFiniteSearch::key(category, kAfterState + 8 * point), "the divergence of the gas velocity",
                    gridPlace(grid_, -1, c), unsolvable.value);
  }
  PetscFunctionReturn(0);
}

} // namespace tsunagi::fluid
