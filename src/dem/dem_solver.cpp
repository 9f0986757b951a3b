// DemSolver's set-up (the block decomposition and setUp) and the velocity-Verlet step.
// The force evaluation is in dem_pairs.cpp, the lists and histories in dem_lists.cpp, the
// step limit in dem_time_step.cpp, the diagnostics and particle output in
// dem_diagnostics.cpp.
#include "dem/dem_solver.h"
#include "dem/contact_output.h"

#include "core/log_stage.h"
#include "core/memory.h"

#include <algorithm>
#include <cmath>

namespace tsunagi::dem {

PetscErrorCode DemSolver::createDecomposition(OptionRegistry &options, const DemEmbedding &embedding) {
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm_, &size));
  PetscCheck(shear_rate_ == 0 || (embedding.ranges[0].empty() && !embedding.external_force), comm_, PETSC_ERR_SUP,
             "-dem_shear_rate: Lees-Edwards shear is for particle-only scenes; the gas has no sliding images");
  if (!embedding.ranges[0].empty()) {
    // The blocks of the gas grid: each must still be at least the ghost width wide.
    for (int a = 0; a < dim_; ++a) {
      PetscInt total = 0, smallest = PETSC_MAX_INT;
      for (PetscInt cells : embedding.ranges[a]) total += cells, smallest = std::min(smallest, cells);
      const double width = (box_.hi[a] - box_.lo[a]) * (double)smallest / (double)total;
      const bool cut = embedding.ranges[a].size() > 1 || box_.periodic[a];
      PetscCheck(!cut || width >= ghost_width_, comm_, PETSC_ERR_USER_INPUT,
                 "The gas grid gives a rank a block %.4g m wide along %c, less than the particles' ghost width "
                 "d_max + skin = %.4g m: use fewer ranks along %c (-fluid_processors) or a larger box",
                 width, 'x' + a, ghost_width_, 'x' + a);
    }
    decomposition_ = std::make_unique<Decomposition>(
        dim_, std::array<double, 3>{box_.lo[0], box_.lo[1], box_.lo[2]},
        std::array<double, 3>{box_.hi[0], box_.hi[1], box_.hi[2]}, embedding.ranges);
    fitSkinRange();
    PetscFunctionReturn(0);
  }
  std::vector<PetscInt> requested;
  PetscCall(options.getIntArray("-dem_processors", {}, "MPI ranks along x,y,z (default: fewest cut faces)", 3, 3,
                                &requested, Bound::positive()));
  BlockLayoutRequest request;
  request.dim = dim_;
  request.ranks = size;
  for (int a = 0; a < 3; ++a) {
    request.length[a] = box_.hi[a] - box_.lo[a];
    request.periodic[a] = box_.periodic[a];
    request.gravity[a] = gravity_[a];
    if (requested.size() == 3) request.requested[a] = (int)requested[a];
  }
  request.ghost_width = ghost_width_;
  request.uncut[0] = shear_rate_ != 0;
  std::array<int, 3> blocks;
  std::string message;
  PetscCheck(chooseBlocks(request, &blocks, &message), comm_, PETSC_ERR_USER_INPUT, "%s", message.c_str());
  std::array<std::vector<PetscInt>, 3> ranges;
  for (int a = 0; a < 3; ++a) ranges[a].assign((size_t)blocks[a], 1); // equal blocks
  decomposition_ = std::make_unique<Decomposition>(
      dim_, std::array<double, 3>{box_.lo[0], box_.lo[1], box_.lo[2]},
      std::array<double, 3>{box_.hi[0], box_.hi[1], box_.hi[2]}, ranges);
  fitSkinRange();
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::setUp(MPI_Comm comm, OptionRegistry &options, const DemEmbedding &embedding) {
  PetscFunctionBeginUser;
  comm_ = comm;
  PetscCall(logStage("DEM", &log_stage_));
  PetscCall(readParameters(options));
  PetscCall(readWalls(options));
  PetscCall(readContactOutput(options));
  std::vector<NewParticle> particles;
  PetscCall(makeParticles(options, &particles));
  if (stress_) { // the virial over the pairs is the whole contact stress only without walls
    for (int a = 0; a < dim_; ++a)
      PetscCheck(box_.periodic[a], comm_, PETSC_ERR_SUP,
                 "-dem_stress needs a fully periodic box (-dem_periodic x,y%s): wall forces are not in the stress",
                 dim_ == 3 ? ",z" : "");
    PetscCheck(planes_.empty() && boxes_.empty() && cylinders_.empty() && spheres_.empty() && meshes_.empty(), comm_,
               PETSC_ERR_SUP,
               "-dem_stress: walls (-dem_wall_planes, -dem_wall_boxes, -dem_wall_cylinders, -dem_wall_mesh<N>_*) are "
               "not in the stress; "
               "leave them out");
  }
  if (shear_rate_ != 0) {
    PetscBool profile = PETSC_TRUE;
    PetscCall(options.getBool("-dem_shear_initial_profile", profile,
                              "start the particles with the shear flow's velocity rate (y - y_middle) added to x",
                              &profile));
    const double y_middle = 0.5 * (box_.lo[1] + box_.hi[1]);
    if (profile)
      for (NewParticle &p : particles) p.velocity[0] += shear_rate_ * (p.position[1] - y_middle);
  }
  external_forcing_ = embedding.external_force;
  PetscCheck(!embedding.mass || embedding.heat, comm_, PETSC_ERR_USER_INPUT,
             "Moist particles (-mass) need -heat: drying takes its latent heat from the particles");
  if (embedding.heat) {
    temperature_field_ = (int)scalar_fields_.size();
    scalar_fields_.push_back("temperature");
  }
  if (embedding.mass) {
    moisture_field_ = (int)scalar_fields_.size();
    scalar_fields_.push_back("moisture");
  }
  if (embedding.heat) PetscCall(readThermalParameters(options, embedding, &particles));
  for (const BodyWall &b : body_walls_)
    PetscCheck(embedding.heat || !b.spec.heated(), comm_, PETSC_ERR_USER_INPUT,
               "Body '%s' has a temperature (%s), which needs -heat", b.spec.name.c_str(),
               b.spec.option("temperature").c_str());
  PetscCall(readFrozenMechanics(options, embedding));
  // The gas conducts across gaps: the lists and ghosts reach that far (before the blocks are chosen).
  ghost_width_ = 2 * r_max_ + listRange() + skin_;
  PetscCall(createDecomposition(options, embedding));
  if (bridge_ && bridge_volume_.fromParticles()) { // the particles carry the bridges' liquid
    liquid_field_ = (int)scalar_fields_.size();
    scalar_fields_.push_back("liquid_volume");
    for (NewParticle &p : particles)
      p.scalars[(size_t)liquid_field_] = liquid_content_ * 4.0 / 3.0 * M_PI * p.radius * p.radius * p.radius;
  }
  PetscCall(store_.create(comm, dim_, history_width_ > 0 ? history_slots_ : 0, history_width_,
                          embedding.external_force, scalar_fields_));
  PetscCall(store_.add(particles, *decomposition_));
  PetscCall(store_.moveInto(&set_));
  PetscCall(rebuild(0.0));
  // The first forces now, so that a problem they reveal (too few history slots) stops the
  // run before it writes anything.
  PetscCall(computeForces(0.0));
  PetscCall(storeHistories());
  set_.releaseHistory(); // the candidates keep it
  forces_current_ = true;
  // The conductances too, for the first step's conduction limit (a held bed has no other).
  PetscCall(conductHeat(0.0));
  if (freezeDue(0.0)) PetscCall(freezeMechanics(0.0));
  PetscFunctionReturn(0);
}

