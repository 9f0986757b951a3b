#include "dem/dem_solver.h"
#include "dem/coarse_grain.h"
#include "dem/contact_loops.h"
#include "dem/contact_output.h"

#include "core/log_stage.h"
#include "core/memory.h"
#include "dem/contact/time_step.h"

#include <petscviewerhdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tsunagi::dem {

namespace {
const double pi = 3.14159265358979323846;
using detail::cross;
using detail::tangentialSlip;
} // namespace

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

void DemSolver::fitSkinRange() {
  if (skin_fixed_ > 0) return;
  // Up to half the largest diameter where every block cut or periodic along an axis stays
  // at least the ghost width d_max + skin wide (and a periodic length twice that), so the
  // adaptive skin never changes which decompositions are accepted.
  double largest = r_max_;
  for (int a = 0; a < dim_; ++a) {
    const int blocks = decomposition_->blocks(a);
    double smallest = INFINITY;
    for (int b = 0; b < blocks; ++b) {
      int block[3] = {0, 0, 0};
      block[a] = b;
      double lo[3], hi[3];
      decomposition_->blockBounds(block, lo, hi);
      smallest = std::min(smallest, hi[a] - lo[a]);
    }
    const double reach = 2 * r_max_ + listRange();
    if (blocks > 1 || box_.periodic[a]) largest = std::min(largest, smallest - reach);
    if (box_.periodic[a]) largest = std::min(largest, 0.5 * (box_.hi[a] - box_.lo[a]) - reach);
  }
  skin_max_ = std::max(skin_min_, largest);
  ghost_width_ = 2 * r_max_ + listRange() + skin_max_;
}

