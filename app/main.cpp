// tsunagi: runs the scene an options file describes.
//
//   tsunagi -options_file examples/cavity.opts [-output_dir out] [more options]
//   tsunagi -help            lists every option of the scene (and of its PETSc solvers)
//
// Order of work: read and check every option -> build the scene -> refuse any option that
// nobody read -> create the output folder, echo the resolved case -> run -> summary.json.
// Nothing is written before the whole input has been checked, and summary.json (written
// last) marks a completed run.
#include "core/error.h"
#include "core/option_repeats.h"
#include "core/options.h"
#include "core/options_files.h"
#include "core/output.h"
#include "core/run_loop.h"
#include "fluid/fluid_solver.h"
#include "fluid/probe.h"
#include "fluid/time_averages.h"
#include "dem/dem_solver.h"
#include "dem/particle_finite.h"
#include "coupling/coupled_solver.h"

#include <petscsys.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using namespace tsunagi;

// The gas-temperature monitors of a scene with -heat: the gas enthalpy Σ ε ρ c_p T V and
// the heat that entered through the box's faces since the start (J; J/m in 2D unless the
// scene gives the depth), the flow-weighted outlet temperature and the volume-mean T (K).
const std::vector<std::string> &gasHeatColumns() {
  static const std::vector<std::string> columns = {"gas_enthalpy", "gas_boundary_heat_in", "gas_outlet_temperature",
                                                   "gas_mean_temperature"};
  return columns;
}
PetscErrorCode gasHeatValues(fluid::FluidSolver &fluid, double depth, std::vector<double> *values) {
  PetscFunctionBeginUser;
  const fluid::GasScalar &heat = *fluid.temperature();
  double volume = depth, enthalpy, eps_sum;
  for (int a = 0; a < fluid.grid().dim(); ++a) volume *= fluid.grid().spacing(a);
  PetscCall(heat.content(fluid.massWeight(), volume, &enthalpy));
  PetscCall(VecSum(fluid.voidFraction(), &eps_sum));
  double mean = enthalpy / (eps_sum * volume * heat.properties().capacity);
  if (fluid.lowMachGas()) { // the ε-weighted volume mean, not the mass-weighted one
    PetscCall(VecDot(fluid.voidFraction(), heat.field(), &mean));
    mean /= eps_sum;
  }
  values->insert(values->end(), {enthalpy, depth * heat.boundaryInflow(), heat.outletValue(), mean});
  PetscFunctionReturn(0);
}

// The monitor columns of the thermal patches (-heat_patch<N>_*, docs/physics.md 5.3), per
// patch LABEL: _temperature (K; a flux patch's equivalent wall temperature T_w, NaN on a
// step no particle touched it), the heat rate at the last step (W) and the heat so far (J)
// into the particles (_heat_rate_particles, _heat_particles) and into the gas (_heat_rate_gas,
// _heat_gas), and with particles _h = (rate into the particles + into the gas) / (A (T -
// particle_mean_temperature)), W/(m² K). Gas figures are through the depth in 2D.
class PatchMonitor {
public:
  // dem / gas null when the scene has no such phase; `depth` the 2D scene's depth (m), else 1.
  PatchMonitor(const dem::WallPatches *dem, const fluid::GasScalar *gas, double depth) : depth_(depth) {
    if (dem)
      for (size_t k = 0; k < dem->size(); ++k) rows_.push_back({(*dem)[k].name, (int)k, -1, (*dem)[k].area * depth});
    const std::vector<fluid::GasWallPatch> none;
    const std::vector<fluid::GasWallPatch> &faces = gas ? gas->properties().patches : none;
    for (size_t k = 0; k < faces.size(); ++k) {
      auto row = std::find_if(rows_.begin(), rows_.end(), [&](const Row &r) { return r.name == faces[k].name; });
      if (row == rows_.end()) rows_.push_back({faces[k].name, -1, (int)k, faces[k].area * depth});
      else row->gas = (int)k;
    }
    particles_ = dem != nullptr;
  }
  void columns(std::vector<std::string> *c) const {
    for (const Row &r : rows_) {
      c->push_back(r.name + "_temperature");
      if (r.dem >= 0) c->insert(c->end(), {r.name + "_heat_rate_particles", r.name + "_heat_particles"});
      if (r.gas >= 0) c->insert(c->end(), {r.name + "_heat_rate_gas", r.name + "_heat_gas"});
      if (particles_) c->push_back(r.name + "_h");
    }
  }
  PetscErrorCode values(dem::DemSolver *dem, const fluid::GasScalar *gas, double bed_temperature,
                        std::vector<double> *values) const {
    std::vector<double> t_dem, rate_dem, heat_dem, t_gas, rate_gas, heat_gas;
    PetscFunctionBeginUser;
    if (dem) PetscCall(dem->wallPatchValues(&t_dem, &rate_dem, &heat_dem));
    if (gas) gas->patchValues(&t_gas, &rate_gas, &heat_gas);
    for (const Row &r : rows_) {
      const size_t d = (size_t)r.dem, g = (size_t)r.gas;
      const double temperature = r.dem >= 0 ? t_dem[d] : t_gas[g];
      double rate = 0;
      values->push_back(temperature);
      if (r.dem >= 0) {
        values->insert(values->end(), {rate_dem[d], heat_dem[d]});
        rate += rate_dem[d];
      }
      if (r.gas >= 0) {
        values->insert(values->end(), {depth_ * rate_gas[g], depth_ * heat_gas[g]});
        rate += depth_ * rate_gas[g];
      }
      if (particles_) values->push_back(rate / (r.area * (temperature - bed_temperature)));
    }
    PetscFunctionReturn(0);
  }

private:
  struct Row {
    std::string name;
    int dem, gas; // the patch's index among the DEM's and the gas's (-1: not there)
    double area;  // m²
  };
  std::vector<Row> rows_;
  bool particles_ = false;
  double depth_ = 1;
};
// -dem_freeze_mechanics_at: whether the bed is frozen now (0/1) and the last implicit
// conduction solve's iterations (0 for the explicit scheme and before the freeze).
void addFrozenColumns(const dem::DemSolver &dem, std::vector<std::string> *columns) {
  if (dem.freezesMechanics()) columns->insert(columns->end(), {"mechanics_frozen", "conduction_iterations"});
}
void addFrozenValues(const dem::DemSolver &dem, std::vector<double> *values) {
  if (dem.freezesMechanics())
    values->insert(values->end(), {dem.mechanicsFrozen() ? 1.0 : 0.0, (double)dem.conductionIterations()});
}
// The ideal gas's monitors (-fluid_equation_of_state ideal_gas): the thermodynamic pressure
// (Pa), the gas mass Σ ε ρ V and the mass that entered through the faces since the start (kg;
// kg/m in 2D unless the scene gives the depth), the last step's inlet and outlet mass flows
// (kg/s) and the outlet's mean normal velocity (m/s).
const std::vector<std::string> &lowMachColumns() {
  static const std::vector<std::string> columns = {"thermodynamic_pressure", "gas_mass", "gas_boundary_mass_in",
                                                   "gas_inlet_mass_flow", "gas_outlet_mass_flow",
                                                   "gas_outlet_velocity"};
  return columns;
}
PetscErrorCode lowMachValues(const fluid::FluidSolver &fluid, double depth, std::vector<double> *values) {
  PetscFunctionBeginUser;
  const fluid::LowMachGas &gas = *fluid.lowMachGas();
  double mass;
  PetscCall(gas.totalMass(&mass));
  values->insert(values->end(), {gas.thermodynamicPressure(), depth * mass, depth * gas.boundaryMassIn(),
                                 depth * gas.inletMassFlow(), depth * gas.outletMassFlow(), gas.outletVelocity()});
  PetscFunctionReturn(0);
}

