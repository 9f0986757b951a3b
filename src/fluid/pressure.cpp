#include "fluid/pressure.h"

#include "core/finite_check.h"

#include "fluid/stencil.h"

#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

namespace tsunagi::fluid {

PressureSolver::~PressureSolver() {
  KSPDestroy(&ksp_);
  MatNullSpaceDestroy(&null_space_);
  MatDestroy(&matrix_);
  VecDestroy(&rhs_);
  VecDestroy(&phi_);
  VecDestroy(&work_);
  VecDestroy(&phi_cell_);
  VecDestroy(&phi_local_);
  DMDestroy(&dm_);
}

PetscErrorCode PressureSolver::create(const MacGrid &grid, const BoundaryConditions &bc, PetscInt rebuild_every) {
  MPI_Comm comm;
  PetscFunctionBeginUser;
  grid_ = &grid;
  bc_ = &bc;
  PetscCall(PetscObjectGetComm((PetscObject)grid.cellDM(), &comm));
  PetscCall(grid.createCellLayoutDM(1, 1, DMDA_STENCIL_STAR, &dm_));
  PetscCall(DMDASetInterpolationType(dm_, DMDA_Q0)); // cell-centred multigrid transfer
  PetscCall(DMCreateMatrix(dm_, &matrix_));
  PetscCall(setOperatorPattern());
  PetscCall(MatSetOption(matrix_, MAT_SYMMETRIC, PETSC_TRUE));
  PetscCall(DMCreateGlobalVector(dm_, &rhs_));
  PetscCall(VecDuplicate(rhs_, &phi_));
  PetscCall(VecDuplicate(rhs_, &work_));
  PetscCall(VecSet(phi_, 0.0));
  PetscCall(DMCreateGlobalVector(grid.cellDM(), &phi_cell_));
  PetscCall(DMCreateLocalVector(grid.cellDM(), &phi_local_));
  if (!bc.hasOutlet(grid.dim())) {
    PetscCall(MatNullSpaceCreate(comm, PETSC_TRUE, 0, nullptr, &null_space_));
    PetscCall(MatSetNullSpace(matrix_, null_space_));
  }

  PetscCall(KSPCreate(comm, &ksp_));
  PetscCall(KSPSetOptionsPrefix(ksp_, "fluid_pressure_"));
  PetscCall(KSPSetDM(ksp_, dm_));
  PetscCall(KSPSetDMActive(ksp_, PETSC_FALSE)); // we assemble the operator ourselves
  PetscCall(KSPSetOperators(ksp_, matrix_, matrix_));
  PetscCall(KSPSetType(ksp_, KSPCG));
  PetscCall(KSPSetNormType(ksp_, KSP_NORM_UNPRECONDITIONED));
  // No divergence test: PETSc compares the residual with ‖b‖ for it, and in incremental form
  // b can vanish while the initial guess (the last increment) does not, e.g. when the first
  // stage has reached a steady state exactly (a packed bed under semi-implicit drag); that
  // is no divergence. A solve that fails is still stopped by the iteration limit.
  PetscCall(KSPSetTolerances(ksp_, 1e-8, 1e-50, PETSC_MAX_REAL, 500));
  PetscCall(KSPSetInitialGuessNonzero(ksp_, PETSC_TRUE)); // the last pressure is a good guess
  PC pc;
  PetscCall(KSPGetPC(ksp_, &pc));
  bool direct;
  PetscCall(directByDefault(&direct));
  if (direct) {
    PetscCall(PCSetType(pc, PCCHOLESKY));
  } else {
    PetscCall(PCSetType(pc, PCHYPRE));
    PetscCall(PCHYPRESetType(pc, "boomeramg"));
  }
  PetscCall(KSPSetFromOptions(ksp_));
  PetscCall(configureAmg());
  PetscCall(KSPGetTolerances(ksp_, &rtol_, &atol_, nullptr, nullptr));
  PetscCheck(rebuild_every >= 1, comm, PETSC_ERR_ARG_OUTOFRANGE, "PressureSolver: rebuild_every must be >= 1");
  rebuild_every_ = rebuild_every;
  PetscCall(configureMultigrid());
  PetscFunctionReturn(0);
}

PetscErrorCode PressureSolver::directByDefault(bool *direct) const {
  PetscMPIInt ranks;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(PetscObjectComm((PetscObject)dm_), &ranks));
  // PETSc's own sparse Cholesky (sequential) in the cells' natural order, x fastest: its
  // factor holds about N b entries, b the cells of one row (2D) or one layer (3D) of the
  // grid. Measured in coupled beds on one rank (docs/solver-tuning.md), it took 0.55-0.69
  // of BoomerAMG's pressure time on 2D grids of 1350 to 21,600 cells (N b up to 1.3e6) and
  // 0.9 on a 3D grid of 2916 (N b 0.94e6). Beyond the measured fill, and on several ranks,
  // a periodic axis (whose wrap-around entries widen the band) or a singular operator (no
  // outlet), BoomerAMG.
  const MacGrid &grid = *grid_;
  double cells = 1.0, band = 1.0;
  bool periodic = false;
  for (int a = 0; a < grid.dim(); ++a) {
    cells *= grid.spec().cells[a];
    if (a < grid.dim() - 1) band *= grid.spec().cells[a];
    periodic = periodic || grid.spec().periodic[a];
  }
  // Options for BoomerAMG given without -fluid_pressure_pc_type still choose it.
  char *all = nullptr;
  PetscCall(PetscOptionsGetAll(nullptr, &all));
  const bool amg_options = std::strstr(all, "-fluid_pressure_pc_hypre_") != nullptr;
  PetscCall(PetscFree(all));
  *direct = ranks == 1 && !null_space_ && !periodic && cells * band <= 1.5e6 && !amg_options;
  PetscFunctionReturn(0);
}

