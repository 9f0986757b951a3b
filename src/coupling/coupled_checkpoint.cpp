// The coupling's part of a checkpoint (core/checkpoint.h): besides the gas and the
// particles, what the next step reads of the last one: the solid volume that ∂ε/∂t is taken
// against, the last step's length, the drag on the gas faces (the gas's stable-step query
// reads it before the next step sets it again), the particles' shortest drag relaxation
// time, and the running totals.
#include "coupling/coupled_solver.h"

#include <algorithm>

namespace tsunagi::coupling {

PetscErrorCode CoupledSolver::writeCheckpoint(CheckpointWriter &file) {
  PetscFunctionBeginUser;
  PetscCall(fluid_.writeCheckpoint(file));
  PetscCall(dem_.writeCheckpoint(file));
  PetscCall(file.pushGroup("/coupling"));
  PetscCall(file.writeValues("state", {last_dt_, (double)dem_steps_, (double)bounded_, (double)bounded_total_,
                                       evaporated_, heat_to_particles_}));
  PetscCall(file.writeVec("solid_volume", solid_previous_));
  if (two_way_)
    for (int d = 0; d < fluid_.grid().dim(); ++d) {
      PetscCall(file.writeVec(componentName("beta", d), beta_[d]));
      PetscCall(file.writeVec(componentName("beta_velocity", d), beta_velocity_[d]));
    }
  PetscCall(file.writeRankValues("relaxation_time", {relaxation_time_}));
  PetscCall(file.popGroup());
  PetscFunctionReturn(0);
}

PetscErrorCode CoupledSolver::readCheckpoint(CheckpointReader &file, bool continue_series) {
  std::vector<double> state, relaxation;
  PetscFunctionBeginUser;
  PetscCall(fluid_.readCheckpoint(file, continue_series)); // first: it checks that the grid is the same
  PetscCall(file.pushGroup("/coupling"));
  PetscCall(file.readValues("state", &state, 6));
  PetscCall(file.readVec("solid_volume", solid_previous_));
  if (two_way_) {
    for (int d = 0; d < fluid_.grid().dim(); ++d) {
      PetscCall(file.readVec(componentName("beta", d), beta_[d]));
      PetscCall(file.readVec(componentName("beta_velocity", d), beta_velocity_[d]));
    }
    // The gas's drag as after the step that wrote the checkpoint.
    PetscCall(fluid_.setParticleDrag(beta_, beta_velocity_, gas_implicit_));
  }
  PetscCall(file.readRankValues("relaxation_time", &relaxation));
  PetscCall(file.popGroup());
  last_dt_ = state[0];
  dem_steps_ = (PetscInt)state[1];
  bounded_ = (PetscInt)state[2];
  bounded_total_ = (PetscInt)state[3];
  evaporated_ = state[4];
  heat_to_particles_ = state[5];
  // Its own value on the same ranks; on others the smallest of all (on rank 0), which is
  // what the step limit reduces to anyway.
  relaxation_time_ = INFINITY;
  for (double t : relaxation) relaxation_time_ = std::min(relaxation_time_, t);
  PetscCall(dem_.readCheckpoint(file, continue_series));
  PetscFunctionReturn(0);
}

} // namespace tsunagi::coupling
