#pragma once
// -log_view stages: each module times its work under its own stage name.
#include <petscsys.h>

namespace tsunagi {

// The stage of that name, registered on first use: stages are global to the process, and
// a scene may set up more than one solver of a kind.
inline PetscErrorCode logStage(const char *name, PetscLogStage *stage) {
  PetscFunctionBeginUser;
  PetscCall(PetscLogStageGetId(name, stage));
  if (*stage < 0) PetscCall(PetscLogStageRegister(name, stage));
  PetscFunctionReturn(0);
}

} // namespace tsunagi