namespace {
// The kernel of DemSolver::kick on plain arrays: restrict holds for function parameters
// (GCC 12 ignores it on the member's local pointers and then does not vectorize).
template <bool kDrift, bool kExternal>
long kickParticles(size_t n, double dt, double limit2, const PetscReal *__restrict m, const PetscReal *__restrict r,
                   const PetscReal *__restrict f, const PetscReal *__restrict t, const PetscReal *__restrict e,
                   PetscReal *__restrict v, PetscReal *__restrict w, PetscReal *__restrict x,
                   const PetscReal *__restrict x0) {
  const double h = 0.5 * dt;
  long farther = 0; // a count, not a flag: GCC vectorizes that reduction
  for (size_t p = 0; p < n; ++p) {
    if constexpr (kExternal) {
      const size_t k = kExternalWidth * p;
      const double beta = e[k + kExternalBeta], inverse = 1.0 / (m[p] + h * beta);
      for (int c = 0; c < 3; ++c)
        v[3 * p + c] =
            (m[p] * v[3 * p + c] + h * (f[3 * p + c] + e[k + kExternalF + c] + beta * e[k + kExternalU + c])) * inverse;
    } else {
      const double inverse = h / m[p];
      for (int c = 0; c < 3; ++c) v[3 * p + c] += inverse * f[3 * p + c];
    }
    const double inverse_inertia = 2.5 * h / (m[p] * r[p] * r[p]);
    for (int c = 0; c < 3; ++c) w[3 * p + c] += inverse_inertia * t[3 * p + c];
    if constexpr (kDrift) {
      double d2 = 0;
      for (int c = 0; c < 3; ++c) {
        x[3 * p + c] += dt * v[3 * p + c];
        const double d = x[3 * p + c] - x0[3 * p + c];
        d2 += d * d;
      }
      farther += (d2 <= limit2) ? 0 : 1; // NaN too: the build then fails loudly elsewhere, not here
    }
  }
  return farther;
}
} // namespace

