#pragma once
// The particle (DEM) solver: soft spheres after Cundall & Strack (1979) with the normal
// contact laws of contact/, rigid plane walls on the non-periodic faces of the box,
// gravity, and velocity-Verlet integration (Verlet 1967; Swope et al. 1982):
//   v(t+½Δt) = v(t) + ½Δt F(t)/m;  x(t+Δt) = x(t) + Δt v(t+½Δt);  v(t+Δt) = v(t+½Δt) + ½Δt F(t+Δt)/m.
// Tangential friction (a Mindlin or linear spring + Coulomb limit, contact/tangential.h,
// contact/linear_tangential.h) and the epsd
// rolling spring keep per-contact history: between list builds in arrays parallel to the
// contact candidates (neighbour-list pairs, particles near walls), which the force loop
// reads in order; at a build in per-particle slots that migrate with the particle (the
// partner with the smaller id keeps them). Rolling resistance: contact/rolling.h; rotation
// is integrated like translation with I = (2/5) m R².
// MPI: the box is cut into blocks (chooseBlocks, or -dem_processors), a particle belongs to
// the rank of the block that holds its centre, and ghost copies of the particles near a
// block (halo.h) let each rank compute every contact of its own particles; a contact that
// joins two ranks is computed once, on the rank of the partner with the smaller id, and its
// force and torque on the ghost are sent back to the owner. Particles change rank only when
// the neighbour list is rebuilt (after some particle has moved half the skin).
// Walls: the non-periodic faces of the box, planes (-dem_wall_planes) and solid boxes
// (-dem_wall_boxes), with the contact laws of particle pairs (walls.h).
#include "core/aligned.h"
#include "core/checkpoint.h"
#include "core/options.h"
#include "core/output.h"
#include "dem/bed_height.h"
#include "dem/candidate_history.h"
#include "dem/frozen_conduction.h"
#include "dem/mesh_walls.h"
#include "dem/contact/cohesion_registry.h"
#include "dem/contact/conduction.h"
#include "dem/contact/gas_gap.h"
#include "dem/contact/liquid_bridge.h"
#include "dem/contact/registry.h"
#include "dem/contact/rolling_registry.h"
#include "dem/contact/time_step.h"
#include "dem/dem_types.h"
#include "dem/halo.h"
#include "dem/neighbor_list.h"
#include "dem/particle_store.h"
#include "dem/wall_heat.h"
#include "dem/walls.h"

#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace tsunagi::dem {

struct ParticleSeed; // sources.h

class ContactOutput; // contact_output.h
struct ContactRecord;

