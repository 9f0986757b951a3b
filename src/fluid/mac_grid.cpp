#include "fluid/mac_grid.h"

#include <cmath>
#include <vector>

namespace tsunagi::fluid {

MacGrid::~MacGrid() {
  DMDestroy(&cell_vector_dm_);
  for (DM &dm : face_dm_) DMDestroy(&dm);
  DMDestroy(&cell_dm_);
}

PetscInt MacGrid::faceCount(int d, int a) const {
  return spec_.cells[a] + ((a == d && !spec_.periodic[a]) ? 1 : 0);
}

namespace {

IndexBox ownedBox(DM dm);

PetscErrorCode createDMDA(MPI_Comm comm, int dim, const std::array<DMBoundaryType, 3> &boundary,
                          const std::array<PetscInt, 3> &size, const PetscInt procs[3],
                          const PetscInt *ranges[3], PetscInt dof, PetscInt width, DM *dm,
                          DMDAStencilType stencil = DMDA_STENCIL_BOX) {
  PetscFunctionBeginUser;
  if (dim == 2)
    PetscCall(DMDACreate2d(comm, boundary[0], boundary[1], stencil, size[0], size[1],
                           procs ? procs[0] : PETSC_DECIDE, procs ? procs[1] : PETSC_DECIDE, dof,
                           width, ranges ? ranges[0] : nullptr, ranges ? ranges[1] : nullptr, dm));
  else
    PetscCall(DMDACreate3d(comm, boundary[0], boundary[1], boundary[2], stencil, size[0],
                           size[1], size[2], procs ? procs[0] : PETSC_DECIDE,
                           procs ? procs[1] : PETSC_DECIDE, procs ? procs[2] : PETSC_DECIDE, dof,
                           width, ranges ? ranges[0] : nullptr, ranges ? ranges[1] : nullptr,
                           ranges ? ranges[2] : nullptr, dm));
  PetscCall(DMSetUp(*dm));
  PetscFunctionReturn(0);
}

} // namespace

namespace {
IndexBox ownedBox(DM dm) {
  PetscInt xs, ys, zs, xm, ym, zm;
  DMDAGetCorners(dm, &xs, &ys, &zs, &xm, &ym, &zm);
  IndexBox box;
  box.lo = {xs, ys, zs};
  box.hi = {xs + xm, ys + ym, zs + zm};
  return box;
}

} // namespace

PetscErrorCode MacGrid::create(MPI_Comm comm, const GridSpec &spec) {
  PetscFunctionBeginUser;
  spec_ = spec;
  for (int a = 0; a < 3; ++a) spacing_[a] = spec.extent[a] / (PetscReal)spec.cells[a];
  std::array<DMBoundaryType, 3> boundary;
  for (int a = 0; a < 3; ++a)
    boundary[a] = spec.periodic[a] ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_GHOSTED;
  // Width 2: the TVD stencil reads two points upwind of a face. PETSc picks the rank layout
  // unless the spec gives it.
  const PetscInt width = 2;
  PetscInt procs[3];
  for (int a = 0; a < 3; ++a) procs[a] = spec.processors[a] > 0 ? spec.processors[a] : PETSC_DECIDE;
  PetscCall(createDMDA(comm, spec.dim, boundary, spec.cells, procs, nullptr, 1, width, &cell_dm_));
  PetscCall(DMDAGetInfo(cell_dm_, nullptr, nullptr, nullptr, nullptr, &procs_[0], &procs_[1],
                        &procs_[2], nullptr, nullptr, nullptr, nullptr, nullptr, nullptr));
  const PetscInt *cell_ranges[3] = {nullptr, nullptr, nullptr};
  PetscCall(DMDAGetOwnershipRanges(cell_dm_, &cell_ranges[0], &cell_ranges[1], &cell_ranges[2]));
  for (int a = 0; a < spec.dim; ++a) cell_ranges_[a].assign(cell_ranges[a], cell_ranges[a] + procs_[a]);
  for (int d = 0; d < spec.dim; ++d) {
    for (int a = 0; a < spec.dim; ++a) {
      face_ranges_[d][a] = cell_ranges_[a];
      // One more face than cells in a non-periodic direction: the last rank owns it.
      if (a == d && !spec.periodic[a]) face_ranges_[d][a].back() += 1;
    }
    PetscCall(createFaceLayoutDM(d, width, DMDA_STENCIL_BOX, &face_dm_[d]));
    owned_faces_[d] = ownedBox(face_dm_[d]);
  }
  PetscCall(createCellLayoutDM(3, 1, DMDA_STENCIL_BOX, &cell_vector_dm_));
  owned_cells_ = ownedBox(cell_dm_);
  PetscFunctionReturn(0);
}

PetscErrorCode MacGrid::createLayout(const std::array<PetscInt, 3> &size,
                                     std::vector<PetscInt> const *ranges, PetscInt dof,
                                     PetscInt width, DMDAStencilType stencil, DM *dm) const {
  MPI_Comm comm;
  PetscFunctionBeginUser;
  PetscCall(PetscObjectGetComm((PetscObject)cell_dm_, &comm));
  std::array<DMBoundaryType, 3> boundary;
  for (int a = 0; a < 3; ++a)
    boundary[a] = spec_.periodic[a] ? DM_BOUNDARY_PERIODIC : DM_BOUNDARY_GHOSTED;
  const PetscInt *range_ptr[3] = {ranges[0].data(), ranges[1].data(),
                                  spec_.dim == 3 ? ranges[2].data() : nullptr};
  PetscCall(createDMDA(comm, spec_.dim, boundary, size, procs_, range_ptr, dof, width, dm, stencil));
  PetscFunctionReturn(0);
}

PetscErrorCode MacGrid::createCellLayoutDM(PetscInt dof, PetscInt width, DMDAStencilType stencil,
                                           DM *dm) const {
  PetscFunctionBeginUser;
  PetscCall(createLayout(spec_.cells, cell_ranges_, dof, width, stencil, dm));
  PetscFunctionReturn(0);
}

PetscErrorCode MacGrid::createFaceLayoutDM(int d, PetscInt width, DMDAStencilType stencil,
                                           DM *dm) const {
  PetscFunctionBeginUser;
  std::array<PetscInt, 3> size = spec_.cells;
  if (!spec_.periodic[d]) size[d] += 1;
  PetscCall(createLayout(size, face_ranges_[d], 1, width, stencil, dm));
  PetscFunctionReturn(0);
}

namespace {
void setExtent(DM dm, bool ghosted, ArrayView *view) {
  PetscInt s[3], m[3];
  if (ghosted) DMDAGetGhostCorners(dm, &s[0], &s[1], &s[2], &m[0], &m[1], &m[2]);
  else DMDAGetCorners(dm, &s[0], &s[1], &s[2], &m[0], &m[1], &m[2]);
  for (int a = 0; a < 3; ++a) {
    view->start[a] = s[a];
    view->size[a] = m[a];
  }
}
} // namespace

PetscErrorCode MacGrid::getView(DM dm, Vec vec, bool ghosted, ArrayView *view) const {
  PetscFunctionBeginUser;
  setExtent(dm, ghosted, view);
  PetscCall(VecGetArray(vec, &view->data));
  PetscFunctionReturn(0);
}

PetscErrorCode MacGrid::restoreView(Vec vec, ArrayView *view) const {
  PetscFunctionBeginUser;
  PetscCall(VecRestoreArray(vec, &view->data));
  PetscFunctionReturn(0);
}

PetscErrorCode MacGrid::getReadView(DM dm, Vec vec, bool ghosted, ArrayView *view) const {
  const PetscScalar *data;
  PetscFunctionBeginUser;
  setExtent(dm, ghosted, view);
  PetscCall(VecGetArrayRead(vec, &data));
  view->data = const_cast<PetscScalar *>(data); // read-only by contract
  PetscFunctionReturn(0);
}

PetscErrorCode MacGrid::restoreReadView(Vec vec, ArrayView *view) const {
  const PetscScalar *data = view->data;
  PetscFunctionBeginUser;
  PetscCall(VecRestoreArrayRead(vec, &data));
  view->data = nullptr;
  PetscFunctionReturn(0);
}

PetscErrorCode MacGrid::checkGlobalLayout(DM dm, Vec vec, const char *what, const char *dm_name) const {
  PetscFunctionBeginUser;
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  PetscCheck(vec, comm, PETSC_ERR_ARG_NULL, "%s is null: pass a global vector of %s", what,
             dm_name);
  Vec reference;
  PetscLayout layout, layout_ref;
  PetscBool same;
  PetscCall(DMGetGlobalVector(dm, &reference));
  PetscCall(VecGetLayout(reference, &layout_ref));
  PetscCall(VecGetLayout(vec, &layout));
  // Every rank holds every rank's range: the comparison needs no communication.
  PetscCall(PetscLayoutCompare(layout, layout_ref, &same));
  PetscInt size, size_ref;
  PetscCall(VecGetSize(reference, &size_ref));
  PetscCall(DMRestoreGlobalVector(dm, &reference));
  PetscCall(VecGetSize(vec, &size));
  PetscCheck(same, comm, PETSC_ERR_ARG_SIZ,
             "%s has %d entries, not the layout of %s (%d entries): create it with "
             "DMCreateGlobalVector(%s)",
             what, (int)size, dm_name, (int)size_ref, dm_name);
  PetscFunctionReturn(0);
}

PetscErrorCode MacGrid::checkGlobalField(DM dm, Vec vec, const char *what, const char *dm_name,
                                         FieldRange *range) const {
  PetscFunctionBeginUser;
  PetscCall(checkGlobalLayout(dm, vec, what, dm_name));
  PetscInt n, first;
  const PetscScalar *x;
  PetscCall(VecGetLocalSize(vec, &n));
  PetscCall(VecGetOwnershipRange(vec, &first, nullptr));
  PetscCall(VecGetArrayRead(vec, &x));
  // MINLOC over (value, index) pairs: the lowest, minus the highest, and minus one where an
  // entry is not finite.
  struct {
    double value;
    int index;
  } local[3] = {{INFINITY, -1}, {INFINITY, -1}, {0.0, -1}}, all[3];
  for (PetscInt i = 0; i < n; ++i) {
    const double v = x[i];
    if (!std::isfinite(v)) {
      if (local[2].index < 0) local[2] = {-1.0, (int)(first + i)};
      continue;
    }
    if (v < local[0].value) local[0] = {v, (int)(first + i)};
    if (-v < local[1].value) local[1] = {-v, (int)(first + i)};
  }
  PetscCall(VecRestoreArrayRead(vec, &x));
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  PetscCallMPI(MPI_Allreduce(local, all, 3, MPI_DOUBLE_INT, MPI_MINLOC, comm));
  PetscCheck(all[2].value == 0.0, comm, PETSC_ERR_FP,
             "%s holds a value that is not finite (NaN or Inf) at entry %d", what, all[2].index);
  if (range) *range = {all[0].value, -all[1].value, all[0].index, all[1].index};
  PetscFunctionReturn(0);
}

} // namespace tsunagi::fluid