PetscErrorCode PressureSolver::configureAmg() {
  PC pc;
  PetscBool is_hypre;
  PetscFunctionBeginUser;
  PetscCall(KSPGetPC(ksp_, &pc));
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCHYPRE, &is_hypre));
  if (!is_hypre) PetscFunctionReturn(0);
  // Only PCHYPRE's options reach BoomerAMG's smoothers: each default below is set there
  // unless the user gave the option, and removed again so that it is not taken for the user's.
  auto given = [](const char *name) {
    PetscBool has = PETSC_FALSE;
    PetscOptionsHasName(nullptr, nullptr, name, &has);
    return has == PETSC_TRUE;
  };
  std::vector<std::pair<const char *, const char *>> defaults;
  // One forward hybrid Gauss-Seidel sweep down the V-cycle and one backward sweep up: a
  // symmetric cycle, as CG needs, with one sweep per level and direction where PETSc's
  // symmetric-SOR/Jacobi does two. The same iterations and 0.69-0.80 of the solve time
  // (docs/solver-tuning.md).
  const char *all = "-fluid_pressure_pc_hypre_boomeramg_relax_type_all",
             *down = "-fluid_pressure_pc_hypre_boomeramg_relax_type_down",
             *up = "-fluid_pressure_pc_hypre_boomeramg_relax_type_up",
             *coarse = "-fluid_pressure_pc_hypre_boomeramg_relax_type_coarse";
  if (!given(all) && !given(down) && !given(up)) {
    defaults.push_back({down, "SOR/Jacobi"});
    defaults.push_back({up, "backward-SOR/Jacobi"});
  }
  // Without an outlet the operator is singular, and so is BoomerAMG's coarsest matrix: its
  // default direct solve there returns a round-off null-space component of either sign,
  // which CG finds indefinite (DIVERGED_INDEFINITE_PC) on a fully periodic box depending on
  // the last bits of ε. Smoothing on the coarsest level instead is well defined.
  if (null_space_ && !given(all) && !given(coarse)) defaults.push_back({coarse, "symmetric-SOR/Jacobi"});
  if (defaults.empty()) PetscFunctionReturn(0);
  for (const auto &[name, value] : defaults) PetscCall(PetscOptionsSetValue(nullptr, name, value));
  PetscCall(PCSetFromOptions(pc));
  for (const auto &[name, value] : defaults) PetscCall(PetscOptionsClearValue(nullptr, name));
  PetscFunctionReturn(0);
}

