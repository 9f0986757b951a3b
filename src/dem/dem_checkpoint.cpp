// The particles' part of a checkpoint (core/checkpoint.h).
//
// Bit-for-bit continuation needs more than the particles: the force loop sums in the order
// of the neighbour list, which was built from the positions at the last build, and the next
// build comes when some particle has moved half that build's skin from there. So the checkpoint
// keeps each rank's particles in their order with those reference positions, and a restart
// on the same ranks rebuilds the ghosts and lists from the reference positions (the same
// lists, the same ghost shifts), then puts the current positions back.
#include "dem/dem_solver.h"

#include <algorithm>
#include <cmath>

namespace tsunagi::dem {

namespace {

// History keys as reals: ids and wall keys are exact below 2^53; the free-slot mark is not
// representable, so it is stored as -2^53 (no wall index comes near it).
constexpr double kFreeSlotReal = -9007199254740992.0;
double keyToReal(PetscInt64 key) { return key == kFreeSlot ? kFreeSlotReal : (double)key; }
PetscInt64 realToKey(double key) { return key == kFreeSlotReal ? kFreeSlot : (PetscInt64)key; }

// The per-rank values `name`, `count` per rank, summed into `sums`: this rank's own on the same
// layout, every rank's on rank 0 otherwise (diagnostics() adds the ranks up). A count that does
// not divide them is another scene's: "has the <what> of other <whose>: restart with the <options>".
PetscErrorCode readRankSums(CheckpointReader &file, const char *name, size_t count, const char *what,
                            const char *whose, const char *options, std::vector<double> *sums) {
  PetscFunctionBeginUser;
  std::vector<double> values;
  PetscCall(file.readRankValues(name, &values));
  PetscCheck(values.size() % count == 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "The checkpoint %s has the %s of other %s: restart with the %s of the run that wrote it",
             file.path().c_str(), what, whose, options);
  sums->assign(count, 0.0);
  for (size_t r = 0; r < values.size(); ++r) (*sums)[r % count] += values[r];
  PetscFunctionReturn(0);
}

// One rank's "rank_state": wall impulse (3), wall heat, conduction rate, contacts, largest
// overlap, then the virial (9), the stress sums (18) and the time they span.
constexpr size_t kStateVirial = 7, kStateStress = kStateVirial + 9, kStateTime = kStateStress + 18,
                 kStateRecord = kStateTime + 1;

template <class T> std::vector<double> asReals(const std::vector<T> &v, size_t n) {
  return std::vector<double>(v.begin(), v.begin() + (std::ptrdiff_t)n);
}

} // namespace

PetscErrorCode DemSolver::writeCheckpoint(CheckpointWriter &file) {
  PetscFunctionBeginUser;
  // The contacts' history to their keepers (what a build does first; the next build does it
  // again, so the run goes on unchanged).
  PetscCall(storeHistories());
  const size_t n = (size_t)set_.local, K = (size_t)set_.history_slots, W = (size_t)set_.history_width;
  PetscCall(file.pushGroup("/dem"));
  PetscCall(file.writeValues("layout", {(double)dim_, (double)K, (double)W, (double)scalar_fields_.size(),
                                        external_forcing_ ? 1.0 : 0.0, (double)decomposition_->blocks(0),
                                        (double)decomposition_->blocks(1), (double)decomposition_->blocks(2)}));
  PetscCall(file.writeValues("next_id", {(double)store_.nextId()}));
  PetscCall(file.writeValues("neighbor_skin", {skin_}));
  // Lees-Edwards: how far the images have slid, now and at the last build.
  PetscCall(file.writeValues("shear_offset", {shear_offset_, shear_offset_at_build_}));
  PetscCall(file.writeRankValues("position", asReals(set_.position, 3 * n)));
  PetscCall(file.writeRankValues("reference_position", asReals(reference_positions_, 3 * n)));
  PetscCall(file.writeRankValues("velocity", asReals(set_.velocity, 3 * n)));
  PetscCall(file.writeRankValues("angular_velocity", asReals(set_.angular_velocity, 3 * n)));
  PetscCall(file.writeRankValues("force", asReals(set_.force, 3 * n)));
  PetscCall(file.writeRankValues("torque", asReals(set_.torque, 3 * n)));
  PetscCall(file.writeRankValues("radius", asReals(set_.radius, n)));
  PetscCall(file.writeRankValues("mass", asReals(set_.mass, n)));
  PetscCall(file.writeRankValues("id", asReals(set_.id, n)));
  PetscCall(file.writeRankValues("species", asReals(set_.species, n)));
  if (external_forcing_) {
    std::vector<double> used(kExternalUsed * n);
    for (size_t p = 0; p < (size_t)n; ++p)
      std::copy_n(&set_.external_force[kExternalWidth * p], kExternalUsed, &used[kExternalUsed * p]);
    PetscCall(file.writeRankValues("external_force", used));
  }
  for (size_t f = 0; f < scalar_fields_.size(); ++f)
    PetscCall(file.writeRankValues("scalar_" + scalar_fields_[f], asReals(set_.scalars[f], n)));
  if (K > 0) {
    // Only the slots in use (most are free: a particle keeps the history of the contacts
    // it is the keeper of), each with the file position of its slot: particle index in the
    // file's order (this rank's offset + p) times K plus the slot.
    PetscInt64 offset;
    PetscCall(rankOffset(comm_, (PetscInt64)n, &offset));
    std::vector<double> where, keys, state;
    const std::vector<PetscInt> &start = set_.history_start;
    for (size_t p = 0; p < n; ++p) {
      PetscInt64 slot = (PetscInt64)K * (offset + (PetscInt64)p); // a particle's contacts fill its first slots
      for (PetscInt e = start[p]; e < start[p + 1]; ++e) {
        if (set_.history_key[(size_t)e] == kFreeSlot) continue;
        where.push_back((double)slot++);
        keys.push_back(keyToReal(set_.history_key[(size_t)e]));
        state.insert(state.end(), set_.history_state.begin() + (std::ptrdiff_t)(W * (size_t)e),
                     set_.history_state.begin() + (std::ptrdiff_t)(W * (size_t)(e + 1)));
      }
    }
    PetscCall(file.writeRankValues("history_slot", where));
    PetscCall(file.writeRankValues("history_key", keys));
    PetscCall(file.writeRankValues("history_state", state));
  }
  set_.releaseHistory(); // the candidates keep the history
  // Per rank: its sums of the last evaluation (the stress's contact part, the virial, too).
  std::vector<double> state = {wall_impulse_[0], wall_impulse_[1], wall_impulse_[2], wall_heat_, conduction_rate_,
                               (double)contacts_, max_overlap_};
  state.insert(state.end(), std::begin(virial_), std::end(virial_));
  state.insert(state.end(), std::begin(stress_sum_), std::end(stress_sum_));
  state.push_back(stress_time_);
  PetscCheck(state.size() == kStateRecord, PETSC_COMM_SELF, PETSC_ERR_PLIB, "rank_state has %d values, not %d",
             (int)state.size(), (int)kStateRecord);
  PetscCall(file.writeRankValues("rank_state", state));
  if (!own_walls_.empty()) PetscCall(file.writeRankValues("own_wall_heat", own_wall_heat_));
  if (!body_walls_.empty()) {
    std::vector<double> impulses;
    for (const BodyWall &b : body_walls_) impulses.insert(impulses.end(), b.impulse, b.impulse + 3);
    PetscCall(file.writeRankValues("body_impulse", impulses));
    // Where each body's wall is and was at the last build, and its velocity (the same on every rank).
    std::vector<double> places;
    for (const BodyWall &b : body_walls_) {
      const std::array<double, 3> v = b.kind == BodyWall::Kind::Cylinder ? cylinders_[b.index].velocity
                                      : b.kind == BodyWall::Kind::Sphere ? spheres_[b.index].velocity
                                                                         : boxes_[b.index].velocity;
      for (const std::array<double, 3> *a : {&b.shift, &b.shift_at_build, &v}) places.insert(places.end(), a->begin(), a->end());
    }
    PetscCall(file.writeValues("body_wall_places", places));
  }
  if (!meshes_.empty()) { // the meshes' impulses, and where they are and were at the last build (s)
    PetscCall(file.writeRankValues("mesh_impulse", meshes_.impulses()));
    PetscCall(file.writeValues("mesh_times", {meshes_.time(), meshes_.binsTime()}));
  }
  PetscCall(wall_patches_.writeCheckpoint(file));
  PetscCall(file.writeSeries("output_series", output_series_));
  PetscCall(writeFrozenState(file));
  PetscCall(file.popGroup());
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::readCheckpoint(CheckpointReader &file, bool continue_series) {
  std::vector<double> layout, next_id;
  PetscFunctionBeginUser;
  PetscCall(file.pushGroup("/dem"));
  PetscCall(file.readValues("layout", &layout, 8));
  const PetscInt K = set_.history_slots, W = set_.history_width;
  PetscCheck(layout[0] == dim_ && layout[1] == K && layout[2] == W && layout[3] == (double)scalar_fields_.size() &&
                 layout[4] == (external_forcing_ ? 1.0 : 0.0),
             comm_, PETSC_ERR_USER_INPUT,
             "The checkpoint %s holds %dD particles with %d history slots of %d values, %d scalar fields and%s gas "
             "forcing; this scene has %dD, %d slots of %d, %d fields and%s: restart with the options of the run that "
             "wrote it (-dem_history_slots, the contact models, -heat, -mass, -fluid)",
             file.path().c_str(), (int)layout[0], (int)layout[1], (int)layout[2], (int)layout[3],
             layout[4] != 0 ? "" : " no", dim_, (int)K,
             (int)W, (int)scalar_fields_.size(), external_forcing_ ? "" : " no");
  PetscCall(file.readValues("next_id", &next_id, 1));
  // The skin of the last build: the lists rebuilt from it are that build's, and the next
  // build comes when the particles have moved half of it.
  std::vector<double> skin;
  PetscCall(file.readValues("neighbor_skin", &skin, 1));
  skin_ = std::clamp(skin[0], skin_min_, skin_max_);
  std::vector<double> shear;
  PetscCall(file.readValues("shear_offset", &shear, 2));
  const double shear_now = shear[0];
  shear_offset_ = shear[1]; // the last build's, for the lists rebuilt below
  // The same blocks on the same ranks: each rank reads its own particles back in order.
  bool same_layout = file.sameRanks();
  for (int a = 0; a < 3; ++a) same_layout = same_layout && layout[(size_t)(5 + a)] == decomposition_->blocks(a);

  std::vector<double> position, reference, velocity, spin, force, torque, radius, mass, id, species;
  auto read = [&](const char *name, std::vector<double> *v) { return file.readRankValues(name, v); };
  PetscCall(read("position", &position));
  PetscCall(read("reference_position", &reference));
  PetscCall(read("velocity", &velocity));
  PetscCall(read("angular_velocity", &spin));
  PetscCall(read("force", &force));
  PetscCall(read("torque", &torque));
  PetscCall(read("radius", &radius));
  PetscCall(read("mass", &mass));
  PetscCall(read("id", &id));
  PetscCall(read("species", &species));
  const size_t n = radius.size();
  ParticleSet &a = set_;
  a.local = (PetscInt)n;
  a.resizeGhosts(0);
  std::copy(position.begin(), position.end(), a.position.begin());
  std::copy(velocity.begin(), velocity.end(), a.velocity.begin());
  std::copy(spin.begin(), spin.end(), a.angular_velocity.begin());
  std::copy(force.begin(), force.end(), a.force.begin());
  std::copy(torque.begin(), torque.end(), a.torque.begin());
  std::copy(radius.begin(), radius.end(), a.radius.begin());
  std::copy(mass.begin(), mass.end(), a.mass.begin());
  for (size_t p = 0; p < n; ++p) {
    a.id[p] = (PetscInt64)id[p];
    a.species[p] = (PetscInt)species[p];
    PetscCheck(a.species[p] >= 0 && a.species[p] < (PetscInt)materials_.size(), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "The checkpoint %s has particles of species %d; this scene has %d species", file.path().c_str(),
               (int)a.species[p], (int)materials_.size());
  }
  std::vector<double> values;
  if (external_forcing_) {
    PetscCall(read("external_force", &values));
    PetscCheck(values.size() == kExternalUsed * n, PETSC_COMM_SELF, PETSC_ERR_FILE_READ,
               "The checkpoint %s has %zu external-force values for %zu particles, not %zu each", file.path().c_str(),
               values.size(), n, kExternalUsed);
    a.external_force.assign(kExternalWidth * n, 0.0);
    for (size_t p = 0; p < n; ++p)
      std::copy_n(&values[kExternalUsed * p], kExternalUsed, &a.external_force[kExternalWidth * p]);
  }
  for (size_t f = 0; f < scalar_fields_.size(); ++f) {
    PetscCall(file.readRankValues("scalar_" + scalar_fields_[f], &values));
    a.scalars[f].assign(values.begin(), values.end());
  }
  a.releaseHistory();
  if (K > 0) {
    // The slots in use, at their file positions less this rank's offset in the file (on the
    // same layout; otherwise rank 0 holds every particle in the file's order).
    PetscInt64 offset;
    PetscCall(rankOffset(comm_, (PetscInt64)n, &offset));
    if (!file.sameRanks()) offset = 0;
    std::vector<double> where, keys, state;
    PetscCall(read("history_slot", &where));
    PetscCall(read("history_key", &keys));
    PetscCall(read("history_state", &state));
    // Each particle's contacts in the order of their slots (ParticleSet's history entries).
    std::vector<std::pair<PetscInt64, size_t>> slots; // slot of this rank's particles, entry in the file
    for (size_t u = 0; u < where.size(); ++u) {
      const PetscInt64 q = (PetscInt64)where[u] - (PetscInt64)K * offset;
      PetscCheck(q >= 0 && q < (PetscInt64)(K * (PetscInt)n), PETSC_COMM_SELF, PETSC_ERR_FILE_READ,
                 "The checkpoint %s is damaged: a contact-history slot lies outside its particles", file.path().c_str());
      slots.push_back({q, u});
    }
    std::sort(slots.begin(), slots.end());
    a.history_start.assign(n + 1, 0);
    for (const auto &slot : slots) ++a.history_start[(size_t)(slot.first / K) + 1];
    for (size_t p = 0; p < n; ++p) a.history_start[p + 1] += a.history_start[p];
    for (const auto &slot : slots) {
      a.history_key.push_back(realToKey(keys[slot.second]));
      a.history_state.insert(a.history_state.end(), state.begin() + (std::ptrdiff_t)(W * slot.second),
                             state.begin() + (std::ptrdiff_t)(W * (slot.second + 1)));
    }
  }
  if (continue_series) PetscCall(file.readSeries("output_series", &output_series_));
  PetscCall(read("rank_state", &values));
  std::vector<std::array<double, 3>> body_velocity(body_walls_.size(), {0, 0, 0});
  if (!own_walls_.empty()) { // the heat through each wall of its own temperature: this rank's, or all on rank 0
    bool present;
    PetscCall(file.has("own_wall_heat", &present));
    PetscCheck(present, comm_, PETSC_ERR_USER_INPUT,
               "The checkpoint %s has no heat of walls with their own temperature: restart with the "
               "-dem_wall_temperatures of the run that wrote it",
               file.path().c_str());
    PetscCall(readRankSums(file, "own_wall_heat", own_walls_.size(), "heat", "walls", "-dem_wall_temperatures",
                           &own_wall_heat_));
  }
  if (!body_walls_.empty()) { // this rank's impulses, or all ranks' on rank 0 (as the wall heat)
    std::vector<double> impulses;
    PetscCall(readRankSums(file, "body_impulse", 3 * body_walls_.size(), "impulses", "bodies", "-body<N>_*",
                           &impulses));
    for (size_t k = 0; k < 3 * body_walls_.size(); ++k) body_walls_[k / 3].impulse[k % 3] = impulses[k];
    std::vector<double> places;
    PetscCall(file.readValues("body_wall_places", &places, (PetscInt)(9 * body_walls_.size())));
    for (size_t k = 0; k < body_walls_.size(); ++k)
      for (size_t c = 0; c < 3; ++c) {
        body_walls_[k].shift[c] = places[9 * k + c];
        body_walls_[k].shift_at_build[c] = places[9 * k + 3 + c];
        body_velocity[k][c] = places[9 * k + 6 + c];
      }
  }
  double mesh_times[2] = {0, 0}; // where the meshes are, and were at the last build
  if (!meshes_.empty()) { // this rank's impulses, or all ranks' on rank 0 (as the bodies')
    std::vector<double> times;
    PetscCall(readRankSums(file, "mesh_impulse", meshes_.impulses().size(), "impulses", "mesh walls",
                           "-dem_wall_mesh<N>_*", &meshes_.impulses()));
    PetscCall(file.readValues("mesh_times", &times, 2));
    std::copy_n(times.begin(), 2, mesh_times);
  }
  PetscCall(wall_patches_.readCheckpoint(file, comm_));
  bool frozen;
  PetscCall(readFrozenState(file, &frozen));
  PetscCall(file.popGroup());
  PetscCall(store_.setNextId((PetscInt64)next_id[0]));

  if (same_layout) {
    // The lists of the last build, then the current positions (ghosts follow their owners);
    // the moving bodies' walls likewise.
    std::copy(reference.begin(), reference.end(), a.position.begin());
    for (size_t k = 0; k < body_walls_.size(); ++k) placeBodyWall(body_walls_[k], body_walls_[k].shift_at_build, body_velocity[k]);
    if (meshes_.moves()) meshes_.place(mesh_times[1]);
    PetscCall(buildLists());
    for (size_t k = 0; k < body_walls_.size(); ++k) placeBodyWall(body_walls_[k], body_walls_[k].shift, body_velocity[k]);
    if (meshes_.moves()) meshes_.place(mesh_times[0]);
    std::copy(position.begin(), position.end(), a.position.begin());
    shear_offset_ = shear_now;
    PetscCall(halo_.updateGhosts(&a, shearDrift()));
    PetscCall(countParticles(&particle_count_));
    std::copy(values.begin(), values.begin() + 3, wall_impulse_);
    wall_heat_ = values[3];
    conduction_rate_ = values[4];
    contacts_ = (PetscInt)values[5];
    max_overlap_ = values[6];
    std::copy(values.begin() + kStateVirial, values.begin() + kStateStress, virial_);
    std::copy(values.begin() + kStateStress, values.begin() + kStateTime, stress_sum_);
    stress_time_ = values[kStateTime];
  } else {
    // Another decomposition: every particle to its new rank, new lists from where they are
    // now (the run then agrees with the original to round-off, not bit for bit). This rank
    // 0 holds every rank's sums, which diagnostics() adds up.
    shear_offset_ = shear_now;
    for (size_t k = 0; k < body_walls_.size(); ++k) placeBodyWall(body_walls_[k], body_walls_[k].shift, body_velocity[k]);
    if (meshes_.moves()) meshes_.place(mesh_times[0]);
    PetscCall(migrateAndSort());
    PetscCall(buildLists());
    for (double &w : wall_impulse_) w = 0;
    std::fill(std::begin(virial_), std::end(virial_), 0.0);
    std::fill(std::begin(stress_sum_), std::end(stress_sum_), 0.0);
    stress_time_ = 0;
    wall_heat_ = conduction_rate_ = max_overlap_ = 0;
    contacts_ = 0;
    for (size_t r = 0; r + kStateRecord <= values.size(); r += kStateRecord) { // on rank 0 only
      for (int c = 0; c < 3; ++c) wall_impulse_[c] += values[r + (size_t)c];
      wall_heat_ += values[r + 3];
      conduction_rate_ = std::max(conduction_rate_, values[r + 4]);
      contacts_ += (PetscInt)values[r + 5];
      max_overlap_ = std::max(max_overlap_, values[r + 6]);
      for (size_t k = 0; k < 9; ++k) virial_[k] += values[r + kStateVirial + k];
      for (size_t k = 0; k < 18; ++k) stress_sum_[k] += values[r + kStateStress + k];
      if (r == 0) stress_time_ = values[r + kStateTime]; // the same on every rank
    }
    // Rank 0 holds every rank's sums; every rank needs the time they span.
    PetscCallMPI(MPI_Bcast(&stress_time_, 1, MPI_DOUBLE, 0, comm_));
  }
  forces_current_ = true; // the forces of the checkpoint's last evaluation came with the particles
  // The pair loops that diagnostics and output run before the next step (elastic energy,
  // agglomerates) read the records of these particles, not of set-up's.
  loadHotRecords();
  if (frozen) PetscCall(freezeMechanics(frozen_at_)); // the network anew from the saved positions
  PetscFunctionReturn(0);
}

} // namespace tsunagi::dem