// The gas's force on each solid body (-body<N>_*, fluid/body_penalization.h): NAME_force_x,
// _y[, _z] in N, its torque about the body's centre NAME_torque_z (2D) or _x, _y, _z (N m), and for a held body the heat it gives the gas, NAME_heat_rate_gas (W) and
// NAME_heat_gas (J) (a 2D gas: over `depth` m, or per metre with depth 1).
void addBodyColumns(const fluid::FluidSolver &fluid, std::vector<std::string> *columns) {
  if (!fluid.bodies()) return;
  const int dim = fluid.grid().dim();
  for (const BodySpec &b : fluid.bodies()->bodies()) {
    for (int a = 0; a < dim; ++a) columns->push_back(b.name + "_force_" + "xyz"[a]);
    for (int a = dim == 2 ? 2 : 0; a < 3; ++a) columns->push_back(b.name + "_torque_" + "xyz"[a]);
    if (b.heated()) columns->insert(columns->end(), {b.name + "_heat_rate_gas", b.name + "_heat_gas"});
  }
}

PetscErrorCode addBodyValues(const fluid::FluidSolver &fluid, double depth, std::vector<double> *values) {
  PetscFunctionBeginUser;
  if (!fluid.bodies()) PetscFunctionReturn(0);
  std::vector<std::array<double, 3>> forces, torques;
  PetscCall(fluid.bodyForces(&forces, &torques));
  const fluid::BodyPenalization &bodies = *fluid.bodies();
  const int dim = fluid.grid().dim();
  for (size_t b = 0; b < forces.size(); ++b) {
    for (int a = 0; a < dim; ++a) values->push_back(depth * forces[b][(size_t)a]);
    for (int a = dim == 2 ? 2 : 0; a < 3; ++a) values->push_back(depth * torques[b][(size_t)a]);
    if (bodies.bodies()[b].heated())
      values->insert(values->end(), {depth * bodies.heatRate()[b], depth * bodies.heatTotal()[b]});
  }
  PetscFunctionReturn(0);
}

