#pragma once
// Implicit (backward-Euler within each stage) viscous term, option -fluid_viscous implicit:
// for each component d solve
//     ε_P u_P - c ∇·(ε ∇u)_P = ε_P u*_P,     c = Δt ν,
// with the same ε-weighted Laplacian and boundary ghosts as the explicit term (advection.h),
// so the two agree as Δt → 0. The system is symmetric positive definite: fixed boundary
// values are moved to the right-hand side. With the semi-implicit particle drag
// (particle_drag.h) the drag joins the same solve, s = Δt/ρ:
//     (ε_P + s β_P) u_P - c ∇·(ε ∇u)_P = ε_P u*_P + s (βv)_P,
// i.e. ε_P (1 + α_P) u = ε_P (u* + Δt (βv)/(ε_P ρ)) + c ∇·(ε∇u), so that a steady state of
// drag, viscosity and pressure is a fixed point of the stage (drag applied after the
// viscous solve would not be: (I - c L)⁻¹ would act on the drag too).
// KSP prefix -fluid_momentum_ (default CG + Jacobi, which suits the diagonally dominant
// operator).
#include "fluid/boundary.h"
#include "fluid/mac_grid.h"

#include <petscksp.h>

#include <vector>

namespace tsunagi::fluid {

class ImplicitViscousSolver {
public:
  ImplicitViscousSolver() = default;
  ImplicitViscousSolver(const ImplicitViscousSolver &) = delete;
  ImplicitViscousSolver &operator=(const ImplicitViscousSolver &) = delete;
  ~ImplicitViscousSolver();

  PetscErrorCode create(const MacGrid &grid, const BoundaryConditions &bc);
  // u_star_local: ghosted u* of component d (boundary faces and ghosts filled);
  // u (global) receives the solution. eps: ghosted void fraction. `time` is the time the
  // boundary values refer to. `beta`, `beta_velocity`: β and βv of component d (face DMDA
  // global, zero on fixed faces) and drag_scale = s = Δt/ρ, or null for no drag.
  PetscErrorCode solve(int d, double c, double time, const ArrayView &eps, Vec u_star_local, Vec u,
                       double drag_scale = 0.0, Vec beta = nullptr, Vec beta_velocity = nullptr);
  // Rebuilds the stored operator for a new void fraction (call when ε changes).
  PetscErrorCode assembleOperator(int d, const ArrayView &eps);
  PetscInt lastIterations() const { return iterations_; }
  PetscInt totalIterations() const { return total_iterations_; }
  // Its iteration counts (the operators are rebuilt from ε, the initial guess is the velocity).
  std::vector<double> counters() const { return {(double)iterations_, (double)total_iterations_}; }
  void restoreCounters(const std::vector<double> &c) {
    iterations_ = (PetscInt)c.at(0);
    total_iterations_ = (PetscInt)c.at(1);
  }

private:
  const MacGrid *grid_ = nullptr;
  const BoundaryConditions *bc_ = nullptr;
  DM dm_[3] = {nullptr, nullptr, nullptr}; // star-stencil DMDAs with the face layouts
  Mat matrix_[3] = {nullptr, nullptr, nullptr};
  KSP ksp_[3] = {nullptr, nullptr, nullptr};
  Vec rhs_[3] = {nullptr, nullptr, nullptr};
  Mat laplacian_[3] = {nullptr, nullptr, nullptr}; // -∇·(ε∇) with the boundary rows, c = 1
  Vec mass_[3] = {nullptr, nullptr, nullptr};      // ε_P on unknowns, 1 on fixed faces
  Vec diagonal_[3] = {nullptr, nullptr, nullptr};  // ε_P + s β_P, with drag
  PetscInt iterations_ = 0, total_iterations_ = 0;
};

} // namespace tsunagi::fluid