PetscErrorCode PressureSolver::configureMultigrid() {
  PC pc;
  PetscBool is_mg, given;
  PetscFunctionBeginUser;
  PetscCall(KSPGetPC(ksp_, &pc));
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCMG, &is_mg));
  if (!is_mg) PetscFunctionReturn(0);
  // Geometric MG on the cell DMDA: without a level count PETSc would use one level. Take as
  // many as halve every rank's block evenly down to at least 2 cells.
  PetscCall(PetscOptionsHasName(nullptr, "fluid_pressure_", "-pc_mg_levels", &given));
  if (!given) {
    const IndexBox box = grid_->ownedCells();
    PetscInt local_levels = 8;
    for (int a = 0; a < grid_->dim(); ++a) {
      PetscInt m = box.hi[a] - box.lo[a], halvings = 0;
      while (m % 2 == 0 && m / 2 >= 2) m /= 2, ++halvings;
      local_levels = PetscMin(local_levels, halvings + 1);
    }
    PetscInt levels;
    PetscCallMPI(MPI_Allreduce(&local_levels, &levels, 1, MPIU_INT, MPI_MIN,
                               PetscObjectComm((PetscObject)pc)));
    PetscCall(PCMGSetLevels(pc, levels, nullptr));
  }
  PetscCall(PetscOptionsHasName(nullptr, "fluid_pressure_", "-pc_mg_galerkin", &given));
  if (!given) PetscCall(PCMGSetGalerkin(pc, PC_MG_GALERKIN_BOTH));
  // The coarse operator is singular without an outlet: shift the factorisation.
  if (null_space_) {
    KSP coarse;
    PC coarse_pc;
    PetscCall(PCMGGetCoarseSolve(pc, &coarse));
    PetscCall(KSPGetPC(coarse, &coarse_pc));
    PetscCall(PCFactorSetShiftType(coarse_pc, MAT_SHIFT_NONZERO));
  }
  PetscCall(PCSetFromOptions(pc));
  PetscFunctionReturn(0);
}

bool PressureSolver::hasNeighbour(const Index &c, int a, int high) const {
  const PetscInt neighbour = c[(size_t)a] + (high ? 1 : -1);
  return grid_->spec().periodic[(size_t)a] || (neighbour >= 0 && neighbour < grid_->spec().cells[(size_t)a]);
}

int PressureSolver::operatorColumns(const Index &c, Index columns[7]) const {
  int n = 1;
  columns[0] = c;
  for (int a = 0; a < grid_->dim(); ++a)
    for (int high = 0; high < 2; ++high)
      if (hasNeighbour(c, a, high)) {
        columns[n] = c;
        columns[n++][(size_t)a] += high ? 1 : -1;
      }
  return n;
}

PetscErrorCode PressureSolver::setOperatorPattern() {
  PetscInt x0, y0, z0, nx, ny, nz;
  PetscFunctionBeginUser;
  PetscCall(DMDAGetGhostCorners(dm_, &x0, &y0, &z0, &nx, &ny, &nz));
  // The index of a cell in this rank's ghosted numbering, which the matrix's local-to-global
  // map (from DMCreateMatrix) takes to the global one; periodic neighbours are ghosts too.
  const auto local = [&](const Index &c) { return ((c[2] - z0) * ny + (c[1] - y0)) * nx + (c[0] - x0); };
  std::vector<PetscInt> rows, columns;
  forEachIndex(grid_->ownedCells(), [&](PetscInt i, PetscInt j, PetscInt k) {
    Index entries[7];
    const int n = operatorColumns({i, j, k}, entries);
    for (int m = 0; m < n; ++m) {
      rows.push_back(local(entries[0]));
      columns.push_back(local(entries[m]));
    }
  });
  coo_values_.resize(rows.size());
  PetscCall(MatSetPreallocationCOOLocal(matrix_, (PetscCount)rows.size(), rows.data(), columns.data()));
  PetscFunctionReturn(0);
}

