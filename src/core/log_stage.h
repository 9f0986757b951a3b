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

// The event of that name (a part of a stage's work, a line of -log_view's event table),
// registered on first use, as the stages are.
inline PetscErrorCode logEvent(const char *name, PetscLogEvent *event) {
  PetscFunctionBeginUser;
  PetscCall(PetscLogEventGetId(name, event));
  if (*event < 0) {
    static PetscClassId tsunagi_class = 0;
    if (!tsunagi_class) PetscCall(PetscClassIdRegister("Tsunagi", &tsunagi_class));
    PetscCall(PetscLogEventRegister(name, tsunagi_class, event));
  }
  PetscFunctionReturn(0);
}

} // namespace tsunagi
