// DemSolver's force evaluation: the pair and wall contact loops (the scalar loop and the
// batched, vectorized kernel), the hot records they read, computeForces, and the memory
// count (it needs the batch's size).
#include "dem/dem_solver.h"
#include "dem/contact_loops.h"
#include "dem/contact_output.h"

#include "core/memory.h"

#include <algorithm>
#include <cmath>

namespace tsunagi::dem {

namespace {
using detail::cross;
} // namespace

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
    tangentialForce(pair, p, o, state, n, law.contactOverlap(pair, overlap), rp, ro, f_n, dt, wall_motion, f_o,
                    n_x_f);
    // f_o acts on o at -ro n, -f_o on p at +rp n: torques lever × force.
    for (int c = 0; c < 3; ++c) {
      acc[kAcc * p + kAccF + c] -= f_o[c];
      acc[kAcc * p + kAccT + c] -= rp * n_x_f[c];
      if (!wall) {
        acc[kAcc * o + kAccF + c] += f_o[c];
        acc[kAcc * o + kAccT + c] -= ro * n_x_f[c];
      }
    }
  }
  if (rolling_) {
    double omega_rel[3], m_p[3];
    for (int c = 0; c < 3; ++c)
      omega_rel[c] = hot[kHot * p + kHotW + c] -
                     (wall ? (wall_motion ? wall_motion[3 + c] : 0.0) : hot[kHot * o + kHotW + c]);
    const RollingBodies bodies{a.mass[p], a.radius[p], wall ? 0.0 : a.mass[o], wall ? 0.0 : a.radius[o], wall};
    visitRolling(*rolling_, [&](const auto &model) {
      model.contactTorque(law, pair, overlap, f_n, bodies, n, omega_rel, dt, state + rolling_offset_, m_p);
    });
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
    else if constexpr (!NormalLaw::adhesive) // an adhesive law keeps a history (batchedPairs())
      batchedPairForces(law, NoFriction{}, dt);
    return;
  }
  // The partner's data from one record (hot_) and its forces into one (acc_): a partner
  // costs two cache lines to read and one to write, not one per array.
  const double *hot = hot_.data();
  double *acc = acc_.data();
  const bool friction = tangential_ || rolling_;
  PetscInt contacts = 0;
  double max_overlap = 0;
  const PetscInt S = moduli_.species;
  const double *young = moduli_.young_pp.data(), *shear = moduli_.shear_pp.data();
  const Cohesion *cohesion = cohesion_ ? &*cohesion_ : nullptr;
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
    if constexpr (!NormalLaw::adhesive) {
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
    }
    const double *hi = &hot[kHot * i], *hj = &hot[kHot * j];
    const double approach = (hi[kHotV] - hj[kHotV]) * normal[0] + (hi[kHotV + 1] - hj[kHotV + 1]) * normal[1] +
                            (hi[kHotV + 2] - hj[kHotV + 2]) * normal[2];
    const double r_i = hi[kHotR], r_j = hj[kHotR];
    // Local to the contact: the compiler then knows the force stores do not touch it, and
    // keeps its fields (and their roots) in registers across the models.
    const ContactPair pair = recordPair(hot, kHot * i, kHot * j, S, young, shear);
    if constexpr (NormalLaw::adhesive) { // a gap: only a contact that has touched holds, up to the law's reach
      if (!law.holds(pair, overlap, pair_history_.touching[(size_t)q])) {
        pair_history_.release((size_t)q, W);
        return;
      }
    }
    const double f = law.force(pair, overlap, approach);
    // The attraction acts along the normal only: friction and rolling resistance below see
    // the repulsive force f (no adhesion-enhanced Coulomb limit), with a rescaled attraction
    // the one the original contact would carry (-dem_cohesion_friction).
    const double attraction = cohesion ? cohesion->force(pair, overlap) : 0.0;
    double f_net = f - attraction;
    const double f_friction = law.frictionLoad(pair, overlap, f) + friction_restore_ * attraction;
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
    } else if constexpr (NormalLaw::adhesive) {
      pair_history_.touch((size_t)q, W); // the mark that the pair has touched
    }
    ++contacts;
    max_overlap = std::max(max_overlap, overlap / std::min(r_i, r_j));
  };
  auto miss = [&](PetscInt i, PetscInt j, int q) {
    if (bridges) ruptureBridge(i, j, (size_t)q);
    pair_history_.release((size_t)q, W);
  };
  const double range = std::max(cohesion_range_, adhesionRange()); // the gaps visited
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
    forEachPairContact(measured, miss, range);
    for (int k = 0; k < 9; ++k) virial_[k] += virial[k];
  } else {
    forEachPairContact(visit, miss, range);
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
  // One byte: it makes GCC vectorize the kernel 64 contacts wide (eight vectors per value),
  // whose independent gathers overlap; 8 wide was 10-15 % slower (benchmarks/README.md).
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
  // An adhesive law's contacts that have touched hold across gaps up to its reach.
  const double range = NormalLaw::adhesive ? adhesionRange() : 0.0;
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
      const double reach = hot[ai + kHotR] + hot[aj + kHotR] + range;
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
  const char *__restrict was_touching = pair_history_.touching.data();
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
    const ContactPair pair = recordPair(hot, ai, aj, S, young, shear);
    // Touching at a point (overlap 0) or NaN: no force, and the history is released; an
    // adhesive law's contact that touched holds across a gap up to its reach.
    batch.touching[b] = local_law.holds(pair, overlap, NormalLaw::adhesive && was_touching[batch.slot[b]]);
    // Each reading of the records once (a gather of 8 for each): p's and o's below are these.
    const double v_i[3] = {hot[ai + kHotV], hot[ai + kHotV + 1], hot[ai + kHotV + 2]};
    const double v_j[3] = {hot[aj + kHotV], hot[aj + kHotV + 1], hot[aj + kHotV + 2]};
    const double approach =
        (v_i[0] - v_j[0]) * normal[0] + (v_i[1] - v_j[1]) * normal[1] + (v_i[2] - v_j[2]) * normal[2];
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
      const int s = kState * batch.slot[b];
      double state[kState], f_o[3], n_x_f[3];
      for (int c = 0; c < kState; ++c) state[c] = spring[s + c];
      detail::contactFriction(friction_model, pair, local_law.contactOverlap(pair, overlap),
                              local_law.frictionLoad(pair, overlap, f), n_po, v_p, w_p, v_o, w_o, r_p, r_o, dt, state,
                              f_o, n_x_f);
      for (int c = 0; c < kState; ++c) batch.spring[c][b] = state[c];
      // f_o acts on o at -r_o n_po, -f_o on p at +r_p n_po: torques lever × force.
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
  const bool friction = tangential_ || rolling_;
  const PetscInt W = history_width_;
  auto visit = [&](size_t c, PetscInt p, const double n[3], double overlap) {
    // The wall impulse (DemDiagnostics) takes what this contact adds to the particle's
    // force, friction included; a body's wall the reaction.
    double *force = &acc_[kAcc * p + kAccF];
    const double before[3] = {force[0], force[1], force[2]};
    const int body = walls[(size_t)candidates[c].wall].body;
    if (!NormalLaw::adhesive && !(overlap > 0)) { // a gap within the cohesion's range: the attraction alone
      ContactPair gap_pair;
      gap_pair.radius = a.radius[p]; // a plane: R* = R
      const double attraction = cohesion_->force(gap_pair, overlap);
      for (int k = 0; k < 3; ++k) {
        force[k] -= attraction * n[k];
        wall_impulse_[k] -= attraction * n[k] * dt;
        if (body >= 0) body_walls_[(size_t)body].impulse[k] += attraction * n[k] * dt;
      }
      if (friction) history->release(c, W);
      return;
    }
    const WallContact contact = wallContact(law, walls[(size_t)candidates[c].wall], p, n, overlap);
    if (!law.holds(contact.pair, overlap, NormalLaw::adhesive && history->touching[c])) {
      history->release(c, W); // a gap: only a contact that has touched holds, up to the law's reach
      return;
    }
    const double f_net = contact.f_net;
    for (int c = 0; c < 3; ++c) acc_[kAcc * p + kAccF + c] += f_net * n[c];
    if (friction) {
      // The wall is body o; the normal from the particle to it is -n.
      const double n_pw[3] = {-n[0], -n[1], -n[2]};
      frictionForces(law, contact.pair, p, -1, history->touch(c, W), n_pw, overlap, a.radius[p] - 0.5 * overlap, 0.0,
                     contact.f_friction, dt, Shape::moves ? contact.motion : nullptr);
    } else if (NormalLaw::adhesive) {
      history->touch(c, W);
    }
    for (int k = 0; k < 3; ++k) wall_impulse_[k] += (force[k] - before[k]) * dt;
    if (body >= 0)
      for (int k = 0; k < 3; ++k) body_walls_[(size_t)body].impulse[k] -= (force[k] - before[k]) * dt;
    if constexpr (std::is_same_v<Shape, TriangleWall>)
      addMeshImpulse(walls[(size_t)candidates[c].wall].mesh, p, n, overlap, before, force, dt);
    ++contacts_;
    max_overlap_ = std::max(max_overlap_, overlap / a.radius[p]);
  };
  auto release = [&](size_t c) { history->release(c, W); };
  const double range = std::max(wall_cohesion_range_, adhesionRange());
  if constexpr (std::is_same_v<Shape, TriangleWall>) {
    // A contact that crossed onto a neighbouring triangle takes the spring it had.
    auto handover = [&](size_t from, size_t to) {
      if (W == 0 || history->touching[to] || !history->touching[from]) return false;
      std::copy_n(&history->state[from * (size_t)W], W, &history->state[to * (size_t)W]);
      history->touching[to] = 1;
      history->release(from, W);
      return true;
    };
    forEachTriangleContact(candidates, visit, release, handover, range);
  } else {
    forEachWallContact(walls, candidates, visit, release, range);
  }
}