PetscErrorCode PressureSolver::assemble(const ArrayView &eps, const ArrayView *mobility) {
  PetscFunctionBeginUser;
  // Row c of -∇·(ε m ∇φ): for each face, its weight w = ε_f m_f / h² (m = 1 without a
  // mobility) on the diagonal and -w in the neighbour's column (operatorColumns' order); at
  // an outlet 2w on the diagonal (φ_ghost = 2 φ_b - φ_c), at a wall or inlet nothing (no
  // flux). Each face weight is computed once, for both cells it separates. The values go in
  // setOperatorPattern()'s order, which PETSc writes straight into its rows (a repeated
  // entry, as along a periodic axis of 2 cells where both neighbours are one cell, is summed).
  const MacGrid &grid = *grid_;
  const int dim = grid.dim();
  const IndexBox cells = grid.ownedCells();
  std::array<PetscInt, 3> stride[3]; // of each axis's face box: the owned cells' faces
  bool outlet[3][2] = {{false, false}, {false, false}, {false, false}};
  for (int a = 0; a < dim; ++a) {
    IndexBox faces = cells;
    faces.hi[(size_t)a] += 1;
    const PetscInt nx = faces.hi[0] - faces.lo[0], ny = faces.hi[1] - faces.lo[1];
    stride[a] = {1, nx, nx * ny};
    face_weights_[a].resize((size_t)(nx * ny * (faces.hi[2] - faces.lo[2])));
    const double inv_h2 = 1.0 / (grid.spacing(a) * grid.spacing(a));
    std::size_t f = 0;
    forEachIndex(faces, [&](PetscInt i, PetscInt j, PetscInt k) {
      const Index face = {i, j, k};
      const double m = mobility ? mobility[a](face) : 1.0;
      face_weights_[a][f++] = faceVoidFraction(eps, face, a) * m * inv_h2;
    });
    for (int high = 0; high < 2; ++high) outlet[a][high] = bc_->side(a, high).type == BoundaryType::Outlet;
  }
  std::size_t next = 0;
  forEachIndex(cells, [&](PetscInt i, PetscInt j, PetscInt k) {
    const Index c = {i, j, k};
    const std::size_t first = next++; // the diagonal's place
    double diagonal = 0.0;
    for (int a = 0; a < dim; ++a) {
      const PetscInt low_face = (i - cells.lo[0]) * stride[a][0] + (j - cells.lo[1]) * stride[a][1] +
                                (k - cells.lo[2]) * stride[a][2];
      for (int high = 0; high < 2; ++high) {
        const double w = face_weights_[a][(size_t)(low_face + high * stride[a][(size_t)a])];
        if (hasNeighbour(c, a, high)) {
          diagonal += w;
          coo_values_[next++] = -w;
        } else if (outlet[a][high]) {
          diagonal += 2.0 * w;
        }
      }
    }
    coo_values_[first] = diagonal;
  });
  PetscCall(MatSetValuesCOO(matrix_, coo_values_.data(), INSERT_VALUES));
  // A coupled run rebuilds the operator every stage (ε and the drag mobility change); the
  // preconditioner's set-up (BoomerAMG) then cost more than the solves (measured: 68 % of the
  // pressure time of the jet bed on 2 ranks). The operator changes little from one stage to
  // the next, so the preconditioner is rebuilt only every -fluid_pressure_pc_rebuild_every
  // assemblies; CG still solves with the current operator to the same tolerance. The cycle
  // counts from the first assembly after the set-up one, so that in a coupled run (two per
  // step) it starts at a step's first stage, where a checkpoint can wait for it.
  PetscCall(KSPSetReusePreconditioner(ksp_, rebuildsNext() ? PETSC_FALSE : PETSC_TRUE));
  ++assemblies_;
  PetscFunctionReturn(0);
}

