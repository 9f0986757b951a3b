// benchmarks/fluid_pressure: pressure-solver iterations and time per solve on a 3D
// lid-driven cavity (unit cube, lid u = 1 at y = 1, Re = 100) at 32³, 64³ and 128³, for
// hypre BoomerAMG (the default), GAMG and geometric multigrid on the cell DMDA.
//
//   mpiexec -n 2 build/benchmarks/bench_fluid_pressure [-sizes 32,64,128] [-steps 4]
//
// Each case takes `steps` time steps (2 projections each) and every solve starts from a
// zero initial guess to rtol 1e-8, so the iteration counts measure the solver, not the
// quality of the previous pressure as a guess. The first step (which includes the
// preconditioner set-up) is reported separately from the mean of the others.
#include "core/error.h"
#include "core/options.h"
#include "fluid/fluid_solver.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

using namespace tsunagi;

namespace {

struct Result {
  std::string solver;
  PetscInt n;
  double setup_step_s, mean_iterations, time_per_solve_s;
};

PetscErrorCode runCase(const std::string &solver_options, PetscInt n, PetscInt steps, Result *result) {
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsClear(nullptr));
  const std::string text = "-fluid_grid " + std::to_string(n) + "," + std::to_string(n) + "," +
                           std::to_string(n) +
                           " -fluid_extent 1,1,1 -fluid_density 1 -fluid_viscosity 0.01"
                           " -fluid_bc_yhi moving -fluid_bc_yhi_velocity 1,0,0"
                           " -fluid_viscous implicit -fluid_pressure_ksp_rtol 1e-8"
                           " -fluid_pressure_ksp_initial_guess_nonzero 0 " +
                           solver_options;
  PetscCall(PetscOptionsInsertString(nullptr, text.c_str()));
  OptionRegistry options(PETSC_COMM_WORLD);
  fluid::FluidSolver fluid;
  PetscCall(fluid.setUp(PETSC_COMM_WORLD, options));
  PetscCall(options.checkAllUsed());
  double time = 0;
  PetscLogDouble t0, t1;
  PetscInt iterations_before = 0, solves_before = 0;
  double pressure_before = 0;
  for (PetscInt s = 0; s < steps; ++s) {
    PetscReal dt;
    std::string limit;
    PetscCall(fluid.stableTimeStep(&dt, &limit));
    if (dt > 1e100) dt = 0.5 / n; // at rest: the lid sets the CFL step
    PetscCall(PetscTime(&t0));
    PetscCall(fluid.advance(time, dt));
    PetscCall(PetscTime(&t1));
    time += dt;
    if (s == 0) {
      result->setup_step_s = t1 - t0;
      iterations_before = fluid.pressureSolver().stats().total_iterations;
      solves_before = fluid.pressureSolver().stats().solves;
      pressure_before = fluid.timings().pressure;
    }
  }
  const fluid::PressureStats &stats = fluid.pressureSolver().stats();
  const PetscInt solves = stats.solves - solves_before;
  result->mean_iterations = (double)(stats.total_iterations - iterations_before) / (double)solves;
  result->time_per_solve_s = (fluid.timings().pressure - pressure_before) / (double)solves;
  result->n = n;
  PetscFunctionReturn(0);
}

PetscErrorCode run() {
  PetscFunctionBeginUser;
  PetscCall(installErrorHandler());
  PetscInt sizes[8] = {32, 64, 128}, nsizes = 8, steps = 4;
  PetscBool given = PETSC_FALSE;
  PetscCall(PetscOptionsGetIntArray(nullptr, nullptr, "-sizes", sizes, &nsizes, &given));
  if (!given) nsizes = 3;
  PetscCall(PetscOptionsGetInt(nullptr, nullptr, "-steps", &steps, nullptr));
  PetscCheck(steps >= 2, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-steps must be at least 2");
  const std::vector<std::pair<std::string, std::string>> solvers = {
      {"hypre BoomerAMG (default)", ""},
      {"GAMG", "-fluid_pressure_pc_type gamg"},
      {"geometric MG (DMDA, Galerkin)", "-fluid_pressure_pc_type mg"},
      {"BoomerAMG, one forward sweep down, one backward up",
       "-fluid_pressure_pc_hypre_boomeramg_relax_type_down SOR/Jacobi "
       "-fluid_pressure_pc_hypre_boomeramg_relax_type_up backward-SOR/Jacobi"},
  };
  std::vector<Result> results;
  for (const auto &solver : solvers)
    for (PetscInt i = 0; i < nsizes; ++i) {
      Result r;
      r.solver = solver.first;
      PetscCall(runCase(solver.second, sizes[i], steps, &r));
      PetscCall(PetscPrintf(PETSC_COMM_WORLD, "  done: %s at %d^3\n", r.solver.c_str(), (int)r.n));
      results.push_back(r);
    }
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD,
                        "\n3D lid-driven cavity, Re 100, CG to rtol 1e-8 from a zero guess, %d MPI ranks\n\n"
                        "| solver | grid | iterations per solve | time per solve (s) | first step incl. set-up (s) |\n"
                        "|---|---|---|---|---|\n",
                        size));
  for (const Result &r : results)
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "| %s | %d^3 | %.1f | %.4f | %.3f |\n", r.solver.c_str(),
                          (int)r.n, r.mean_iterations, r.time_per_solve_s, r.setup_step_s));
  // Scalability of the default solver: iterations within ±30 % across the grids.
  double lo = 1e300, hi = 0;
  for (const Result &r : results)
    if (r.solver == solvers[0].first) lo = std::min(lo, r.mean_iterations), hi = std::max(hi, r.mean_iterations);
  const double mid = 0.5 * (lo + hi);
  PetscCall(PetscPrintf(PETSC_COMM_WORLD,
                        "\nDefault solver: iterations %.1f to %.1f, spread ±%.0f %% about the mid value "
                        "(target: within ±30 %%)\n",
                        lo, hi, 100.0 * (hi - mid) / mid));
  PetscFunctionReturn(0);
}

} // namespace

int main(int argc, char **argv) {
  if (PetscInitialize(&argc, &argv, nullptr, nullptr)) return 1;
  const PetscErrorCode ierr = run();
  PetscFinalize();
  return ierr ? 1 : 0;
}