// The impulse the particles gave each body's wall so far, NAME_particle_impulse_x, _y, _z (N s;
// dem::BodyWall), after the columns of the wall impulse's kind; then each mesh wall's impulse
// and angular impulse about its axis point, mesh<N>_impulse_x.., mesh<N>_angular_impulse_x..
// (N s, N m s: dem::DemDiagnostics::mesh_impulse; a mesh body's NAME_particle_impulse_x..).
void addBodyImpulseColumns(const dem::DemSolver &dem, std::vector<std::string> *columns) {
  for (const dem::BodyWall &b : dem.bodyWalls())
    for (const char *axis : {"x", "y", "z"}) columns->push_back(b.spec.name + "_particle_impulse_" + axis);
  for (size_t k = 0; k < dem.meshWalls().count(); ++k) {
    const dem::MeshSpec &m = dem.meshWalls().mesh(k); // a mesh body's as the other bodies': NAME_particle_...
    for (const char *kind : {"_impulse_", "_angular_impulse_"})
      for (const char *axis : {"x", "y", "z"}) columns->push_back(m.name + (m.body ? "_particle" : "") + kind + axis);
  }
}

// A scene with gas only.
// Gas cells this rank owns.
PetscInt ownedCellCount(const fluid::MacGrid &grid) {
  const fluid::IndexBox box = grid.ownedCells();
  PetscInt cells = 1;
  for (int a = 0; a < grid.dim(); ++a) cells *= box.hi[(size_t)a] - box.lo[(size_t)a];
  return cells;
}

class FluidScene : public Simulation {
public:
  PetscErrorCode setUp(MPI_Comm comm, OptionRegistry &options, const RunSettings &settings) {
    PetscFunctionBeginUser;
    dir_ = settings.output_dir;
    comm_ = comm;
    PetscCall(fluid_.setUp(comm, options));
    PetscCall(fluid::readProbeLines(options, fluid_.grid().spec(), &probes_));
    PetscCall(averages_.setUp(comm, options, settings.end_time, fluid_.grid(),
                              [this](std::vector<fluid::FluidSolver::OutputField> *f) { return fluid_.cellFields(f); }));
    PetscFunctionReturn(0);
  }
  PetscErrorCode stableTimeStep(PetscReal *dt, std::string *limit) override {
    return fluid_.stableTimeStep(dt, limit);
  }
  PetscErrorCode advance(PetscReal time, PetscReal dt) override {
    PetscFunctionBeginUser;
    PetscCall(fluid_.advance(time, dt));
    PetscCall(averages_.sample(time, dt));
    PetscFunctionReturn(0);
  }
  std::vector<std::string> monitorColumns() const override {
    std::vector<std::string> c = {"kinetic_energy", "max_divergence", "cfl", "pressure_iterations",
                                  "pressure_residual"};
    if (fluid_.parameters().implicit_viscous) c.push_back("momentum_iterations");
    if (fluid_.temperature()) {
      c.insert(c.end(), gasHeatColumns().begin(), gasHeatColumns().end());
      PatchMonitor(nullptr, fluid_.temperature(), 1.0).columns(&c);
    }
    if (fluid_.lowMachGas()) c.insert(c.end(), lowMachColumns().begin(), lowMachColumns().end());
    addBodyColumns(fluid_, &c);
    return c;
  }
  PetscErrorCode monitorValues(std::vector<double> *values) override {
    double energy, divergence;
    PetscFunctionBeginUser;
    PetscCall(fluid_.kineticEnergy(&energy));
    PetscCall(fluid_.maxDivergence(&divergence));
    const fluid::PressureStats &p = fluid_.pressureSolver().stats();
    *values = {energy, divergence, fluid_.lastCfl(), (double)p.iterations, (double)p.residual};
    if (fluid_.parameters().implicit_viscous)
      values->push_back((double)fluid_.viscousSolver().lastIterations());
    if (fluid_.temperature()) {
      PetscCall(gasHeatValues(fluid_, 1.0, values));
      PetscCall(PatchMonitor(nullptr, fluid_.temperature(), 1.0).values(nullptr, fluid_.temperature(), 0.0, values));
    }
    if (fluid_.lowMachGas()) PetscCall(lowMachValues(fluid_, 1.0, values));
    PetscCall(addBodyValues(fluid_, 1.0, values));
    PetscFunctionReturn(0);
  }
  PetscErrorCode writeFields(PetscInt index, PetscReal time) override {
    PetscLogDouble t0, t1;
    PetscFunctionBeginUser;
    PetscCall(PetscTime(&t0));
    PetscCall(fluid_.writeFields(dir_, index, time));
    PetscCall(averages_.write(dir_));
    PetscCall(PetscTime(&t1));
    output_time_ += t1 - t0;
    PetscFunctionReturn(0);
  }
  MemoryUse memoryUse() const override {
    MemoryUse use;
    use.cells = ownedCellCount(fluid_.grid());
    return use;
  }
  PetscErrorCode findNonFinite(NonFinite *found) override {
    NonFiniteSearch search;
    PetscFunctionBeginUser;
    PetscCall(fluid_.proposeNonFinite(0, &search));
    PetscCall(search.agree(comm_, found));
    PetscFunctionReturn(0);
  }
  PetscErrorCode writeCheckpoint(CheckpointWriter &file) override {
    PetscFunctionBeginUser;
    PetscCall(fluid_.writeCheckpoint(file));
    PetscCall(averages_.writeCheckpoint(file));
    PetscFunctionReturn(0);
  }
  PetscErrorCode readCheckpoint(CheckpointReader &file, bool continue_series) override {
    PetscFunctionBeginUser;
    PetscCall(fluid_.readCheckpoint(file, continue_series));
    PetscCall(averages_.readCheckpoint(file, fluid_.time()));
    PetscFunctionReturn(0);
  }
  bool checkpointReady() const override { return fluid_.checkpointReady(); }
  PetscErrorCode finish(JsonObject *summary) override {
    PetscFunctionBeginUser;
    PetscCall(fluid::writeProbeLines(fluid_, probes_, dir_));
    const fluid::FluidTimings &t = fluid_.timings();
    const fluid::PressureStats &p = fluid_.pressureSolver().stats();
    double divergence;
    PetscCall(fluid_.maxDivergence(&divergence));
    JsonObject stages, pressure, grid;
    stages.set("advection", t.advection).set("diffusion", t.diffusion).set("pressure", t.pressure)
        .set("output", output_time_);
    pressure.set("solves", p.solves).set("total_iterations", p.total_iterations)
        .set("mean_iterations", p.solves ? (double)p.total_iterations / (double)p.solves : 0.0)
        .set("final_residual", (double)p.residual);
    const fluid::GridSpec &g = fluid_.grid().spec();
    grid.set("dim", (PetscInt)g.dim).set("nx", g.cells[0]).set("ny", g.cells[1]).set("nz", g.cells[2]);
    summary->set("wall_time_per_stage_s", stages).set("pressure_solver", pressure)
        .set("final_max_divergence", divergence).set("grid", grid);
    PetscFunctionReturn(0);
  }

private:
  fluid::FluidSolver fluid_;
  fluid::TimeAverages averages_; // -average_from
  std::vector<fluid::ProbeLine> probes_;
  MPI_Comm comm_ = MPI_COMM_NULL;
  std::string dir_;
  double output_time_ = 0;
};

