// DemSolver's neighbour and wall lists and the contact histories across their builds: the
// skin, periodic wrapping, migration and the cell order of the owned particles, the lists
// themselves, and the per-particle history slots that carry each contact through a build.
#include "dem/dem_solver.h"

#include "core/memory.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace tsunagi::dem {

double DemSolver::adhesionRange() const {
  if (!contact_ || !contact_->adhesive()) return 0.0;
  // The reach grows with R* and falls with E*: R* = r_max bounds a pair's (R1 R2/(R1 + R2))
  // and a wall's (R).
  double range = 0;
  ContactPair pair;
  pair.radius = r_max_;
  for (double young : moduli_.young_pp) pair.young = young, range = std::max(range, contact_->reach(pair));
  for (double young : moduli_.young_pw) pair.young = young, range = std::max(range, contact_->reach(pair));
  return range;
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
  std::vector<PetscInt> &start = set_.history_start;
  if (start.empty()) return;
  // The history entries by particle in the new order.
  const size_t W = (size_t)set_.history_width;
  std::vector<PetscInt> new_start((size_t)n + 1, 0);
  for (size_t q = 0; q < keys.size(); ++q) {
    const PetscInt p = keys[q].second;
    new_start[q + 1] = new_start[q] + (start[(size_t)p + 1] - start[(size_t)p]);
  }
  std::vector<PetscInt64> key(set_.history_key.size());
  std::vector<PetscReal> state(set_.history_state.size());
  for (size_t q = 0; q < keys.size(); ++q) {
    const size_t from = (size_t)start[(size_t)keys[q].second], count = (size_t)(new_start[q + 1] - new_start[q]);
    std::copy_n(&set_.history_key[from], count, &key[(size_t)new_start[q]]);
    std::copy_n(&set_.history_state[W * from], W * count, &state[W * (size_t)new_start[q]]);
  }
  start.swap(new_start);
  set_.history_key.swap(key);
  set_.history_state.swap(state);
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
  PetscCall(countParticles(&before));
  set_.resizeGhosts(0);
  PetscMPIInt ranks;
  PetscCallMPI(MPI_Comm_size(comm_, &ranks));
  // On one rank every particle stays where it is: the round trip through the swarm (two
  // copies of every field and DMSwarm's migration) would leave the set as it was. It cost
  // about 3 % of a softened coupled bed, whose list is rebuilt every 20 steps.
  if (ranks > 1) {
    // Only the particles that leave this rank go through the swarm; the others stay in the
    // set, in their order, and the arrivals come after them.
    PetscMPIInt rank;
    PetscCallMPI(MPI_Comm_rank(comm_, &rank));
    std::vector<char> leaving((size_t)set_.local);
    for (PetscInt p = 0; p < set_.local; ++p) leaving[(size_t)p] = decomposition_->owner(&set_.position[3 * (size_t)p]) != rank;
    PetscCall(store_.writeFrom(set_, &leaving));
    set_.removeOwned(leaving);
    PetscCall(store_.migrate(*decomposition_));
    PetscCall(store_.moveInto(&set_, true));
    PetscCall(countParticles(&after));
    PetscCheck(after == before, comm_, PETSC_ERR_PLIB, "Particle migration lost particles: %d before, %d after",
               (int)before, (int)after);
  } else {
    after = set_.local;
  }
  particle_count_ = after;
  sortByCell();
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::countParticles(PetscInt *count) {
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Allreduce(&set_.local, count, 1, MPIU_INT, MPI_SUM, comm_));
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
  neighbors_.keep_reference_positions = false; // reference_positions_ holds the owned ones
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
  partners.resize((size_t)kept); // no shifts: the search box has no periodic axis
  findWallCandidates();
  loadHistories();
  // The force loop's records are sized to the particles at every evaluation: room for these.
  resizeWithSlack(hot_, kHot * (size_t)n);
  resizeWithSlack(acc_, kAcc * (size_t)n);
  reference_positions_.assign(set_.position.begin(), set_.position.begin() + 3 * set_.local);
  PetscFunctionReturn(0);
}

