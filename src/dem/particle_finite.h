#pragma once
// The particles' part of the run loop's check for a state that is not finite
// (core/finite_check.h): position, velocity and spin, and temperature and moisture when the
// scene has them, of the owned particles.
#include "core/finite_check.h"
#include "dem/dem_solver.h"

namespace tsunagi::dem {

// Proposes to `search` this rank's non-finite particle value with the lowest (id, quantity),
// under `category` (NonFiniteSearch::key). One pass over the arrays when all are finite; local.
void proposeNonFiniteParticles(DemSolver &dem, int category, NonFiniteSearch *search);

} // namespace tsunagi::dem