// Wall time and count of a scene's steps, for its summary.
struct StepClock {
  double seconds = 0;
  PetscInt steps = 0;
  template <class Step> PetscErrorCode time(Step &&step) {
    PetscLogDouble t0, t1;
    PetscFunctionBeginUser;
    PetscCall(PetscTime(&t0));
    PetscCall(step());
    PetscCall(PetscTime(&t1));
    seconds += t1 - t0;
    ++steps;
    PetscFunctionReturn(0);
  }
};

// A scene with particles only (pure granular flow).
class ParticleScene : public Simulation {
public:
  PetscErrorCode setUp(MPI_Comm comm, OptionRegistry &options, const std::string &dir) {
    PetscFunctionBeginUser;
    dir_ = dir;
    comm_ = comm;
    PetscBool averages;
    PetscCall(PetscOptionsHasName(nullptr, nullptr, "-average_from", &averages));
    PetscCheck(!averages, comm, PETSC_ERR_USER_INPUT,
               "-average_from averages the gas fields on the gas grid; this scene has particles only (-particles "
               "without -fluid) and no gas grid");
    PetscBool heat = PETSC_FALSE;
    PetscCall(options.getBool("-heat", heat, "the particles carry a temperature and conduct heat through their "
                              "contacts", &heat));
    dem::DemEmbedding embedding;
    embedding.heat = heat == PETSC_TRUE;
    PetscCall(dem_.setUp(comm, options, embedding));
    PetscFunctionReturn(0);
  }
  PetscErrorCode stableTimeStep(PetscReal *dt, std::string *limit) override {
    return dem_.stableTimeStep(dt, limit);
  }
  PetscErrorCode advance(PetscReal time, PetscReal dt) override {
    return clock_.time([&] { return dem_.advance(time, dt); });
  }
  std::vector<std::string> monitorColumns() const override {
    std::vector<std::string> c = {"particles", "kinetic_energy", "elastic_energy", "contacts", "max_overlap",
                                  "wall_impulse_x", "wall_impulse_y", "wall_impulse_z"};
    if (dem_.hasBed()) c.insert(c.end(), {"bed_height", "bed_height_99"});
    if (dem_.hasHeat()) {
      c.insert(c.end(), {"particle_enthalpy", "particle_mean_temperature", "wall_heat_to_particles"});
      for (const std::string &wall : dem_.ownTemperatureWalls()) c.push_back("wall_heat_" + wall);
      PatchMonitor(&dem_.wallPatches(), nullptr, 1.0).columns(&c);
      addFrozenColumns(dem_, &c);
    }
    if (dem_.hasBridges()) c.insert(c.end(), {"liquid_bridges", "bridge_liquid"});
    if (dem_.hasLiquid()) c.push_back("particle_liquid");
    if (dem_.hasAgglomerates()) c.insert(c.end(), {"agglomerates", "largest_agglomerate_share"});
    if (dem_.hasStress()) {
      if (dem_.dimension() == 3) c.insert(c.end(), {"stress_xx", "stress_yy", "stress_zz", "stress_xy", "stress_xz",
                                                    "stress_yz"});
      else c.insert(c.end(), {"stress_xx", "stress_yy", "stress_xy"});
      c.insert(c.end(), {"shear_stress", "shear_stress_kinetic", "stress_asymmetry_xy"});
    }
    addBodyImpulseColumns(dem_, &c);
    return c;
  }
  PetscErrorCode monitorValues(std::vector<double> *values) override {
    dem::DemDiagnostics d;
    PetscFunctionBeginUser;
    PetscCall(dem_.diagnostics(&d));
    *values = {(double)d.particles, d.kinetic_energy, d.elastic_energy, (double)d.contacts, d.max_overlap,
               d.wall_impulse[0], d.wall_impulse[1], d.wall_impulse[2]};
    if (dem_.hasBed()) {
      double top, height_99;
      PetscCall(dem_.bedHeights(&top, &height_99));
      values->insert(values->end(), {top, height_99});
    }
    if (dem_.hasHeat()) {
      double enthalpy, mean, wall_heat;
      PetscCall(dem_.thermalDiagnostics(&enthalpy, &mean, &wall_heat));
      values->insert(values->end(), {enthalpy, mean, wall_heat});
      std::vector<double> heats;
      PetscCall(dem_.ownWallHeats(&heats));
      values->insert(values->end(), heats.begin(), heats.end());
      PetscCall(PatchMonitor(&dem_.wallPatches(), nullptr, 1.0).values(&dem_, nullptr, mean, values));
      addFrozenValues(dem_, values);
    }
    if (dem_.hasBridges()) values->insert(values->end(), {(double)d.bridges, d.bridge_liquid});
    if (dem_.hasLiquid()) values->push_back(d.particle_liquid);
    if (dem_.hasAgglomerates()) values->insert(values->end(), {(double)d.agglomerates, d.largest_agglomerate});
    if (dem_.hasStress()) {
      // Symmetrised (the contact part is not symmetric with friction: its xy asymmetry is
      // reported); shear stress tau = -P_xy for u_x = rate y.
      auto sym = [&](int a, int b) { return 0.5 * (d.stress[3 * a + b] + d.stress[3 * b + a]); };
      if (dem_.dimension() == 3) values->insert(values->end(), {sym(0, 0), sym(1, 1), sym(2, 2), sym(0, 1), sym(0, 2),
                                                                sym(1, 2)});
      else values->insert(values->end(), {sym(0, 0), sym(1, 1), sym(0, 1)});
      values->insert(values->end(), {-sym(0, 1), -0.5 * (d.kinetic_stress[1] + d.kinetic_stress[3]),
                                     0.5 * (d.stress[1] - d.stress[3])});
    }
    values->insert(values->end(), d.body_impulse.begin(), d.body_impulse.end());
    values->insert(values->end(), d.mesh_impulse.begin(), d.mesh_impulse.end());
    PetscFunctionReturn(0);
  }
  PetscErrorCode writeFields(PetscInt index, PetscReal time) override {
    return dem_.writeParticles(dir_, index, time);
  }
  PetscErrorCode findNonFinite(NonFinite *found) override {
    NonFiniteSearch search;
    dem::proposeNonFiniteParticles(dem_, 0, &search);
    return search.agree(comm_, found);
  }
  PetscErrorCode writeCheckpoint(CheckpointWriter &file) override { return dem_.writeCheckpoint(file); }
  PetscErrorCode readCheckpoint(CheckpointReader &file, bool continue_series) override {
    return dem_.readCheckpoint(file, continue_series);
  }
  std::string progressNote() const override { return std::to_string(dem_.particleCount()) + " particles"; }
  MemoryUse memoryUse() const override {
    MemoryUse use;
    use.particle_bytes = dem_.memoryBytes();
    use.particles = dem_.localParticleCount();
    return use;
  }
  PetscErrorCode finish(JsonObject *summary) override {
    dem::DemDiagnostics d;
    PetscFunctionBeginUser;
    PetscCall(dem_.diagnostics(&d));
    JsonObject particles;
    particles.set("count", d.particles).set("final_kinetic_energy", d.kinetic_energy)
        .set("step_wall_time_s", clock_.seconds)
        .set("particle_steps_per_s",
             clock_.seconds > 0 ? (double)d.particles * (double)clock_.steps / clock_.seconds : 0.0)
        .set("neighbor_list_builds", dem_.listBuilds()).set("mean_skin_m", dem_.meanSkin())
        .set("pair_kernel", dem_.pairKernel())
        .set("stiffness_scale", dem_.stiffnessScale()).set("contact_time_factor", dem_.contactTimeFactor())
        .set("original_particles", d.original_particles);
    summary->set("particles", particles);
    PetscFunctionReturn(0);
  }

private:
  dem::DemSolver dem_;
  MPI_Comm comm_ = MPI_COMM_NULL;
  std::string dir_;
  StepClock clock_;
};