template <bool kDrift> bool DemSolver::kick(double dt, double limit2) {
  // v' = (v + h (F_c + F + β u)/m) / (1 + h β/m) = (m v + h (F_c + F + β u)) / (m + h β),
  // h = Δt/2, and ω' = ω + h T / I with I = (2/5) m R²: two divisions per particle. With
  // kDrift, then x += Δt v' and the displacement test in the same pass: on a dilute bed (few
  // contacts) streaming the particle arrays is most of a step's cost, so each is read once.
  ParticleSet &a = set_;
  const size_t n = (size_t)a.local;
  const PetscReal *x0 = kDrift ? reference_positions_.data() : nullptr;
  const long farther =
      a.external_force.empty()
          ? kickParticles<kDrift, false>(n, dt, limit2, a.mass.data(), a.radius.data(), a.force.data(),
                                         a.torque.data(), nullptr, a.velocity.data(), a.angular_velocity.data(),
                                         a.position.data(), x0)
          : kickParticles<kDrift, true>(n, dt, limit2, a.mass.data(), a.radius.data(), a.force.data(),
                                        a.torque.data(), a.external_force.data(), a.velocity.data(),
                                        a.angular_velocity.data(), a.position.data(), x0);
  return kDrift && (limit2 < 0 || farther > 0);
}


PetscErrorCode DemSolver::advance(PetscReal time, PetscReal dt) {
  PetscFunctionBeginUser;
  heat_time_ = time;
  PetscCall(PetscLogStagePush(log_stage_));
  if (frozen_) PetscCall(frozenStep(dt));
  else PetscCall(step(dt));
  if (freezeDue(time + dt)) PetscCall(freezeMechanics(time + dt));
  PetscCall(PetscLogStagePop());
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::step(PetscReal dt) {
  PetscFunctionBeginUser;
  if (hold_) { // a fixed bed: no motion, no contact history to advance; its contacts conduct
    PetscCall(conductHeat(dt));
    PetscFunctionReturn(0);
  }
  if (!forces_current_) PetscCall(computeForces(0.0));
  // Half kick of v and ω, drift, new forces, half kick. The external forcing (set by an
  // embedding scene between steps) is added to the contact forces at the kicks, so that it
  // acts with its current value: F explicitly, the drag β (u - v) with the velocity at the
  // end of the half kick (backward Euler), stable for any h β/m (small particles in a dense
  // bed relax in far less than a step). Each kick reads the arrays anew: a list build in
  // between re-sorts the particles.
  shear_offset_ += dt * shearVelocity(); // the Lees-Edwards images slide with the drift
  bool moved_far = kick<true>(dt, rebuildLimit2());
  if (!body_walls_.empty()) { // the walls of moving bodies go where they are at the step's end
    moveBodyWalls(heat_time_ + dt);
    moved_far = moved_far || bodyWallsMovedFar();
  }
  if (meshes_.moves()) { // likewise the moving meshes (as a moving body, half the skin)
    meshes_.place(heat_time_ + dt);
    moved_far = moved_far || meshes_.movedSinceBins() > 0.5 * skin_;
  }
  bool rebuild_now;
  PetscCall(rebuildNeeded(moved_far, &rebuild_now));
  if (rebuild_now) PetscCall(rebuild(dt));
  else PetscCall(halo_.updateGhosts(&set_, shearDrift()));
  // Conduction from the temperatures at the step's start, through the contacts at its end
  // (the contacts the force loop has just found).
  PetscCall(computeForces(dt));
  PetscCall(conductHeat(dt));
  kick<false>(dt, 0.0);
  forces_current_ = true;
  if (stress_) {
    double now[18];
    stressSums(now);
    for (int k = 0; k < 18; ++k) stress_sum_[k] += dt * now[k];
    stress_time_ += dt;
  }
  PetscFunctionReturn(0);
}

} // namespace tsunagi::dem
