#pragma once
// The coupled scene's engine: DEM particles in the locally averaged gas (Anderson & Jackson
// 1967; Tsuji, Kawaguchi & Tanaka 1993). -coupling_model chooses the form of the averaged
// momentum equations (Zhou, Kuang, Chu & Yu 2010, J. Fluid Mech. 661, sets I and II):
//   A (default): gas ερ Du/Dt = -ε∇p - Σ f_d/V + ...; particle m dv/dt = f_d - V_p ∇p + ...
//   B:           gas ερ Du/Dt = -∇p  - Σ (f_d/ε)/V + ...; particle m dv/dt = f_d/ε + ...
// with f_d = β_p (u - v) the drag law's force (drag.h) and p without its hydrostatic part
// (both models add the buoyancy -ρ_g V_p g to the particles). For a uniform bed both give
// -∇p = n (m - ρ_g V_p) g; they differ where ε and p vary over a particle's surroundings. Below,
// model B reads β_p/ε_p for β_p and drops the pressure-gradient force.
//
// One gas step Δt carries n = -coupling_interval DEM steps of Δt/n:
//   1. ε^n from the particles' volume (solid_projection.h, -coupling_projection kernel),
//      bounded below by -coupling_void_fraction_min; ∂ε/∂t ≈ -(V_s^n - V_s^{n-1})/(V_cell
//      Δt^{n-1}) from the unbounded solid volume V_s (lagged one step: the particles move
//      after the gas) in the continuity constraint.
//   2. Each particle's drag coefficient β_p (-coupling_drag) from the gas at its centre
//      (u^n and ε interpolated trilinearly, interpolation.h); β_p and β_p v_p spread to the
//      gas faces with the same trilinear weights, per unit volume: β_f, (βv)_f.
//   3. The gas step with the drag -β_f (u - v_f)/(ε ρ) in its momentum equation, implicit
//      (-coupling_scheme semi_implicit, default, and implicit) or explicit (fluid_solver.h).
//   4. Each particle's forcing for its n steps: the pressure-gradient force -V_p ∇p̄ (model
//      A; p̄ the pressure that acted on the gas over its step, fluid_solver.h) and the buoyancy -ρ_g V_p g (the gas pressure excludes the hydrostatic ρ_g g part),
//      and the drag with ū the gas velocity the gas's own drag acted on over the step,
//      interpolated with the weights of step 2:
//        semi_implicit, explicit: β_p (ū - v_p^n), held over the n steps. Summed over the
//          particles this is exactly minus the gas's drag impulse (the weights are the
//          transpose of step 2's), so the exchange conserves momentum; the particle side is
//          explicit, stable while Δt β_p/m_p <= 1 (the step is limited to that);
//        implicit: β_p (ū - v) with the particle's current v in every kick (dem_solver.cpp,
//          stable for any β_p Δt/m_p, for particles that relax faster than a gas step), at
//          the price of an O(Δt) mismatch in the momentum exchanged.
//      The pressure force is -V_p Σ_c w_pc (∇p)_c with the projection kernel's weights w_pc
//      and (∇p)_c the mean of the face gradients of cell c: with those weights the particles
//      take Σ_f (1 - ε_f) V ∇p_f and the gas -Σ_f ε_f V ∇p_f (ε_f the mean of the two cells,
//      as the gas uses it), which sum to the whole pressure force.
//   5. With -heat, the convective heat exchange over the gas step (exchangeHeat): each
//      particle's conductance H_p = h_p π d² (h_p from -coupling_heat_transfer, with the ε
//      and slip of step 2) over the step becomes G_p = Δt H_p/(1 + Δt H_p/(m_p c_p)), the
//      series of the gas film and the particle's own heat capacity; the gas cells take the
//      exchange implicitly (GasScalar::exchange, with the projection kernel's weights
//      w_pc) and then each particle Q_p = G_p (T̃_p - T_p), T̃_p = Σ_c w_pc T_c the new gas
//      temperature with the same weights. Q summed over the particles is exactly what the
//      gas lost (the weights sum to one), and every temperature stays between its old value
//      and its partners' for any Δt (both sides implicit). For fixed T_g the particle follows
//      T_g + (T_p - T_g)/(1 + Δt/τ) per step, τ = m_p c_p/H_p: backward Euler, first order in
//      Δt/τ (a gas step is far below τ: 0.6 ms for 10 µm glass in air, seconds for mm grains).
//      With -mass the vapour is exchanged the same way (drying.h: G_p = Δt k_m π d² ρ_g f(X)
//      with the saturation mass fraction at T_p on the particle's side), after the heat; the
//      latent heat of what evaporated is taken from the particle, explicitly.
//   6. n DEM steps.
// The particles are distributed by the gas cells' ownership (DemEmbedding), so the
// projection and interpolation of a rank's particles stay in its ghosted region.
// Fluid torque on the particles is neglected (as in Tsuji et al. 1993).
#include "core/options.h"
#include "core/step_limits.h"
#include "coupling/drag.h"
#include "coupling/drying.h"
#include "coupling/heat_transfer.h"
#include "coupling/interpolation.h"
#include "coupling/projection.h"
#include "coupling/solid_projection.h"
#include "dem/dem_solver.h"
#include "fluid/fluid_solver.h"