// Particles in gas (DEM-CFD, coupling/coupled_solver.h): one scene step is one gas step
// with -coupling_interval DEM steps.
class CoupledScene : public Simulation {
public:
  PetscErrorCode setUp(MPI_Comm comm, OptionRegistry &options, const RunSettings &settings) {
    PetscFunctionBeginUser;
    dir_ = settings.output_dir;
    comm_ = comm;
    PetscCall(solver_.setUp(comm, options));
    // The gas's fields and the particles' on the grid, as in fields_NNNNNN.h5.
    PetscCall(averages_.setUp(comm, options, settings.end_time, solver_.fluid().grid(),
                              [this](std::vector<fluid::FluidSolver::OutputField> *f) {
                                std::vector<fluid::FluidSolver::OutputField> solid;
                                PetscFunctionBeginUser;
                                PetscCall(solver_.fluid().cellFields(f));
                                PetscCall(solver_.outputFields(&solid));
                                f->insert(f->end(), solid.begin(), solid.end());
                                PetscFunctionReturn(0);
                              }));
    PetscFunctionReturn(0);
  }
  PetscErrorCode stableTimeStep(PetscReal *dt, std::string *limit) override {
    return solver_.stableTimeStep(dt, limit);
  }
  PetscErrorCode advance(PetscReal time, PetscReal dt) override {
    PetscFunctionBeginUser;
    PetscCall(clock_.time([&] { return solver_.advance(time, dt); }));
    PetscCall(averages_.sample(time, dt));
    PetscFunctionReturn(0);
  }
  std::vector<std::string> monitorColumns() const override {
    std::vector<std::string> c = {"particles", "particle_kinetic_energy", "gas_kinetic_energy", "contacts",
                                  "void_fraction_min", "void_fraction_max", "bounded_cells", "bed_height",
                                  "bed_height_99", "bed_height_grid", "max_divergence", "pressure_iterations", "particle_momentum_x",
                                  "particle_momentum_y", "particle_momentum_z", "gas_momentum_x", "gas_momentum_y",
                                  "gas_momentum_z", "wall_impulse_x", "wall_impulse_y", "wall_impulse_z"};
    if (solver_.monitorsPressureDrop()) c.push_back("pressure_drop");
    if (solver_.hasHeat()) {
      c.insert(c.end(), gasHeatColumns().begin(), gasHeatColumns().end());
      c.insert(c.end(), {"particle_enthalpy", "particle_mean_temperature", "heat_to_particles",
                         "wall_heat_to_particles"});
      for (const std::string &wall : solver_.dem().ownTemperatureWalls()) c.push_back("wall_heat_" + wall);
      patchMonitor().columns(&c);
      addFrozenColumns(solver_.dem(), &c);
    }
    if (solver_.fluid().lowMachGas()) c.insert(c.end(), lowMachColumns().begin(), lowMachColumns().end());
    if (solver_.hasMass())
      c.insert(c.end(), {"gas_vapour_mass", "gas_vapour_boundary_in", "gas_outlet_vapour", "particle_water",
                         "particle_mean_moisture", "evaporated"});
    addBodyColumns(solver_.fluid(), &c);
    addBodyImpulseColumns(solver_.dem(), &c);
    return c;
  }
  PetscErrorCode monitorValues(std::vector<double> *values) override {
    dem::DemDiagnostics d;
    coupling::CouplingDiagnostics c;
    double gas_energy, divergence;
    PetscFunctionBeginUser;
    PetscCall(solver_.dem().diagnostics(&d));
    PetscCall(solver_.diagnostics(&c));
    PetscCall(solver_.fluid().kineticEnergy(&gas_energy));
    PetscCall(solver_.fluid().maxDivergence(&divergence));
    *values = {(double)d.particles, d.kinetic_energy, gas_energy, (double)d.contacts, c.void_fraction_min,
               c.void_fraction_max, (double)c.bounded_cells, c.bed_height, c.bed_height_99, c.bed_height_grid,
               divergence,
               (double)solver_.fluid().pressureSolver().stats().iterations};
    for (double m : c.particle_momentum) values->push_back(m);
    for (double m : c.gas_momentum) values->push_back(m);
    for (double m : d.wall_impulse) values->push_back(m);
    if (solver_.monitorsPressureDrop()) values->push_back(c.pressure_drop);
    if (solver_.hasHeat()) {
      PetscCall(gasHeatValues(solver_.fluid(), solver_.fluid().grid().dim() == 2 ? solver_.depth() : 1.0, values));
      values->insert(values->end(), {c.particle_enthalpy, c.particle_mean_temperature, c.heat_to_particles,
                                     c.wall_heat});
      std::vector<double> heats;
      PetscCall(solver_.dem().ownWallHeats(&heats));
      values->insert(values->end(), heats.begin(), heats.end());
      PetscCall(patchMonitor().values(&solver_.dem(), solver_.fluid().temperature(), c.particle_mean_temperature,
                                      values));
      addFrozenValues(solver_.dem(), values);
    }
    if (solver_.fluid().lowMachGas())
      PetscCall(lowMachValues(solver_.fluid(), solver_.fluid().grid().dim() == 2 ? solver_.depth() : 1.0, values));
    if (solver_.hasMass()) {
      // kg of vapour in the gas and through its faces (through the depth in 2D), kg of water
      // in the particles.
      const fluid::FluidSolver &fluid = solver_.fluid();
      const double depth = fluid.grid().dim() == 2 ? solver_.depth() : 1.0;
      double volume = depth, vapour;
      for (int a = 0; a < fluid.grid().dim(); ++a) volume *= fluid.grid().spacing(a);
      PetscCall(fluid.vapour()->content(fluid.voidFraction(), volume, &vapour));
      values->insert(values->end(), {vapour, depth * fluid.vapour()->boundaryInflow(), fluid.vapour()->outletValue(),
                                     c.particle_water, c.particle_mean_moisture, c.evaporated});
    }
    PetscCall(addBodyValues(solver_.fluid(), solver_.fluid().grid().dim() == 2 ? solver_.depth() : 1.0, values));
    values->insert(values->end(), d.body_impulse.begin(), d.body_impulse.end());
    values->insert(values->end(), d.mesh_impulse.begin(), d.mesh_impulse.end());
    PetscFunctionReturn(0);
  }
  PetscErrorCode writeFields(PetscInt index, PetscReal time) override {
    PetscLogDouble t0, t1;
    PetscFunctionBeginUser;
    PetscCall(PetscTime(&t0));
    PetscCall(solver_.writeOutput(dir_, index, time));
    PetscCall(averages_.write(dir_));
    PetscCall(PetscTime(&t1));
    output_time_ += t1 - t0;
    PetscFunctionReturn(0);
  }
  // The particles first: they come before the gas in the order of the report.
  PetscErrorCode findNonFinite(NonFinite *found) override {
    NonFiniteSearch search;
    PetscFunctionBeginUser;
    dem::proposeNonFiniteParticles(solver_.dem(), 0, &search);
    PetscCall(solver_.fluid().proposeNonFinite(1, &search));
    PetscCall(search.agree(comm_, found));
    PetscFunctionReturn(0);
  }
  PetscErrorCode writeCheckpoint(CheckpointWriter &file) override {
    PetscFunctionBeginUser;
    PetscCall(solver_.writeCheckpoint(file));
    PetscCall(averages_.writeCheckpoint(file));
    PetscFunctionReturn(0);
  }
  PetscErrorCode readCheckpoint(CheckpointReader &file, bool continue_series) override {
    PetscFunctionBeginUser;
    PetscCall(solver_.readCheckpoint(file, continue_series));
    PetscCall(averages_.readCheckpoint(file, solver_.fluid().time()));
    dem_steps_before_ = solver_.demSteps(); // the solver's counts go on from the checkpoint
    bounded_before_ = solver_.boundedCellSteps();
    PetscFunctionReturn(0);
  }
  bool checkpointReady() const override { return solver_.checkpointReady(); }
  std::string progressNote() const override {
    return std::to_string(solver_.dem().particleCount()) + " particles";
  }
  MemoryUse memoryUse() const override {
    MemoryUse use;
    use.particle_bytes = solver_.particleBytes();
    use.particles = solver_.dem().localParticleCount();
    use.cells = ownedCellCount(solver_.fluid().grid());
    return use;
  }
  PetscErrorCode finish(JsonObject *summary) override {
    dem::DemDiagnostics d;
    coupling::CouplingDiagnostics c;
    PetscFunctionBeginUser;
    PetscCall(solver_.dem().diagnostics(&d));
    PetscCall(solver_.diagnostics(&c));
    JsonObject coupled;
    // This run's steps, all (after a restart the solver's DEM and bounded-cell counts include
    // the runs before).
    const PetscInt dem_steps = solver_.demSteps() - dem_steps_before_;
    coupled.set("particles", d.particles).set("gas_steps", clock_.steps).set("dem_steps", dem_steps)
        .set("dem_steps_per_gas_step", clock_.steps > 0 ? (double)dem_steps / (double)clock_.steps : 0.0)
        .set("step_wall_time_s", clock_.seconds).set("bounded_cell_steps", c.bounded_total - bounded_before_)
        .set("solid_volume_on_grid", c.solid_volume).set("final_bed_height", c.bed_height)
        .set("final_bed_height_99", c.bed_height_99).set("final_bed_height_grid", c.bed_height_grid)
        .set("output_wall_time_s", output_time_)
        .set("neighbor_list_builds", solver_.dem().listBuilds()).set("mean_skin_m", solver_.dem().meanSkin())
        .set("pair_kernel", solver_.dem().pairKernel())
        .set("stiffness_scale", solver_.dem().stiffnessScale())
        .set("contact_time_factor", solver_.dem().contactTimeFactor())
        .set("original_particles", d.original_particles)
        .set("dem_step_limits", solver_.demStepLimits().json())
        .set("dem_step_over_its_limit_mean", solver_.meanDemStepRatio())
        .set("dem_step_over_its_limit_max", solver_.maxDemStepRatio());
    summary->set("coupled", coupled);
    PetscFunctionReturn(0);
  }

private:
  PatchMonitor patchMonitor() const {
    return PatchMonitor(&solver_.dem().wallPatches(), solver_.fluid().temperature(),
                        solver_.fluid().grid().dim() == 2 ? solver_.depth() : 1.0);
  }
  coupling::CoupledSolver solver_;
  fluid::TimeAverages averages_; // -average_from
  MPI_Comm comm_ = MPI_COMM_NULL;
  std::string dir_;
  StepClock clock_;
  double output_time_ = 0;       // s, in writeFields
  PetscInt dem_steps_before_ = 0; // DEM steps of the runs before a restart
  PetscInt bounded_before_ = 0;   // and their bounded cell-steps
};

