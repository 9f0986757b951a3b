#pragma once
// The projection step: the variable-coefficient pressure equation of the averaged
// continuity equation ∂ε/∂t + ∇·(ε u) = 0 (Anderson & Jackson 1967; Tsuji et al. 1993).
//
// With u = u* - Δt ∇φ (φ = p/ρ, the kinematic pressure) the constraint on u gives
//     ∇·(ε ∇φ) = ( ∇·(ε u*) + ∂ε/∂t ) / Δt,
// discretised on cells with ε at faces as the mean of the two neighbouring cells (the same
// face ε that the divergence uses, so the projected field satisfies the discrete
// constraint to the solver tolerance). Walls and inlets give ∂φ/∂n = 0; outlets give
// φ = p_out/ρ at the boundary face. Without any outlet the operator is singular (constant
// null space) and the right-hand side is made compatible by removing its mean.
//
// Face mobility (semi-implicit particle drag, particle_drag.h): when the momentum update of
// face f divides by (1 + α_f), the pressure correction does too: u = u** - Δt m_f ∇φ with
// m_f = 1/(1 + α_f), and the constraint gives ∇·(ε m ∇φ) = (∇·(ε u**) + ∂ε/∂t)/Δt, i.e.
// the same operator with the face weight ε_f m_f instead of ε_f. Without a mobility m = 1.
//
// Incremental form (van Kan 1986): when the predictor u* already contains -∇p^old/ρ, the
// same equation gives the increment δφ, p = p^old + ρ δφ, with δφ = 0 at outlets. Then a
// steady state is an exact fixed point of the step whatever Δt, also with the implicit
// viscous term (the non-incremental form leaves an O(Δt ν ∇²∇p) splitting error there).
//
// The KSP has the options prefix -fluid_pressure_ (default CG with hypre BoomerAMG); it is
// given the cell DMDA so that -fluid_pressure_pc_type mg builds a geometric hierarchy
// (Galerkin coarse operators, Q0 transfer; the level count is chosen from the grid when
// -fluid_pressure_pc_mg_levels is not given).
#include "core/checkpoint.h"
#include "fluid/advection.h"
#include "fluid/boundary.h"
#include "fluid/mac_grid.h"

#include <petscksp.h>

#include <array>
#include <vector>

namespace tsunagi::fluid {

struct PressureStats {
  PetscInt iterations = 0;       // of the last solve
  PetscInt total_iterations = 0; // over the run
  PetscInt solves = 0;
  PetscReal residual = 0;        // final residual norm of the last solve
};

class PressureSolver {
public:
  PressureSolver() = default;
  PressureSolver(const PressureSolver &) = delete;
  PressureSolver &operator=(const PressureSolver &) = delete;
  ~PressureSolver();

  // `rebuild_every`: the preconditioner is set up again every so many assemble() calls (>= 1).
  PetscErrorCode create(const MacGrid &grid, const BoundaryConditions &bc, PetscInt rebuild_every = 1);
  // Assembles the operator for the void fraction in `eps` (ghosted view, ghosts filled) and
  // the face mobility (ghosted views of each component, ghosts exchanged; null: m = 1).
  // Call again whenever ε or the mobility changes.
  PetscErrorCode assemble(const ArrayView &eps, const ArrayView *mobility = nullptr);
  // Projects the velocity: on entry `velocity_local` hold u* with ghosts filled, on exit
  // `velocity` (global) holds the divergence-free u on every updatable face, and `pressure`
  // (cell DMDA, global) holds p = ρ φ, or p + ρ δφ with `increment`. `eps_rate` is ∂ε/∂t
  // (cell DMDA, global) or null. `mobility` must be the one the operator was assembled with.
  PetscErrorCode project(double dt, double density, const ArrayView &eps, Vec velocity_local[3],
                         Vec velocity[3], Vec eps_rate, Vec pressure, bool increment,
                         const ArrayView *mobility = nullptr);
  const PressureStats &stats() const { return stats_; }
  // After a projection whose right-hand side held a value that is not finite (or about to
  // overflow; the projection then left the velocity and pressure as they were): where.
  struct Unsolvable {
    bool anywhere = false, here = false; // on some rank; on this one, at `cell`
    std::array<PetscInt, 3> cell = {0, 0, 0};
    double value = 0; // the right-hand side there, 1/s²
  };
  const Unsolvable &unsolvable() const { return unsolvable_; }
  KSP ksp() const { return ksp_; }
  // Whether a restart can rebuild the preconditioner now in use exactly: it is set up again
  // at the next assemble() (so the one in use does not matter), or it is the one built from
  // the set-up operator (one assemble so far), which a restart builds again the same way.
  bool preconditionerReproducible() const { return rebuildsNext(); }
  // The solver's state between solves: the last increment (the next solve's initial
  // guess), the assembly count (the preconditioner's rebuild cycle) and the statistics.
  PetscErrorCode writeCheckpoint(CheckpointWriter &file) const;
  PetscErrorCode readCheckpoint(CheckpointReader &file);

private:
  // BoomerAMG's smoothers unless the user chose them: a forward sweep down and a backward
  // one up, and smoothing on the coarsest level of a singular (outlet-free) operator.
  PetscErrorCode configureAmg();
  // Whether the default preconditioner is a direct factorization (small grids, one rank).
  PetscErrorCode directByDefault(bool *direct) const;
  PetscErrorCode configureMultigrid();
  // Row c of the operator -∇·(ε m ∇): its columns (c first, then the neighbours inside the
  // box or across a periodic side, axis by axis, low side first); returns their count.
  using CellIndex = std::array<PetscInt, 3>;
  int operatorColumns(const CellIndex &c, CellIndex columns[7]) const;
  // Whether cell c has a neighbour across its low (high = 0) or high face along axis a.
  bool hasNeighbour(const CellIndex &c, int a, int high) const;
  PetscErrorCode setOperatorPattern(); // the operator's entries, once: assemble() fills them
  // The next assemble() sets the preconditioner up: the set-up's, then every rebuild_every_.
  bool rebuildsNext() const { return assemblies_ <= 1 || (assemblies_ - 1) % rebuild_every_ == 0; }

  const MacGrid *grid_ = nullptr;
  const BoundaryConditions *bc_ = nullptr;
  DM dm_ = nullptr; // star-stencil DMDA with the cell layout, for the operator and multigrid
  Mat matrix_ = nullptr;
  std::vector<PetscScalar> coo_values_; // the operator's values in setOperatorPattern()'s order
  std::vector<double> face_weights_[3];  // assemble()'s, per axis over the owned cells' faces
  MatNullSpace null_space_ = nullptr;
  KSP ksp_ = nullptr;
  Vec rhs_ = nullptr, phi_ = nullptr, work_ = nullptr; // on dm_
  Unsolvable unsolvable_;
  PetscErrorCode recordUnsolvable();
  PetscReal rtol_ = 1e-8, atol_ = 1e-50;              // as the user set them
  PetscInt rebuild_every_ = 1, assemblies_ = 0; // preconditioner set-up every so many operators
  Vec phi_cell_ = nullptr, phi_local_ = nullptr; // the same φ on the cell DMDA, for ghosts
  PressureStats stats_;
};

} // namespace tsunagi::fluid
