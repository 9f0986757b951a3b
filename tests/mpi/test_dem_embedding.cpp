// The DEM embedded in another scene (the coupled one): particles distributed by the blocks of
// a gas grid's DMDA, and an external force per particle that travels with it. 27 spheres
// far apart (no contacts) under gravity with an external force m (2, g, 0): each moves with
// the constant acceleration (2, 0, 0) m/s², which velocity Verlet integrates exactly (to
// round-off), while crossing rank boundaries; on 1, 2 and 3 ranks.
#include "core/options.h"
#include "dem/dem_solver.h"

#include <catch2/catch.hpp>
#include <petscdmda.h>

#include <cmath>

using namespace tsunagi;

TEST_CASE("Embedded DEM: gas-grid blocks and external forces", "[mpi]") {
  for (const char *o : {"-dem_source lattice", "-dem_domain 0,0,0,0.1,0.1,0.1", "-dem_size_parameters 0.004",
                        "-dem_lattice_gap 6", "-dem_contact_tangential none", "-gravity 0,-9.81,0"}) {
    std::string text(o);
    const size_t space = text.find(' ');
    PetscOptionsSetValue(nullptr, text.substr(0, space).c_str(), text.substr(space + 1).c_str());
  }
  DM da;
  DMDACreate3d(PETSC_COMM_WORLD, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DM_BOUNDARY_NONE, DMDA_STENCIL_BOX, 10, 10, 10,
               PETSC_DECIDE, PETSC_DECIDE, PETSC_DECIDE, 1, 1, nullptr, nullptr, nullptr, &da);
  DMSetUp(da);
  PetscInt m[3];
  DMDAGetInfo(da, nullptr, nullptr, nullptr, nullptr, &m[0], &m[1], &m[2], nullptr, nullptr, nullptr, nullptr,
              nullptr, nullptr);
  const PetscInt *r[3];
  DMDAGetOwnershipRanges(da, &r[0], &r[1], &r[2]);
  dem::DemEmbedding embedding;
  for (int a = 0; a < 3; ++a) embedding.ranges[a].assign(r[a], r[a] + m[a]);
  embedding.external_force = true;
  DMDestroy(&da);

  OptionRegistry options(PETSC_COMM_WORLD);
  dem::DemSolver solver;
  REQUIRE(solver.setUp(PETSC_COMM_WORLD, options, embedding) == 0);
  const double dt = 1e-4, a_x = 2.0;
  PetscInt total = 0, local = solver.particles().local;
  MPI_Allreduce(&local, &total, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD);
  CHECK(total == 27);
  // Initial positions by id, to compare with after the run.
  std::vector<double> x0(3 * 27, 0.0);
  for (PetscInt p = 0; p < local; ++p)
    for (int c = 0; c < 3; ++c) x0[(size_t)(3 * solver.particles().id[p] + c)] = solver.particles().position[3 * p + c];
  MPI_Allreduce(MPI_IN_PLACE, x0.data(), 81, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  const int steps = 1000;
  for (int s = 0; s < steps; ++s) {
    // The embedding sets the force of the particles as they are now (their order changes
    // at list builds).
    const dem::ParticleSet &set = solver.particles();
    std::vector<PetscReal> &force = solver.externalForces();
    REQUIRE(force.size() == dem::kExternalWidth * (size_t)set.local);
    for (PetscInt p = 0; p < set.local; ++p) {
      PetscReal *f = &force[dem::kExternalWidth * (size_t)p];
      f[dem::kExternalF] = set.mass[p] * a_x;
      f[dem::kExternalF + 1] = set.mass[p] * 9.81;
      f[dem::kExternalF + 2] = 0.0;
      f[dem::kExternalBeta] = 0.0; // no drag
    }
    REQUIRE(solver.advance(s * dt, dt) == 0);
  }
  const double t = steps * dt;
  const dem::ParticleSet &set = solver.particles();
  double worst_x = 0, worst_v = 0;
  for (PetscInt p = 0; p < set.local; ++p) {
    const double *start = &x0[(size_t)(3 * set.id[p])];
    worst_x = std::max({worst_x, std::fabs(set.position[3 * p] - (start[0] + 0.5 * a_x * t * t)),
                        std::fabs(set.position[3 * p + 1] - start[1]), std::fabs(set.position[3 * p + 2] - start[2])});
    worst_v = std::max({worst_v, std::fabs(set.velocity[3 * p] - a_x * t), std::fabs(set.velocity[3 * p + 1]),
                        std::fabs(set.velocity[3 * p + 2])});
  }
  CHECK(worst_x < 1e-12);
  CHECK(worst_v < 1e-12);
  local = set.local;
  MPI_Allreduce(&local, &total, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD);
  CHECK(total == 27);
  for (const char *o : {"-dem_source", "-dem_domain", "-dem_size_parameters", "-dem_lattice_gap",
                        "-dem_contact_tangential", "-gravity"})
    PetscOptionsClearValue(nullptr, o);
}