class DemSolver {
public:
  DemSolver();
  ~DemSolver(); // where ContactBatch is complete (dem_solver.cpp)
  DemSolver(const DemSolver &) = delete;
  DemSolver &operator=(const DemSolver &) = delete;
  PetscErrorCode setUp(MPI_Comm comm, OptionRegistry &options, const DemEmbedding &embedding = {});
  // The external forcing of each owned particle (kExternalWidth per particle: F, β, u; the
  // order of particles()); it moves with the particles when they are re-sorted or change
  // rank. Empty unless the embedding asked for it.
  std::vector<PetscReal> &externalForces() { return set_.external_force; }
  // The temperature of each owned particle (K, the order of particles()), which the
  // embedding scene changes; empty without DemEmbedding::heat.
  std::vector<PetscReal> &temperatures() { return set_.scalars[(size_t)temperature_field_]; }
  bool hasHeat() const { return temperature_field_ >= 0; }
  // The moisture of each owned particle (kg water / kg particle mass); empty without -mass.
  std::vector<PetscReal> &moistures() { return set_.scalars[(size_t)moisture_field_]; }
  bool hasMoisture() const { return moisture_field_ >= 0; }
  // Heat capacity of owned particle p (J/K): m c_p, plus m X c_water with moisture X (c_water =
  // 4186 J/(kg K), liquid water); with heat transfer only.
  double heatCapacity(PetscInt p) const {
    const double solid = materials_[(size_t)set_.species[p]].heat_capacity;
    return set_.mass[p] *
           (moisture_field_ >= 0 ? solid + kWaterHeatCapacity * set_.scalars[(size_t)moisture_field_][(size_t)p] : solid);
  }
  static constexpr double kWaterHeatCapacity = 4186.0; // J/(kg K)
  // Σ m X over the particles (kg of water) and their mass-weighted mean moisture; collective,
  // with -mass only.
  PetscErrorCode moistureDiagnostics(double *water, double *mean_moisture);
  // Σ m c_p T over the particles (J), their mass-weighted mean temperature (K), and the heat
  // the walls have conducted into them so far (J; 0 unless -dem_wall_temperature(s) is given);
  // collective, with heat transfer only.
  PetscErrorCode thermalDiagnostics(double *enthalpy, double *mean_temperature, double *wall_heat);
  // The walls with their own temperature (-dem_wall_temperatures), by the names given there,
  // and the heat each has conducted into the particles so far (J; collective).
  const std::vector<std::string> &ownTemperatureWalls() const { return own_wall_names_; }
  const std::vector<BodyWall> &bodyWalls() const { return body_walls_; } // -body<N>_* bodies' walls
  const MeshWalls &meshWalls() const { return meshes_; } // -dem_wall_mesh<N>_* walls
  PetscErrorCode ownWallHeats(std::vector<double> *heats);
  // The thermal patches of the walls (-heat_patch<N>_*, wall_heat.h): each one's name, area
  // (m², per metre of depth in 2D) and whether the gas exchanges with it too; and per patch its
  // temperature (K; a flux patch's T_w), the heat rate into the particles at the last step (W)
  // and the heat so far (J), collective.
  const WallPatches &wallPatches() const { return wall_patches_; }
  PetscErrorCode wallPatchValues(std::vector<double> *temperature, std::vector<double> *rate,
                                 std::vector<double> *heat);
  // Each owned particle's heat rate from the gas (W, at the last gas step), which the coupling
  // sets; with a gas (DemEmbedding::gas_conductivity > 0) and heat only.
  std::vector<PetscReal> &convectiveHeatRates() { return set_.scalars[(size_t)convective_rate_field_]; }
  PetscErrorCode stableTimeStep(PetscReal *dt, std::string *limit);
  PetscErrorCode advance(PetscReal time, PetscReal dt);
  PetscErrorCode diagnostics(DemDiagnostics *d);
  // Writes <dir>/particles_<index>.h5 (collectively, in the order of the particle ids, so
  // the file does not depend on the rank count) and updates <dir>/particles.xmf; with
  // -dem_contact_output also contacts_<index>.h5 and contacts.xmf (contact_output.h).
  PetscErrorCode writeParticles(const std::string &dir, PetscInt index, double time);
  // The particle outputs so far (a checkpoint saves and restores it: output.h), and what
  // each file holds (set by the first writeParticles).
  OutputSeries &outputSeries() { return output_series_; }
  const OutputSeries &outputSeries() const { return output_series_; }
  const XdmfParticles &outputLayout() const { return output_layout_; }
  // What each contacts file holds (contacts.xmf); null without -dem_contact_output.
  const XdmfContacts *contactLayout() const;
  const ParticleSet &particles() const { return set_; }
  // Particles in the box at the last list build (cached: no MPI).
  PetscInt particleCount() const { return particle_count_; }
  PetscInt localParticleCount() const { return set_.local; }
  // -dem_stiffness_scale s and the factor it lengthens the contact time (and the DEM step)
  // by: s^{-1/2} for linear springs, s^{-2/5} for Hertz.
  double stiffnessScale() const { return stiffness_scale_; }
  double contactTimeFactor() const { return contact_time_factor_; }
  // Neighbour-list builds in this run (the first at set-up or restart included) and the
  // mean skin they used, m.
  PetscInt listBuilds() const { return list_builds_; }
  // The kernel the particle-particle contact forces run in (-dem_pair_kernel): "batched", or
  // "scalar" when asked for or when a model the batched kernel lacks is on.
  const char *pairKernel() const { return batchedPairs() ? "batched" : "scalar"; }
  // Liquid bridges between the particles (-dem_cohesion liquid_bridge), and whether the
  // particles carry the liquid (-dem_liquid_content) rather than each bridge a fixed volume.
  bool hasBridges() const { return bridge_ != nullptr; }
  bool hasLiquid() const { return liquid_field_ >= 0; }
  // Agglomerates in the output and monitor (-dem_agglomerates; on by default with cohesion).
  bool hasAgglomerates() const { return agglomerates_; }
  bool hasStress() const { return stress_; }
  // Frozen mechanics (-dem_freeze_mechanics_at, dem_frozen.cpp): whether it was asked for,
  // whether the bed is frozen now, and the last implicit conduction solve's KSP iterations.
  bool freezesMechanics() const { return freeze_at_ >= 0; }
  bool mechanicsFrozen() const { return frozen_; }
  PetscInt conductionIterations() const;
  // The coarse-graining factor l of particle p (owned or ghost): it stands for l³ original
  // particles of diameter 2 r_p / l (-dem_coarse_grain); 1 without.
  double coarseGrain(PetscInt p) const { return materials_[(size_t)set_.species[(size_t)p]].coarse_grain; }
  bool coarseGrained() const { return coarse_grained_; }
  int dimension() const { return dim_; }
  double shearRate() const { return shear_rate_; }
  // The agglomerates at the last force evaluation (agglomerates.cpp); collective.
  PetscErrorCode findAgglomerates(Agglomerates *result);
  double meanSkin() const { return list_builds_ > 0 ? skin_sum_ / (double)list_builds_ : skin_; }
  // Bytes the particle data hold on this rank (core/memory.h): the store's swarm, the
  // working set with its ghosts, the neighbour list, contact candidates and histories, the
  // force loop's records, the heat arrays and the springs the contact output keeps.
  std::size_t memoryBytes() const;
  // Checkpoint/restart (core/checkpoint.h), group /dem: every particle with its contact
  // history and the positions of the last list build, in each rank's order, so that the
  // same ranks rebuild the same lists and continue bit-for-bit (another rank count
  // redistributes the particles and rebuilds the lists from the current positions).
  // readCheckpoint follows a setUp with the same options and replaces its particles.
  PetscErrorCode writeCheckpoint(CheckpointWriter &file);
  // continue_series: the output series (particles.xmf) goes on from the saved one.
  PetscErrorCode readCheckpoint(CheckpointReader &file, bool continue_series);
  const std::array<double, 3> &gravity() const { return gravity_; }
  // The vertical: the axis of gravity's largest component (y without gravity), and whether
  // "up" (against gravity) is towards its high end.
  int verticalAxis() const {
    int axis = 1;
    double strongest = 0;
    for (int a = 0; a < dim_; ++a)
      if (std::fabs(gravity_[(size_t)a]) > strongest) strongest = std::fabs(gravity_[(size_t)a]), axis = a;
    return axis;
  }
  bool upIsHigh() const { return gravity_[(size_t)verticalAxis()] <= 0; }
  // A bed forms under gravity: then the monitor has its heights (bed_height.h), along the
  // vertical from the box's low face: the highest particle top and the height below which 99 %
  // of the solid volume lies. Collective.
  bool hasBed() const { return gravity_[0] != 0 || gravity_[1] != 0 || (dim_ == 3 && gravity_[2] != 0); }
  PetscErrorCode bedHeights(double *top, double *height_99) const {
    return dem::bedHeights(comm_, set_, verticalAxis(), box_.lo[verticalAxis()], 0.99, top, height_99);
  }

private:
  using WallCandidate = dem::WallCandidate;
  using CandidateHistory = dem::CandidateHistory;

