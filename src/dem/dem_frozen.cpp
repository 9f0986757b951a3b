// Frozen mechanics (-dem_freeze_mechanics_at, docs/physics.md §5): from the given time the
// particles stay where they are, their contacts, spots and gas gaps are those of that moment
// (one pass of the conduction loops hands them to a ConductanceNetwork), and the heat is
// stepped on that network at its own step (frozen_conduction.h).
#include "dem/contact_loops.h"

#include <petscviewerhdf5.h>

#include <cmath>

namespace tsunagi::dem {

PetscErrorCode DemSolver::readFrozenMechanics(OptionRegistry &options, const DemEmbedding &embedding) {
  PetscFunctionBeginUser;
  PetscBool given = PETSC_FALSE;
  PetscReal at = 0;
  PetscCall(options.getOptionalReal("-dem_freeze_mechanics_at", "s",
                                    "from this time on the particles no longer move: their contacts, contact spots "
                                    "and gas gaps are kept as they are, and only the heat is stepped, through that "
                                    "fixed network, at its own step (-dem_frozen_conduction; for hours of heating of "
                                    "a settled bed; needs -heat). Default: never",
                                    &at, &given, Bound::nonNegative()));
  if (!given && !options.helpRequested()) PetscFunctionReturn(0);
  std::string scheme;
  PetscCall(options.getChoice("-dem_frozen_conduction", "backward_euler", frozenSchemeNames(),
                              "time scheme of the frozen bed's conduction: explicit (at the stability limit 0.5 "
                              "C/sum(H), as the DEM), backward_euler or crank_nicolson (a linear solve per step, "
                              "options -dem_conduction_ksp_* and -dem_conduction_pc_*; CG and GAMG by default)",
                              &scheme));
  PetscCall(options.getReal("-dem_conduction_dt", 0.0, "s",
                            "the frozen bed's conduction step with an implicit -dem_frozen_conduction (0: the run's "
                            "-dt, or up to -dt_max or the next output)",
                            &conduction_dt_, Bound::time()));
  if (!given) PetscFunctionReturn(0);
  PetscCheck(conduction_, comm_, PETSC_ERR_USER_INPUT,
             "-dem_freeze_mechanics_at keeps the particles still to step their heat: it needs -heat and contact "
             "conduction (not -dem_conduction none)");
  PetscCheck(!embedding.mass, comm_, PETSC_ERR_USER_INPUT,
             "-dem_freeze_mechanics_at with -mass: drying changes the particles' heat capacities at every step, "
             "which the frozen network keeps fixed; run without -dem_freeze_mechanics_at");
  PetscCheck(shear_rate_ == 0, comm_, PETSC_ERR_USER_INPUT,
             "-dem_freeze_mechanics_at with -dem_shear_rate: a sheared bed moves; frozen mechanics is for a bed at "
             "rest");
  for (const CylinderWall &c : cylinders_)
    PetscCheck(c.omega == 0, comm_, PETSC_ERR_USER_INPUT,
               "-dem_freeze_mechanics_at with a rotating cylinder (omega %g rad/s in -dem_wall_cylinders): its "
               "particles move; frozen mechanics is for a bed at rest",
               c.omega);
  PetscCheck(!meshes_.moves(), comm_, PETSC_ERR_USER_INPUT,
             "-dem_freeze_mechanics_at with a moving mesh wall (-dem_wall_mesh<N>_velocity or _omega): its particles "
             "move; frozen mechanics is for a bed at rest");
  PetscCheck(wall_patches_.empty(), comm_, PETSC_ERR_USER_INPUT,
             "-dem_freeze_mechanics_at with thermal patches on the particles' walls (-heat_patch<N>_*): the frozen "
             "network keeps each wall's temperature of the freeze, not a patch's T(t) or flux; hold whole walls at "
             "fixed temperatures with -dem_wall_temperatures, or run without -dem_freeze_mechanics_at");
  const FrozenScheme chosen = (FrozenScheme)(std::find(frozenSchemeNames().begin(), frozenSchemeNames().end(), scheme) -
                                             frozenSchemeNames().begin());
  PetscCheck(chosen != FrozenScheme::Explicit || conduction_dt_ == 0, comm_, PETSC_ERR_USER_INPUT,
             "-dem_conduction_dt is the step of an implicit -dem_frozen_conduction; the explicit one steps at its "
             "stability limit (use -dt_max to shorten it)");
  freeze_at_ = at;
  frozen_conduction_ = std::make_unique<FrozenConduction>();
  PetscCall(frozen_conduction_->setUp(comm_, chosen));
  PetscFunctionReturn(0);
}

bool DemSolver::freezeDue(double time) const {
  return freeze_at_ >= 0 && !frozen_ && time >= freeze_at_ - 1e-12 * std::max(1.0, freeze_at_);
}

PetscErrorCode DemSolver::freezeMechanics(double time) {
  PetscFunctionBeginUser;
  // At rest from now on: the kinetic energy of the monitor is 0, the output's velocities too.
  std::fill(set_.velocity.begin(), set_.velocity.begin() + 3 * set_.local, 0.0);
  std::fill(set_.angular_velocity.begin(), set_.angular_velocity.begin() + 3 * set_.local, 0.0);
  ConductanceNetwork network;
  conductance_sink_ = &network;
  const PetscErrorCode found = conductHeat(0.0); // dt 0: the loops run, nothing changes
  conductance_sink_ = nullptr;
  PetscCall(found);
  // Matrix rows: this rank's particles after the lower ranks'; a ghost takes its owner's row.
  PetscInt first = 0;
  PetscCallMPI(MPI_Exscan(&set_.local, &first, 1, MPIU_INT, MPI_SUM, comm_));
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  if (rank == 0) first = 0;
  std::vector<PetscReal> row_value((size_t)set_.total());
  for (PetscInt p = 0; p < set_.local; ++p) row_value[(size_t)p] = (PetscReal)(first + p);
  PetscCall(halo_.updateGhostValues(set_, row_value.data()));
  std::vector<PetscInt> rows(row_value.size());
  for (size_t k = 0; k < rows.size(); ++k) rows[k] = (PetscInt)std::llround(row_value[k]);
  std::vector<double> capacity((size_t)set_.local);
  for (PetscInt p = 0; p < set_.local; ++p) capacity[(size_t)p] = heatCapacity(p);
  PetscCall(frozen_conduction_->assemble(set_.local, rows, capacity, network));
  frozen_ = true;
  frozen_at_ = time;
  const FrozenScheme scheme = frozen_conduction_->scheme();
  PetscCall(PetscPrintf(comm_,
                        "tsunagi: mechanics frozen at t = %g s (-dem_freeze_mechanics_at): %d particles, %d pair and "
                        "%d wall conductances kept; the heat is stepped %s (explicit limit %.4g s)\n",
                        time, (int)particle_count_, (int)frozen_conduction_->pairLinks(),
                        (int)frozen_conduction_->wallLinks(), frozenSchemeNames()[(size_t)scheme].c_str(),
                        frozen_conduction_->explicitLimit()));
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::frozenStep(double dt) {
  PetscFunctionBeginUser;
  if (external_forcing_) PetscCall(checkNotFluidized());
  std::vector<double> heat(wall_temperature_.size(), 0.0);
  PetscCall(frozen_conduction_->advance(dt, temperatures().data(), &heat));
  for (double q : heat) wall_heat_ += q;
  for (size_t k = 0; k < own_walls_.size(); ++k)
    for (size_t w : own_walls_[k]) own_wall_heat_[k] += heat[w];
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::checkNotFluidized() {
  PetscFunctionBeginUser;
  // The gas's force on the bed (drag on particles at rest, pressure, buoyancy) against its
  // weight: near 1 a packed bed starts to fluidize, and a frozen one would be wrong.
  const double g = std::sqrt(gravity_[0] * gravity_[0] + gravity_[1] * gravity_[1] + gravity_[2] * gravity_[2]);
  if (g == 0) PetscFunctionReturn(0);
  double sums[2] = {0, 0}; // Σ F·up, Σ m g
  for (PetscInt p = 0; p < set_.local; ++p) {
    const PetscReal *e = &set_.external_force[kExternalWidth * (size_t)p];
    for (int c = 0; c < 3; ++c) sums[0] -= (e[kExternalF + c] + e[kExternalBeta] * e[kExternalU + c]) * gravity_[c] / g;
    sums[1] += set_.mass[p] * g;
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, comm_));
  PetscCheck(sums[0] < kFluidizedShare * sums[1], comm_, PETSC_ERR_USER_INPUT,
             "-dem_freeze_mechanics_at: the gas carries %.3g of the frozen bed's weight (more than %g): the bed "
             "would fluidize, which frozen mechanics cannot show; lower the gas flow or run without "
             "-dem_freeze_mechanics_at",
             sums[1] > 0 ? sums[0] / sums[1] : 0.0, kFluidizedShare);
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::frozenTimeStep(PetscReal *dt, std::string *limit) {
  PetscFunctionBeginUser;
  char text[200];
  if (frozen_conduction_->scheme() == FrozenScheme::Explicit) {
    *dt = frozen_conduction_->explicitLimit();
    std::snprintf(text, sizeof text,
                  "frozen bed's explicit conduction limit 0.5 C/sum(H) = %.4g s (-dem_frozen_conduction explicit)",
                  *dt);
  } else {
    *dt = conduction_dt_ > 0 ? conduction_dt_ : 1e300;
    std::snprintf(text, sizeof text, "frozen bed's implicit conduction step (-dem_conduction_dt %g s)",
                  conduction_dt_);
  }
  *limit = text;
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::writeFrozenState(CheckpointWriter &file) {
  PetscFunctionBeginUser;
  if (freeze_at_ >= 0) PetscCall(file.writeValues("frozen_mechanics", {frozen_ ? 1.0 : 0.0, frozen_at_}));
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::readFrozenState(CheckpointReader &file, bool *frozen) {
  PetscFunctionBeginUser;
  *frozen = false;
  if (freeze_at_ < 0) PetscFunctionReturn(0);
  frozen_ = false; // set-up's freeze (at t = 0) was of the initial particles, not the saved ones
  bool present;
  PetscCall(file.has("frozen_mechanics", &present));
  if (!present) PetscFunctionReturn(0); // written before the freeze was asked for: it comes at its time
  std::vector<double> state;
  PetscCall(file.readValues("frozen_mechanics", &state, 2));
  *frozen = state[0] != 0;
  frozen_at_ = state[1];
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::writeFrozenAttributes(PetscViewer viewer) const {
  PetscFunctionBeginUser;
  if (freeze_at_ < 0) PetscFunctionReturn(0);
  const PetscInt frozen = frozen_ ? 1 : 0;
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "mechanics_frozen", PETSC_INT, &frozen));
  if (frozen_) PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "mechanics_frozen_at", PETSC_REAL, &frozen_at_));
  PetscFunctionReturn(0);
}

PetscInt DemSolver::conductionIterations() const {
  return frozen_ && frozen_conduction_ ? frozen_conduction_->lastIterations() : 0;
}

} // namespace tsunagi::dem
