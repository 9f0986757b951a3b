#pragma once
// Ranges of the values a particle file gives (sources.h, fileSource): wider than any powder or
// apparatus, so that a value outside is a typing or unit mistake, refused before any work.
#include "dem/sources.h"

#include <string>

namespace tsunagi::dem {

constexpr double kMinParticleRadius = 1e-9;  // m: a nanometre
constexpr double kMaxParticleRadius = 1e4;   // m
constexpr double kMaxCoordinate = 1e4;       // m from the origin, as the box's own bound
constexpr double kMaxParticleSpeed = 1e4;    // m/s, of the centre and of the surface (|w| r)
// The neighbour search's cells are sized by the largest particle and the DEM step by the
// smallest: with radii further apart than this, a step would scan millions of pairs, or the
// run would take billions of steps.
constexpr double kMaxRadiusRatio = 100;

// Empty if one row's particle is in range; else what is wrong: column, value and range.
std::string particleValueError(const ParticleSeed &p);
// Empty if the largest radius (at file line line_max) is within kMaxRadiusRatio of the smallest
// (line_min); else a message naming both lines.
std::string radiusRatioError(double r_min, long line_min, double r_max, long line_max);

} // namespace tsunagi::dem
