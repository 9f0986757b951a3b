#pragma once
#include <petscsys.h>

namespace tsunagi {
// Installs Tsunagi's error handler: errors caused by the user's input (a bad option, a
// missing file, an unstable setting, an unknown PETSc solver type, a file HDF5 cannot open)
// print one clean "tsunagi: error: ..." message on the first rank of the failing
// communicator; internal errors keep PETSc's full traceback (and HDF5's own error stack).
// It also turns off HDF5's automatic printing of its error stack, which would otherwise
// reach the user before the message.
PetscErrorCode installErrorHandler();

// After a failed run: on a rank that reported an internal error (or caught a signal), the
// line that asks for a bug report. Not collective.
void reportInternalError();
} // namespace tsunagi