PetscErrorCode PressureSolver::project(double dt, double density, const ArrayView &eps,
                                       Vec velocity_local[3], Vec velocity[3], Vec eps_rate,
                                       Vec pressure, bool increment, const ArrayView *mobility) {
  PetscFunctionBeginUser;
  const MacGrid &grid = *grid_;
  const int dim = grid.dim();
  const IndexBox box = grid.ownedCells();

  // Right-hand side: -(∇·(ε u*) + ∂ε/∂t)/Δt plus the outlet values (A = -∇·ε∇).
  {
    ArrayView u[3], b, rate;
    for (int d = 0; d < dim; ++d)
      PetscCall(grid.getReadView(grid.faceDM(d), velocity_local[d], true, &u[d]));
    PetscCall(grid.getView(dm_, rhs_, false, &b));
    if (eps_rate) PetscCall(grid.getReadView(grid.cellDM(), eps_rate, false, &rate));
    forEachIndex(box, [&](PetscInt i, PetscInt j, PetscInt k) {
      const std::array<PetscInt, 3> c = {i, j, k};
      const double divergence = (eps_rate ? rate(c) : 0.0) + massDivergence(grid, eps, u, c);
      double boundary = 0.0;
      for (int a = 0; a < dim; ++a) {
        const Index high = shifted(c, a, 1);
        const double inv_h2 = 1.0 / (grid.spacing(a) * grid.spacing(a));
        for (int side = 0; side < 2; ++side) {
          const SideCondition &s = bc_->side(a, side);
          const bool at_boundary = !grid.spec().periodic[a] &&
                                   (side ? c[a] == grid.spec().cells[a] - 1 : c[a] == 0);
          if (at_boundary && s.type == BoundaryType::Outlet) {
            const Index face = side ? high : c;
            const double m = mobility ? mobility[a](face) : 1.0;
            boundary += 2.0 * faceVoidFraction(eps, face, a) * m * inv_h2 *
                        (increment ? 0.0 : s.pressure / density);
          }
        }
      }
      b(c) = -divergence / dt + boundary;
    });
    if (eps_rate) PetscCall(grid.restoreReadView(eps_rate, &rate));
    PetscCall(grid.restoreView(rhs_, &b));
    for (int d = 0; d < dim; ++d) PetscCall(grid.restoreReadView(velocity_local[d], &u[d]));
  }
  if (null_space_) PetscCall(MatNullSpaceRemove(null_space_, rhs_));

  if (increment) {
    // -fluid_pressure_ksp_rtol keeps its meaning: relative to the right-hand side of the
    // whole pressure, b + A φ_old, not of the (much smaller) increment, which would make the
    // solver chase round-off (found: 3x the iterations for no change in the answer).
    PetscCall(VecCopy(pressure, work_));
    PetscCall(VecScale(work_, 1.0 / density));
    // phi_cell_ is free until the solve is done: use it for b + A φ_old.
    PetscCall(MatMultAdd(matrix_, work_, rhs_, phi_cell_));
    if (null_space_) PetscCall(MatNullSpaceRemove(null_space_, phi_cell_));
    PetscReal full_norm;
    PetscCall(VecNorm(phi_cell_, NORM_2, &full_norm));
    PetscCall(KSPSetTolerances(ksp_, rtol_, PetscMax(atol_, rtol_ * full_norm), PETSC_DEFAULT,
                               PETSC_DEFAULT));
  }
  PetscCall(KSPSolve(ksp_, rhs_, phi_));
  KSPConvergedReason reason;
  PetscCall(KSPGetConvergedReason(ksp_, &reason));
  PetscCall(KSPGetIterationNumber(ksp_, &stats_.iterations));
  // A right-hand side that is not finite comes from a velocity that is not (or is about to
  // overflow): the pressure is left as it was, the velocity keeps the values where they
  // began, and the run loop stops the run after this step, saying where (unsolvable()).
  unsolvable_ = {};
  if (reason == KSP_DIVERGED_NANORINF) PetscCall(recordUnsolvable());
  PetscCheck(reason > 0 || unsolvable_.anywhere, PetscObjectComm((PetscObject)ksp_), PETSC_ERR_NOT_CONVERGED,
             "The pressure solver did not converge (%s after %d iterations). Try "
             "-fluid_pressure_ksp_max_it, another -fluid_pressure_pc_type, or a smaller time "
             "step (-fluid_cfl).",
             KSPConvergedReasons[reason], (int)stats_.iterations);
  if (unsolvable_.anywhere) PetscCall(VecSet(phi_, 0.0));
  PetscCall(KSPGetResidualNorm(ksp_, &stats_.residual));
  stats_.total_iterations += stats_.iterations;
  stats_.solves += 1;

  // Correct the velocity: u = u* - Δt m ∇φ on every face that is not fixed by a boundary.
  PetscCall(VecCopy(phi_, phi_cell_));
  PetscCall(DMGlobalToLocal(grid.cellDM(), phi_cell_, INSERT_VALUES, phi_local_));
  {
    ArrayView phi;
    PetscCall(grid.getView(grid.cellDM(), phi_local_, true, &phi));
    // An increment is zero at an outlet: the pressure it adds to already has the outlet value.
    fillCellGhosts(grid, *bc_, CellGhostRule::Pressure, increment ? 0.0 : 1.0 / density, phi);
    bool fixes_normal[6];
    for (int s = 0; s < 6; ++s) fixes_normal[s] = bc_->sides[s].fixesNormalVelocity();
    for (int d = 0; d < dim; ++d) {
      ArrayView u_star, u;
      PetscCall(grid.getReadView(grid.faceDM(d), velocity_local[d], true, &u_star));
      PetscCall(grid.getView(grid.faceDM(d), velocity[d], false, &u));
      const IndexBox faces = grid.ownedFaces(d);
      const double scale = dt / grid.spacing(d);
      forEachIndex(faces, [&](PetscInt i, PetscInt j, PetscInt k) {
        std::array<PetscInt, 3> p = {i, j, k}, low = p;
        low[d] -= 1;
        if (isFixedFace(grid, fixes_normal, d, p)) u(p) = u_star(p);
        else u(p) = u_star(p) - (mobility ? scale * mobility[d](p) : scale) * (phi(p) - phi(low));
      });
      PetscCall(grid.restoreView(velocity[d], &u));
      PetscCall(grid.restoreReadView(velocity_local[d], &u_star));
    }
    PetscCall(grid.restoreView(phi_local_, &phi));
  }
  PetscCall(VecAXPBY(pressure, density, increment ? 1.0 : 0.0, phi_cell_));
  PetscFunctionReturn(0);
}

