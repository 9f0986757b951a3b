#include "fluid/equation_of_state.h"

#include "fluid/stencil.h"

#include <cmath>

namespace tsunagi::fluid {

PetscErrorCode readEquationOfState(OptionRegistry &options, MPI_Comm comm, EquationOfState *eos) {
  PetscFunctionBeginUser;
  std::string law;
  PetscCall(options.getChoice("-fluid_equation_of_state", "constant", {"constant", "ideal_gas"},
                              "gas density: constant (-fluid_density), or the low-Mach ideal gas rho = p_th M/(R T) "
                              "of the gas temperature (needs -heat; docs/design.md 4.6)",
                              &law));
  eos->ideal_gas = law == "ideal_gas";
  if (eos->ideal_gas || options.helpRequested()) {
    PetscCall(options.getReal("-fluid_molar_mass", eos->molar_mass, "kg/mol",
                              "molar mass of the ideal gas (0.02897: dry air)", &eos->molar_mass,
                              Bound::leftOpen(0, 1)));
    PetscCall(options.getReal("-fluid_thermodynamic_pressure", eos->reference_pressure, "Pa",
                              "thermodynamic pressure of the ideal gas: constant in a box with an outlet, the "
                              "initial one in a closed box",
                              &eos->reference_pressure, Bound::leftOpen(0, 1e9)));
  }
  if (eos->ideal_gas)
    PetscCall(options.getReal("-fluid_initial_temperature", 293.15, "K", "uniform initial gas temperature",
                              &eos->initial_temperature, Bound::temperature()));
  (void)comm;
  PetscFunctionReturn(0);
}

PetscErrorCode checkEquationOfState(const EquationOfState &eos, MPI_Comm comm, bool heat, bool mass,
                                    bool implicit_viscous) {
  PetscFunctionBeginUser;
  if (!eos.ideal_gas) PetscFunctionReturn(0);
  PetscCheck(heat, comm, PETSC_ERR_USER_INPUT,
             "-fluid_equation_of_state ideal_gas needs -heat: the gas density follows from the gas temperature");
  PetscCheck(!mass, comm, PETSC_ERR_USER_INPUT,
             "-fluid_equation_of_state ideal_gas does not carry the vapour of -mass (its content would need the "
             "variable density too): use the constant density with -mass");
  PetscCheck(!implicit_viscous, comm, PETSC_ERR_USER_INPUT,
             "-fluid_equation_of_state ideal_gas needs -fluid_viscous explicit (the implicit viscous operator is "
             "weighted by a constant density)");
  PetscFunctionReturn(0);
}

LowMachGas::~LowMachGas() {
  VecDestroy(&density_);
  VecDestroy(&density_local_);
  VecDestroy(&weight_);
  VecDestroy(&weight_local_);
  VecDestroy(&previous_weight_);
  VecDestroy(&previous_weight_local_);
  VecDestroy(&weight_rate_);
  for (int d = 0; d < 3; ++d) {
    VecDestroy(&face_scale_[d]);
    VecDestroy(&face_scale_local_[d]);
  }
}

PetscErrorCode LowMachGas::setUp(const MacGrid &grid, const BoundaryConditions &bc, const EquationOfState &eos,
                                 const GasScalar &temperature, Vec eps) {
  PetscFunctionBeginUser;
  PetscCall(PetscObjectGetComm((PetscObject)grid.cellDM(), &comm_));
  grid_ = &grid;
  bc_ = &bc;
  eos_ = eos;
  const int dim = grid.dim();
  closed_ = !bc.hasOutlet(dim);
  cell_volume_ = 1;
  for (int a = 0; a < dim; ++a) cell_volume_ *= grid.spacing(a);
  reference_density_ = eos.densityAt(eos.reference_pressure, eos.initial_temperature);
  pressure_ = previous_pressure_ = eos.reference_pressure;
  for (int s = 0; s < 2 * dim; ++s)
    if (bc.sides[s].type == BoundaryType::Inlet)
      inlet_density_[s] = eos.densityAt(pressure_, temperature.properties().sides[s].inflow_value);
  PetscCall(DMCreateGlobalVector(grid.cellDM(), &density_));
  PetscCall(VecDuplicate(density_, &weight_));
  PetscCall(VecDuplicate(density_, &previous_weight_));
  PetscCall(VecDuplicate(density_, &weight_rate_));
  PetscCall(VecSet(weight_rate_, 0.0));
  PetscCall(DMCreateLocalVector(grid.cellDM(), &density_local_));
  PetscCall(VecDuplicate(density_local_, &weight_local_));
  PetscCall(VecDuplicate(density_local_, &previous_weight_local_));
  for (int d = 0; d < dim; ++d) {
    PetscCall(DMCreateGlobalVector(grid.faceDM(d), &face_scale_[d]));
    PetscCall(DMCreateLocalVector(grid.faceDM(d), &face_scale_local_[d]));
  }
  PetscCall(computeDensity(temperature.field(), eps));
  PetscCall(totalMass(&mass_));
  PetscFunctionReturn(0);
}

PetscErrorCode LowMachGas::computeDensity(Vec temperature, Vec eps) {
  PetscInt n;
  const PetscScalar *t;
  PetscScalar *rho;
  PetscFunctionBeginUser;
  PetscCall(VecGetLocalSize(density_, &n));
  PetscCall(VecGetArrayRead(temperature, &t));
  PetscCall(VecGetArray(density_, &rho));
  for (PetscInt c = 0; c < n; ++c) rho[c] = eos_.densityAt(pressure_, t[c]);
  PetscCall(VecRestoreArray(density_, &rho));
  PetscCall(VecRestoreArrayRead(temperature, &t));
  PetscCall(computeWeight(eps));
  PetscFunctionReturn(0);
}

PetscErrorCode LowMachGas::computeWeight(Vec eps) {
  PetscFunctionBeginUser;
  PetscCall(VecPointwiseMult(weight_, eps, density_));
  PetscCall(VecScale(weight_, 1.0 / reference_density_));
  PetscReal lowest;
  PetscCall(VecMin(density_, nullptr, &lowest));
  largest_ratio_ = reference_density_ / lowest;
  const MacGrid &grid = *grid_;
  PetscCall(DMGlobalToLocal(grid.cellDM(), density_, INSERT_VALUES, density_local_));
  PetscCall(DMGlobalToLocal(grid.cellDM(), weight_, INSERT_VALUES, weight_local_));
  ArrayView rho, w;
  PetscCall(grid.getView(grid.cellDM(), density_local_, true, &rho));
  PetscCall(grid.getView(grid.cellDM(), weight_local_, true, &w));
  fillCellGhosts(grid, *bc_, CellGhostRule::ZeroGradient, 1.0, rho);
  fillCellGhosts(grid, *bc_, CellGhostRule::ZeroGradient, 1.0, w);
  // At an inlet the face between the ghosts and the first cell carries the entering gas's
  // density: the face means ½(ρ_g + ρ_c) = ρ_in and ½(w_g + w_c) = ε_c ρ_in/ρ_ref.
  for (int a = 0; a < grid.dim(); ++a)
    for (int high = 0; high < 2; ++high) {
      const int s = 2 * a + high;
      if (grid.spec().periodic[a] || bc_->sides[s].type != BoundaryType::Inlet) continue;
      IndexBox box = grid.ownedCells();
      const PetscInt edge = high ? grid.spec().cells[a] - 1 : 0;
      if (box.lo[a] > edge || box.hi[a] <= edge) continue;
      box.lo[a] = edge;
      box.hi[a] = edge + 1;
      forEachIndex(box, [&](PetscInt i, PetscInt j, PetscInt k) {
        const Index c = {i, j, k};
        const double ghost_density = 2.0 * inlet_density_[s] - rho(c), ghost_weight = w(c) * ghost_density / rho(c);
        for (PetscInt m = 1; m <= 2; ++m) {
          const Index g = shifted(c, a, high ? m : -m);
          rho(g) = ghost_density;
          w(g) = ghost_weight;
        }
      });
    }
  PetscCall(grid.restoreView(weight_local_, &w));
  PetscCall(grid.restoreView(density_local_, &rho));
  PetscFunctionReturn(0);
}

PetscErrorCode LowMachGas::computeFaceScale(Vec eps_local, bool model_b) {
  PetscFunctionBeginUser;
  const MacGrid &grid = *grid_;
  ArrayView eps, w;
  PetscCall(grid.getReadView(grid.cellDM(), eps_local, true, &eps));
  PetscCall(grid.getReadView(grid.cellDM(), weight_local_, true, &w));
  for (int d = 0; d < grid.dim(); ++d) {
    ArrayView scale;
    PetscCall(grid.getView(grid.faceDM(d), face_scale_[d], false, &scale));
    // -ε∇p/(ε_f ρ_f) = -(ε_f/w_f) ∇p/ρ_ref in model A, -∇p/(ε_f ρ_f) = -(1/w_f) ∇p/ρ_ref in B.
    forEachIndex(grid.ownedFaces(d), [&](PetscInt i, PetscInt j, PetscInt k) {
      const Index p = {i, j, k};
      scale(p) = (model_b ? 1.0 : faceVoidFraction(eps, p, d)) / faceVoidFraction(w, p, d);
    });
    PetscCall(grid.restoreView(face_scale_[d], &scale));
    PetscCall(DMGlobalToLocal(grid.faceDM(d), face_scale_[d], INSERT_VALUES, face_scale_local_[d]));
  }
  PetscCall(grid.restoreReadView(weight_local_, &w));
  PetscCall(grid.restoreReadView(eps_local, &eps));
  PetscFunctionReturn(0);
}

PetscErrorCode LowMachGas::volumeOverTemperature(Vec temperature, Vec eps, double *sum) const {
  PetscInt n;
  const PetscScalar *t, *e;
  PetscFunctionBeginUser;
  double local = 0;
  PetscCall(VecGetLocalSize(temperature, &n));
  PetscCall(VecGetArrayRead(temperature, &t));
  PetscCall(VecGetArrayRead(eps, &e));
  for (PetscInt c = 0; c < n; ++c) local += e[c] / t[c];
  PetscCall(VecRestoreArrayRead(eps, &e));
  PetscCall(VecRestoreArrayRead(temperature, &t));
  PetscCallMPI(MPI_Allreduce(&local, sum, 1, MPI_DOUBLE, MPI_SUM, comm_));
  *sum *= cell_volume_;
  PetscFunctionReturn(0);
}

PetscErrorCode LowMachGas::totalMass(double *mass) const {
  PetscFunctionBeginUser;
  PetscCall(VecSum(weight_, mass));
  *mass *= reference_density_ * cell_volume_;
  PetscFunctionReturn(0);
}

PetscErrorCode LowMachGas::update(double dt, GasScalar &temperature, double heat_capacity, Vec eps, Vec eps_rate) {
  PetscFunctionBeginUser;
  if (closed_ && previous_dt_ > 0 && pressure_ != previous_pressure_) {
    // ρ c_p DT/Dt = dp_th/dt + ...: the compression work of the last step's pressure rise,
    // explicit (lagged by one step).
    const double rise = dt * (pressure_ - previous_pressure_) / (previous_dt_ * heat_capacity);
    PetscInt n;
    const PetscScalar *rho;
    PetscScalar *t;
    PetscCall(VecGetLocalSize(density_, &n));
    PetscCall(VecGetArrayRead(density_, &rho));
    PetscCall(VecGetArray(temperature.field(), &t));
    for (PetscInt c = 0; c < n; ++c) t[c] += rise / rho[c];
    PetscCall(VecRestoreArray(temperature.field(), &t));
    PetscCall(VecRestoreArrayRead(density_, &rho));
  }
  PetscCall(VecCopy(weight_, previous_weight_));
  PetscCall(VecCopy(weight_local_, previous_weight_local_));
  previous_pressure_ = pressure_;
  previous_dt_ = dt;
  if (closed_) {
    double volume_over_t;
    PetscCall(volumeOverTemperature(temperature.field(), eps, &volume_over_t));
    pressure_ = mass_ * kGasConstant / (eos_.molar_mass * volume_over_t);
  }
  PetscCall(computeDensity(temperature.field(), eps));
  // ∂w/∂t = (w - w^n)/Δt, plus the particles' ∂ε/∂t at the new density.
  PetscCall(VecWAXPY(weight_rate_, -1.0, previous_weight_, weight_));
  PetscCall(VecScale(weight_rate_, 1.0 / dt));
  if (eps_rate) {
    PetscInt n;
    const PetscScalar *rho, *rate;
    PetscScalar *out;
    PetscCall(VecGetLocalSize(weight_rate_, &n));
    PetscCall(VecGetArrayRead(density_, &rho));
    PetscCall(VecGetArrayRead(eps_rate, &rate));
    PetscCall(VecGetArray(weight_rate_, &out));
    for (PetscInt c = 0; c < n; ++c) out[c] += rho[c] / reference_density_ * rate[c];
    PetscCall(VecRestoreArray(weight_rate_, &out));
    PetscCall(VecRestoreArrayRead(eps_rate, &rate));
    PetscCall(VecRestoreArrayRead(density_, &rho));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LowMachGas::setVoidFraction(const GasScalar &temperature, Vec eps) {
  PetscFunctionBeginUser;
  if (closed_) {
    double volume_over_t;
    PetscCall(volumeOverTemperature(temperature.field(), eps, &volume_over_t));
    pressure_ = mass_ * kGasConstant / (eos_.molar_mass * volume_over_t);
    PetscCall(computeDensity(temperature.field(), eps));
  } else {
    PetscCall(computeWeight(eps));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LowMachGas::accountBoundaryFlow(double dt, const Vec velocity_local[3]) {
  PetscFunctionBeginUser;
  const MacGrid &grid = *grid_;
  const int dim = grid.dim();
  ArrayView w;
  PetscCall(grid.getReadView(grid.cellDM(), weight_local_, true, &w));
  // in: inlets' inflow; out: outlets' outflow; net inflow over all sides; outlet u A and A.
  double sums[5] = {0, 0, 0, 0, 0}, totals[5];
  for (int a = 0; a < dim; ++a) {
    if (grid.spec().periodic[a]) continue;
    double area = 1;
    for (int b = 0; b < dim; ++b)
      if (b != a) area *= grid.spacing(b);
    ArrayView u;
    PetscCall(grid.getReadView(grid.faceDM(a), velocity_local[a], true, &u));
    for (int high = 0; high < 2; ++high) {
      const BoundaryType type = bc_->side(a, high).type;
      IndexBox box = grid.ownedFaces(a);
      const PetscInt b = high ? grid.spec().cells[a] : 0;
      if (box.lo[a] > b || box.hi[a] <= b) continue;
      box.lo[a] = b;
      box.hi[a] = b + 1;
      forEachIndex(box, [&](PetscInt i, PetscInt j, PetscInt k) {
        const Index p = {i, j, k};
        const double inward = (high ? -1.0 : 1.0) * u(p);
        const double flow = reference_density_ * faceVoidFraction(w, p, a) * inward * area;
        sums[2] += flow;
        if (type == BoundaryType::Inlet) sums[0] += flow;
        if (type == BoundaryType::Outlet) {
          sums[1] -= flow;
          sums[3] -= inward * area;
          sums[4] += area;
        }
      });
    }
    PetscCall(grid.restoreReadView(velocity_local[a], &u));
  }
  PetscCall(grid.restoreReadView(weight_local_, &w));
  PetscCallMPI(MPI_Allreduce(sums, totals, 5, MPI_DOUBLE, MPI_SUM, comm_));
  inlet_flow_ = totals[0];
  outlet_flow_ = totals[1];
  outlet_velocity_ = totals[4] > 0 ? totals[3] / totals[4] : 0.0;
  boundary_mass_in_ += dt * totals[2];
  PetscFunctionReturn(0);
}

PetscErrorCode LowMachGas::writeCheckpoint(CheckpointWriter &file) const {
  PetscFunctionBeginUser;
  PetscCall(file.writeVec("gas_density", density_));
  PetscCall(file.writeValues("low_mach", {pressure_, previous_pressure_, previous_dt_, mass_, boundary_mass_in_,
                                          inlet_flow_, outlet_flow_, outlet_velocity_}));
  PetscFunctionReturn(0);
}

PetscErrorCode LowMachGas::readCheckpoint(CheckpointReader &file, Vec eps) {
  std::vector<double> v;
  PetscFunctionBeginUser;
  PetscCall(file.readVec("gas_density", density_));
  PetscCall(file.readValues("low_mach", &v, 8));
  pressure_ = v[0];
  previous_pressure_ = v[1];
  previous_dt_ = v[2];
  mass_ = v[3];
  boundary_mass_in_ = v[4];
  inlet_flow_ = v[5];
  outlet_flow_ = v[6];
  outlet_velocity_ = v[7];
  PetscCall(computeWeight(eps));
  PetscFunctionReturn(0);
}

} // namespace tsunagi::fluid
