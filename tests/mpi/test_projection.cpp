// The projection and the MAC layout on 1, 2 and 3 ranks.
#include "core/options.h"
#include "fluid/fluid_solver.h"
#include "fluid_test_support.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace tsunagi;
using namespace tsunagi::fluid;

namespace {

using testing::makeSolver;

// Projects u* = u_sol + ∇φ on the unit square (walls) and returns the largest error of the
// projected velocity against the solenoidal part u_sol at a lattice of interior points.
// φ = cos πx cos πy has zero normal gradient on the walls and u_sol vanishes there, so the
// discrete projection must recover u_sol to second order in h.
double helmholtzError(int n, const std::string &pressure_solver = "") {
  const std::string options =
      pressure_solver + " -fluid_grid " + std::to_string(n) + "," + std::to_string(n) +
      " -fluid_pressure_ksp_rtol 1e-12"
      " -fluid_initial_u \"sin(pi*x)^2*sin(2*pi*y) - pi*sin(pi*x)*cos(pi*y)\""
      " -fluid_initial_v \"(-sin(2*pi*x)*sin(pi*y)^2 - pi*cos(pi*x)*sin(pi*y))\"";
  FluidSolver solver;
  REQUIRE(makeSolver(options, solver) == 0);
  std::vector<std::array<double, 3>> points;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) points.push_back({0.05 + 0.1 * i, 0.05 + 0.1 * j, 0.0});
  std::vector<std::string> names;
  std::vector<double> values;
  REQUIRE(solver.sample(points, &names, &values) == 0);
  double error = 0.0;
  const double pi = M_PI;
  for (size_t q = 0; q < points.size(); ++q) {
    const double x = points[q][0], y = points[q][1];
    const double u = std::pow(std::sin(pi * x), 2) * std::sin(2 * pi * y);
    const double v = -std::sin(2 * pi * x) * std::pow(std::sin(pi * y), 2);
    error = std::max(error, std::hypot(values[q * names.size()] - u, values[q * names.size() + 1] - v));
  }
  // Only rank 0 holds the samples; share its verdict.
  MPI_Bcast(&error, 1, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
  double divergence;
  REQUIRE(solver.maxDivergence(&divergence) == 0);
  CHECK(divergence < 1e-8);
  return error;
}

} // namespace

TEST_CASE("Projection recovers the solenoidal part to second order", "[mpi]") {
  const double coarse = helmholtzError(16), fine = helmholtzError(32);
  INFO("max error 16^2: " << coarse << ", 32^2: " << fine);
  CHECK(fine < 0.01);
  CHECK(coarse / fine > 3.0); // second order: 4 in the limit
}

// The answer must not depend on the solver a user picks beyond its tolerance (docs/solver-tuning.md
// lists what each costs): the preconditioners of the tuning table and another Krylov method.
TEST_CASE("Every pressure solver choice gives the projection of the default BoomerAMG", "[mpi]") {
  const double reference = helmholtzError(32);
  for (const char *solver :
       {"-fluid_pressure_pc_type gamg", "-fluid_pressure_pc_type mg",
        "-fluid_pressure_pc_type bjacobi -fluid_pressure_sub_pc_type icc",
        "-fluid_pressure_pc_type lu -fluid_pressure_pc_factor_mat_solver_type mumps",
        "-fluid_pressure_pc_type cholesky -fluid_pressure_pc_factor_mat_solver_type mumps",
        "-fluid_pressure_ksp_type gmres", "-fluid_pressure_pc_hypre_boomeramg_coarsen_type HMIS "
                                          "-fluid_pressure_pc_hypre_boomeramg_strong_threshold 0.5"}) {
    INFO(solver);
    CHECK(helmholtzError(32, solver) == Approx(reference).epsilon(1e-6));
  }
}