PetscErrorCode run() {
  MPI_Comm comm = PETSC_COMM_WORLD;
  PetscFunctionBeginUser;
  PetscCall(installErrorHandler());
  OptionRegistry options(comm);
  RunSettings settings;
  PetscCall(readRunSettings(options, &settings));
  // The phases the scene has.
  PetscBool fluid, particles = PETSC_FALSE;
  PetscCall(options.getBool("-particles", particles, "the scene has particles (DEM)", &particles));
  PetscCall(options.getBool("-fluid", particles ? PETSC_FALSE : PETSC_TRUE,
                            "the scene has a gas phase (default: when it has no particles)", &fluid));
  PetscCheck(fluid || particles, comm, PETSC_ERR_USER_INPUT,
             "The scene has neither gas nor particles: set -fluid or -particles");
  std::string help_format;
  PetscCall(options.getChoice("-help_format", "text", {"text", "tsv"},
                              "how -help lists the options: for a reader, or one tab-separated line each "
                              "(name, type, default, unit, allowed values, help; tools/options_doc.py reads it)",
                              &help_format));
  MemoryMeter meter; // its baseline: the heap before any scene is set up
  FluidScene fluid_scene;
  ParticleScene particle_scene;
  CoupledScene coupled_scene;
  Simulation *chosen = nullptr;
  if (fluid && particles) {
    PetscCall(coupled_scene.setUp(comm, options, settings));
    chosen = &coupled_scene;
  } else if (fluid) {
    PetscCall(fluid_scene.setUp(comm, options, settings));
    chosen = &fluid_scene;
  } else {
    PetscCall(particle_scene.setUp(comm, options, settings.output_dir));
    chosen = &particle_scene;
  }
  Simulation &scene = *chosen;
  if (options.helpRequested()) {
    PetscCall(options.printHelp(help_format == "tsv"));
    PetscFunctionReturn(0);
  }
  PetscCall(options.checkAllUsed());
  if (settings.restart.empty()) PetscCall(checkInitialTimeStep(comm, settings, scene));

  PetscCall(makeOutputDirectory(comm, settings.output_dir));
  // A summary from an earlier run in the same folder must not make this one look complete.
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) std::remove((settings.output_dir + "/summary.json").c_str());
  PetscCall(options.writeResolved(settings.output_dir + "/case.opts"));

  JsonObject summary;
  PetscCall(runLoop(comm, settings, scene, meter, &summary));
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  summary.set("ranks", (PetscInt)size);
  PetscCall(writeTextFile(comm, settings.output_dir + "/summary.json", summary.str() + "\n"));
  PetscCall(PetscPrintf(comm, "Output in %s (open the .xmf file in ParaView; monitor.csv, summary.json)\n",
                        settings.output_dir.c_str()));
  PetscFunctionReturn(0);
}