  PetscErrorCode step(PetscReal dt); // advance() under the DEM stage
  PetscErrorCode readParameters(OptionRegistry &options);
  // -dem_heat_capacity (per species), -dem_initial_temperature and the conduction options
  // of a scene with heat (dem_heat.cpp), before the decomposition: the gas conduction's reach
  // widens the lists and ghosts.
  PetscErrorCode readThermalParameters(OptionRegistry &options, const DemEmbedding &embedding,
                                       std::vector<NewParticle> *particles);
  // Their parts: the walls' temperatures, the gas between the particles, rough spots.
  PetscErrorCode readWallTemperatures(OptionRegistry &options, bool with_gas);
  // Walls `walls` (indices in wallNames()' order) conduct at `temperature` (K) as the wall `name`
  // of their own (its heat in the monitor's wall_heat_<name>).
  void holdWalls(const std::string &name, const std::vector<size_t> &walls, double temperature);
  PetscErrorCode readGasConduction(OptionRegistry &options, const DemEmbedding &embedding);
  PetscErrorCode readRoughSpots(OptionRegistry &options);
  // The largest gap (m) the neighbour lists and ghosts reach across beyond the skin: the
  // cohesion's or bridges' range, or the gas conduction's; and the same for the walls.
  double listRange() const { return std::max({cohesion_range_, adhesionRange(), gas_range_}); }
  double wallListRange() const { return std::max({wall_cohesion_range_, adhesionRange(), gas_range_}); }
  // The largest gap (m) across which an adhesive normal law holds a touched contact, over
  // the species' pair and wall moduli at the largest radius (0 for other laws).
  double adhesionRange() const;
  // The initial particles as every rank sees them.
  PetscErrorCode makeParticles(OptionRegistry &options, std::vector<NewParticle> *particles);
  PetscErrorCode createDecomposition(OptionRegistry &options, const DemEmbedding &embedding);
  // Wraps periodic positions, migrates, orders the owned particles by cell, rebuilds the
  // ghosts and the neighbour list: the contact histories into the slots, migrateAndSort(),
  // buildLists().
  // `dt` the step being taken (0 before the first), from which the skin is chosen.
  PetscErrorCode rebuild(double dt);
  // The skin of the next build: -dem_skin if given, else from the fastest particle's speed
  // and `dt`, within [skin_min_, skin_max_]; the same on every rank.
  PetscErrorCode chooseSkin(double dt);
  // The largest adaptive skin the decomposition's blocks allow, and the ghost width with it.
  void fitSkinRange();
  // Refuses a fixed -dem_skin wider than the largest particle (r_max: its radius).
  PetscErrorCode checkSkin(double r_max) const;
  // The owned particles (with their history slots) wrapped, migrated and sorted by cell.
  PetscErrorCode migrateAndSort();
  // The owned particles of all ranks (collective).
  PetscErrorCode countParticles(PetscInt *count);
  // Ghosts, neighbour list and wall candidates from the current positions, the candidates'
  // history from the slots; the positions become the reference of the next build.
  PetscErrorCode buildLists();
  // The displacement since the build that triggers the next one (squared; negative when the
  // Lees-Edwards images have slid by the whole skin: rebuild now).
  double rebuildLimit2() const;
  // True on every rank when some particle (`mine`: one of this rank's) moved more than half
  // the skin since the build.
  PetscErrorCode rebuildNeeded(bool mine, bool *needed);
  // stableTimeStep's parts (dem_time_step.cpp). The particles' extremes over all ranks, from
  // one reduction: per species the smallest radius and mass (infinite: no particle of it),
  // the fastest speed, whether a velocity is NaN, the largest conduction rate Σ H / C (1/s)
  // and the deepest overlap of the last force evaluation (/ the smaller radius).
  struct StepExtremes {
    std::vector<double> radius, mass; // m, kg: [species]
    double fastest = 0;               // m/s
    bool nan_seen = false;
    double conduction_rate = 0;
    double deepest_overlap = 0;
  };
  PetscErrorCode reduceStepExtremes(StepExtremes *extremes) const;
  // NaN and the message when an overlap of more than twice the smaller radius shows the run
  // has diverged; false otherwise.
  bool overlapDiverged(double overlap_max, PetscReal *dt, std::string *limit) const;
  // The shortest contact time (s) of the smallest, lightest particles of each pair of species
  // closing at `speed`, and of each species against a wall at `wall_speed`; infinite without
  // particles.
  double shortestContactTime(const StepExtremes &extremes, double speed, double wall_speed) const;
  // Each limit: the step from the contact time (set), or the lubrication's or conduction's
  // when shorter than *dt, with the message naming it.
  void limitByContactTime(double contact_time, double speed, PetscReal *dt, std::string *limit) const;
  void limitByLubrication(const StepExtremes &extremes, double speed, PetscReal *dt, std::string *limit) const;
  void limitByConduction(double conduction_rate, PetscReal *dt, std::string *limit) const;
  // Half a step's kick of v and ω of the owned particles from the forces and the external
  // forcing (see step()); with kDrift, then x += dt v, returning whether one of them has
  // moved farther than sqrt(limit2) from its position at the build (NaN counts as farther).
  template <bool kDrift> bool kick(double dt, double limit2);
  // Forces and torques at the current positions, ghost contributions returned to their
  // owners; `dt` advances the tangential springs (0 for a first evaluation).
  PetscErrorCode computeForces(double dt);
  // hot_ from the particle set (owned and ghosts): what the pair loops read; with
  // zero_accumulators also acc_ sized and zeroed, in the same pass (a force evaluation's).
  void loadHotRecords(bool zero_accumulators = false);
  // Its kernel: n records of kHot from the particle arrays, and n of kAcc zeroed if acc.
  static void packHotRecords(size_t n, const PetscReal *__restrict x, const PetscReal *__restrict v,
                             const PetscReal *__restrict w, const PetscReal *__restrict r,
                             const PetscReal *__restrict m, const PetscInt64 *__restrict id,
                             const PetscInt *__restrict species, double *__restrict hot,
                             double *__restrict acc);
  // Calls visit(i, j, q, normal from i to j, overlap) for each listed pair in contact or, with
  // range > 0, with a surface gap below range (overlap <= 0 then); each once, q its index in
  // the neighbour list; and miss(i, j, q) for each listed pair beyond.
  template <class Visit, class Miss> void forEachPairContact(Visit &&visit, Miss &&miss, double range = 0);
  // Calls visit(c, p, normal from the wall to p, overlap) for each candidate c of `walls`
  // (particle p near wall w) in contact or within range of it (overlap <= 0), miss(c) for
  // the others.
  template <class Shape, class Visit, class Miss>
  void forEachWallContact(const std::vector<Shape> &walls, const std::vector<WallCandidate> &candidates,
                          Visit &&visit, Miss &&miss, double range = 0);
  // The same for the triangles of the mesh walls (their candidates in runs per particle):
  // one contact per touching point (triangle_wall.h), and before the visits, for each kept
  // contact c and each dropped or missed candidate d of the same particle and mesh,
  // handover(d, c) until it returns true (a contact that crossed onto another triangle keeps
  // its history).
  template <class Visit, class Miss, class Handover>
  void forEachTriangleContact(const std::vector<WallCandidate> &candidates, Visit &&visit, Miss &&miss,
                              Handover &&handover, double range = 0);
  template <class Visit, class Miss>
  void forEachWallContact(const std::vector<TriangleWall> &, const std::vector<WallCandidate> &candidates,
                          Visit &&visit, Miss &&miss, double range = 0) {
    forEachTriangleContact(candidates, visit, miss, [](size_t, size_t) { return false; }, range);
  }
  template <class NormalLaw> void pairForces(const NormalLaw &law, double dt);
  // A contact of particle p with a triangle of `mesh` changed p's force from `before` to
  // `after` over dt: the mesh's impulse and angular impulse take the reaction.
  void addMeshImpulse(int mesh, PetscInt p, const double n[3], double overlap, const double before[3],
                      const double after[3], double dt);
  // pairForces for the common models: normal law and (optionally) the tangential spring,
  // no cohesion, bridges, rolling resistance or stress. The list is taken in blocks: the
  // distance test of a block and the forces of its contacts each in one loop that
  // vectorizes (issue 3), then the forces added to the particles in list order, each row's
  // particle summed in registers. The physics of pairForces, the same forces to round-off
  // (the sums run in another order, the multiply-adds fused in other places).
  struct ContactBatch;                      // dem_solver.cpp
  // R*, m* and the pair moduli of the hot records at offsets a and b (of kHot reals each).
  template <class Index>
  static ContactPair recordPair(const double *hot, Index a, Index b, PetscInt species, const double *young,
                                const double *shear);
  // Whether pairForces runs batchedPairForces: asked for, and no model it lacks. It keeps
  // only the tangential spring in a contact's history, and indexes the records with int
  // (what vectorizes), so up to 134 million particles and ghosts on a rank.
  bool batchedPairs() const {
    return batched_pairs_ && !cohesion_ && !bridge_ && !rolling_ && !stress_ &&
           history_width_ == (tangential_ ? batchedTangentialState(*tangential_) : 0) &&
           (size_t)set_.total() * kHot < (size_t)std::numeric_limits<int>::max();
  }
  // `Friction` the tangential model (one of TangentialModel's), or NoFriction.
  struct NoFriction {
    static constexpr int fixed_state = 0;
  };
  template <class NormalLaw, class Friction>
  void batchedPairForces(const NormalLaw &law, const Friction &friction, double dt);
  template <class NormalLaw, class Friction>
  void flushContactBatch(const NormalLaw &law, const Friction &friction, ContactBatch &batch, double dt);
  // -dem_contact_tangential and its parameters (dem_friction.cpp), for the normal law named
  // `normal` (its `traits`): tangential_ and tangential_speedup_. After contact_ is made.
  PetscErrorCode readTangential(OptionRegistry &options, const std::string &normal, const NormalModelTraits &traits);
  // -dem_cohesion and its models' options, the scaling rules and the liquid bridge's
  // (dem_cohesion_rolling.cpp): cohesion_, its reach and friction_restore_; `name` the choice.
  // After contact_ is made; `uniform_grain`: one -dem_coarse_grain factor for all species.
  PetscErrorCode readCohesion(OptionRegistry &options, bool uniform_grain, std::string *name);
  // -dem_contact_rolling and its model's options (dem_cohesion_rolling.cpp): rolling_.
  PetscErrorCode readRolling(OptionRegistry &options);
  // Liquid bridges (dem_bridges.cpp). -dem_cohesion liquid_bridge's options; `attraction_scale`
  // the -dem_cohesion_scaling factor on the capillary force.
  PetscErrorCode readLiquidBridge(OptionRegistry &options, double attraction_scale);
  // Once the particles' radii are known: refuses bridges beyond the pendular state, sets
  // the largest bridge and the reach of the lists (cohesion_range_).
  PetscErrorCode setBridgeLimits(double r_min, double r_max);
  // Pair q (i, j; unit normal from i to j) in contact: forms its bridge if it has none and
  // there is liquid, applies the bridge's tangential and rotational lubrication, and returns
  // its normal force (lubrication - capillary; repulsive positive) for the caller to apply.
  double bridgeInContact(PetscInt i, PetscInt j, size_t q, const double normal[3], double overlap, double approach);
  // Pair q at a gap (overlap <= 0) within the lists' reach: applies the forces of its bridge
  // and returns true, or ruptures a bridge stretched past s_c (or none) and returns false.
  bool bridgeAcrossGap(PetscInt i, PetscInt j, size_t q, const double normal[3], double overlap);
  // Pair q's bridge, if any, breaks: its liquid back to i and j. The caller releases the history.
  void ruptureBridge(PetscInt i, PetscInt j, size_t q);
  // The bridge's tangential and rotational lubrication on i and j at lubrication gap s.
  void lubricateShear(PetscInt i, PetscInt j, const double normal[3], double overlap, double r_eff, double s);
  PetscErrorCode bridgeDiagnostics(DemDiagnostics *d);
  // This rank's Σ m c c (9, the kinetic part) then the virial (9), at the current state.
  void stressSums(double sums[18]) const;
  // The edges of the contact graph at the last force evaluation, pairs of local indices
  // (owned, then ghosts): the listed pairs in contact and those joined by a liquid bridge.
  void contactGraphEdges(std::vector<PetscInt> *edges);
  template <class NormalLaw, class Shape>
  void wallForces(const NormalLaw &law, const std::vector<Shape> &walls, const std::vector<WallCandidate> &candidates,
                  CandidateHistory *history, double dt);
  // A wall contact in force (particle p, unit normal n from the wall to p, overlap > 0):
  // its pair (R* = r, m* = m, the wall moduli), the wall's velocity at the contact point and
  // angular velocity (0 for a wall at rest), the net normal force on p along n (repulsive
  // positive, the attraction of cohesion taken off) and the normal force friction sees.
  struct WallContact {
    ContactPair pair;
    double motion[6] = {0, 0, 0, 0, 0, 0};
    double f_net = 0, f_friction = 0;
  };
  template <class NormalLaw, class Shape>
  WallContact wallContact(const NormalLaw &law, const Shape &wall, PetscInt p, const double n[3], double overlap) const;
  // The tangential (friction) force on body o (a particle index, or -1 for a wall) of its contact
  // with p, as frictionForces takes it: `state` the contact's spring (advanced in place),
  // the rest as there; also n × f_o (detail::contactFriction); returns whether it slides.
  bool tangentialForce(const ContactPair &pair, PetscInt p, PetscInt o, double *state, const double n[3],
                       double overlap, double rp, double ro, double f_n, double dt, const double *wall_motion,
                       double f_o[3], double n_x_f[3]) const;
  // Friction and rolling of one contact: particle p (owned, the history keeper) and body o
  // (a particle index, or -1 for a wall), unit normal n from p to o, lever arms rp and ro to
  // the contact point, normal force f_n, `state` the contact's history (null without).
  // Adds the forces and torques to both bodies.
  // `wall_motion` (o = -1 only): the wall's velocity at the contact point (3) and its angular
  // velocity (3); null for a wall at rest.
  template <class NormalLaw>
  void frictionForces(const NormalLaw &law, const ContactPair &pair, PetscInt p, PetscInt o, double *state,
                      const double n[3], double overlap, double rp, double ro, double f_n, double dt,
                      const double *wall_motion = nullptr);
  // The particles near each wall (within the skin), for the wall loops between builds.
  void findWallCandidates();
  // Refuses initial particles that overlap a wall by more than `tolerance` of their radius, or
  // start inside a mesh body (dem_seed_walls.cpp).
  PetscErrorCode checkSeedsClearOfWalls(const std::vector<ParticleSeed> &seeds, double tolerance, double r_max);
  void moveBodyWalls(double time);  // moving bodies' walls to where they are at `time` (dem_bodies.cpp)
  void placeBodyWall(const BodyWall &b, const std::array<double, 3> &shift, const std::array<double, 3> &velocity);
  bool bodyWallsMovedFar() const;   // has one moved half the skin since the last build?
  PetscErrorCode readWalls(OptionRegistry &options);
  // Elastic energy of the normal springs of all contacts, J (the tangential springs not
  // included).
  PetscErrorCode elasticEnergy(double *energy);
  // Each owned particle's contacts in force (overlaps with particles and walls) at the
  // current positions, from the lists (the coordination number of the output). Counted
  // here, not in the force loop, so that it is right after a restart too, whose forces come
  // from the checkpoint without a force evaluation.
  PetscErrorCode contactCounts(std::vector<PetscReal> *counts);
  // Before a build: the history of every contact in force to its keeper (ParticleSet's
  // history entries; an error naming -dem_history_slots if a particle has more contacts than
  // slots). After a build: that history into the new candidates' arrays, and the entries freed.
  PetscErrorCode storeHistories();
  void loadHistories();
  // Calls f(keeper, key, candidate's history) for every candidate of every list; the key
  // is the partner's id, or -(w+1) for wall w (planes, then boxes).
  template <class F> void forEachCandidateHistory(F &&f);
  // f(walls, candidates, history, first, list) for each kind of wall in the order of the walls'
  // indices (planes, boxes, cylinders, spheres, triangles): `first` the index of its first
  // wall, `list` its number in the contact output (1-5; 0 is the pairs').
  template <class F> void forEachWallKind(F &&f) {
    size_t first = 0;
    f(planes_, plane_candidates_, plane_history_, first, 1);
    f(boxes_, box_candidates_, box_history_, first += planes_.size(), 2);
    f(cylinders_, cylinder_candidates_, cylinder_history_, first += boxes_.size(), 3);
    f(spheres_, sphere_candidates_, sphere_history_, first += cylinders_.size(), 4);
    f(meshes_.triangles(), triangle_candidates_, triangle_history_, first += spheres_.size(), 5);
  }
  void sortByCell();
  // Heat conducted through the particle-particle contacts (and the gas between near
  // particles) over a step of dt, explicitly from the temperatures at its start (each pair's
  // Q once, +Q to one partner and -Q to the other, across ranks through the ghosts: the
  // particles' enthalpy is conserved to round-off), and between the particles and the walls
  // that have a temperature (dem_heat.cpp).
  PetscErrorCode conductHeat(double dt);
  // Frozen mechanics (dem_frozen.cpp): the options (after the walls and the heat), whether the
  // freeze is due at `time`, the freeze itself (the conductance network from one pass of the
  // conduction loops), a heat step of the frozen bed and its step limit, the refusal of a bed
  // the gas would fluidize, and the state a checkpoint keeps and a particle output names.
  PetscErrorCode readFrozenMechanics(OptionRegistry &options, const DemEmbedding &embedding);
  bool freezeDue(double time) const;
  PetscErrorCode freezeMechanics(double time);
  PetscErrorCode frozenStep(double dt);
  PetscErrorCode frozenTimeStep(PetscReal *dt, std::string *limit);
  PetscErrorCode checkNotFluidized();
  static constexpr double kFluidizedShare = 0.9; // of the weight the gas may carry
  PetscErrorCode writeFrozenState(CheckpointWriter &file);
  PetscErrorCode readFrozenState(CheckpointReader &file, bool *frozen);
  PetscErrorCode writeFrozenAttributes(PetscViewer viewer) const;
  // Its loops, with the contact law resolved: adds each pair's and wall contact's H (W/K)
  // and Q (W) to conductance_sum_ and heat_rate_.
  template <class NormalLaw> void conductPairs(const NormalLaw &law);
  template <class NormalLaw, class Shape>
  void conductWalls(const NormalLaw &law, const std::vector<Shape> &walls, const std::vector<WallCandidate> &candidates,
                    size_t first_wall, double dt);
  // Positions on periodic axes that left the box, back into it (n particles, 3 reals each);
  // with Lees-Edwards shear also their x and, if given, their velocity's x across the y faces.
  void wrapPeriodic(PetscReal *position, PetscInt n, PetscReal *velocity = nullptr) const;
  // Lees-Edwards: the images' velocity jump γ̇ L_y, their x offset now (wrapped into [0, L_x))
  // and how far they have slid since the last build.
  double shearVelocity() const { return shear_rate_ * (box_.hi[1] - box_.lo[1]); }
  double shearOffset() const {
    const double length = box_.hi[0] - box_.lo[0], x = std::fmod(shear_offset_, length);
    return x < 0 ? x + length : x;
  }
  double shearDrift() const { return shear_offset_ - shear_offset_at_build_; }