#include <cmath>
#include <string>
#include <vector>

namespace tsunagi::coupling {

struct CouplingDiagnostics {
  double void_fraction_min = 1, void_fraction_max = 1;
  PetscInt bounded_cells = 0;   // cells where ε hit the lower bound at the last step
  PetscInt bounded_total = 0;   // cell-steps over the run
  double pressure_drop = 0;     // Pa, p(z0) - p(z1) of -monitor_pressure_drop (0 without)
  // Bed heights, m, along the vertical (the axis of gravity) from the gas box's low face
  // (dem/bed_height.h): the highest particle top (one ejected particle moves it); the height
  // below which 99 % of the particles' solid volume lies (each sphere cut by the plane); and
  // the bed surface on the gas grid: going up from the densest cell layer, where the lateral
  // mean solid fraction of the cells (the -coupling_projection kernel's, of the particles now)
  // first falls below -monitor_bed_surface_ratio times that layer's, linear between the
  // centres of the layers above and below it (the box's height if it never does, 0 without
  // particles). All three the same on any rank count (integer sums).
  double bed_height = 0, bed_height_99 = 0, bed_height_grid = 0;
  double solid_volume = 0;      // m³ on the grid (equals the particles' volume)
  double particle_momentum[3] = {0, 0, 0}, gas_momentum[3] = {0, 0, 0}; // N s (2D: through the depth)
  // With -heat (J, K): Σ m c_p T of the particles, the convective heat they received from
  // the gas since the start, and their mass-weighted mean temperature. (The gas's enthalpy:
  // GasScalar::content.)
  double particle_enthalpy = 0, heat_to_particles = 0, particle_mean_temperature = 0;
  double wall_heat = 0; // J the walls conducted into the particles (-dem_wall_temperature)
  // With -mass: the particles' water Σ m X (kg), their mean moisture, and the water they
  // have given the gas since the start (kg).
  double particle_water = 0, particle_mean_moisture = 0, evaporated = 0;
};

class CoupledSolver {
public:
  CoupledSolver() = default;
  CoupledSolver(const CoupledSolver &) = delete;
  CoupledSolver &operator=(const CoupledSolver &) = delete;
  ~CoupledSolver();

