// Solid volume projected onto the gas grid (coupling/solid_projection.h) on 1, 2 and 3
// ranks: the field equals a serial projection of all particles cell by cell (ghost-cell
// contributions summed into their owners, periodic images included), and the total equals
// the particles' volume to round-off.
#include "coupling/solid_projection.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace tsunagi;

namespace {
// The box of both tests: 12 x 10 x 8 cells of 1 cm, periodic along x; the gas grid and the
// kernels' view of it.
void createGrid(fluid::MacGrid *grid) {
  fluid::GridSpec spec;
  spec.dim = 3;
  spec.cells = {12, 10, 8};
  spec.extent = {0.12, 0.10, 0.08};
  spec.periodic = {true, false, false};
  REQUIRE(grid->create(PETSC_COMM_WORLD, spec) == 0);
}

coupling::CellGrid cellGrid() {
  coupling::CellGrid cells;
  cells.dim = 3;
  cells.h = {0.01, 0.01, 0.01};
  cells.cells = {12, 10, 8};
  cells.periodic = {true, false, false};
  return cells;
}
} // namespace

TEST_CASE("Solid volume projection is the same on any number of ranks", "[mpi]") {
  fluid::MacGrid grid;
  createGrid(&grid);
  PetscMPIInt rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  PetscInt m[3];
  DMDAGetInfo(grid.cellDM(), nullptr, nullptr, nullptr, nullptr, &m[0], &m[1], &m[2], nullptr, nullptr, nullptr,
              nullptr, nullptr, nullptr);
  const PetscInt *r[3];
  DMDAGetOwnershipRanges(grid.cellDM(), &r[0], &r[1], &r[2]);
  std::array<std::vector<PetscInt>, 3> ranges;
  for (int a = 0; a < 3; ++a) ranges[a].assign(r[a], r[a] + m[a]);
  const dem::Decomposition decomposition(3, {0, 0, 0}, {0.12, 0.10, 0.08}, ranges);

  // The same 400 particles on every rank; each keeps its own. Some lie up to 1 mm outside
  // the periodic faces (drift between migrations), some overlap the walls.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::array<double, 4>> all;
  for (int n = 0; n < 400; ++n)
    all.push_back({-0.001 + 0.122 * u(rng), 0.1 * u(rng), 0.08 * u(rng), 0.001 + 0.004 * u(rng)});
  dem::ParticleSet set;
  for (const auto &p : all) {
    if (decomposition.owner(p.data()) != rank) continue;
    set.position.insert(set.position.end(), {p[0], p[1], p[2]});
    set.radius.push_back(p[3]);
    // A velocity varying from particle to particle (for the solid velocity).
    set.velocity.insert(set.velocity.end(), {p[1] - 0.05, 2.0 * p[0], -p[2]});
    ++set.local;
  }
  const double pi = 3.14159265358979323846;
  double total = 0;
  for (const auto &p : all) total += 4.0 / 3.0 * pi * p[3] * p[3] * p[3];

  const coupling::CellGrid cells = cellGrid();
  for (const auto &[name, sigma] : {std::pair<const char *, double>{"pcm", 0.0}, {"divided", 0.0}, {"gaussian", 0.003}}) {
    INFO("kernel " << name);
    std::string message;
    auto kernel = coupling::ProjectionKernel::create(name, sigma, cells, 0.005, 1, &message);
    INFO(message);
    REQUIRE(kernel);
    coupling::SolidProjection projection;
    REQUIRE(projection.setUp(grid, *kernel) == 0);
    Vec solid, eps;
    DMCreateGlobalVector(grid.cellDM(), &solid);
    VecDuplicate(solid, &eps);
    REQUIRE(projection.projectVolume(set, solid) == 0);
    PetscScalar sum;
    VecSum(solid, &sum);
    CHECK(sum == Approx(total).epsilon(1e-13));

    // The serial reference, cell by cell.
    std::vector<double> reference(12 * 10 * 8, 0.0);
    std::vector<coupling::CellWeight> w;
    for (const auto &p : all) {
      kernel->weights(cells, p.data(), p[3], &w);
      for (const auto &c : w) {
        const int i = (c.cell[0] % 12 + 12) % 12;
        reference[(size_t)((c.cell[2] * 10 + c.cell[1]) * 12 + i)] += c.weight * 4.0 / 3.0 * pi * p[3] * p[3] * p[3];
      }
    }
    fluid::ArrayView view;
    grid.getReadView(grid.cellDM(), solid, false, &view);
    double worst = 0;
    fluid::forEachIndex(grid.ownedCells(), [&](PetscInt i, PetscInt j, PetscInt k) {
      worst = std::max(worst, std::fabs(view(i, j, k) - reference[(size_t)((k * 10 + j) * 12 + i)]));
    });
    grid.restoreReadView(solid, &view);
    CHECK(worst <= 1e-15 * total);

    // Void fraction with a bound: the count of bounded cells matches the reference.
    const double eps_min = 0.97; // high, so that some cells are bounded
    PetscInt bounded = -1, expected = 0;
    for (double s : reference) expected += (1.0 - s / 1e-6) < eps_min;
    REQUIRE(projection.voidFraction(solid, eps_min, eps, &bounded) == 0);
    CHECK(bounded == expected);
    CHECK(expected > 0);
    PetscReal lowest;
    VecMin(eps, nullptr, &lowest);
    CHECK(lowest == Approx(eps_min));

    // Another quantity through the same weights (a heat source, say): its total too.
    Vec source;
    VecDuplicate(solid, &source);
    REQUIRE(projection.project(set, [&](PetscInt q) { return 1.0 + 10.0 * set.position[(size_t)(3 * q)]; },
                               source) == 0);
    double source_total = 0;
    for (const auto &p : all) source_total += 1.0 + 10.0 * p[0];
    VecSum(source, &sum);
    CHECK(sum == Approx(source_total).epsilon(1e-13));
    // Solid velocity: Σ_c V_solid,c u_s,c is the particles' Σ V_p v_p, per component.
    Vec velocity[3];
    for (Vec &v : velocity) VecDuplicate(solid, &v);
    REQUIRE(projection.solidVelocity(set, solid, velocity) == 0);
    for (int d = 0; d < 3; ++d) {
      double expected = 0, magnitude = 0;
      for (const auto &p : all) {
        const double v = d == 0 ? p[1] - 0.05 : d == 1 ? 2.0 * p[0] : -p[2];
        const double volume = 4.0 / 3.0 * pi * p[3] * p[3] * p[3];
        expected += volume * v;
        magnitude += volume * std::fabs(v);
      }
      Vec momentum;
      VecDuplicate(solid, &momentum);
      VecPointwiseMult(momentum, solid, velocity[d]);
      PetscScalar measured;
      VecSum(momentum, &measured);
      INFO("component " << d << ": solid momentum " << measured << ", particles " << expected);
      CHECK(std::fabs(measured - expected) <= 1e-13 * magnitude);
      VecDestroy(&momentum);
    }
    for (Vec &v : velocity) VecDestroy(&v);
    VecDestroy(&source);
    VecDestroy(&solid);
    VecDestroy(&eps);
  }
}

TEST_CASE("A particle whose kernel reaches beyond the ghost cells is refused, not lost", "[mpi]") {
  // One particle 2.5 cells beyond the periodic face x = 0 on every rank: its cells lie
  // outside every rank's ghosted block (one ghost layer), for every kernel.
  fluid::MacGrid grid;
  createGrid(&grid);
  const coupling::CellGrid cells = cellGrid();
  dem::ParticleSet set;
  set.position = {-0.025, 0.05, 0.04};
  set.radius = {0.002};
  set.velocity = {0, 0, 0};
  set.local = 1;
  for (const char *name : {"pcm", "divided"}) {
    INFO("kernel " << name);
    std::string message;
    auto kernel = coupling::ProjectionKernel::create(name, 0, cells, 0.005, 1, &message);
    REQUIRE(kernel);
    coupling::SolidProjection projection;
    REQUIRE(projection.setUp(grid, *kernel) == 0);
    Vec solid;
    DMCreateGlobalVector(grid.cellDM(), &solid);
    PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
    const PetscErrorCode code = projection.projectVolume(set, solid);
    PetscPopErrorHandler();
    CHECK(code == PETSC_ERR_ARG_OUTOFRANGE);
    VecDestroy(&solid);
  }
}