void DemSolver::addMeshImpulse(int mesh, PetscInt p, const double n[3], double overlap, const double before[3],
                               const double after[3], double dt) {
  // The mesh takes the reaction at the contact point, x - (r - δ/2) n; its angular impulse
  // about the axis point.
  double *impulse = meshes_.impulse((size_t)mesh);
  const std::array<double, 3> &centre = meshes_.axisPoint((size_t)mesh);
  double arm[3], f[3];
  for (int k = 0; k < 3; ++k) {
    f[k] = -(after[k] - before[k]) * dt;
    arm[k] = set_.position[(size_t)(3 * p + k)] - (set_.radius[(size_t)p] - 0.5 * overlap) * n[k] - centre[(size_t)k];
    impulse[k] += f[k];
  }
  impulse[3] += arm[1] * f[2] - arm[2] * f[1];
  impulse[4] += arm[2] * f[0] - arm[0] * f[2];
  impulse[5] += arm[0] * f[1] - arm[1] * f[0];
}

// restrict holds for function parameters (see kickParticles), so the packing is a static
// member with the arrays as parameters.
void DemSolver::packHotRecords(size_t n, const PetscReal *__restrict x, const PetscReal *__restrict v,
                               const PetscReal *__restrict w, const PetscReal *__restrict r,
                               const PetscReal *__restrict m, const PetscInt64 *__restrict id,
                               const PetscInt *__restrict species, double *__restrict hot,
                               double *__restrict acc) {
  for (size_t p = 0; p < n; ++p) {
    if (acc)
      for (size_t c = 0; c < kAcc; ++c) acc[kAcc * p + c] = 0.0; // in the same pass: one sweep, not two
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

void DemSolver::loadHotRecords(bool zero_accumulators) {
  const ParticleSet &a = set_;
  const size_t total = (size_t)a.total();
  hot_.resize(kHot * total);
  if (zero_accumulators) acc_.resize(kAcc * total);
  packHotRecords(total, a.position.data(), a.velocity.data(), a.angular_velocity.data(), a.radius.data(),
                 a.mass.data(), a.id.data(), a.species.data(), hot_.data(),
                 zero_accumulators ? acc_.data() : nullptr);
}

PetscErrorCode DemSolver::computeForces(double dt) {
  PetscFunctionBeginUser;
  ParticleSet &a = set_;
  const size_t total = (size_t)a.total();
  loadHotRecords(true);
  if (contact_output_) keepContactInputs(dt);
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
    forEachWallKind([&](const auto &walls, const std::vector<WallCandidate> &candidates, CandidateHistory &history,
                        size_t, int) { wallForces(law, walls, candidates, &history, dt); });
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
  return store_.bytes() + set_.bytes() + halo_.bytes() + neighbors_.bytes() + bytesOf(plane_candidates_) +
         bytesOf(box_candidates_) + bytesOf(cylinder_candidates_) + bytesOf(sphere_candidates_) +
         bytesOf(triangle_candidates_) + pair_history_.bytes() + plane_history_.bytes() + box_history_.bytes() +
         cylinder_history_.bytes() + sphere_history_.bytes() + triangle_history_.bytes() + meshes_.bytes() +
         bytesOf(hot_) + bytesOf(acc_) + bytesOf(reference_positions_) + bytesOf(ghosted_temperature_) + bytesOf(ghosted_liquid_) +
         bytesOf(heat_rate_) + bytesOf(conductance_sum_) + (contact_batch_ ? sizeof(ContactBatch) : 0) +
         (contact_output_ ? contact_output_->bytes() : 0);
}

} // namespace tsunagi::dem
