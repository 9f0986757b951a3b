#pragma once
// The staggered (MAC) grid on PETSc DMDAs, and the one place that says how it is laid out.
//
// Cells: `cellDM()` is a DMDA of N[0] x N[1] (x N[2]) cells, dof 1, box stencil of width 2
// (the TVD advection stencil reaches two points upwind). Cell (i,j,k) spans
// [x0 + i h_x, x0 + (i+1) h_x] x ...; pressure, void fraction and every other cell
// quantity lives at its centre.
//
// Faces: `faceDM(d)` holds velocity component d. Entry (i,j,k) of component d sits on the
// LOW face, in direction d, of cell (i,j,k): for d = x at (x0 + i h_x, y0 + (j+1/2) h_y, ...).
// In a non-periodic direction d there are N[d]+1 faces (0 and N[d] lie on the domain
// boundary); in a periodic direction there are N[d] (face N[d] is face 0).
// Face DMDAs are built with the cell DMDA's ownership ranges, the last rank one larger in
// direction d, so a cell and its low faces are owned by the same rank (as LaMEM does).
//
// Ghosts: DMDA ghost points outside a non-periodic boundary are filled by the boundary
// conditions (boundary.h), so stencils never need to test for the boundary.
//
// 2D grids use 2D DMDAs; all kernels index with (i,j,k) through ArrayView, which makes
// k = 0 the only plane in 2D, so one kernel serves both.
#include <petscdmda.h>

#include <array>
#include <vector>

namespace tsunagi::fluid {

struct GridSpec {
  int dim = 2;
  std::array<PetscInt, 3> cells = {1, 1, 1};
  std::array<PetscReal, 3> extent = {1, 1, 1};  // m
  std::array<PetscReal, 3> origin = {0, 0, 0};  // m
  std::array<bool, 3> periodic = {false, false, false};
  std::array<PetscInt, 3> processors = {0, 0, 0}; // MPI ranks along each axis (0: PETSc decides)
};

// Half-open index box [lo, hi) in (i, j, k).
struct IndexBox {
  std::array<PetscInt, 3> lo = {0, 0, 0}, hi = {1, 1, 1};
};

// Calls f(i, j, k) for every index of the box, i fastest (the storage order).
template <class F> inline void forEachIndex(const IndexBox &box, F &&f) {
  for (PetscInt k = box.lo[2]; k < box.hi[2]; ++k)
    for (PetscInt j = box.lo[1]; j < box.hi[1]; ++j)
      for (PetscInt i = box.lo[0]; i < box.hi[0]; ++i) f(i, j, k);
}

// (i,j,k) access to a DMDA array, owned or ghosted, 2D or 3D, dof 1.
struct ArrayView {
  PetscScalar *data = nullptr;
  PetscInt start[3] = {0, 0, 0}; // first index stored in each direction
  PetscInt size[3] = {1, 1, 1};  // number stored in each direction
  PetscScalar &operator()(PetscInt i, PetscInt j, PetscInt k) const {
    return data[((k - start[2]) * size[1] + (j - start[1])) * size[0] + (i - start[0])];
  }
  PetscScalar &operator()(const std::array<PetscInt, 3> &p) const { return (*this)(p[0], p[1], p[2]); }
  // Flat offset of (i,j,k) and the offset step per axis, for hot loops.
  PetscInt offset(PetscInt i, PetscInt j, PetscInt k) const {
    return ((k - start[2]) * size[1] + (j - start[1])) * size[0] + (i - start[0]);
  }
  PetscInt stride(int a) const { return a == 0 ? 1 : a == 1 ? size[0] : size[0] * size[1]; }
};

class MacGrid {
public:
  MacGrid() = default;
  MacGrid(const MacGrid &) = delete;
  MacGrid &operator=(const MacGrid &) = delete;
  ~MacGrid();

  PetscErrorCode create(MPI_Comm comm, const GridSpec &spec);

  const GridSpec &spec() const { return spec_; }
  int dim() const { return spec_.dim; }
  PetscReal spacing(int a) const { return spacing_[a]; }
  DM cellDM() const { return cell_dm_; }
  DM faceDM(int d) const { return face_dm_[d]; }
  // Cell DMDA with dof 3 and the same layout, for vector output (velocity at cell centres).
  DM cellVectorDM() const { return cell_vector_dm_; }
  // A new DMDA with the cell layout (same ownership), e.g. a star-stencil one for an
  // assembled operator, whose vectors share the cell DMDA's parallel layout.
  PetscErrorCode createCellLayoutDM(PetscInt dof, PetscInt width, DMDAStencilType stencil, DM *dm) const;
  // The same for the layout of velocity component d.
  PetscErrorCode createFaceLayoutDM(int d, PetscInt width, DMDAStencilType stencil, DM *dm) const;
  // Number of entries of component d in direction a (N or N+1).
  PetscInt faceCount(int d, int a) const;
  IndexBox ownedCells() const { return owned_cells_; }
  IndexBox ownedFaces(int d) const { return owned_faces_[d]; }
  // Centre of cell index p along axis a, and position of face index p of component d.
  PetscReal cellCentre(int a, PetscInt p) const { return spec_.origin[a] + (p + 0.5) * spacing_[a]; }
  PetscReal facePosition(int d, int a, PetscInt p) const {
    return spec_.origin[a] + (p + (a == d ? 0.0 : 0.5)) * spacing_[a];
  }

  // Views of a global (owned part) or local (ghosted) vector of one of this grid's DMs.
  // Pair every get with a restore.
  PetscErrorCode getView(DM dm, Vec vec, bool ghosted, ArrayView *view) const;
  PetscErrorCode restoreView(Vec vec, ArrayView *view) const;
  PetscErrorCode getReadView(DM dm, Vec vec, bool ghosted, ArrayView *view) const;
  PetscErrorCode restoreReadView(Vec vec, ArrayView *view) const;
  // Refuses a vector that is not a global vector of `dm` (same entries on every rank) or that
  // holds a NaN or an infinity; `what` names it and `dm_name` the DM to create it from, for
  // the message (e.g. "eps", "grid().cellDM()"). With `range`, also its smallest and largest
  // entries and where they are (global indices), from the same single reduction: these checks
  // run on every gas step, and each reduction waits for the slowest rank. Collective.
  struct FieldRange {
    PetscReal lowest = 0, highest = 0;
    PetscInt where_lowest = -1, where_highest = -1;
  };
  PetscErrorCode checkGlobalField(DM dm, Vec vec, const char *what, const char *dm_name,
                                  FieldRange *range = nullptr) const;
  // The layout part alone (no reduction): for a vector about to be overwritten.
  PetscErrorCode checkGlobalLayout(DM dm, Vec vec, const char *what, const char *dm_name) const;

private:
  GridSpec spec_;
  std::array<PetscReal, 3> spacing_ = {1, 1, 1};
  DM cell_dm_ = nullptr, cell_vector_dm_ = nullptr;
  DM face_dm_[3] = {nullptr, nullptr, nullptr};
  IndexBox owned_cells_, owned_faces_[3];
  PetscInt procs_[3] = {1, 1, 1};
  std::vector<PetscInt> cell_ranges_[3], face_ranges_[3][3]; // [component][axis]
  PetscErrorCode createLayout(const std::array<PetscInt, 3> &size, std::vector<PetscInt> const *ranges,
                              PetscInt dof, PetscInt width, DMDAStencilType stencil, DM *dm) const;
};

} // namespace tsunagi::fluid