// PETSc reads options files without a guard (a file that includes itself overflows the
// stack; a folder or binary bytes end in a traceback) and keeps the last of a repeated option
// without a word. Check first and say it plainly: before PetscInitialize, so the rank comes
// from the launcher's environment.
bool startupOptionsSafe(int argc, char **argv) {
  const auto env = [](const char *name) {
    const char *value = std::getenv(name);
    return std::string(value ? value : "");
  };
  const OptionsScan scan = scanStartupOptions(std::vector<std::string>(argv, argv + argc), env("PETSC_OPTIONS"),
                                              env("PETSC_OPTIONS_YAML"), env("HOME"));
  const RepeatReport repeats = reportRepeats(scan.given);
  const std::string error = scan.error.empty() ? repeats.error : scan.error;
  const std::string rank = env("OMPI_COMM_WORLD_RANK").empty() ? env("PMI_RANK") : env("OMPI_COMM_WORLD_RANK");
  if (rank.empty() || rank == "0") {
    if (!error.empty()) std::fprintf(stderr, "tsunagi: error: %s\n", error.c_str());
    else
      for (const std::string &note : repeats.notes) std::fprintf(stderr, "tsunagi: note: %s\n", note.c_str());
  }
  return error.empty();
}

} // namespace

int main(int argc, char **argv) {
  if (!startupOptionsSafe(argc, argv)) return 1;
  // Open MPI's shared-memory shared-file-pointer component keeps a named semaphore per file
  // name in /dev/shm; one left locked by a killed run hangs every later open of a file of
  // that name (found: a checkpoint write waiting forever). HDF5 uses no shared file pointers.
  setenv("OMPI_MCA_sharedfp", "^sm", 0);
  // Open MPI's own MPI-IO (ompio) prints a line for each failed write and leaves an HDF5
  // file it failed to write unclosable, so that a full disk ends in a crash at exit; ROMIO
  // reports the error to HDF5 and closes cleanly. A choice given in the environment stands.
  setenv("OMPI_MCA_io", "romio321", 0);
  PetscErrorCode ierr = PetscInitialize(&argc, &argv, nullptr,
                                        "tsunagi: coupled DEM-CFD simulation (see README.md)\n");
  if (ierr) return 1;
  ierr = run();
  if (ierr) {
    tsunagi::reportInternalError();
    // The failure has been reported. What the libraries print while closing after it is
    // noise: HDF5 1.10 cannot free a file whose metadata flush failed (a full disk) and
    // says "infinite loop closing library" at MPI_Finalize.
    std::fflush(stderr);
    if (std::freopen("/dev/null", "w", stderr) == nullptr) std::fclose(stderr);
  }
  PetscFinalize();
  return ierr ? 1 : 0;
}