PetscErrorCode PressureSolver::writeCheckpoint(CheckpointWriter &file) const {
  PetscFunctionBeginUser;
  PetscCall(file.writeVec("pressure_increment", phi_));
  PetscCall(file.writeValues("pressure_solver", {(double)assemblies_, (double)stats_.iterations,
                                                 (double)stats_.total_iterations, (double)stats_.solves,
                                                 (double)stats_.residual}));
  PetscFunctionReturn(0);
}

PetscErrorCode PressureSolver::readCheckpoint(CheckpointReader &file) {
  std::vector<double> v;
  PetscFunctionBeginUser;
  PetscCall(file.readVec("pressure_increment", phi_));
  PetscCall(file.readValues("pressure_solver", &v, 5));
  assemblies_ = (PetscInt)v[0];
  stats_.iterations = (PetscInt)v[1];
  stats_.total_iterations = (PetscInt)v[2];
  stats_.solves = (PetscInt)v[3];
  stats_.residual = v[4];
  PetscFunctionReturn(0);
}

PetscErrorCode PressureSolver::recordUnsolvable() {
  PetscInt first, start[3], size[3];
  PetscFunctionBeginUser;
  PetscCall(findUnsolvableEntry(rhs_, &first, &unsolvable_.value, &unsolvable_.anywhere));
  unsolvable_.here = first >= 0;
  if (!unsolvable_.here) PetscFunctionReturn(0);
  PetscCall(DMDAGetCorners(dm_, &start[0], &start[1], &start[2], &size[0], &size[1], &size[2]));
  unsolvable_.cell = {start[0] + first % size[0], start[1] + (first / size[0]) % size[1],
                      start[2] + first / (size[0] * size[1])};
  PetscFunctionReturn(0);
}

} // namespace tsunagi::fluid