TEST_CASE("Projection makes a 3D field with periodic and wall faces divergence-free", "[mpi]") {
  FluidSolver solver;
  REQUIRE(makeSolver("-fluid_grid 12,9,10 -fluid_extent 1,0.8,1.2 -fluid_bc_xlo periodic "
                     "-fluid_bc_xhi periodic -fluid_bc_zhi slip -fluid_pressure_ksp_rtol 1e-12 "
                     "-fluid_initial_u \"sin(2*pi*x)*y\" -fluid_initial_v \"z*x\" "
                     "-fluid_initial_w \"cos(3*y)\"",
                     solver) == 0);
  double divergence;
  REQUIRE(solver.maxDivergence(&divergence) == 0);
  CHECK(divergence < 1e-9);
}

TEST_CASE("Projection with an outlet keeps the outlet pressure", "[mpi]") {
  // Uniform inflow through xlo and out through xhi is already solenoidal: the projection
  // must leave it alone and the pressure (zero: no step taken) unchanged.
  FluidSolver solver;
  REQUIRE(makeSolver("-fluid_grid 10,7 -fluid_extent 2,1 -fluid_bc_xlo inlet "
                     "-fluid_bc_xlo_velocity 1,0,0 -fluid_bc_xhi outlet -fluid_bc_ylo slip "
                     "-fluid_bc_yhi slip -fluid_initial_velocity 1,0 -fluid_pressure_ksp_rtol 1e-12",
                     solver) == 0);
  std::vector<std::array<double, 3>> points = {{0.3, 0.5, 0}, {1.0, 0.2, 0}, {1.9, 0.9, 0}};
  std::vector<std::string> names;
  std::vector<double> values;
  REQUIRE(solver.sample(points, &names, &values) == 0);
  PetscMPIInt rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank == 0)
    for (size_t q = 0; q < points.size(); ++q) {
      CHECK(values[q * names.size()] == Approx(1.0).margin(1e-10));
      CHECK(values[q * names.size() + 1] == Approx(0.0).margin(1e-10));
    }
}

TEST_CASE("A cell and its low faces are owned by the same rank", "[mpi]") {
  FluidSolver solver;
  REQUIRE(makeSolver("-fluid_grid 7,6,5 -fluid_bc_ylo periodic -fluid_bc_yhi periodic", solver) == 0);
  const MacGrid &grid = solver.grid();
  const IndexBox cells = grid.ownedCells();
  for (int d = 0; d < 3; ++d) {
    const IndexBox faces = grid.ownedFaces(d);
    for (int a = 0; a < 3; ++a) {
      CHECK(faces.lo[a] == cells.lo[a]);
      const bool last = cells.hi[a] == grid.spec().cells[a];
      const PetscInt extra = (a == d && last && !grid.spec().periodic[a]) ? 1 : 0;
      CHECK(faces.hi[a] == cells.hi[a] + extra);
    }
    CHECK(grid.faceCount(d, d) == grid.spec().cells[d] + (grid.spec().periodic[d] ? 0 : 1));
  }
}