PetscErrorCode DemSolver::chooseSkin(double dt) {
  PetscFunctionBeginUser;
  if (skin_fixed_ > 0 || !(dt > 0)) {
    skin_ = skin_min_;
    PetscFunctionReturn(0);
  }
  // A list lasts until the fastest particle has moved half the skin: give it about
  // kStepsPerBuild steps at the fastest particle's speed. A build (migration, re-sort, list,
  // histories) costs as much as several force evaluations, and a wider skin only adds
  // candidate pairs whose distance is checked and found too large; a tenth of a diameter
  // rebuilt every two or three steps, as soft contacts gave, spent a third of the DEM time
  // in builds.
  constexpr double kStepsPerBuild = 20;
  double fastest2 = 0;
  for (PetscInt q = 0; q < set_.local; ++q) {
    double v2 = 0;
    for (int c = 0; c < 3; ++c) v2 += set_.velocity[3 * q + c] * set_.velocity[3 * q + c];
    if (!(v2 <= fastest2)) fastest2 = v2; // NaN too: the skin then falls back to the smallest
  }
  // The same skin on every rank: a ghost's owner tests its moves against it.
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &fastest2, 1, MPI_DOUBLE, MPI_MAX, comm_));
  const double wanted = 2 * kStepsPerBuild * std::sqrt(fastest2) * dt;
  skin_ = std::isfinite(wanted) ? std::clamp(wanted, skin_min_, skin_max_) : skin_min_;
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
    PetscCheck(planes_.empty() && boxes_.empty() && cylinders_.empty(), comm_, PETSC_ERR_SUP,
               "-dem_stress: walls (-dem_wall_planes, -dem_wall_boxes, -dem_wall_cylinders) are not in the stress; "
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
  PetscCall(store_.readInto(&set_));
  PetscCall(rebuild(0.0));
  // The first forces now, so that a problem they reveal (too few history slots) stops the
  // run before it writes anything.
  PetscCall(computeForces(0.0));
  PetscCall(storeHistories());
  forces_current_ = true;
  // The conductances too, for the first step's conduction limit (a held bed has no other).
  PetscCall(conductHeat(0.0));
  if (freezeDue(0.0)) PetscCall(freezeMechanics(0.0));
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::moistureDiagnostics(double *water, double *mean_moisture) {
  PetscFunctionBeginUser;
  PetscCheck(hasMoisture(), comm_, PETSC_ERR_ORDER, "moistureDiagnostics: the particles carry no moisture (no -mass)");
  const std::vector<PetscReal> &moisture = moistures();
  double sums[2] = {0, 0}, totals[2]; // Σ m X, Σ m
  for (PetscInt p = 0; p < set_.local; ++p) {
    sums[0] += set_.mass[p] * moisture[(size_t)p];
    sums[1] += set_.mass[p];
  }
  PetscCallMPI(MPI_Allreduce(sums, totals, 2, MPI_DOUBLE, MPI_SUM, comm_));
  *water = totals[0];
  *mean_moisture = totals[1] > 0 ? totals[0] / totals[1] : 0.0;
  PetscFunctionReturn(0);
}

void DemSolver::sortByCell() {
  // Owned particles in the order of cells of the ghost width (x fastest): neighbours then
  // sit close in memory, which the pair loop's cache hits depend on.
  const PetscInt n = set_.local;
  if (n < 2) return;
  double lo[3], cell[3];
  int cells[3] = {1, 1, 1};
  for (int a = 0; a < 3; ++a) {
    lo[a] = box_.lo[a];
    const double length = box_.hi[a] - box_.lo[a];
    cells[a] = a < dim_ ? std::max(1, (int)std::min(1e6, std::floor(length / std::max(ghost_width_, 1e-300)))) : 1;
    cell[a] = length / cells[a];
  }
  std::vector<std::pair<long long, PetscInt>> keys((size_t)n);
  for (PetscInt p = 0; p < n; ++p) {
    long long key = 0;
    for (int a = 2; a >= 0; --a) {
      const long long c = std::clamp((long long)std::floor((set_.position[3 * p + a] - lo[a]) / cell[a]), 0LL,
                                     (long long)cells[a] - 1);
      key = key * cells[a] + c;
    }
    keys[(size_t)p] = {key, p};
  }
  std::sort(keys.begin(), keys.end()); // by cell, then by old index: deterministic
  auto permute = [&](auto &v, size_t width) {
    auto copy = v;
    for (size_t q = 0; q < keys.size(); ++q)
      std::copy_n(copy.begin() + width * (size_t)keys[q].second, width, v.begin() + width * q);
  };
  for (std::vector<PetscReal> *v : {&set_.position, &set_.velocity, &set_.angular_velocity, &set_.force, &set_.torque})
    permute(*v, 3);
  permute(set_.radius, 1);
  permute(set_.mass, 1);
  permute(set_.id, 1);
  permute(set_.species, 1);
  if (!set_.external_force.empty()) permute(set_.external_force, kExternalWidth);
  for (std::vector<PetscReal> &scalar : set_.scalars) permute(scalar, 1);
  const size_t K = (size_t)set_.history_slots;
  if (K > 0) {
    permute(set_.history_key, K);
    permute(set_.history_state, (size_t)set_.history_width * K);
  }
}

void DemSolver::wrapPeriodic(PetscReal *position, PetscInt n, PetscReal *velocity) const {
  if (shear_rate_ != 0) {
    // Lees-Edwards: a particle leaving through the top comes back through the bottom slid
    // back by the images' offset and slower by γ̇ L_y (the reverse through the bottom); x is
    // wrapped below.
    const double lo = box_.lo[1], length = box_.hi[1] - lo, offset = shearOffset(), jump = shearVelocity();
    for (PetscInt p = 0; p < n; ++p) {
      PetscReal &y = position[3 * p + 1];
      if (y >= lo && y < box_.hi[1]) continue;
      const double crossings = std::floor((y - lo) / length);
      y -= crossings * length;
      if (y >= box_.hi[1]) y -= length; // round-off at the face
      if (y < lo) y += length;
      position[3 * p] -= crossings * offset;
      if (velocity) velocity[3 * p] -= crossings * jump;
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (!box_.periodic[axis]) continue;
    const double lo = box_.lo[axis], length = box_.hi[axis] - lo;
    for (PetscInt p = 0; p < n; ++p) {
      PetscReal &x = position[3 * p + axis];
      if (x >= lo && x < box_.hi[axis]) continue; // inside: left exactly as it is
      x = lo + std::fmod(x - lo, length);
      if (x < lo) x += length;
    }
  }
}

PetscErrorCode DemSolver::rebuild(double dt) {
  PetscFunctionBeginUser;
  PetscCall(chooseSkin(dt));
  PetscCall(storeHistories()); // the slots carry it through migration and the re-sort
  PetscCall(migrateAndSort());
  PetscCall(buildLists());
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::migrateAndSort() {
  PetscFunctionBeginUser;
  // Periodic positions are wrapped only here: between builds a ghost is its owner shifted
  // by a fixed vector, which a wrap would break.
  wrapPeriodic(set_.position.data(), set_.local, set_.velocity.data());
  PetscInt before, after;
  PetscCall(store_.globalCount(&before));
  set_.resizeGhosts(0);
  PetscMPIInt ranks;
  PetscCallMPI(MPI_Comm_size(comm_, &ranks));
  // On one rank every particle stays where it is: the round trip through the swarm (two
  // copies of every field and DMSwarm's migration) would leave the set as it was. It cost
  // about 3 % of a softened coupled bed, whose list is rebuilt every 20 steps.
  if (ranks > 1) {
    PetscCall(store_.writeFrom(set_));
    PetscCall(store_.migrate(*decomposition_));
    PetscCall(store_.globalCount(&after));
    PetscCheck(after == before, comm_, PETSC_ERR_PLIB, "Particle migration lost particles: %d before, %d after",
               (int)before, (int)after);
    PetscCall(store_.readInto(&set_));
  } else {
    after = set_.local;
  }
  particle_count_ = after;
  sortByCell();
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::buildLists() {
  PetscFunctionBeginUser;
  ShearImages shear;
  shear_offset_at_build_ = shear_offset_;
  shear.offset = shearOffset();
  shear.velocity = shearVelocity();
  PetscCall(halo_.build(comm_, *decomposition_, box_.periodic, ghost_width_, &set_, shear_rate_ != 0 ? &shear : nullptr));

  // The list covers the block and its ghosts; no periodic axes (images are ghosts).
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  int block[3];
  decomposition_->blockOf(rank, block);
  SearchBox search;
  search.dim = dim_;
  decomposition_->blockBounds(block, search.lo, search.hi);
  for (int a = 0; a < 3; ++a) {
    search.lo[a] -= ghost_width_;
    search.hi[a] += ghost_width_;
  }
  const PetscInt n = set_.total();
  // Pairs within the cohesion's (or the gas conduction's) range too; skin_ stays the move
  // allowed between builds.
  buildNeighborList(set_.position.data(), set_.radius.data(), (int)n, search, skin_ + listRange(), &neighbors_);
  ++list_builds_;
  skin_sum_ += skin_;
  // Keep each contact once in the whole run: pairs of owned particles, and an owned
  // particle with a ghost when the owned one has the smaller id (the ghost's owner skips
  // the mirror pair). Ghost rows (pairs of two ghosts) are dropped.
  std::vector<int> &offsets = neighbors_.offsets, &partners = neighbors_.partners;
  int kept = 0;
  for (PetscInt i = 0; i < n; ++i) {
    const int begin = offsets[i], end = offsets[i + 1];
    offsets[i] = kept;
    if (i >= set_.local) continue;
    for (int q = begin; q < end; ++q) {
      const int j = partners[q];
      if (j < set_.local || set_.id[i] < set_.id[j]) partners[kept++] = j;
    }
  }
  offsets[n] = kept;
  partners.resize((size_t)kept);
  neighbors_.shift.clear();
  findWallCandidates();
  loadHistories();
  reference_positions_.assign(set_.position.begin(), set_.position.begin() + 3 * set_.local);
  PetscFunctionReturn(0);
}

void DemSolver::findWallCandidates() {
  // A particle moves at most half the skin between builds and a wall not at all, so one
  // that can touch a wall before the next build is now within the skin of it.
  auto find = [&](const auto &walls, std::vector<WallCandidate> *candidates) {
    candidates->clear();
    for (size_t w = 0; w < walls.size(); ++w)
      for (PetscInt p = 0; p < set_.local; ++p) {
        double overlap, n[3];
        if (walls[w].contact(&set_.position[(size_t)(3 * p)], set_.radius[(size_t)p] + wallListRange() + skin_,
                             &overlap, n))
          candidates->push_back({p, (PetscInt)w});
      }
  };
  find(planes_, &plane_candidates_);
  find(boxes_, &box_candidates_);
  find(cylinders_, &cylinder_candidates_);
}

template <class F> void DemSolver::forEachCandidateHistory(F &&f) {
  const PetscInt W = history_width_;
  const int *offsets = neighbors_.offsets.data(), *partners = neighbors_.partners.data();
  const PetscInt rows = neighbors_.offsets.empty() ? 0 : set_.local; // no list before the first build
  for (PetscInt i = 0; i < rows; ++i)
    for (int q = offsets[i]; q < offsets[i + 1]; ++q) {
      const PetscInt j = partners[q];
      const bool i_keeps = set_.id[(size_t)i] < set_.id[(size_t)j];
      f(i_keeps ? i : j, set_.id[(size_t)(i_keeps ? j : i)], &pair_history_.state[(size_t)(W * q)],
        &pair_history_.touching[(size_t)q]);
    }
  const PetscInt64 planes = (PetscInt64)planes_.size();
  for (size_t c = 0; c < plane_candidates_.size(); ++c)
    f(plane_candidates_[c].particle, -((PetscInt64)plane_candidates_[c].wall + 1),
      &plane_history_.state[(size_t)W * c], &plane_history_.touching[c]);
  for (size_t c = 0; c < box_candidates_.size(); ++c)
    f(box_candidates_[c].particle, -(planes + (PetscInt64)box_candidates_[c].wall + 1),
      &box_history_.state[(size_t)W * c], &box_history_.touching[c]);
  const PetscInt64 boxes = (PetscInt64)boxes_.size();
  for (size_t c = 0; c < cylinder_candidates_.size(); ++c)
    f(cylinder_candidates_[c].particle, -(planes + boxes + (PetscInt64)cylinder_candidates_[c].wall + 1),
      &cylinder_history_.state[(size_t)W * c], &cylinder_history_.touching[c]);
}

PetscErrorCode DemSolver::storeHistories() {
  PetscFunctionBeginUser;
  if (history_width_ == 0) PetscFunctionReturn(0);
  const PetscInt W = history_width_;
  std::fill(set_.history_key.begin(), set_.history_key.end(), kFreeSlot);
  PetscInt64 overflow = -1;
  forEachCandidateHistory([&](PetscInt p, PetscInt64 key, const PetscReal *state, const char *touching) {
    if (!*touching) return;
    const PetscInt k = historySlot(p, key);
    if (k < 0) {
      overflow = std::max(overflow, (PetscInt64)set_.id[(size_t)p]);
      return;
    }
    std::copy_n(state, W, &set_.history_state[(size_t)(W * (set_.history_slots * p + k))]);
  });
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &overflow, 1, MPIU_INT64, MPI_MAX, comm_));
  PetscCheck(overflow < 0, comm_, PETSC_ERR_USER_INPUT,
             "Particle %lld has more than %d contacts with history at once; raise -dem_history_slots",
             (long long)overflow, (int)set_.history_slots);
  PetscFunctionReturn(0);
}

void DemSolver::loadHistories() {
  const PetscInt W = history_width_, K = set_.history_slots;
  pair_history_.reset(neighbors_.partners.size(), W);
  plane_history_.reset(plane_candidates_.size(), W);
  box_history_.reset(box_candidates_.size(), W);
  cylinder_history_.reset(cylinder_candidates_.size(), W);
  if (W == 0) return;
  // Every contact in force at the build is a candidate now (it is within reach).
  forEachCandidateHistory([&](PetscInt p, PetscInt64 key, PetscReal *state, char *touching) {
    const PetscInt64 *keys = &set_.history_key[(size_t)(K * p)];
    for (PetscInt k = 0; k < K; ++k)
      if (keys[k] == key) {
        std::copy_n(&set_.history_state[(size_t)(W * (K * p + k))], W, state);
        *touching = 1;
        return;
      }
  });
}

double DemSolver::rebuildLimit2() const {
  // The Lees-Edwards images have slid by the drift since the build: the rest of the skin is
  // what the particles may move (half each, a pair closing from both sides).
  const double allowed = 0.5 * (skin_ - std::fabs(shearDrift()));
  return allowed > 0 ? allowed * allowed : -1.0;
}

PetscErrorCode DemSolver::rebuildNeeded(bool mine, bool *needed) {
  PetscFunctionBeginUser;
  int local = mine ? 1 : 0, any = 0;
  PetscCallMPI(MPI_Allreduce(&local, &any, 1, MPI_INT, MPI_LOR, comm_));
  *needed = any != 0;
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

PetscInt DemSolver::historySlot(PetscInt p, PetscInt64 key) {
  const PetscInt K = set_.history_slots, W = set_.history_width;
  PetscInt64 *keys = &set_.history_key[(size_t)(K * p)];
  PetscInt free = -1;
  for (PetscInt k = 0; k < K; ++k) {
    if (keys[k] == key) return k;
    if (keys[k] == kFreeSlot && free < 0) free = k;
  }
  if (free >= 0) {
    keys[free] = key;
    for (PetscInt c = 0; c < W; ++c) set_.history_state[(size_t)(W * (K * p + free) + c)] = 0.0;
  }
  return free;
}

// Inlined into the contact loops: measured 5 % faster on a dense frictional bed.
template <class NormalLaw>
[[gnu::always_inline]] inline void DemSolver::frictionForces(const NormalLaw &law, const ContactPair &pair,
                                                             PetscInt p, PetscInt o, double *state, const double n[3],
                                                             double overlap, double rp, double ro, double f_n,
                                                             double dt, const double *wall_motion) {
  ParticleSet &a = set_;
  const double *hot = hot_.data();
  double *acc = acc_.data();
  const bool wall = o < 0;
  if (tangential_) {
    double f_o[3], n_x_f[3];
    tangentialForce(pair, p, o, state, n, overlap, rp, ro, f_n, dt, wall_motion, f_o);
    // f_o acts on o at -ro n, -f_o on p at +rp n: torques lever × force.
    cross(n, f_o, n_x_f);
    for (int c = 0; c < 3; ++c) {
      acc[kAcc * p + kAccF + c] -= f_o[c];
      acc[kAcc * p + kAccT + c] -= rp * n_x_f[c];
      if (!wall) {
        acc[kAcc * o + kAccF + c] += f_o[c];
        acc[kAcc * o + kAccT + c] -= ro * n_x_f[c];
      }
    }
  }
  if (constant_rolling_ || epsd_rolling_) {
    double omega_rel[3], m_p[3];
    for (int c = 0; c < 3; ++c)
      omega_rel[c] = hot[kHot * p + kHotW + c] -
                     (wall ? (wall_motion ? wall_motion[3 + c] : 0.0) : hot[kHot * o + kHotW + c]);
    if (constant_rolling_) {
      // Effective moment of inertia about the centres, I* = I_p I_o / (I_p + I_o).
      const double i_p = 0.4 * a.mass[p] * a.radius[p] * a.radius[p];
      const double i_o = wall ? 0.0 : 0.4 * a.mass[o] * a.radius[o] * a.radius[o];
      constant_rolling_->torque(pair, f_n, wall ? i_p : i_p * i_o / (i_p + i_o), omega_rel, dt, m_p);
    } else {
      const double inertia = wall ? ElasticPlasticRolling::rollingInertia(a.mass[p], a.radius[p])
                                  : ElasticPlasticRolling::rollingInertia(a.mass[p], a.radius[p], a.mass[o],
                                                                          a.radius[o]);
      epsd_rolling_->torque(pair, law.stiffness(pair, overlap), f_n, inertia, n, omega_rel, dt,
                            state + rolling_offset_, m_p);
    }
    for (int c = 0; c < 3; ++c) {
      acc[kAcc * p + kAccT + c] += m_p[c];
      if (!wall) acc[kAcc * o + kAccT + c] -= m_p[c];
    }
  }
}

template <class NormalLaw> void DemSolver::pairForces(const NormalLaw &law, double dt) {
  if (batchedPairs()) {
    // The tangential model resolved once, outside the kernel, as the normal law is.
    if (tangential_)
      std::visit(
          [&](const auto &friction) {
            if constexpr (std::decay_t<decltype(friction)>::fixed_state > 0) batchedPairForces(law, friction, dt);
          },
          *tangential_);
    else batchedPairForces(law, NoFriction{}, dt);
    return;
  }
  // The partner's data from one record (hot_) and its forces into one (acc_): a partner
  // costs two cache lines to read and one to write, not one per array.
  const double *hot = hot_.data();
  double *acc = acc_.data();
  const bool friction = tangential_ || constant_rolling_ || epsd_rolling_;
  PetscInt contacts = 0;
  double max_overlap = 0;
  const PetscInt S = moduli_.species;
  const double *young = moduli_.young_pp.data(), *shear = moduli_.shear_pp.data();
  const Cohesion *cohesion = cohesion_.get();
  // Read once: as a member it is loaded again after every store of the loop.
  const bool bridges = bridge_ != nullptr;
  // The history of the listed pairs, read and written in list order.
  const PetscInt W = history_width_;
  // Each pair once, its force applied to both particles (Newton's third law).
  // Inlined into the candidate loop: as a call of its own it cost about 5 % (issue 3).
  auto visit = [&](PetscInt i, PetscInt j, int q, const double normal[3],
                   double overlap) __attribute__((always_inline)) {
    if (!(overlap > 0) && bridges) { // a gap: the liquid bridge's forces, if it has one
      if (!bridgeAcrossGap(i, j, (size_t)q, normal, overlap)) pair_history_.release((size_t)q, W);
      return;
    }
    if (!(overlap > 0) && !cohesion) { // touching at a point (overlap 0), or NaN: no force
      if (friction) pair_history_.release((size_t)q, W);
      return;
    }
    if (!(overlap > 0)) { // a gap within the cohesion's range: the attraction alone
      const double r_i = hot[kHot * i + kHotR], r_j = hot[kHot * j + kHotR];
      ContactPair gap_pair;
      gap_pair.radius = r_i * r_j / (r_i + r_j);
      const double attraction = cohesion->force(gap_pair, overlap);
      for (int c = 0; c < 3; ++c) {
        acc[kAcc * i + kAccF + c] += attraction * normal[c];
        acc[kAcc * j + kAccF + c] -= attraction * normal[c];
      }
      if (friction) pair_history_.release((size_t)q, W);
      return;
    }
    const double *hi = &hot[kHot * i], *hj = &hot[kHot * j];
    const double approach = (hi[kHotV] - hj[kHotV]) * normal[0] + (hi[kHotV + 1] - hj[kHotV + 1]) * normal[1] +
                            (hi[kHotV + 2] - hj[kHotV + 2]) * normal[2];
    const double r_i = hi[kHotR], r_j = hj[kHotR];
    // Local to the contact: the compiler then knows the force stores do not touch it, and
    // keeps its fields (and their roots) in registers across the models.
    const ContactPair pair = recordPair(hot, kHot * i, kHot * j, S, young, shear);
    const double f = law.force(pair, overlap, approach);
    // The attraction acts along the normal only: friction and rolling resistance below see
    // the repulsive force f (no adhesion-enhanced Coulomb limit), with a rescaled attraction
    // the one the original contact would carry (-dem_cohesion_friction).
    const double attraction = cohesion ? cohesion->force(pair, overlap) : 0.0;
    double f_net = f - attraction;
    const double f_friction = f + friction_restore_ * attraction;
    if (bridges) f_net += bridgeInContact(i, j, (size_t)q, normal, overlap, approach);
    for (int c = 0; c < 3; ++c) {
      acc[kAcc * i + kAccF + c] -= f_net * normal[c];
      acc[kAcc * j + kAccF + c] += f_net * normal[c];
    }
    if (friction) {
      // The particle with the smaller id keeps the history; it is always owned (rebuild()
      // keeps an owned-ghost pair only on that particle's rank).
      const bool i_keeps = hi[kHotId] < hj[kHotId];
      const PetscInt p = i_keeps ? i : j, o = i_keeps ? j : i;
      const double sign = i_keeps ? 1.0 : -1.0;
      const double n_po[3] = {sign * normal[0], sign * normal[1], sign * normal[2]};
      // Lever arms to the middle of the overlap.
      const double r_p = i_keeps ? r_i : r_j, r_o = i_keeps ? r_j : r_i;
      frictionForces(law, pair, p, o, pair_history_.touch((size_t)q, W), n_po, overlap, r_p - 0.5 * overlap,
                     r_o - 0.5 * overlap, f_friction, dt);
    }
    ++contacts;
    max_overlap = std::max(max_overlap, overlap / std::min(r_i, r_j));
  };
  auto miss = [&](PetscInt i, PetscInt j, int q) {
    if (bridges) ruptureBridge(i, j, (size_t)q);
    pair_history_.release((size_t)q, W);
  };
  if (stress_) {
    // The pair's force on j is what this visit adds to j's record.
    double virial[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    auto measured = [&](PetscInt i, PetscInt j, int q, const double normal[3], double overlap) {
      const double before[3] = {acc[kAcc * j + kAccF], acc[kAcc * j + kAccF + 1], acc[kAcc * j + kAccF + 2]};
      visit(i, j, q, normal, overlap);
      const double d = hot[kHot * i + kHotR] + hot[kHot * j + kHotR] - overlap;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) virial[3 * a + b] += d * normal[a] * (acc[kAcc * j + kAccF + b] - before[b]);
    };
    forEachPairContact(measured, miss, cohesion_range_);
    for (int k = 0; k < 9; ++k) virial_[k] += virial[k];
  } else {
    forEachPairContact(visit, miss, cohesion_range_);
  }
  contacts_ += contacts;
  max_overlap_ = std::max(max_overlap_, max_overlap);
}

// One block of the neighbour list and the contacts in it, in list order: the block's
// candidates (row particle, squared distance, whether in range); the pairs in range
// (particles i and j, list index q, squared distance); then what the kernel computed for
// them (the force on j, the torques on i and j, the spring, the overlap relative to the
// smaller radius, whether they touch).
struct DemSolver::ContactBatch {
  // 1024 candidates (about 500 contacts in a dense bed; 144 kB with the contacts' arrays):
  // on the dem_settle bed of 10,000, 2000 steps took 2.04-2.07 s, against 2.08-2.17 s with
  // 512 and 2.01-2.24 s with 2048 (alternated; the loops' start and end against the cache).
  static constexpr int kCapacity = 1024;
  static constexpr int kLanes = 8; // doubles in an AVX-512 vector; kCapacity is a multiple
  int size = 0;
  int first[kCapacity], second[kCapacity], slot[kCapacity];
  double distance2[kCapacity];
  double force_j[3][kCapacity], torque_i[3][kCapacity], torque_j[3][kCapacity], relative_overlap[kCapacity];
  static constexpr int kMaxState = 4; // the largest fixed_state of a tangential model
  double spring[kMaxState][kCapacity];
  bool touching[kCapacity];
  // The block of candidates the distance test takes: row, squared distance, in range.
  int candidate_row[kCapacity], candidate_hit[kCapacity];
  double candidate_distance2[kCapacity];
};

DemSolver::DemSolver() = default;
DemSolver::~DemSolver() = default;

template <class NormalLaw, class Friction>
void DemSolver::batchedPairForces(const NormalLaw &law, const Friction &friction, double dt) {
  constexpr bool kFriction = !std::is_same_v<Friction, NoFriction>;
  constexpr int kState = Friction::fixed_state; // reals of the contact's history
  const int *offsets = neighbors_.offsets.data(), *partners = neighbors_.partners.data();
  const int candidates = offsets[set_.local];
  const double *__restrict hot = hot_.data(), *acc = acc_.data();
  if (!contact_batch_) contact_batch_ = std::make_unique<ContactBatch>();
  ContactBatch &batch = *contact_batch_;
  int *__restrict row_of = batch.candidate_row;
  double *__restrict distance2 = batch.candidate_distance2;
  int *__restrict hit = batch.candidate_hit;
  int *__restrict first = batch.first, *__restrict second = batch.second, *__restrict slot = batch.slot;
  double *__restrict pair_distance2 = batch.distance2;
  const char *touching = pair_history_.touching.data(); // which pairs' histories to release
  PetscInt row = 0;
  // The list in blocks of kCapacity candidates (rows cut where a block ends), each in four
  // loops: the candidates' rows; their distance test, vectorized; the pairs in range packed
  // into the batch; the kernel and the scatter (flushContactBatch). The scalar loop's
  // staged test (forEachPairContact) works row by row, and rows are too short to vectorize.
  for (int q0 = 0; q0 < candidates; q0 += ContactBatch::kCapacity) {
    const int m = std::min(ContactBatch::kCapacity, candidates - q0);
    for (int t = 0; t < m;) {
      while (offsets[row + 1] <= q0 + t) ++row; // past the rows ended (or empty)
      const int row_end = std::min(offsets[row + 1] - q0, m);
      for (; t < row_end; ++t) {
        row_of[t] = (int)row;
        // The partner's record (both lines) and forces, for the distance test below and, if
        // in range, the kernel and the scatter. Without, at 1e5 particles (13 MB of records)
        // the gathers waited for memory one by one and the batched loop was slower than the
        // scalar one; the second line and the forces only for the pairs in range, just
        // before the kernel, were 4 % slower at 1e5 (1.5 % faster at 1e4).
        __builtin_prefetch(&hot[kHot * partners[q0 + t]]);
        __builtin_prefetch(&hot[kHot * partners[q0 + t] + 8]);
        __builtin_prefetch(&acc[kAcc * partners[q0 + t]], 1);
      }
    }
    // The distance test of the block, vectorized (gathers of both records' x and R).
#pragma GCC ivdep
    for (int t = 0; t < m; ++t) {
      const int ai = (int)kHot * row_of[t], aj = (int)kHot * partners[q0 + t];
      const double r[3] = {hot[aj + kHotX] - hot[ai + kHotX], hot[aj + kHotX + 1] - hot[ai + kHotX + 1],
                           hot[aj + kHotX + 2] - hot[ai + kHotX + 2]};
      const double d2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
      const double reach = hot[ai + kHotR] + hot[aj + kHotR];
      distance2[t] = d2;
      hit[t] = !(d2 >= reach * reach); // NaN: a pair (the kernel then finds no contact)
    }
    // The pairs found into the batch, without a branch; the misses' histories released (a
    // branch almost always not taken: a contact that ended since the last step).
    int found = 0;
    for (int t = 0; t < m; ++t) {
      const int q = q0 + t;
      first[found] = row_of[t];
      second[found] = partners[q];
      slot[found] = q;
      pair_distance2[found] = distance2[t];
      found += hit[t];
      // One branch, on the rare case: a branch on hit[t] alone, taken half the time at
      // random, was mispredicted.
      if (kFriction && (touching[q] & (hit[t] ^ 1))) pair_history_.release((size_t)q, kState);
    }
    batch.size = found;
    if (found > 0) flushContactBatch(law, friction, batch, dt);
  }
}

template <class NormalLaw, class Friction>
void DemSolver::flushContactBatch(const NormalLaw &law, const Friction &friction, ContactBatch &batch, double dt) {
  constexpr bool kFriction = !std::is_same_v<Friction, NoFriction>;
  constexpr int kState = Friction::fixed_state; // reals of the contact's history
  static_assert(kState <= ContactBatch::kMaxState, "a tangential history too long for the batched kernel");
  // The models as local copies: their parameters are then values the vectorizer keeps in
  // registers, not loads through references it cannot prove the stores leave alone (which
  // kept it from vectorizing).
  const auto elastic = law.normal;
  const auto damping = law.damping;
  const NormalLaw local_law{elastic, damping};
  const Friction friction_model = friction;
  const double *__restrict hot = hot_.data();
  const double *__restrict spring = pair_history_.state.data();
  const PetscInt S = moduli_.species;
  const double *__restrict young = moduli_.young_pp.data(), *__restrict shear = moduli_.shear_pp.data();
  const int n = batch.size;
  // Padded to whole vectors with copies of the first contact, their results unused: the
  // batch's last few contacts would otherwise run the loop's scalar remainder.
  const int n_padded = (n + ContactBatch::kLanes - 1) / ContactBatch::kLanes * ContactBatch::kLanes;
  for (int b = n; b < n_padded; ++b) {
    batch.first[b] = batch.first[0];
    batch.second[b] = batch.second[0];
    batch.slot[b] = batch.slot[0];
    batch.distance2[b] = batch.distance2[0];
  }
  // The kernel: each contact on its own, so the loop vectorizes (GCC 12, AVX-512: gathers
  // from the records). Offsets into hot_ as int arithmetic: with pointers into it GCC finds
  // no vector type for the loads and leaves the loop scalar. The physics is the scalar
  // loop's (pairForces' visit and frictionForces), through the same functions.
#pragma GCC ivdep
  for (int b = 0; b < n_padded; ++b) {
    const int ai = (int)kHot * batch.first[b], aj = (int)kHot * batch.second[b];
    const double distance = std::sqrt(batch.distance2[b]), inverse = 1.0 / distance;
    double normal[3]; // from i to j
    for (int c = 0; c < 3; ++c) normal[c] = (hot[aj + kHotX + c] - hot[ai + kHotX + c]) * inverse;
    const double r_i = hot[ai + kHotR], r_j = hot[aj + kHotR];
    const double overlap = r_i + r_j - distance;
    // Touching at a point (overlap 0) or NaN: no force, and the history is released.
    batch.touching[b] = overlap > 0;
    // Each reading of the records once (a gather of 8 for each): p's and o's below are these.
    const double v_i[3] = {hot[ai + kHotV], hot[ai + kHotV + 1], hot[ai + kHotV + 2]};
    const double v_j[3] = {hot[aj + kHotV], hot[aj + kHotV + 1], hot[aj + kHotV + 2]};
    const double approach =
        (v_i[0] - v_j[0]) * normal[0] + (v_i[1] - v_j[1]) * normal[1] + (v_i[2] - v_j[2]) * normal[2];
    const ContactPair pair = recordPair(hot, ai, aj, S, young, shear);
    const double f = local_law.force(pair, overlap, approach);
    batch.relative_overlap[b] = overlap / std::min(r_i, r_j);
    double force_j[3], torque_i[3] = {0, 0, 0}, torque_j[3] = {0, 0, 0};
    for (int c = 0; c < 3; ++c) force_j[c] = f * normal[c];
    if constexpr (kFriction) {
      // The particle with the smaller id, p, keeps the history (see pairForces).
      const bool i_keeps = hot[ai + kHotId] < hot[aj + kHotId];
      const double sign = i_keeps ? 1.0 : -1.0;
      const double n_po[3] = {sign * normal[0], sign * normal[1], sign * normal[2]};
      // Lever arms to the middle of the overlap.
      const double lever_i = r_i - 0.5 * overlap, lever_j = r_j - 0.5 * overlap;
      const double r_p = i_keeps ? lever_i : lever_j, r_o = i_keeps ? lever_j : lever_i;
      const double w_i[3] = {hot[ai + kHotW], hot[ai + kHotW + 1], hot[ai + kHotW + 2]};
      const double w_j[3] = {hot[aj + kHotW], hot[aj + kHotW + 1], hot[aj + kHotW + 2]};
      double v_p[3], v_o[3], w_p[3], w_o[3];
      for (int c = 0; c < 3; ++c) {
        v_p[c] = i_keeps ? v_i[c] : v_j[c];
        v_o[c] = i_keeps ? v_j[c] : v_i[c];
        w_p[c] = i_keeps ? w_i[c] : w_j[c];
        w_o[c] = i_keeps ? w_j[c] : w_i[c];
      }
      double wo_x_n[3], u_o[3], v_t[3], f_o[3], n_x_f[3];
      cross(w_o, n_po, wo_x_n);
      for (int c = 0; c < 3; ++c) u_o[c] = v_o[c] - r_o * wo_x_n[c];
      tangentialSlip(u_o, v_p, w_p, r_p, n_po, v_t);
      const int s = kState * batch.slot[b];
      double state[kState];
      for (int c = 0; c < kState; ++c) state[c] = spring[s + c];
      friction_model.force(pair, overlap, f, n_po, v_t, dt, state, f_o);
      for (int c = 0; c < kState; ++c) batch.spring[c][b] = state[c];
      // f_o acts on o at -r_o n_po, -f_o on p at +r_p n_po: torques lever × force.
      cross(n_po, f_o, n_x_f);
      for (int c = 0; c < 3; ++c) {
        force_j[c] += sign * f_o[c];
        torque_i[c] = -lever_i * n_x_f[c];
        torque_j[c] = -lever_j * n_x_f[c];
      }
    }
    for (int c = 0; c < 3; ++c) {
      batch.force_j[c][b] = force_j[c];
      batch.torque_i[c][b] = torque_i[c];
      batch.torque_j[c][b] = torque_j[c];
    }
  }
  // The scatter, in list order. A row's pairs come one after another: the row particle's
  // sums stay in registers until the row ends.
  double *acc = acc_.data();
  PetscReal *history = pair_history_.state.data();
  double max_overlap = max_overlap_;
  PetscInt contacts = 0;
  size_t row = (size_t)batch.first[0];
  double row_force[3] = {0, 0, 0}, row_torque[3] = {0, 0, 0};
  for (int b = 0; b < n; ++b) {
    const size_t i = (size_t)batch.first[b], j = (size_t)batch.second[b];
    if (i != row) {
      for (int c = 0; c < 3; ++c) {
        acc[kAcc * row + kAccF + c] += row_force[c];
        acc[kAcc * row + kAccT + c] += row_torque[c];
        row_force[c] = row_torque[c] = 0;
      }
      row = i;
    }
    if (kFriction) {
      // Not touching: the spring the kernel advanced is forgotten, as the contact that ended.
      // (CandidateHistory::touch and release, written out: with their branch on the flag the
      // scatter measured 1-2 % slower.)
      const size_t q = (size_t)batch.slot[b];
      pair_history_.touching[q] = batch.touching[b];
      for (int c = 0; c < kState; ++c) history[kState * q + c] = batch.touching[b] ? batch.spring[c][b] : 0.0;
    }
    if (!batch.touching[b]) continue;
    for (int c = 0; c < 3; ++c) {
      row_force[c] -= batch.force_j[c][b];
      acc[kAcc * j + kAccF + c] += batch.force_j[c][b];
      if (kFriction) {
        row_torque[c] += batch.torque_i[c][b];
        acc[kAcc * j + kAccT + c] += batch.torque_j[c][b];
      }
    }
    ++contacts;
    max_overlap = std::max(max_overlap, batch.relative_overlap[b]);
  }
  for (int c = 0; c < 3; ++c) {
    acc[kAcc * row + kAccF + c] += row_force[c];
    acc[kAcc * row + kAccT + c] += row_torque[c];
  }
  contacts_ += contacts;
  max_overlap_ = max_overlap;
}

template <class NormalLaw, class Shape>
void DemSolver::wallForces(const NormalLaw &law, const std::vector<Shape> &walls,
                           const std::vector<WallCandidate> &candidates, CandidateHistory *history, double dt) {
  ParticleSet &a = set_;
  const bool friction = tangential_ || constant_rolling_ || epsd_rolling_;
  const PetscInt W = history_width_;
  auto visit = [&](size_t c, PetscInt p, const double n[3], double overlap) {
    // The wall impulse (DemDiagnostics) takes what this contact adds to the particle's
    // force, friction included.
    double *force = &acc_[kAcc * p + kAccF];
    const double before[3] = {force[0], force[1], force[2]};
    if (!(overlap > 0)) { // a gap within the cohesion's range: the attraction alone
      ContactPair gap_pair;
      gap_pair.radius = a.radius[p]; // a plane: R* = R
      const double attraction = cohesion_->force(gap_pair, overlap);
      for (int k = 0; k < 3; ++k) {
        force[k] -= attraction * n[k];
        wall_impulse_[k] -= attraction * n[k] * dt;
      }
      if (friction) history->release(c, W);
      return;
    }
    const WallContact contact = wallContact(law, walls[(size_t)candidates[c].wall], p, n, overlap);
    const double f_net = contact.f_net;
    for (int c = 0; c < 3; ++c) acc_[kAcc * p + kAccF + c] += f_net * n[c];
    if (friction) {
      // The wall is body o; the normal from the particle to it is -n.
      const double n_pw[3] = {-n[0], -n[1], -n[2]};
      frictionForces(law, contact.pair, p, -1, history->touch(c, W), n_pw, overlap, a.radius[p] - 0.5 * overlap, 0.0,
                     contact.f_friction, dt, Shape::moves ? contact.motion : nullptr);
    }
    for (int k = 0; k < 3; ++k) wall_impulse_[k] += (force[k] - before[k]) * dt;
    ++contacts_;
    max_overlap_ = std::max(max_overlap_, overlap / a.radius[p]);
  };
  forEachWallContact(walls, candidates, visit, [&](size_t c) { history->release(c, W); }, wall_cohesion_range_);
}

void DemSolver::contactGraphEdges(std::vector<PetscInt> *edges) {
  edges->clear();
  const PetscInt W = history_width_;
  forEachPairContact(
      [&](PetscInt i, PetscInt j, int q, const double *, double overlap) {
        const bool bridged = bridge_ && pair_history_.touching[(size_t)q] &&
                             pair_history_.state[(size_t)(W * q + bridge_offset_)] > 0;
        if (overlap > 0 || bridged) edges->insert(edges->end(), {i, j});
      },
      [](auto...) {}, bridge_ ? cohesion_range_ : 0.0);
}

PetscErrorCode DemSolver::contactCounts(std::vector<PetscReal> *counts) {
  PetscFunctionBeginUser;
  counts->assign((size_t)set_.total(), 0.0);
  PetscReal *count = counts->data();
  // Range 0: the pairs and wall candidates visited are those that overlap.
  forEachPairContact(
      [&](PetscInt i, PetscInt j, int, const double *, double) {
        count[i] += 1;
        count[j] += 1;
      },
      [](auto...) {});
  auto wall = [&](size_t, PetscInt p, const double *, double) { count[p] += 1; };
  auto ignore = [](auto...) {};
  forEachWallContact(planes_, plane_candidates_, wall, ignore);
  forEachWallContact(boxes_, box_candidates_, wall, ignore);
  forEachWallContact(cylinders_, cylinder_candidates_, wall, ignore);
  PetscCall(halo_.returnGhostValues(set_, count));
  counts->resize((size_t)set_.local);
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::elasticEnergy(double *energy) {
  PetscFunctionBeginUser;
  double sum = 0;
  std::visit(
      [&](const auto &normal) {
        ContactPair pair;
        auto ignore = [](auto...) {};
        forEachPairContact(
            [&](PetscInt i, PetscInt j, int, const double *, double overlap) {
              pair.young = moduli_.young_pp[(size_t)(set_.species[i] * moduli_.species + set_.species[j])];
              pair.radius = set_.radius[i] * set_.radius[j] / (set_.radius[i] + set_.radius[j]);
              sum += normal.energy(pair, overlap);
            },
            ignore);
        auto wall = [&](size_t, PetscInt p, const double *, double overlap) {
          pair.young = moduli_.young_pw[(size_t)set_.species[p]];
          pair.radius = set_.radius[p];
          sum += normal.energy(pair, overlap);
        };
        forEachWallContact(planes_, plane_candidates_, wall, ignore);
        forEachWallContact(boxes_, box_candidates_, wall, ignore);
        forEachWallContact(cylinders_, cylinder_candidates_, wall, ignore);
      },
      contact_->normal);
  PetscCallMPI(MPI_Allreduce(&sum, energy, 1, MPI_DOUBLE, MPI_SUM, comm_));
  PetscFunctionReturn(0);
}

// restrict holds for function parameters (see kickParticles), so the packing is a static
// member with the arrays as parameters.
void DemSolver::packHotRecords(size_t n, const PetscReal *__restrict x, const PetscReal *__restrict v,
                               const PetscReal *__restrict w, const PetscReal *__restrict r,
                               const PetscReal *__restrict m, const PetscInt64 *__restrict id,
                               const PetscInt *__restrict species, double *__restrict hot) {
  for (size_t p = 0; p < n; ++p) {
    double *h = &hot[kHot * p];
    for (int c = 0; c < 3; ++c) {
      h[kHotX + c] = x[3 * p + c];
      h[kHotV + c] = v[3 * p + c];
      h[kHotW + c] = w[3 * p + c];
    }
    h[kHotR] = r[p];
    h[kHotM] = m[p];
    h[kHotId] = (double)id[p]; // exact below 2^53
    h[kHotSpecies] = (double)species[p];
  }
}

void DemSolver::loadHotRecords() {
  const ParticleSet &a = set_;
  const size_t total = (size_t)a.total();
  hot_.resize(kHot * total);
  packHotRecords(total, a.position.data(), a.velocity.data(), a.angular_velocity.data(), a.radius.data(),
                 a.mass.data(), a.id.data(), a.species.data(), hot_.data());
}

PetscErrorCode DemSolver::computeForces(double dt) {
  PetscFunctionBeginUser;
  ParticleSet &a = set_;
  const size_t total = (size_t)a.total();
  loadHotRecords();
  if (contact_output_) keepContactInputs(dt);
  acc_.assign(kAcc * total, 0.0);
  contacts_ = 0;
  max_overlap_ = 0;
  std::fill(std::begin(virial_), std::end(virial_), 0.0);
  if (liquid_field_ >= 0) { // new bridges take their liquid from both partners, ghosts too
    ghosted_liquid_.resize(total);
    std::copy(a.scalars[(size_t)liquid_field_].begin(), a.scalars[(size_t)liquid_field_].end(),
              ghosted_liquid_.begin());
    PetscCall(halo_.updateGhostValues(set_, ghosted_liquid_.data()));
  }
  // The normal law is resolved once here, not per contact.
  contact_->visit([&](const auto &law) {
    pairForces(law, dt);
    wallForces(law, planes_, plane_candidates_, &plane_history_, dt);
    wallForces(law, boxes_, box_candidates_, &box_history_, dt);
    wallForces(law, cylinders_, cylinder_candidates_, &cylinder_history_, dt);
  });
  // Gravity before the ghosts' share is added: the owner's force is then summed in the
  // order it always was, (m g + own contacts) + each ghost's.
  for (PetscInt p = 0; p < a.local; ++p)
    for (int c = 0; c < 3; ++c) acc_[kAcc * p + kAccF + c] += a.mass[p] * gravity_[c];
  PetscCall(halo_.returnGhostRecords(a, (PetscInt)kAcc, acc_.data()));
  if (liquid_field_ >= 0) {
    // What the particles gave to new bridges and got back from broken ones. A bridge takes
    // φ of each partner's liquid at the start of the evaluation, so a particle runs dry only
    // if it forms more than 1/φ bridges at once.
    PetscReal *liquid = a.scalars[(size_t)liquid_field_].data();
    for (PetscInt p = 0; p < a.local; ++p) {
      liquid[p] += acc_[kAcc * p + kAccLiquid];
      PetscCheck(liquid[p] >= -1e-12 * ghosted_liquid_[(size_t)p], PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
                 "Particle %lld gave more liquid to new bridges than it had (%g m^3 left): it formed more than "
                 "1/phi bridges in one step; lower -dem_bridge_liquid_fraction",
                 (long long)a.id[p], (double)liquid[p]);
      liquid[p] = std::max(liquid[p], (PetscReal)0);
    }
  }
  for (size_t p = 0; p < total; ++p)
    for (int c = 0; c < 3; ++c) {
      a.force[3 * p + c] = acc_[kAcc * p + kAccF + c];
      a.torque[3 * p + c] = acc_[kAcc * p + kAccT + c] * torque_factor_[(size_t)a.species[p]];
    }
  if (dim_ == 2)
    for (PetscInt p = 0; p < a.local; ++p) {
      a.force[3 * p + 2] = 0.0;
      a.torque[3 * p] = a.torque[3 * p + 1] = 0.0; // spin about z only in the plane
    }
  PetscFunctionReturn(0);
}

std::size_t DemSolver::memoryBytes() const {
  return store_.bytes(set_.local) + set_.bytes() + halo_.bytes() + neighbors_.bytes() + bytesOf(plane_candidates_) +
         bytesOf(box_candidates_) + bytesOf(cylinder_candidates_) + pair_history_.bytes() + plane_history_.bytes() +
         box_history_.bytes() + cylinder_history_.bytes() +
         bytesOf(hot_) + bytesOf(acc_) + bytesOf(reference_positions_) + bytesOf(ghosted_temperature_) + bytesOf(ghosted_liquid_) +
         bytesOf(heat_rate_) + bytesOf(conductance_sum_) + (contact_batch_ ? sizeof(ContactBatch) : 0) +
         (contact_output_ ? contact_output_->bytes() : 0);
}

PetscErrorCode DemSolver::stableTimeStep(PetscReal *dt, std::string *limit) {
  PetscFunctionBeginUser;
  if (frozen_) {
    PetscCall(frozenTimeStep(dt, limit));
    PetscFunctionReturn(0);
  }
  // Per species the smallest radius and mass, and the fastest particle, a NaN velocity and
  // the fastest contact conduction: all as minima (of r, m, -|v|, -[NaN seen], -Σ H / C), so
  // that one reduction serves them. It runs at every step, and on several ranks each
  // reduction is a synchronisation.
  const PetscInt S = moduli_.species;
  const size_t fastest = (size_t)(2 * S), nan_seen = fastest + 1, conduction = fastest + 2, deepest = fastest + 3;
  std::vector<double> local(deepest + 1, INFINITY), global(local.size());
  local[fastest] = 0;
  local[nan_seen] = 0;
  local[conduction] = -conduction_rate_;
  local[deepest] = -max_overlap_; // of the last force evaluation, / the smaller radius
  double fastest2 = 0; // the largest |v|², its root taken once
  for (PetscInt p = 0; p < set_.local; ++p) {
    const size_t s = (size_t)set_.species[p];
    local[2 * s] = std::min(local[2 * s], (double)set_.radius[p]);
    local[2 * s + 1] = std::min(local[2 * s + 1], (double)set_.mass[p]);
    double v2 = 0;
    for (int c = 0; c < 3; ++c) v2 += set_.velocity[3 * p + c] * set_.velocity[3 * p + c];
    if (std::isnan(v2)) local[nan_seen] = -1;
    else fastest2 = std::max(fastest2, v2);
  }
  local[fastest] = -std::sqrt(fastest2);
  PetscCallMPI(MPI_Allreduce(local.data(), global.data(), (int)local.size(), MPI_DOUBLE, MPI_MIN, comm_));
  const bool nan_anywhere = global[nan_seen] < 0;
  const double v_max = -global[fastest];
  // An overlap of twice the smaller radius puts that sphere wholly inside the other (or
  // beyond a wall): soft spheres are passing through each other and the run has diverged,
  // whatever the step. (Overlaps of about one radius do occur in tests of extreme softness,
  // Hertz with RPS at 1e-4 of the modulus, dem_cohesion.py; the stability map counts half a
  // radius as blown up.)
  const double overlap_max = -global[deepest];
  if (overlap_max > 2.0) {
    *dt = NAN;
    char text[320];
    std::snprintf(text, sizeof text,
                  "or stiffen the contacts: particles overlap by %.3g of the smaller radius, a sphere wholly inside "
                  "another or beyond a wall; raise -dem_young (-dem_stiffness for linear springs) or "
                  "-dem_stiffness_scale, or slow the impacts",
                  overlap_max);
    *limit = text;
    PetscFunctionReturn(0);
  }
  // The shortest contact: for each pair of species present, their smallest, lightest
  // particles against each other (closing at twice the fastest speed), and for each species
  // its smallest, lightest particle against a wall (closing at the fastest speed). A rigid
  // wall's contact is the shorter one at equal speeds: m*²/(R* E*²) is half that of a pair.
  const double speed = std::max(impact_speed_, 2.0 * v_max);
  const double wall_speed = std::max(impact_speed_, v_max);
  const bool has_walls = !planes_.empty() || !boxes_.empty() || !cylinders_.empty();
  const bool linear = std::holds_alternative<LinearNormal>(contact_->normal);
  auto duration = [&](const ContactPair &pair, double v) {
    return linear ? linearContactTime(pair, contact_->stiffness(pair, 0.0), 0.0) : hertzContactTime(pair, v);
  };
  double contact_time = INFINITY;
  for (PetscInt a = 0; a < S; ++a) {
    const double r_a = global[(size_t)(2 * a)], m_a = global[(size_t)(2 * a + 1)];
    if (!std::isfinite(r_a)) continue; // no particle of this species
    for (PetscInt b = a; b < S; ++b) {
      const double r_b = global[(size_t)(2 * b)], m_b = global[(size_t)(2 * b + 1)];
      if (!std::isfinite(r_b)) continue;
      ContactPair pair;
      pair.radius = r_a * r_b / (r_a + r_b);
      pair.mass = m_a * m_b / (m_a + m_b);
      pair.young = moduli_.young_pp[(size_t)(a * S + b)];
      pair.shear = moduli_.shear_pp[(size_t)(a * S + b)];
      contact_time = std::min(contact_time, duration(pair, speed));
    }
    if (has_walls) {
      ContactPair wall;
      wall.radius = r_a;
      wall.mass = m_a;
      wall.young = moduli_.young_pw[(size_t)a];
      wall.shear = moduli_.shear_pw[(size_t)a];
      contact_time = std::min(contact_time, duration(wall, wall_speed));
    }
  }
  // Explicit conduction: a particle's temperature relaxes towards its partners' at the rate
  // Σ H / C (W/K over J/K) of its contacts at the last step; forward Euler needs
  // Δt Σ H / C < 1 to keep it between them, kept with a factor 2.
  const double conduction_rate = -global[conduction];
  double conduction_limit = INFINITY;
  if (conduction_rate > 0) conduction_limit = 0.5 / conduction_rate;
  auto conductionLimit = [&]() {
    if (conduction_limit < *dt) {
      *dt = conduction_limit;
      char text[200];
      std::snprintf(text, sizeof text,
                    "contact-conduction limit 0.5 C/sum(H) = %.4g s of the most conductive particle (explicit in the "
                    "DEM step)",
                    conduction_limit);
      *limit = text;
    }
  };
  if (!std::isfinite(contact_time) || hold_) {
    *dt = 1e300;
    *limit = hold_ ? "particles held (-dem_hold_particles)" : "no particles";
    conductionLimit();
    PetscFunctionReturn(0);
  }
  // The epsd rolling spring spins a sphere on a wall at 2.37 mu_r sqrt(k_n/m) (rolling.h):
  // faster than the normal contact oscillates when mu_r > 0.42.
  if (epsd_rolling_) contact_time /= std::max(1.0, 2.37 * epsd_rolling_->rollingFriction());
  // A linear tangential spring stiffer than 2/7 k_n oscillates faster than the normal one:
  // its half period π sqrt(m_t/k_t) takes the contact time's place.
  contact_time /= tangential_speedup_;
  *dt = tsunagi::dem::stableTimeStep(contact_time, dt_fraction_);
  char text[320];
  std::snprintf(text, sizeof text,
                "contact-time limit (%g of the shortest contact time %.4g s, of the smallest, lightest particles at %g m/s%s; "
                "-dem_dt_fraction)",
                dt_fraction_, contact_time, speed,
                tangential_speedup_ > 1 ? ", the tangential spring's half period" : "");
  *limit = text;
  if (lubrication_) {
    // The bridge's viscous force F_N = C_N v_n relaxes the approach speed in m*/C_N, shortest
    // at the floor gap s_min of the smallest pair; the explicit step resolves it as it
    // resolves a contact (π/ω there, π m*/C_N here, times -dem_dt_fraction).
    double relaxation = INFINITY;
    for (PetscInt a = 0; a < S; ++a)
      for (PetscInt b = a; b < S; ++b) {
        const double r_a = global[(size_t)(2 * a)], m_a = global[(size_t)(2 * a + 1)];
        const double r_b = global[(size_t)(2 * b)], m_b = global[(size_t)(2 * b + 1)];
        if (!std::isfinite(r_a) || !std::isfinite(r_b)) continue;
        const double r_eff = r_a * r_b / (r_a + r_b), m_eff = m_a * m_b / (m_a + m_b);
        const double c_n = lubrication_->normalCoefficient(r_eff, lubrication_->effectiveGap(r_eff, 0.0), speed);
        relaxation = std::min(relaxation, m_eff / c_n);
      }
    const double lubrication_limit = dt_fraction_ * M_PI * relaxation;
    if (lubrication_limit < *dt) {
      *dt = lubrication_limit;
      std::snprintf(text, sizeof text,
                    "lubrication limit (%g x pi m*/C_N = %.4g s: the viscous force of a liquid bridge at the minimum "
                    "gap %g R* of the smallest particles; -dem_dt_fraction, -dem_lubrication_min_gap_ratio)",
                    dt_fraction_, lubrication_limit, lubrication_->minGapRatio());
      *limit = text;
    }
  }
  conductionLimit();
  if (nan_anywhere) *dt = NAN;
  PetscFunctionReturn(0);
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
  const bool moved_far = kick<true>(dt, rebuildLimit2());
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

void DemSolver::stressSums(double sums[18]) const {
  // Kinetic part from the peculiar velocities (the mean shear flow taken out).
  std::fill(sums, sums + 9, 0.0);
  std::copy(std::begin(virial_), std::end(virial_), sums + 9);
  const double y_middle = 0.5 * (box_.lo[1] + box_.hi[1]);
  for (PetscInt p = 0; p < set_.local; ++p) {
    double c[3];
    for (int k = 0; k < 3; ++k) c[k] = set_.velocity[3 * p + k];
    c[0] -= shear_rate_ * (set_.position[3 * p + 1] - y_middle);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) sums[3 * a + b] += set_.mass[p] * c[a] * c[b];
  }
}

PetscErrorCode DemSolver::diagnostics(DemDiagnostics *d) {
  PetscFunctionBeginUser;
  if (!forces_current_) {
    PetscCall(computeForces(0.0));
    forces_current_ = true;
  }
  double energy = 0;
  for (PetscInt p = 0; p < set_.local; ++p) {
    double v2 = 0, w2 = 0;
    for (int c = 0; c < 3; ++c) {
      v2 += set_.velocity[3 * p + c] * set_.velocity[3 * p + c];
      w2 += set_.angular_velocity[3 * p + c] * set_.angular_velocity[3 * p + c];
    }
    // Solid sphere: I = (2/5) m R².
    energy += 0.5 * set_.mass[p] * v2 + 0.5 * 0.4 * set_.mass[p] * set_.radius[p] * set_.radius[p] * w2;
  }
  double originals = 0;
  for (PetscInt p = 0; p < set_.local; ++p) originals += std::pow(coarseGrain(p), 3);
  double sums[4] = {energy, (double)contacts_, (double)set_.local, originals}, totals[4];
  PetscCallMPI(MPI_Allreduce(sums, totals, 4, MPI_DOUBLE, MPI_SUM, comm_));
  d->original_particles = totals[3];
  double overlap = max_overlap_;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &overlap, 1, MPI_DOUBLE, MPI_MAX, comm_));
  PetscCall(elasticEnergy(&d->elastic_energy));
  PetscCallMPI(MPI_Allreduce(wall_impulse_, d->wall_impulse, 3, MPI_DOUBLE, MPI_SUM, comm_));
  d->kinetic_energy = totals[0];
  d->contacts = (PetscInt)totals[1];
  d->particles = (PetscInt)totals[2];
  d->max_overlap = overlap;
  if (bridge_) PetscCall(bridgeDiagnostics(d));
  if (stress_) {
    // The mean over the steps since the last report (a collision lasts a small part of a
    // monitor interval: sampling one instant would catch few of them), else this instant.
    double local[18];
    if (stress_time_ > 0) {
      for (int k = 0; k < 18; ++k) local[k] = stress_sum_[k] / stress_time_;
    } else {
      stressSums(local);
    }
    std::fill(std::begin(stress_sum_), std::end(stress_sum_), 0.0);
    stress_time_ = 0;
    double total[18];
    PetscCallMPI(MPI_Allreduce(local, total, 18, MPI_DOUBLE, MPI_SUM, comm_));
    double volume = 1;
    for (int a = 0; a < dim_; ++a) volume *= box_.hi[a] - box_.lo[a];
    for (int k = 0; k < 9; ++k) {
      d->kinetic_stress[k] = total[k] / volume;
      d->stress[k] = (total[k] + total[9 + k]) / volume;
    }
  }
  if (agglomerates_) {
    Agglomerates found;
    PetscCall(findAgglomerates(&found));
    d->agglomerates = found.count;
    d->largest_agglomerate = found.largest_share;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::writeParticles(const std::string &dir, PetscInt index, double time) {
  PetscFunctionBeginUser;
  if (!forces_current_) { // the forces (and their fluid part) of the current positions
    PetscCall(computeForces(0.0));
    forces_current_ = true;
  }
  const PetscInt n = set_.local;
  const size_t un = (size_t)n;
  std::vector<PetscReal> contacts;
  PetscCall(contactCounts(&contacts));
  // Positions wrapped into the periodic box (between list builds they may lie up to half
  // the skin outside it).
  std::vector<PetscReal> position(set_.position.begin(), set_.position.begin() + 3 * n);
  std::vector<PetscReal> velocity(set_.velocity.begin(), set_.velocity.begin() + 3 * n);
  wrapPeriodic(position.data(), n, velocity.data());
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  std::vector<PetscReal> id(un), owner(un, (PetscReal)rank), species(un);
  for (size_t p = 0; p < un; ++p) {
    id[p] = (PetscReal)set_.id[p]; // exact below 2^53
    species[p] = (PetscReal)set_.species[p];
  }
  // An embedding scene's force on each particle (the gas's drag, pressure and buoyancy):
  // F + β (u - v) with the particle's current v (particle_store.h).
  std::vector<PetscReal> external_force(external_forcing_ ? 3 * un : 0);
  for (size_t p = 0; p < (external_forcing_ ? un : 0); ++p) {
    const PetscReal *e = &set_.external_force[kExternalWidth * p];
    for (int c = 0; c < 3; ++c)
      external_force[3 * p + c] = e[kExternalF + c] + e[kExternalBeta] * (e[kExternalU + c] - set_.velocity[3 * p + c]);
  }
  // Every dataset on every rank, also on one without particles (the writes are collective);
  // (N, 3) and (N) in the order of the ids.
  struct Dataset {
    const char *name;
    PetscInt width;
    const PetscReal *data;
  };
  std::vector<Dataset> datasets = {
      {"velocity", 3, velocity.data()},
      {"angular_velocity", 3, set_.angular_velocity.data()},
      {"radius", 1, set_.radius.data()},
      {"mass", 1, set_.mass.data()},
      {"id", 1, id.data()},
      {"species", 1, species.data()},
      // Contacts in force with particles and walls at the last force evaluation.
      {"contacts", 1, contacts.data()},
      // The owning rank, to see the decomposition (the one dataset that depends on it).
      {"rank", 1, owner.data()}};
  if (external_forcing_) datasets.push_back({"fluid_force", 3, external_force.data()});
  Agglomerates agglomerates;
  if (agglomerates_) {
    PetscCall(findAgglomerates(&agglomerates));
    datasets.push_back({"agglomerate", 1, agglomerates.label.data()});
    datasets.push_back({"agglomerate_share", 1, agglomerates.share.data()});
  }
  for (size_t f = 0; f < scalar_fields_.size(); ++f)
    datasets.push_back({scalar_fields_[f].c_str(), 1, set_.scalars[f].data()});
  output_layout_.attributes.clear();
  for (const Dataset &d : datasets)
    output_layout_.attributes.push_back({d.name, std::string("/") + d.name, (int)d.width});

  KeyOrder order;
  PetscCall(order.build(comm_, std::vector<PetscInt64>(set_.id.begin(), set_.id.begin() + n), "particle ids"));
  const std::string name = outputFileName("particles", index);
  PetscViewer viewer;
  PetscCall(PetscViewerHDF5Open(comm_, (dir + "/" + name).c_str(), FILE_MODE_WRITE, &viewer));
  PetscCall(order.write(viewer, "position", 3, position.data()));
  for (const Dataset &d : datasets) PetscCall(order.write(viewer, d.name, d.width, d.data));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "time", PETSC_REAL, &time));
  PetscCall(writeFrozenAttributes(viewer));
  PetscCall(PetscViewerDestroy(&viewer));

  OutputEntry entry;
  entry.time = time;
  entry.particles_file = name;
  entry.particles = order.globalCount();
  if (contact_output_) PetscCall(writeContacts(dir, index, time, &entry));
  output_series_.add(entry);
  PetscCall(writeXdmfIndex(comm_, dir + "/particles.xmf", output_series_.entries(), nullptr, &output_layout_));
  if (contact_output_)
    PetscCall(writeXdmfIndex(comm_, dir + "/contacts.xmf", output_series_.entries(), nullptr, nullptr, contactLayout()));
  PetscFunctionReturn(0);
}

} // namespace tsunagi::dem