  PetscErrorCode setUp(MPI_Comm comm, OptionRegistry &options);
  // The gas step: the smaller of the gas limit, n times the DEM contact limit, and (explicit
  // scheme) the particles' drag relaxation time m_p/β_p.
  PetscErrorCode stableTimeStep(PetscReal *dt, std::string *limit);
  PetscErrorCode advance(PetscReal time, PetscReal dt);
  PetscErrorCode diagnostics(CouplingDiagnostics *d);
  // The particles' fields on the gas cells for the output, from the current particles with
  // the -coupling_projection kernel: solid_fraction (V_solid/V_cell, not bounded) and
  // solid_velocity (the solid-volume-weighted mean particle velocity, 0 where no solid).
  // Valid until the next call.
  PetscErrorCode outputFields(std::vector<fluid::FluidSolver::OutputField> *fields);
  // One output of the coupled run: the gas with the solid fields (fields_<index>.h5,
  // fields.xmf), the particles (particles_<index>.h5, particles.xmf), and <dir>/case.xmf,
  // the index of both (each time a spatial collection of the gas grid and the particles, and
  // the contacts with -dem_contact_output), made from the two solvers' output series
  // (nothing of its own to checkpoint).
  PetscErrorCode writeOutput(const std::string &dir, PetscInt index, double time);
  bool monitorsPressureDrop() const { return has_pressure_planes_; }
  PetscInt interval() const { return interval_; } // 0: chosen at every step
  bool hasHeat() const { return heat_; }
  bool hasMass() const { return mass_; }
  double depth() const { return depth_; } // m, 2D (0 in 3D)
  PetscInt demSteps() const { return dem_steps_; } // DEM steps taken so far
  // This run's DEM steps per what set them: the gas step over -coupling_interval, or the DEM's
  // own limit (-coupling_interval 0).
  const StepLimitCount &demStepLimits() const { return dem_step_limits_; }
  // The DEM step over the DEM's own stable step, this run's mean and largest: well below 1,
  // the contacts do not set the cost (a softer contact would not pay).
  double meanDemStepRatio() const { return dem_ratio_steps_ > 0 ? dem_ratio_sum_ / (double)dem_ratio_steps_ : 0.0; }
  double maxDemStepRatio() const { return dem_ratio_max_; }
  PetscInt boundedCellSteps() const { return bounded_total_; } // cell-steps with a bounded void fraction so far
  // Checkpoint/restart (core/checkpoint.h): the gas, the particles and what the next step
  // reads of the last one (group /coupling). readCheckpoint follows a setUp with the same options.
  PetscErrorCode writeCheckpoint(CheckpointWriter &file);
  PetscErrorCode readCheckpoint(CheckpointReader &file, bool continue_series);
  bool checkpointReady() const { return fluid_.checkpointReady(); }
  fluid::FluidSolver &fluid() { return fluid_; }
  dem::DemSolver &dem() { return dem_; }
  const dem::DemSolver &dem() const { return dem_; }
  const fluid::FluidSolver &fluid() const { return fluid_; }
  // This rank's particle data (DemSolver::memoryBytes) and the coupling's per-particle arrays.
  std::size_t particleBytes() const;

private:
  PetscErrorCode step(PetscReal time, PetscReal dt); // advance() under the Coupling stage
  PetscErrorCode checkDomains(OptionRegistry &options);
  // Step 1: ε^n (and the rate from the previous ε) into the gas.
  PetscErrorCode updateVoidFraction();
  // Step 2: β_p per owned particle (drag_), then β_f and (βv)_f into the gas.
  PetscErrorCode computeDrag();
  // Step 4: the particles' external forcing from the gas after its step.
  PetscErrorCode setParticleForcing();
  // Step 5 (with -heat, and -mass).
  PetscErrorCode exchangeHeat(double dt);
  PetscErrorCode exchangeMass(double dt);
  // The implicit exchange of step 5 for one carried quantity: each owned particle's G_p and
  // surface value q_p spread to the cells, the gas's implicit update, and each particle's
  // gain G_p (q̃_p - q_p) at the new gas value q̃_p (same kernel weights).
  PetscErrorCode exchangeWithGas(fluid::GasScalar &gas, const std::vector<double> &conductance,
                                 const std::vector<double> &surface, std::vector<double> *gain);
  // Σ_c w_pc q_c of each owned particle (the projection kernel's weights).
  PetscErrorCode gatherAtParticles(fluid::GasScalar &gas, std::vector<double> *values);
  // The owned particles' kernel weights at their present positions: within a step those
  // computed at its start (the particles move only in the DEM steps at its end), computed
  // anew at any other time.
  const ParticleWeights &particleWeights();
  // (∇p)_c along d at every cell of the ghosted view `p`: the mean of its two faces'
  // gradients (at the view's edge the one face it holds), for model A's pressure force.
  void cellPressureGradients(const fluid::ArrayView &p);
  // What each owned particle's transfer laws see of the gas: its viscosity and conductivity
  // (the given constants, or Sutherland's law at the gas temperature there, gas_scalar.h) and
  // the particle Reynolds number with that viscosity and the ε and slip of step 2.
  struct ParticleFilm {
    std::vector<double> viscosity, conductivity, reynolds;
  };
  PetscErrorCode particleFilm(ParticleFilm *film);
  // The vertical axis (against gravity) and the cell-plane average of p at height z.
  double planePressure(const fluid::ArrayView &p, double z) const;
  // -monitor_bed_surface_ratio, and the grid's bed surface of CouplingDiagnostics (collective;
  // coupled_bed.cpp).
  PetscErrorCode readBedSurface(OptionRegistry &options);
  PetscErrorCode bedSurfaceHeight(double *height);