TEST_CASE("A jet inlet imposes its patch and the outlet passes the same flux", "[mpi]") {
  // 2D box 1 x 2 with a 0.25-wide jet at 4 m/s in the bottom, centred at x = 0.375, over a
  // background inflow of 0.5 m/s; outlet at the top. With 16 cells across the jet covers
  // exactly 4 faces, so the inflow is 0.25*4 + 0.75*0.5 = 1.375 m²/s per unit depth.
  FluidSolver solver;
  REQUIRE(makeSolver("-fluid_grid 16,24 -fluid_extent 1,2 -fluid_bc_ylo inlet "
                     "-fluid_bc_ylo_velocity 0,0.5,0 -fluid_bc_ylo_jet_velocity 0,4,0 "
                     "-fluid_bc_ylo_jet_centre 0.375 -fluid_bc_ylo_jet_width 0.25 "
                     "-fluid_bc_yhi outlet -fluid_pressure_ksp_rtol 1e-12",
                     solver) == 0);
  std::vector<std::array<double, 3>> points;
  const double dx = 1.0 / 16;
  for (int i = 0; i < 16; ++i) points.push_back({(i + 0.5) * dx, 0.0, 0.0}); // inlet faces
  for (int i = 0; i < 16; ++i) points.push_back({(i + 0.5) * dx, 2.0, 0.0}); // outlet faces
  std::vector<std::string> names;
  std::vector<double> values;
  REQUIRE(solver.sample(points, &names, &values) == 0);
  PetscMPIInt rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (rank != 0) return;
  double inflow = 0, outflow = 0;
  for (int i = 0; i < 16; ++i) {
    const double x = (i + 0.5) * dx;
    const double v_in = values[i * names.size() + 1];
    CHECK(v_in == Approx(std::fabs(x - 0.375) <= 0.125 ? 4.0 : 0.5));
    inflow += v_in * dx;
    outflow += values[(16 + i) * names.size() + 1] * dx;
  }
  CHECK(inflow == Approx(1.375));
  CHECK(outflow == Approx(inflow).epsilon(1e-9));
}

namespace {

// The velocity after the set-up's projection of a non-solenoidal field in a box with an
// outlet at the top, at a lattice of interior points, and the pressure preconditioner used.
std::vector<double> outletProjection(const std::string &pressure_solver, std::string *pc_type) {
  FluidSolver solver;
  REQUIRE(makeSolver("-fluid_grid 20,30 -fluid_extent 1,1.5 -fluid_bc_yhi outlet "
                     "-fluid_pressure_ksp_rtol 1e-12 -fluid_initial_u \"sin(pi*x)*y\" "
                     "-fluid_initial_v \"x*(1-x)*cos(y)\" " +
                         pressure_solver,
                     solver) == 0);
  PC pc;
  PCType type;
  REQUIRE(KSPGetPC(solver.pressureSolver().ksp(), &pc) == 0);
  REQUIRE(PCGetType(pc, &type) == 0);
  *pc_type = type;
  std::vector<std::array<double, 3>> points;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) points.push_back({0.06 + 0.12 * i, 0.09 + 0.18 * j, 0.0});
  std::vector<std::string> names;
  std::vector<double> values;
  REQUIRE(solver.sample(points, &names, &values) == 0);
  values.resize(points.size() * names.size());
  MPI_Bcast(values.data(), (int)values.size(), MPI_DOUBLE, 0, PETSC_COMM_WORLD);
  return values;
}

} // namespace

// docs/solver-tuning.md: on one rank a small grid with an outlet is solved with PETSc's
// sparse Cholesky factorization by default, elsewhere with BoomerAMG; options for BoomerAMG
// alone choose it. Either gives the same projection to the tolerance.
TEST_CASE("The small-grid default preconditioner depends on the ranks and gives BoomerAMG's answer", "[mpi]") {
  PetscMPIInt ranks;
  MPI_Comm_size(PETSC_COMM_WORLD, &ranks);
  std::string default_type, amg_type, amg_option_type;
  const std::vector<double> by_default = outletProjection("", &default_type);
  const std::vector<double> amg = outletProjection("-fluid_pressure_pc_type hypre", &amg_type);
  outletProjection("-fluid_pressure_pc_hypre_boomeramg_strong_threshold 0.5", &amg_option_type);
  CHECK(default_type == (ranks == 1 ? PCCHOLESKY : PCHYPRE));
  CHECK(amg_type == PCHYPRE);
  CHECK(amg_option_type == PCHYPRE);
  REQUIRE(by_default.size() == amg.size());
  double largest = 0, difference = 0;
  for (size_t q = 0; q < amg.size(); ++q) {
    largest = std::max(largest, std::fabs(amg[q]));
    difference = std::max(difference, std::fabs(by_default[q] - amg[q]));
  }
  INFO("largest value " << largest << ", largest difference " << difference);
  CHECK(largest > 0.1);
  CHECK(difference < 1e-8 * largest);
}
