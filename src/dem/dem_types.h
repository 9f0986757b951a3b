#pragma once
#include "core/bodies.h"

#include <array>
#include <string>
// The values the DEM solver takes and gives: a species' material, the pairs' effective
// moduli, the diagnostics, the agglomerates, and what an embedding scene sets before setUp.
#include <petscsys.h>

#include <array>
#include <vector>

namespace tsunagi::dem {

struct Material {
  double density = 2500; // kg/m³
  double young = 5e6;    // Pa
  double poisson = 0.45;
  double shear = 0;      // Pa: the shear modulus G (0: E / (2 (1 + ν)))
  double heat_capacity = 0; // J/(kg K), with heat transfer only
  double conductivity = 0;  // W/(m K), with contact conduction only
  double real_young = 0;    // Pa: the real material's modulus, for the conduction's contact radius
  double coarse_grain = 1;  // l: a particle stands for l³ original ones (-dem_coarse_grain)
};

// Effective moduli E*, G* (contact_pair.h) of every pair of species and of each species
// against the walls (constant for a run: computed once, used by every contact).
// wall_young = 0: rigid walls.
struct PairModuli {
  PetscInt species = 0;
  std::vector<double> young_pp, shear_pp; // [a * species + b]
  std::vector<double> young_pw, shear_pw; // [a]
  static PairModuli of(const std::vector<Material> &materials, double wall_young, double wall_poisson);
};

struct DemDiagnostics {
  double kinetic_energy = 0; // J, translation + rotation
  double elastic_energy = 0; // J, in the normal springs of the contacts
  PetscInt contacts = 0;     // particle-particle and particle-wall contacts in force
  double max_overlap = 0;    // largest overlap / smaller radius of the pair
  PetscInt particles = 0;
  // The original particles the particles stand for: Σ l³ (-dem_coarse_grain; = particles without).
  double original_particles = 0;
  // N s: the impulse the walls (planes and boxes) have given the particles since the start,
  // Σ over the force evaluations of F_wall Δt (so ΔJ/Δt over a window is the mean wall force:
  // the load on a distributor plate or a hopper's walls).
  double wall_impulse[3] = {0, 0, 0};
  std::vector<double> body_impulse; // 3 per body wall (BodyWall::impulse summed over the ranks)
  // 6 per mesh wall: the impulse the particles gave it (N s) and its angular impulse about the
  // mesh's axis point (N m s), since the start.
  std::vector<double> mesh_impulse;
  // Liquid bridges (-dem_cohesion liquid_bridge): how many exist, the liquid they hold and
  // the liquid left on the particles (m³; 0 when every bridge has a fixed volume).
  PetscInt bridges = 0;
  double bridge_liquid = 0, particle_liquid = 0;
  // Agglomerates (-dem_agglomerates): connected groups of two or more particles, and the
  // largest one's share of the solid volume.
  PetscInt agglomerates = 0;
  double largest_agglomerate = 0;
  // The stress tensor (-dem_stress), compressive positive, row-major 3 x 3, Pa (N/m in 2D),
  // averaged over the steps since the last diagnostics (each weighted by its dt; this
  // instant's if none):
  // P = (1/V) [Σ m c c + Σ_contacts r_ij f_ij] over the box, with the peculiar velocity
  // c = v - γ̇ (y - y_middle) e_x and r_ij f_ij = d n f (the pair's distance d, unit normal n
  // from i to j, f the pair's force on j). `stress` is the sum, `kinetic` its first part.
  double stress[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  double kinetic_stress[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
};

// The agglomerate of each owned particle: the connected component of the graph whose edges
// are the contacts in force and the liquid bridges, named by its smallest particle id, with
// its share of all particles' solid volume.
struct Agglomerates {
  std::vector<PetscReal> label; // per owned particle: the smallest id in its agglomerate
  std::vector<PetscReal> share; // per owned particle: the agglomerate's volume / all particles' volume
  PetscInt count = 0;           // agglomerates of two or more particles
  double largest_share = 0;     // the largest agglomerate's share (a single particle's if none)
};

// What a scene that embeds the DEM (the coupled one) sets before setUp.
struct DemEmbedding {
  // Cells per rank along each axis of a grid over the same box (DMDAGetOwnershipRanges of
  // the gas's cell DMDA): particles then belong to the rank of the gas cells around them.
  // Empty: the DEM chooses its own blocks.
  std::array<std::vector<PetscInt>, 3> ranges;
  // Every particle carries an external force F and a linear drag β (u - v) (particle_store.h:
  // kExternalWidth reals), added to its contact forces each step, the drag implicitly; the
  // embedding scene sets them (DemSolver::externalForces()).
  bool external_force = false;
  // The scene has heat transfer (-heat): every particle carries a temperature, and the DEM
  // reads -dem_heat_capacity and -dem_initial_temperature, and conducts heat through its
  // contacts (-dem_conduction, contact/conduction.h) at every step.
  bool heat = false;
  // W/(m K): the conductivity of the scene's gas, for the conduction through the gas between
  // the particles (-dem_gas_conduction, contact/gas_gap.h); 0: a scene without a gas, where
  // -dem_gas_conductivity gives the stagnant gas's.
  double gas_conductivity = 0;
  // The particles also carry moisture (-mass, with heat): -dem_initial_moisture, kg of water
  // per kg of the particle's (dry) mass; the water adds its heat capacity to the particle's.
  bool mass = false;
};

// A wall that is a solid body of -body<N>_* (core/bodies.h): which of the boxes or cylinders it
// is, the body (its label names the wall in -dem_wall_temperatures, patches and monitor.csv;
// its temperature, if held, is the wall's), and the impulse this rank's contacts with it gave
// it so far (N s; the particles' reaction: minus what it gave them).
struct BodyWall {
  enum class Kind { Box, Cylinder, Sphere };
  Kind kind = Kind::Box;
  size_t index = 0; // in boxes_, cylinders_ or spheres_
  BodySpec spec;
  double impulse[3] = {0, 0, 0};
  // Where the wall is at shift 0 (a box's lo and hi, a cylinder's axis point, a sphere's
  // centre), and how far
  // it has moved, now and at the last list build (m).
  std::array<double, 3> base_lo = {0, 0, 0}, base_hi = {0, 0, 0};
  std::array<double, 3> shift = {0, 0, 0}, shift_at_build = {0, 0, 0};
};

} // namespace tsunagi::dem
