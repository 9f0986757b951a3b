#include "dem/particle_file_checks.h"

#include "core/options.h"

#include <cmath>
#include <cstdio>

namespace tsunagi::dem {
namespace {

std::string vectorText(const double v[3]) {
  return "(" + formatReal(v[0]) + ", " + formatReal(v[1]) + ", " + formatReal(v[2]) + ")";
}

double magnitude(const double v[3]) { return std::hypot(v[0], v[1], v[2]); } // no overflow for 1e300

std::string threeDigits(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", x);
  return text;
}

} // namespace

std::string particleValueError(const ParticleSeed &p) {
  if (!(p.radius >= kMinParticleRadius && p.radius <= kMaxParticleRadius))
    return "radius r = " + formatReal(p.radius) + " m is out of range: it must be in [" +
           formatReal(kMinParticleRadius) + ", " + formatReal(kMaxParticleRadius) + "] m";
  for (int a = 0; a < 3; ++a)
    if (!(std::fabs(p.x[a]) <= kMaxCoordinate))
      return std::string("column '") + "xyz"[a] + "': " + formatReal(p.x[a]) + " m is out of range: it must be in [" +
             formatReal(-kMaxCoordinate) + ", " + formatReal(kMaxCoordinate) + "] m";
  const double speed = magnitude(p.v);
  if (!(speed <= kMaxParticleSpeed))
    return "velocity (vx, vy, vz) = " + vectorText(p.v) + " m/s, of magnitude " + formatReal(speed) +
           " m/s, is out of range: it must be <= " + formatReal(kMaxParticleSpeed) + " m/s";
  const double spin = magnitude(p.w), max_spin = kMaxParticleSpeed / p.radius;
  if (!(spin <= max_spin))
    return "angular velocity (wx, wy, wz) = " + vectorText(p.w) + " rad/s, of magnitude " + formatReal(spin) +
           " rad/s, is out of range: its surface speed |w| r must be <= " + formatReal(kMaxParticleSpeed) +
           " m/s, |w| <= " + formatReal(max_spin) + " rad/s at r = " + formatReal(p.radius) + " m";
  return "";
}

std::string radiusRatioError(double r_min, long line_min, double r_max, long line_max) {
  if (r_max <= kMaxRadiusRatio * r_min) return "";
  return "the radius " + formatReal(r_max) + " m (line " + std::to_string(line_max) + ") is " +
         threeDigits(r_max / r_min) + " times the radius " + formatReal(r_min) + " m (line " +
         std::to_string(line_min) + "): the largest radius may be at most " + formatReal(kMaxRadiusRatio) +
         " times the smallest (the neighbour search is sized by the largest particle, the time step by the "
         "smallest)";
}

} // namespace tsunagi::dem
