#include "dem/particle_finite.h"

#include <cmath>
#include <cstdio>

namespace tsunagi::dem {
namespace {

// One quantity of the owned particles: `count` values `stride` apart from `values`.
struct ParticleQuantity {
  const char *name;
  const PetscReal *values;
  PetscInt stride;
};

std::string particlePlace(const ParticleSet &set, int dim, PetscInt p) {
  const PetscReal *x = &set.position[3 * (size_t)p];
  char text[160];
  if (dim == 2) std::snprintf(text, sizeof text, "(x=%.6g,%.6g m)", x[0], x[1]);
  else std::snprintf(text, sizeof text, "(x=%.6g,%.6g,%.6g m)", x[0], x[1], x[2]);
  return "at particle " + std::to_string((long long)set.id[(size_t)p]) + " " + text;
}

} // namespace

void proposeNonFiniteParticles(DemSolver &dem, int category, NonFiniteSearch *search) {
  const ParticleSet &set = dem.particles();
  const PetscInt n = set.local;
  if (n == 0) return;
  const PetscReal *x = set.position.data(), *v = set.velocity.data(), *w = set.angular_velocity.data();
  const PetscReal *temperature = dem.hasHeat() ? dem.temperatures().data() : nullptr;
  const PetscReal *moisture = dem.hasMoisture() ? dem.moistures().data() : nullptr;
  // This runs after every step: first one contiguous pass over each array (almost always all
  // finite), the search per quantity only if one holds a NaN or an infinity.
  if (firstNonFinite(x, 3 * n) == 3 * n && firstNonFinite(v, 3 * n) == 3 * n && firstNonFinite(w, 3 * n) == 3 * n &&
      (!temperature || firstNonFinite(temperature, n) == n) && (!moisture || firstNonFinite(moisture, n) == n))
    return;
  std::vector<ParticleQuantity> quantities = {
      {"the particle position x", x, 3},          {"the particle position y", x + 1, 3},
      {"the particle position z", x + 2, 3},      {"the particle velocity v_x", v, 3},
      {"the particle velocity v_y", v + 1, 3},    {"the particle velocity v_z", v + 2, 3},
      {"the particle angular velocity w_x", w, 3}, {"the particle angular velocity w_y", w + 1, 3},
      {"the particle angular velocity w_z", w + 2, 3}};
  if (temperature) quantities.push_back({"the particle temperature", temperature, 1});
  if (moisture) quantities.push_back({"the particle moisture", moisture, 1});
  for (size_t q = 0; q < quantities.size(); ++q) {
    const ParticleQuantity &quantity = quantities[q];
    if (firstNonFinite(quantity.values, n, quantity.stride) == n) continue;
    // The particles are in cell order: the lowest id is found among all of them.
    PetscInt lowest = -1;
    for (PetscInt p = 0; p < n; ++p)
      if (!std::isfinite(quantity.values[p * quantity.stride]) && (lowest < 0 || set.id[(size_t)p] < set.id[(size_t)lowest]))
        lowest = p;
    search->propose(NonFiniteSearch::key(category, 16 * set.id[(size_t)lowest] + (std::int64_t)q), quantity.name,
                    particlePlace(set, dem.dimension(), lowest), quantity.values[lowest * quantity.stride]);
  }
}

} // namespace tsunagi::dem