  MPI_Comm comm_ = MPI_COMM_NULL;
  int dim_ = 3;
  SearchBox box_;
  std::vector<Material> materials_; // one per species
  PairModuli moduli_{};
  std::unique_ptr<NormalContact> contact_;
  std::unique_ptr<TangentialModel> tangential_;                // null: frictionless
  // The same law with the walls' Coulomb coefficient (-dem_wall_friction); null with tangential_.
  std::unique_ptr<TangentialModel> wall_tangential_;
  // How much faster than the linear normal spring the stuck tangential spring oscillates,
  // at least 1 (sqrt(3.5 k_t/k_n) for -dem_contact_tangential linear): the step is cut by it.
  double tangential_speedup_ = 1.0;
  std::optional<Cohesion> cohesion_;                            // none: no pair attraction
  double stiffness_scale_ = 1.0, contact_time_factor_ = 1.0;    // -dem_stiffness_scale s, t_c(s)/t_c(1)
  double cohesion_range_ = 0; // m: the largest gap a cohesion model or a liquid bridge acts across (0: contacts only)
  double wall_cohesion_range_ = 0; // m: the same for walls (liquid bridges do not wet the walls)
  // 1/λ - 1 for a rescaled attraction (-dem_cohesion_friction original), 0 otherwise: the
  // friction and rolling resistance of a contact see f + friction_restore_ F_R.
  double friction_restore_ = 0;
  std::unique_ptr<LiquidBridge> bridge_;       // null: no liquid bridges
  std::unique_ptr<Lubrication> lubrication_;   // null: bridges without viscous forces
  BridgeVolumeRule bridge_volume_{};
  double liquid_content_ = 0; // -dem_liquid_content: initial liquid per solid volume
  PetscInt bridge_offset_ = 0; // where a contact's bridge volume (1 real) sits in its history
  int liquid_field_ = -1;      // index into set_.scalars of the particles' liquid (m³), -1: none
  bool agglomerates_ = false;  // -dem_agglomerates
  bool coarse_grained_ = false; // some species has l != 1
  double coarse_grain_ = 1;     // l of the first species (of all, where the models need one l)
  double torque_exponent_ = 3;  // -dem_coarse_grain_torque_exponent p
  std::vector<double> torque_factor_; // per species l^(p - 3): on the contact torques
  double shear_rate_ = 0;      // -dem_shear_rate γ̇, 1/s (0: no Lees-Edwards shear)
  double shear_offset_ = 0;    // m: Σ γ̇ L_y Δt, the upper images' x displacement (not wrapped)
  double shear_offset_at_build_ = 0; // m: shear_offset_ at the last list build
  bool stress_ = false;              // -dem_stress
  bool batched_pairs_ = true;        // -dem_pair_kernel batched
  std::unique_ptr<ContactBatch> contact_batch_; // batchedPairForces' scratch, made at first use
  // Σ over this rank's pairs of the last force evaluation of d n_α f_β (f on the partner
  // along n; compressive positive), row-major 3 x 3, J.
  double virial_[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  // Σ dt (Σ m c c, virial) over the steps since the last report, and Σ dt (this rank's).
  double stress_sum_[18] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  double stress_time_ = 0;
  std::vector<double> ghosted_liquid_; // owned then ghosts, at the start of a force evaluation
  std::optional<RollingModel> rolling_; // none: no rolling resistance
  PetscInt history_slots_ = 12;
  PetscInt history_width_ = 0;  // reals of state per contact: tangential spring, rolling spring
  PetscInt rolling_offset_ = 0; // where the rolling spring starts in a slot's state
  std::array<double, 3> gravity_ = {0, -9.81, 0};
  // The skin of the current list (skin_), the -dem_skin value (0: adaptive) and the range
  // the adaptive skin keeps to; r_max_ the largest particle radius.
  double skin_ = 0, skin_fixed_ = 0, skin_min_ = 0, skin_max_ = 0, r_max_ = 0;
  PetscInt list_builds_ = 0;
  double skin_sum_ = 0;
  double dt_fraction_ = contact_time_fraction, impact_speed_ = 1.0;
  bool hold_ = false; // -dem_hold_particles: a fixed bed, nothing moves
  std::vector<PlaneWall> planes_; // box faces, then -dem_wall_planes
  std::vector<BoxWall> boxes_;
  std::vector<CylinderWall> cylinders_;
  std::vector<SphereWall> spheres_; // -body<N>_shape sphere only
  std::vector<BodyWall> body_walls_; // those of them that are -body<N>_* bodies
  MeshWalls meshes_;                 // -dem_wall_mesh<N>_*: triangles, after the cylinders
  size_t box_faces_ = 0; // planes_ that are faces of the box
  ParticleStore store_;
  ParticleSet set_; // owned particles, then ghosts
  std::unique_ptr<Decomposition> decomposition_;
  GhostExchange halo_;
  double ghost_width_ = 0;
  NeighborList neighbors_;
  std::vector<WallCandidate> plane_candidates_, box_candidates_, cylinder_candidates_, sphere_candidates_,
      triangle_candidates_;
  CandidateHistory pair_history_, plane_history_, box_history_, cylinder_history_, sphere_history_, triangle_history_;
  // What the contact loops read of each particle (owned and ghost), one record per
  // particle, and what they add to it: copied in and out once per force evaluation.
  // The distance test reads x and R only: they fill the first half of the first cache line
  // (the contact's forces read the second too: spin, id, species).
  static constexpr size_t kHot = 16, kHotX = 0, kHotR = 3, kHotV = 4, kHotM = 7, kHotW = 8, kHotId = 11,
                          kHotSpecies = 12;
  // kAccLiquid: the liquid (m³) a particle gives to new bridges (negative) and gets back
  // from broken ones, returned from ghosts to owners with the forces. Slot 6 is free (the
  // record is one cache line); the output's contact counts come from contactCounts().
  static constexpr size_t kAcc = 8, kAccF = 0, kAccT = 3, kAccLiquid = 7;
  CacheAlignedVector<double> hot_, acc_; // records on cache-line boundaries
  std::vector<PetscReal> reference_positions_; // owned particles at the last build
  PetscInt particle_count_ = 0;                 // all ranks' particles at the last build
  bool forces_current_ = false;
  // Per force evaluation: contacts found, largest relative overlap.
  PetscInt contacts_ = 0;
  double max_overlap_ = 0;
  double wall_impulse_[3] = {0, 0, 0}; // owned contacts of this rank, N s (diagnostics() sums)
  bool external_forcing_ = false;      // the embedding scene forces the particles (DemEmbedding)
  int temperature_field_ = -1, moisture_field_ = -1; // indices into set_.scalars (-1: none)
  std::vector<std::string> scalar_fields_;           // their names, in that order
  std::unique_ptr<BatchelorOBrien> conduction_; // null: no contact conduction
  PairModuli real_moduli_{};                    // E* of the real materials (conduction)
  double wall_young_ = 0, wall_poisson_ = 0.3;  // -dem_wall_young (0: rigid), -dem_wall_poisson
  bool wall_conduction_ = false;                // some wall has a temperature
  double wall_conductivity_ = 16.0;             // W/(m K)
  // K, per wall in the order of wallNames() (planes, boxes, cylinders, triangles); NaN: it does not conduct.
  std::vector<double> wall_temperature_;
  double wall_heat_ = 0;                        // J into this rank's particles from the walls
  // -dem_wall_temperatures: their names, wall indices (a mesh's are its triangles') and the
  // heat each has given this rank's particles (J); per wall, which of them it is (-1: none).
  std::vector<std::string> own_wall_names_;
  std::vector<std::vector<size_t>> own_walls_;
  std::vector<double> own_wall_heat_;
  std::vector<int> own_wall_of_;
  WallSet wall_set_;          // the walls the thermal patches name
  WallPatches wall_patches_;  // -heat_patch<N>_* on the particles' walls
  double heat_time_ = 0;      // s: the start of the step being taken (the patches' T(t), q(t), moving bodies)
  int conductive_rate_field_ = -1, convective_rate_field_ = -1; // indices into set_.scalars (-1: none)
  std::unique_ptr<GasLens> gas_lens_; // null: the gas between the particles does not conduct
  double gas_conductivity_ = 0;       // k_g, W/(m K)
  double gas_range_ = 0;              // m: the largest gap the gas conducts across (0: none)
  // -dem_conduction_spot rough: the surfaces of each pair of species [a * species + b] and of
  // each species against a wall [a]; empty: smooth spots.
  std::vector<SurfaceTexture> texture_pp_, texture_pw_;
  std::vector<double> ghosted_temperature_, heat_rate_, conductance_sum_; // owned then ghosts: K, W, W/K
  // Set while the conduction loops hand each conductance to a network (freezeMechanics).
  ConductanceNetwork *conductance_sink_ = nullptr;
  double freeze_at_ = -1;     // -dem_freeze_mechanics_at, s (< 0: never)
  bool frozen_ = false;
  double frozen_at_ = 0;      // s: when the bed was frozen
  double conduction_dt_ = 0;  // -dem_conduction_dt, s
  std::unique_ptr<FrozenConduction> frozen_conduction_;
  double conduction_rate_ = 0; // largest Σ H / C of this rank's particles at the last step, 1/s
  PetscLogStage log_stage_ = -1; // "DEM" in -log_view
  OutputSeries output_series_;
  XdmfParticles output_layout_;

  // Per-contact output (-dem_contact_output; contact_output.cpp): null when off, so that it
  // costs the force loop nothing. Otherwise each force evaluation keeps the contact springs
  // it starts from, and an output recomputes its contacts from them and the records.
  std::unique_ptr<ContactOutput> contact_output_;
  PetscErrorCode readContactOutput(OptionRegistry &options);
  void keepContactInputs(double dt);
  template <class NormalLaw> void recordContacts(const NormalLaw &law, std::vector<ContactRecord> *records);
  template <class NormalLaw, class Shape>
  void recordWallContacts(const NormalLaw &law, const std::vector<Shape> &walls,
                          const std::vector<WallCandidate> &candidates, int list, PetscInt first_wall,
                          std::vector<ContactRecord> *records);
  // contacts_<index>.h5 of the last force evaluation, named in `entry` (nothing if this run
  // has not evaluated the forces since a restart).
  PetscErrorCode writeContacts(const std::string &dir, PetscInt index, double time, OutputEntry *entry);
  // One line per wall, "index: what it is", in the order of the walls' indices.
  std::string wallNames() const;
};

} // namespace tsunagi::dem
