// The gas solver's hooks for two-way coupling (FluidSolver::setVoidFraction,
// setParticleDrag, dragVelocity) against closed forms, on 1 and 2 ranks: a packed column's
// pressure drop, the constraint ∇·(εu) + ∂ε/∂t = 0 in a closed box, stiff drag relaxation,
// the drag impulse balance and a Brinkman channel with implicit viscosity and drag.
#include "core/options.h"
#include "fluid/fluid_solver.h"
#include "fluid_test_support.h"
#include "fluid/stencil.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <sstream>
#include <string>

using namespace tsunagi;
using namespace tsunagi::fluid;

namespace {

using Field = std::function<double(double x, double y, double z)>;

using testing::makeSolver;

// Runs f with errors coming back as codes, without PETSc's traceback.
template <class F> PetscErrorCode quietly(F &&f) {
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode code = f();
  PetscPopErrorHandler();
  return code;
}

// Prints a measured figure once (rank 0): the values the tolerances are judged against.
#define REPORT(message)                                                                            \
  do {                                                                                             \
    std::ostringstream report_stream;                                                              \
    report_stream << message << "\n";                                                              \
    PetscPrintf(PETSC_COMM_WORLD, "%s", report_stream.str().c_str());                              \
  } while (0)

double globalMax(double x) {
  double y;
  MPI_Allreduce(&x, &y, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  return y;
}
double globalSum(double x) {
  double y;
  MPI_Allreduce(&x, &y, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  return y;
}

// A global cell vector holding f at the cell centres.
Vec cellField(const MacGrid &grid, const Field &f) {
  Vec v;
  DMCreateGlobalVector(grid.cellDM(), &v);
  ArrayView a;
  grid.getView(grid.cellDM(), v, false, &a);
  forEachIndex(grid.ownedCells(), [&](PetscInt i, PetscInt j, PetscInt k) {
    a(i, j, k) = f(grid.cellCentre(0, i), grid.cellCentre(1, j),
                   grid.dim() == 3 ? grid.cellCentre(2, k) : 0.0);
  });
  grid.restoreView(v, &a);
  return v;
}

// Global face vectors of every component, f[d] at the face positions; destroyed with it.
struct FaceFields {
  Vec v[3] = {nullptr, nullptr, nullptr};
  FaceFields(const MacGrid &grid, const std::array<Field, 3> &f) {
    for (int d = 0; d < grid.dim(); ++d) {
      DMCreateGlobalVector(grid.faceDM(d), &v[d]);
      ArrayView a;
      grid.getView(grid.faceDM(d), v[d], false, &a);
      forEachIndex(grid.ownedFaces(d), [&](PetscInt i, PetscInt j, PetscInt k) {
        a(i, j, k) = f[d](grid.facePosition(d, 0, i), grid.facePosition(d, 1, j),
                          grid.dim() == 3 ? grid.facePosition(d, 2, k) : 0.0);
      });
      grid.restoreView(v[d], &a);
    }
  }
  FaceFields(const FaceFields &) = delete;
  ~FaceFields() {
    for (Vec &x : v)
      VecDestroy(&x);
  }
};

Field constant(double c) {
  return [c](double, double, double) { return c; };
}

// Sets a uniform void fraction (and a rate, if given) as the initial state.
void setVoidFraction(FluidSolver &solver, double eps, const Field &rate = nullptr) {
  Vec e = cellField(solver.grid(), constant(eps)),
      r = rate ? cellField(solver.grid(), rate) : nullptr;
  REQUIRE(solver.setVoidFraction(e, r, FluidSolver::VoidFractionChange::KeepVelocity) == 0);
  VecDestroy(&e);
  VecDestroy(&r);
}

// Visits every owned face of component d with its value in the solver's current velocity.
template <class F> void forEachVelocity(FluidSolver &solver, int d, F &&f) {
  const Vec *local;
  REQUIRE(solver.velocityLocal(&local) == 0);
  const MacGrid &grid = solver.grid();
  ArrayView u;
  grid.getReadView(grid.faceDM(d), local[d], true, &u);
  forEachIndex(grid.ownedFaces(d), [&](PetscInt i, PetscInt j, PetscInt k) {
    f(Index{i, j, k}, u(i, j, k));
  });
  grid.restoreReadView(local[d], &u);
}

// Σ_f V_f ε_f ρ u_f of component d (every face interior: periodic box), kg m/s per unit
// depth in 2D.
double momentum(FluidSolver &solver, int d) {
  const MacGrid &grid = solver.grid();
  double volume = 1.0;
  for (int a = 0; a < grid.dim(); ++a)
    volume *= grid.spacing(a);
  ArrayView eps;
  grid.getReadView(grid.cellDM(), solver.voidFractionLocal(), true, &eps);
  double sum = 0.0;
  forEachVelocity(solver, d,
                  [&](const Index &p, double u) { sum += faceVoidFraction(eps, p, d) * u; });
  grid.restoreReadView(solver.voidFractionLocal(), &eps);
  return globalSum(sum) * volume * solver.parameters().density;
}

// What the gas received on component d over a step of dt (2D), and the sum of the
// magnitudes of its terms (the scale of the round-off): the drag impulse
//   -Δt Σ_f V_f [β_f ū_f - (βv)_f]   (ū from dragVelocity, in `mean`)
// and, with `pressure` and `eps` (ghosted views of p̄ and ε), the pressure impulse
//   -Δt Σ_f V_f ε_f (∂p̄/∂x_d)_f.
struct Impulse {
  double value, scale;
};
Impulse gasImpulse(const MacGrid &grid, int d, double dt, const FaceFields &mean, const FaceFields &b,
                   const FaceFields &bv, const ArrayView *pressure = nullptr, const ArrayView *eps = nullptr) {
  ArrayView m, bb, bbv;
  grid.getReadView(grid.faceDM(d), mean.v[d], false, &m);
  grid.getReadView(grid.faceDM(d), b.v[d], false, &bb);
  grid.getReadView(grid.faceDM(d), bv.v[d], false, &bbv);
  double sum = 0, magnitude = 0;
  forEachIndex(grid.ownedFaces(d), [&](PetscInt i, PetscInt j, PetscInt k) {
    const Index f = {i, j, k};
    const double drag = bb(f) * m(f) - bbv(f);
    const double gradient =
        pressure ? faceVoidFraction(*eps, f, d) * ((*pressure)(f) - (*pressure)(shifted(f, d, -1))) / grid.spacing(d)
                 : 0.0;
    sum += drag + gradient;
    magnitude += std::fabs(drag) + std::fabs(gradient);
  });
  grid.restoreReadView(bv.v[d], &bbv);
  grid.restoreReadView(b.v[d], &bb);
  grid.restoreReadView(mean.v[d], &m);
  const double volume = grid.spacing(0) * grid.spacing(1);
  return {-dt * volume * globalSum(sum), dt * volume * globalSum(magnitude)};
}

} // namespace

TEST_CASE("Packed column: the pressure gradient balances the drag for any step", "[mpi]") {
  // A 2D channel with slip walls, inlet at xlo, outlet (p = 0) at xhi, filled with a bed of
  // ε = 0.4. The superficial velocity U = 0.1 m/s is an interstitial u = U/ε = 0.25 m/s, which
  // the inlet imposes (it sets the face velocity, the interstitial one). At steady state
  // -∂p/∂x = β (u - v)/ε on every face (model A; model B, whose gas carries -∇p: β (u - v)).
  // The semi-implicit step is exact for any α: after
  // the first stage already, up to the pressure solver's tolerance (rtol 1e-12; the
  // gradient is a difference of pressures ~20 times larger, so 1e-8 leaves 1e4 of margin).
  const double eps = 0.4, u = 0.25, rho = 1.0, beta0 = 500.0;
  struct Case {
    const char *name;
    double alpha;
    bool implicit;
    bool varying; // β = β0 (1 + x) and v = 0.1 m/s instead of uniform β0, v = 0
    const char *extra;
    bool model_b = false; // -∇p on the gas: dp/dx = -β (u - v), not -β (u - v)/ε
  };
  const Case cases[] = {{"semi-implicit, alpha 0.01", 0.01, true, false, ""},
                        {"semi-implicit, alpha 100", 100, true, false, ""},
                        {"explicit, alpha 0.01", 0.01, false, false, ""},
                        {"semi-implicit, alpha 100, beta(x), v = 0.1", 100, true, true, ""},
                        {"semi-implicit with implicit viscosity, alpha 100", 100, true, true,
                         " -fluid_viscous implicit"},
                        {"model B, semi-implicit, alpha 100, beta(x), v = 0.1", 100, true, true, "", true},
                        {"model B, explicit, alpha 0.01", 0.01, false, false, "", true}};
  for (const Case &c : cases) {
    INFO(c.name);
    FluidSolver solver;
    REQUIRE(makeSolver(
                std::string("-fluid_grid 20,4 -fluid_extent 1,0.2 -fluid_density 1 "
                            "-fluid_viscosity 1e-5 -fluid_bc_xlo inlet -fluid_bc_xlo_velocity "
                            "0.25,0,0 -fluid_bc_xhi outlet -fluid_bc_ylo slip -fluid_bc_yhi slip "
                            "-fluid_initial_velocity 0.25,0 -fluid_pressure_ksp_rtol 1e-12") +
                    c.extra,
                solver) == 0);
    const MacGrid &grid = solver.grid();
    setVoidFraction(solver, eps);
    if (c.model_b) solver.setMomentumModel(FluidSolver::MomentumModel::B);
    const double v = c.varying ? 0.1 : 0.0;
    const Field beta = [&](double x, double, double) {
      return beta0 * (c.varying ? 1.0 + x : 1.0);
    };
    FaceFields b(grid, {beta, constant(0.0)});
    FaceFields bv(grid,
                  {[&](double x, double y, double z) { return beta(x, y, z) * v; }, constant(0.0)});
    REQUIRE(solver.setParticleDrag(b.v, bv.v, c.implicit) == 0);
    const double dt = c.alpha * eps * rho / beta0;
    if (!c.implicit) {
      PetscReal dt_max;
      std::string limit;
      REQUIRE(solver.stableTimeStep(&dt_max, &limit) == 0);
      CHECK(dt <= dt_max);
    }
    for (int n = 0; n < 3; ++n)
      REQUIRE(solver.advance(n * dt, dt) == 0);

    double velocity_error = 0;
    forEachVelocity(solver, 0, [&](const Index &, double value) {
      velocity_error = std::max(velocity_error, std::fabs(value - u));
    });
    CHECK(globalMax(velocity_error) <= 1e-10 * u);

    // ∂p/∂x on every face of the bed, the outlet face included (ghost p = -p_{N-1}).
    Vec p_local;
    DMGetLocalVector(grid.cellDM(), &p_local);
    DMGlobalToLocal(grid.cellDM(), solver.pressure(), INSERT_VALUES, p_local);
    ArrayView p;
    grid.getReadView(grid.cellDM(), p_local, true, &p);
    const PetscInt n = grid.spec().cells[0];
    const double h = grid.spacing(0);
    double worst = 0;
    forEachIndex(grid.ownedCells(), [&](PetscInt i, PetscInt j, PetscInt k) {
      auto check = [&](PetscInt face, double high, double low) {
        const double x = grid.facePosition(0, 0, face);
        const double expected = -beta(x, 0, 0) * (u - v) / (c.model_b ? 1.0 : eps);
        worst = std::max(worst, std::fabs((high - low) / h - expected) / std::fabs(expected));
      };
      if (i > 0)
        check(i, p(i, j, k), p(i - 1, j, k));
      if (i == n - 1)
        check(n, -p(i, j, k), p(i, j, k));
    });
    grid.restoreReadView(p_local, &p);
    DMRestoreLocalVector(grid.cellDM(), &p_local);
    worst = globalMax(worst);
    CHECK(worst <= 1e-8);
    REPORT(c.name << ": largest relative error of dp/dx " << worst);
  }
}

TEST_CASE("A void-fraction rate drives the gas through a closed box", "[mpi]") {
  // Walls at x = 0 and 1, slip at y = 0 and 0.5, ε = 0.5. ∂ε/∂t = -r in the left half and +r
  // in the right one (zero mean, as a closed box needs): the gas volume grows on the right
  // (particles leave it), so gas flows from the left half to the right. From
  // ∂(εu)/∂x = -∂ε/∂t and u = 0 at the walls: ε u = r x on the left, r (1 - x) on the right,
  // exactly also on the grid (the discrete divergence telescopes), whatever the momentum
  // terms do, as long as the projection meets the constraint.
  const double eps = 0.5, r = 0.01, dt = 0.01;
  FluidSolver solver;
  REQUIRE(makeSolver("-fluid_grid 16,8 -fluid_extent 1,0.5 -fluid_density 1 -fluid_bc_ylo slip "
                     "-fluid_bc_yhi slip -fluid_pressure_ksp_rtol 1e-12",
                     solver) == 0);
  setVoidFraction(solver, eps, [&](double x, double, double) { return x < 0.5 ? -r : r; });
  REQUIRE(solver.advance(0.0, dt) == 0);
  double divergence;
  REQUIRE(solver.maxDivergence(&divergence) == 0);
  REPORT("max |div(eps u) + deps/dt| = " << divergence << " 1/s for a rate of " << r << " 1/s");
  CHECK(divergence <= 1e-10 * r);
  double worst = 0, middle = 0;
  const MacGrid &grid = solver.grid();
  forEachVelocity(solver, 0, [&](const Index &f, double u) {
    const double x = grid.facePosition(0, 0, f[0]);
    worst = std::max(worst, std::fabs(u - r * std::min(x, 1.0 - x) / eps));
    if (f[0] == 8)
      middle = std::max(middle, u);
  });
  CHECK(globalMax(worst) <= 1e-10 * r / eps);
  CHECK(globalMax(middle) == Approx(0.5 * r / eps).epsilon(1e-9)); // left to right

  // A rate with a non-zero mean would change the volume of the closed box: refused.
  setVoidFraction(solver, eps, constant(r));
  CHECK(quietly([&] { return solver.advance(dt, dt); }) != 0);
}

TEST_CASE("Void fractions outside (0, 1] and drags of the wrong layout are refused", "[mpi]") {
  FluidSolver solver;
  REQUIRE(makeSolver("-fluid_grid 8,6", solver) == 0);
  const MacGrid &grid = solver.grid();
  for (double bad : {0.0, 1.2, (double)NAN}) {
    INFO("eps " << bad);
    Vec e = cellField(grid, [&](double x, double, double) { return x < 0.5 ? 0.5 : bad; });
    CHECK(quietly([&] {
            return solver.setVoidFraction(e, nullptr, FluidSolver::VoidFractionChange::KeepVelocity);
          }) != 0);
    VecDestroy(&e);
  }
  FaceFields negative(grid, {constant(-1.0), constant(1.0)}),
      zero(grid, {constant(0.0), constant(0.0)});
  CHECK(quietly([&] { return solver.setParticleDrag(negative.v, zero.v, true); }) != 0);
  Vec wrong[3] = {nullptr, nullptr, nullptr}; // cell vectors where face vectors are needed
  wrong[0] = cellField(grid, constant(1.0));
  wrong[1] = cellField(grid, constant(1.0));
  CHECK(quietly([&] { return solver.setParticleDrag(wrong, zero.v, true); }) != 0);
  VecDestroy(&wrong[0]);
  VecDestroy(&wrong[1]);
  CHECK(quietly([&] { return solver.setParticleDrag(zero.v, nullptr, true); }) != 0);
  Vec out[3] = {zero.v[0], zero.v[1], nullptr};
  CHECK(quietly([&] { return solver.dragVelocity(out); }) != 0); // no step with drag yet
}

TEST_CASE("Stiff drag relaxes a uniform gas exactly; explicit drag limits the step", "[mpi]") {
  // Periodic box, uniform u0, uniform β, v = 0, ε = 0.5: T = 0 but the drag. Semi-implicit,
  // α = Δt β/(ε ρ):
  //   u1      = u0 / (1 + α)
  //   u^{n+1} = (½ u0 + ½ u1) / (1 + α/2) = ½ u0 (2 + α)/(1 + α) / (1 + α/2) = u0 / (1 + α),
  // backward Euler's answer over the whole step, and ū = ½(u1 + u^{n+1}) = u0/(1 + α).
  // Explicit: u^{n+1} = u0 (1 - α + α²/2) (Heun's factor) and ū = ½(u0 + u1) = u0 (1 - α/2).
  const double eps = 0.5, rho = 1.0, beta = 1000.0, u0[2] = {1.0, 0.5};
  const std::string options =
      "-fluid_grid 8,8 -fluid_density 1 -fluid_bc_xlo periodic "
      "-fluid_bc_xhi periodic -fluid_bc_ylo periodic -fluid_bc_yhi periodic "
      "-fluid_initial_velocity 1,0.5";
  struct Case {
    bool implicit;
    double alpha, factor, mean_factor;
  };
  for (const Case &c :
       {Case{true, 1000.0, 1.0 / 1001.0, 1.0 / 1001.0}, Case{false, 0.5, 0.625, 0.75}}) {
    INFO((c.implicit ? "semi-implicit" : "explicit") << ", alpha " << c.alpha);
    FluidSolver solver;
    REQUIRE(makeSolver(options, solver) == 0);
    const MacGrid &grid = solver.grid();
    setVoidFraction(solver, eps);
    FaceFields b(grid, {constant(beta), constant(beta)}), bv(grid, {constant(0.0), constant(0.0)});
    REQUIRE(solver.setParticleDrag(b.v, bv.v, c.implicit) == 0);
    PetscReal dt_max;
    std::string limit;
    REQUIRE(solver.stableTimeStep(&dt_max, &limit) == 0);
    if (c.implicit) {
      CHECK(limit.find("coupling_scheme") == std::string::npos);
    } else {
      // α = 1 at the limit: an explicit α > 2 (unstable) or in (1, 2] (damping less as the
      // step grows) cannot be chosen.
      CHECK(dt_max == Approx(eps * rho / beta).epsilon(1e-14));
      CHECK(limit.find("-coupling_scheme semi_implicit") != std::string::npos);
    }
    const double dt = c.alpha * eps * rho / beta;
    REQUIRE(solver.advance(0.0, dt) == 0);
    FaceFields mean(grid, {constant(0.0), constant(0.0)});
    REQUIRE(solver.dragVelocity(mean.v) == 0);
    for (int d = 0; d < 2; ++d) {
      double worst = 0;
      forEachVelocity(solver, d, [&](const Index &, double u) {
        worst = std::max(worst, std::fabs(u - c.factor * u0[d]) / (c.factor * u0[d]));
      });
      ArrayView m;
      grid.getReadView(grid.faceDM(d), mean.v[d], false, &m);
      forEachIndex(grid.ownedFaces(d), [&](PetscInt i, PetscInt j, PetscInt k) {
        worst = std::max(worst,
                         std::fabs(m(i, j, k) - c.mean_factor * u0[d]) / (c.mean_factor * u0[d]));
      });
      grid.restoreReadView(mean.v[d], &m);
      worst = globalMax(worst);
      REPORT((c.implicit ? "semi-implicit" : "explicit")
             << ", alpha " << c.alpha << ", component " << d << ": relative error of u and u_mean "
             << worst);
      CHECK(worst <= 1e-13);
    }
  }
}

TEST_CASE("The drag impulse from dragVelocity balances the gas momentum", "[mpi][conservation]") {
  // Periodic box, uniform ε (so the pressure force sums to zero), a swirling gas, β and the
  // particle velocity varying in space. Advection, viscosity and pressure conserve the
  // momentum Σ V_f ε_f ρ u_f, so over a step it changes by the drag impulse alone:
  //   ΔM = -Δt Σ_f V_f [β_f ū_f - (βv)_f]
  // with ū from dragVelocity. Left: round-off of the sums (the momentum form is conservative,
  // advection.h).
  const double eps = 0.5;
  const Field beta = [](double x, double y, double) {
    return 200.0 * (1.0 + 0.5 * std::sin(2 * M_PI * x) * std::cos(2 * M_PI * y));
  };
  const Field vx = [](double, double y, double) { return 0.3 + 0.1 * y; };
  const Field vy = [](double x, double, double) { return -0.2 * x; };
  for (const bool implicit : {true, false}) {
    INFO((implicit ? "semi-implicit" : "explicit"));
    FluidSolver solver;
    REQUIRE(makeSolver(
                "-fluid_grid 16,16 -fluid_density 1 -fluid_viscosity 1e-3 -fluid_bc_xlo periodic "
                "-fluid_bc_xhi periodic -fluid_bc_ylo periodic -fluid_bc_yhi periodic "
                "-fluid_initial_u \"sin(2*pi*y)\" -fluid_initial_v \"cos(2*pi*x)\" "
                "-fluid_pressure_ksp_rtol 1e-12",
                solver) == 0);
    const MacGrid &grid = solver.grid();
    setVoidFraction(solver, eps);
    FaceFields b(grid, {beta, beta});
    FaceFields bv(grid,
                  {[&](double x, double y, double z) { return beta(x, y, z) * vx(x, y, z); },
                   [&](double x, double y, double z) { return beta(x, y, z) * vy(x, y, z); }});
    REQUIRE(solver.setParticleDrag(b.v, bv.v, implicit) == 0);
    // α up to 6 semi-implicit; 0.6 explicit (its limit is 1).
    const double dt = implicit ? 0.01 : 0.001;
    double time = 0;
    for (int step = 0; step < 3; ++step) {
      double before[2], impulse[2], scale[2];
      for (int d = 0; d < 2; ++d)
        before[d] = momentum(solver, d);
      REQUIRE(solver.advance(time, dt) == 0);
      time += dt;
      FaceFields mean(grid, {constant(0.0), constant(0.0)});
      REQUIRE(solver.dragVelocity(mean.v) == 0);
      for (int d = 0; d < 2; ++d) {
        const Impulse j = gasImpulse(grid, d, dt, mean, b, bv);
        impulse[d] = j.value;
        scale[d] = j.scale;
        const double change = momentum(solver, d) - before[d];
        INFO("step " << step << ", component " << d << ": momentum change " << change
                     << ", impulse " << impulse[d] << ", scale " << scale[d]);
        CHECK(std::fabs(change - impulse[d]) <= 1e-10 * scale[d]);
        if (step == 2 && d == 0)
          REPORT((implicit ? "semi-implicit" : "explicit")
                 << ": |dM - J| / (dt sum V |beta u - beta v|) = "
                 << std::fabs(change - impulse[d]) / scale[d]);
      }
    }
    double divergence;
    REQUIRE(solver.maxDivergence(&divergence) == 0);
    CHECK(divergence <= 1e-9);
  }
}

TEST_CASE(
    "Brinkman channel: implicit viscosity and drag reach the discrete steady state for any step",
    "[mpi]") {
  // Periodic in x, no-slip walls at y = 0 and 1, body force G, uniform ε, β and particle
  // velocity v: the steady u(y) solves ν u'' - β (u - v)/(ε ρ) + G = 0. On the grid (ghost
  // u = -u beyond a wall) that is the tridiagonal system, per cell row j of n,
  //   ν (u_{j+1} - 2 u_j + u_{j-1})/h² - β (u_j - v)/(ε ρ) + G = 0,  u_{-1} = -u_0, u_n = -u_{n-1},
  // solved here directly. The semi-implicit stage is a fixed point of exactly this state,
  // with the drag inside the implicit viscous solve, whatever α.
  const int n = 16;
  const double eps = 0.5, rho = 1.0, nu = 0.01, beta = 0.125, v = 0.002, g = 1e-3;
  const double h = 1.0 / n, c = nu / (h * h), k = beta / (eps * rho);
  // Thomas algorithm: a_j u_{j-1} + b_j u_j + a_j u_{j+1} = rhs, a = c, b = -2c - k.
  std::vector<double> diag(n, -2 * c - k), rhs(n, -g - k * v), exact(n);
  diag[0] += -c;     // u_{-1} = -u_0
  diag[n - 1] += -c; // u_n = -u_{n-1}
  for (int j = 1; j < n; ++j) {
    const double w = c / diag[j - 1];
    diag[j] -= w * c;
    rhs[j] -= w * rhs[j - 1];
  }
  exact[n - 1] = rhs[n - 1] / diag[n - 1];
  for (int j = n - 2; j >= 0; --j)
    exact[j] = (rhs[j] - c * exact[j + 1]) / diag[j];

  for (const double alpha : {1.0, 100.0}) {
    INFO("alpha " << alpha);
    FluidSolver solver;
    REQUIRE(makeSolver(
                "-fluid_grid 4,16 -fluid_density 1 -fluid_viscosity 0.01 -fluid_viscous implicit "
                "-fluid_bc_xlo periodic -fluid_bc_xhi periodic -fluid_body_force 1e-3,0 "
                "-fluid_momentum_ksp_rtol 1e-14",
                solver) == 0);
    const MacGrid &grid = solver.grid();
    setVoidFraction(solver, eps);
    FaceFields b(grid, {constant(beta), constant(beta)}),
        bv(grid, {constant(beta * v), constant(0.0)});
    REQUIRE(solver.setParticleDrag(b.v, bv.v, true) == 0);
    const double dt = alpha * eps * rho / beta;
    // Each step damps the error by about 1/(1 + α) at least: 60 steps reach round-off.
    for (int step = 0; step < 60; ++step)
      REQUIRE(solver.advance(step * dt, dt) == 0);
    double worst = 0;
    forEachVelocity(solver, 0, [&](const Index &p, double u) {
      worst = std::max(worst, std::fabs(u - exact[p[1]]));
    });
    worst = globalMax(worst);
    REPORT("Brinkman, alpha " << alpha << ": max |u - u_exact| / u_max = " << worst / exact[n / 2]);
    CHECK(worst <= 1e-10 * exact[n / 2]);
  }
}

TEST_CASE("With a moving void fraction the gas momentum changes by the drag and pressure impulses",
          "[mpi][conservation]") {
  // Periodic box; ε(x, y, t) = 0.6 + 0.2 sin(2π(x - c t)) cos(2πy) moves with the particles
  // (here prescribed), ∂ε/∂t its change over each step; a swirling gas with drag. The
  // momentum Σ V_f ε_f ρ u_f is kept across each change of ε (KeepMomentum), and over a step
  // changes only by the drag impulse and the pressure impulse on the gas,
  //   ΔM = -Δt Σ_f V_f [β_f ū_f - (βv)_f]  -  Δt Σ_f V_f ε_f (∂p̄/∂x_d)_f,
  // with ū from dragVelocity and p̄ from stepMeanPressure: the sums that the coupling gives the
  // particles with the opposite sign. With a non-uniform ε the pressure impulse is not zero,
  // and a convective (non-conservative) advection would leave an error of order u ∂ε/∂t.
  const double c = 2.0, dt = 0.01;
  auto eps_at = [&](double t) {
    return [=](double x, double y, double) {
      return 0.6 + 0.2 * std::sin(2 * M_PI * (x - c * t)) * std::cos(2 * M_PI * y);
    };
  };
  const Field beta = [](double x, double y, double) {
    return 20.0 * (1.0 + 0.5 * std::sin(2 * M_PI * x) * std::cos(2 * M_PI * y));
  };
  FluidSolver solver;
  REQUIRE(makeSolver("-fluid_grid 16,16 -fluid_density 1 -fluid_viscosity 1e-3 -fluid_bc_xlo periodic "
                     "-fluid_bc_xhi periodic -fluid_bc_ylo periodic -fluid_bc_yhi periodic "
                     "-fluid_initial_u \"0.5+sin(2*pi*y)\" -fluid_initial_v \"-0.2+cos(2*pi*x)\" "
                     "-fluid_pressure_ksp_rtol 1e-12",
                     solver) == 0);
  const MacGrid &grid = solver.grid();
  {
    Vec e = cellField(grid, eps_at(0.0));
    REQUIRE(solver.setVoidFraction(e, nullptr, FluidSolver::VoidFractionChange::KeepVelocity) == 0);
    VecDestroy(&e);
  }
  FaceFields b(grid, {beta, beta});
  FaceFields bv(grid, {[&](double x, double y, double z) { return 0.3 * beta(x, y, z); },
                       [&](double x, double y, double z) { return -0.1 * beta(x, y, z); }});
  REQUIRE(solver.setParticleDrag(b.v, bv.v, true) == 0);
  Vec p_local;
  DMCreateLocalVector(grid.cellDM(), &p_local);
  double worst = 0, worst_remap = 0;
  for (int step = 1; step <= 4; ++step) {
    const double time = (step - 1) * dt;
    // The particles moved: the new ε, its rate over the step, the gas keeping its momentum.
    double before_change[2], before[2];
    for (int d = 0; d < 2; ++d) before_change[d] = momentum(solver, d);
    Vec e = cellField(grid, eps_at(step * dt)), old_e = cellField(grid, eps_at(time)), rate;
    VecDuplicate(e, &rate);
    VecWAXPY(rate, -1.0, old_e, e);
    VecScale(rate, 1.0 / dt);
    REQUIRE(solver.setVoidFraction(e, rate, FluidSolver::VoidFractionChange::KeepMomentum) == 0);
    for (Vec *v : {&e, &old_e, &rate}) VecDestroy(v);
    for (int d = 0; d < 2; ++d) {
      before[d] = momentum(solver, d);
      worst_remap = std::max(worst_remap, std::fabs(before[d] - before_change[d]) / std::fabs(before_change[d]));
    }
    REQUIRE(solver.advance(time, dt) == 0);
    FaceFields mean(grid, {constant(0.0), constant(0.0)});
    REQUIRE(solver.dragVelocity(mean.v) == 0);
    DMGlobalToLocal(grid.cellDM(), solver.stepMeanPressure(), INSERT_VALUES, p_local);
    ArrayView p, eps;
    grid.getReadView(grid.cellDM(), p_local, true, &p);
    grid.getReadView(grid.cellDM(), solver.voidFractionLocal(), true, &eps);
    for (int d = 0; d < 2; ++d) {
      const Impulse j = gasImpulse(grid, d, dt, mean, b, bv, &p, &eps);
      const double impulse = j.value, scale = j.scale;
      const double change = momentum(solver, d) - before[d];
      INFO("step " << step << ", component " << d << ": momentum change " << change << ", impulse " << impulse
                   << ", scale " << scale);
      CHECK(std::fabs(change - impulse) <= 1e-12 * scale);
      worst = std::max(worst, std::fabs(change - impulse) / scale);
    }
    grid.restoreReadView(solver.voidFractionLocal(), &eps);
    grid.restoreReadView(p_local, &p);
  }
  VecDestroy(&p_local);
  REPORT("moving eps: |dM - J_drag - J_pressure| / (dt sum V (|drag| + |eps grad p|)) = "
         << worst << "; momentum change across the eps updates " << worst_remap);
  CHECK(worst_remap <= 1e-14);
  double divergence;
  REQUIRE(solver.maxDivergence(&divergence) == 0);
  INFO("max |div(eps u) + deps/dt| = " << divergence);
  CHECK(divergence <= 1e-9);
}