void DemSolver::findWallCandidates() {
  // A particle moves at most half the skin between builds and a wall at most the other half
  // (a moving body's: bodyWallsMovedFar), so one that can touch a wall before the next build
  // is now within the skin of it.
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
  find(spheres_, &sphere_candidates_);
  for (BodyWall &b : body_walls_) b.shift_at_build = b.shift;
  // The triangles through the meshes' bins, particle by particle (a particle's run of
  // candidates is what forEachTriangleContact takes together).
  triangle_candidates_.clear();
  if (meshes_.empty()) return;
  const double extra = wallListRange() + skin_;
  meshes_.makeBins({box_.lo[0], box_.lo[1], box_.lo[2]}, {box_.hi[0], box_.hi[1], box_.hi[2]}, r_max_ + extra);
  const std::vector<TriangleWall> &triangles = meshes_.triangles();
  for (PetscInt p = 0; p < set_.local; ++p) {
    const double *x = &set_.position[(size_t)(3 * p)], reach = set_.radius[(size_t)p] + extra;
    meshes_.forEachNearTriangle(x, [&](size_t t) {
      double overlap, n[3];
      if (triangles[t].contact(x, reach, &overlap, n)) triangle_candidates_.push_back({p, (PetscInt)t});
    });
  }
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
  // A wall contact's key: -(the wall's index + 1).
  forEachWallKind([&](const auto &, const std::vector<WallCandidate> &candidates, CandidateHistory &history,
                      size_t first, int) {
    for (size_t c = 0; c < candidates.size(); ++c)
      f(candidates[c].particle, -((PetscInt64)first + (PetscInt64)candidates[c].wall + 1),
        &history.state[(size_t)W * c], &history.touching[c]);
  });
}

PetscErrorCode DemSolver::storeHistories() {
  PetscFunctionBeginUser;
  if (history_width_ == 0) PetscFunctionReturn(0);
  const PetscInt W = history_width_, K = set_.history_slots;
  // Room for each keeper's contacts in force, then each contact into the first entry of its
  // keeper that is free or has its key (the first K of them, as K slots would take them).
  std::vector<PetscInt> &start = set_.history_start;
  start.assign((size_t)set_.local + 1, 0);
  forEachCandidateHistory([&](PetscInt p, PetscInt64, const PetscReal *, const char *touching) {
    if (*touching) ++start[(size_t)p + 1];
  });
  for (PetscInt p = 0; p < set_.local; ++p) start[(size_t)p + 1] += start[(size_t)p];
  std::vector<PetscInt64> &keys = set_.history_key;
  keys.assign((size_t)start[(size_t)set_.local], kFreeSlot);
  set_.history_state.assign((size_t)W * keys.size(), 0.0);
  PetscInt64 overflow = -1;
  forEachCandidateHistory([&](PetscInt p, PetscInt64 key, const PetscReal *state, const char *touching) {
    if (!*touching) return;
    PetscInt e = start[(size_t)p];
    while (keys[(size_t)e] != key && keys[(size_t)e] != kFreeSlot) ++e; // e < start[p + 1]: p's count has this one
    if (keys[(size_t)e] == kFreeSlot) {
      if (e - start[(size_t)p] == K) {
        overflow = std::max(overflow, (PetscInt64)set_.id[(size_t)p]);
        return;
      }
      keys[(size_t)e] = key;
    }
    std::copy_n(state, W, &set_.history_state[(size_t)(W * e)]);
  });
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &overflow, 1, MPIU_INT64, MPI_MAX, comm_));
  PetscCheck(overflow < 0, comm_, PETSC_ERR_USER_INPUT,
             "Particle %lld has more than %d contacts with history at once; raise -dem_history_slots",
             (long long)overflow, (int)set_.history_slots);
  PetscFunctionReturn(0);
}

void DemSolver::loadHistories() {
  const PetscInt W = history_width_;
  pair_history_.reset(neighbors_.partners.size(), W);
  forEachWallKind([&](const auto &, const std::vector<WallCandidate> &candidates, CandidateHistory &history, size_t,
                      int) { history.reset(candidates.size(), W); });
  const std::vector<PetscInt> &start = set_.history_start;
  if (W > 0 && !start.empty()) {
    // Every contact in force at the build is a candidate now (it is within reach).
    forEachCandidateHistory([&](PetscInt p, PetscInt64 key, PetscReal *state, char *touching) {
      for (PetscInt e = start[(size_t)p]; e < start[(size_t)p + 1]; ++e)
        if (set_.history_key[(size_t)e] == key) {
          std::copy_n(&set_.history_state[(size_t)(W * e)], W, state);
          *touching = 1;
          return;
        }
    });
  }
  set_.releaseHistory(); // the candidates hold it until the next build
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

} // namespace tsunagi::dem
