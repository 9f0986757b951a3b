#pragma once
// What the MPI tests of the gas solver share.
#include "core/options.h"
#include "fluid/fluid_solver.h"

#include <string>

namespace tsunagi::testing {

// Builds a gas solver from an options string (replacing the options database), refusing
// options the solver did not read.
inline PetscErrorCode makeSolver(const std::string &text, fluid::FluidSolver &solver) {
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsClear(nullptr));
  PetscCall(PetscOptionsInsertString(nullptr, text.c_str()));
  OptionRegistry options(PETSC_COMM_WORLD);
  PetscCall(solver.setUp(PETSC_COMM_WORLD, options));
  PetscCall(options.checkAllUsed());
  PetscFunctionReturn(0);
}

} // namespace tsunagi::testing