  MPI_Comm comm_ = MPI_COMM_NULL;
  fluid::FluidSolver fluid_;
  dem::DemSolver dem_;
  DragLaw drag_law_;
  CellGrid cells_; // the gas cells as the kernels see them
  SolidProjection projection_;
  ParticleWeights weights_;
  bool weights_current_ = false; // weights_ are of the particles' present positions (within step)
  std::vector<double> cell_gradient_[3]; // cellPressureGradients', in the ghosted view's layout
  PetscInt interval_ = 10;
  double dem_limit_ = 0;   // the DEM's stable step at the last stableTimeStep (s)
  PetscInt dem_steps_ = 0;
  std::string dem_limit_text_; // what set the DEM's stable step at the last stableTimeStep
  StepLimitCount dem_step_limits_;
  double dem_ratio_sum_ = 0, dem_ratio_max_ = 0; // of (gas step / n) / the DEM's stable step
  PetscInt dem_ratio_steps_ = 0;
  bool gas_implicit_ = true, particles_implicit_ = false; // -coupling_scheme
  bool two_way_ = true; // false: the gas does not feel the particles (one-way, for verification)
  bool model_b_ = false; // -coupling_model B
  bool eps_of_cell_ = false; // -coupling_particle_void_fraction cell
  double eps_min_ = 0.3;
  double depth_ = 1.0;       // m: the cells' depth in 2D (the DEM box's z extent)
  double cell_volume_ = 1.0; // m³
  std::array<double, 3> gravity_ = {0, 0, 0};
  int vertical_ = 1;         // the axis against gravity
  bool has_pressure_planes_ = false;
  double pressure_planes_[2] = {0, 0};
  StaggeredLattice cell_lattice_, face_lattice_[3];

  Vec solid_ = nullptr, eps_ = nullptr, solid_previous_ = nullptr, eps_rate_ = nullptr, eps_local_ = nullptr;
  Vec beta_[3] = {nullptr, nullptr, nullptr}, beta_velocity_[3] = {nullptr, nullptr, nullptr};
  Vec beta_local_[3] = {nullptr, nullptr, nullptr}, beta_velocity_local_[3] = {nullptr, nullptr, nullptr};
  Vec drag_velocity_[3] = {nullptr, nullptr, nullptr}, drag_velocity_local_[3] = {nullptr, nullptr, nullptr};
  Vec pressure_local_ = nullptr;
  Vec output_fraction_ = nullptr, output_velocity_ = nullptr; // outputFields(): cellDM, cellVectorDM
  Vec output_component_[3] = {nullptr, nullptr, nullptr};
  Vec bed_solid_ = nullptr;        // bedSurfaceHeight's projection of the particles (cellDM)
  double bed_surface_ratio_ = 0.5; // -monitor_bed_surface_ratio
  std::vector<double> particle_beta_; // β_p of the owned particles at step 2 (their order then)
  // Each owned particle's stencils on the face lattices at step 2, dim per particle: the
  // drag's interpolation and spread, and step 4's interpolation (the particles have not moved).
  std::vector<InterpolationStencil> face_stencils_;
  // With -heat: the convection law, and ε and |u - v| at each owned particle at step 2.
  bool heat_ = false, mass_ = false;
  HeatTransferLaw heat_law_;
  DryingModel drying_;
  double evaporated_ = 0; // kg of water the particles have given the gas so far (all ranks)
  std::vector<double> particle_void_fraction_, particle_slip_;
  // The gas density at each particle (of its cell; the constant one unless the gas is an ideal
  // gas): in the drag law, the buoyancy and the film's Reynolds number.
  std::vector<double> particle_gas_density_;
  double heat_to_particles_ = 0; // J the gas has given the particles by convection so far (all ranks)
  Vec exchange_conductance_ = nullptr, exchange_value_ = nullptr; // Σ w G, Σ w G q per cell
  double relaxation_time_ = INFINITY; // smallest m_p/β_p of the owned particles at step 2 (s)
  double last_dt_ = 0;                // the previous gas step (0: none yet)
  PetscInt bounded_ = 0, bounded_total_ = 0;
  PetscLogStage log_stage_ = -1; // "Coupling" in -log_view
  // Its parts, events of -log_view: the kernel weights, the void fraction, the drag (with its
  // spread to the gas), the particles' forcing.
  struct Events {
    PetscLogEvent weights = -1, void_fraction = -1, drag = -1, forcing = -1;
  } events_;
};

} // namespace tsunagi::coupling
