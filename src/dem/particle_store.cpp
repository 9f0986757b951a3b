#include "dem/particle_store.h"

#include "core/memory.h"

#include <algorithm>

namespace tsunagi::dem {

Decomposition::Decomposition(int dim, const std::array<double, 3> &lo, const std::array<double, 3> &hi,
                             const std::array<std::vector<PetscInt>, 3> &ranges)
    : dim_(dim), lo_(lo), hi_(hi) {
  for (int a = 0; a < 3; ++a) {
    PetscInt total = 0;
    for (PetscInt n : ranges[a]) total += n;
    if (a >= dim || ranges[a].empty() || total == 0) {
      cuts_[a] = {}; // a single block
      continue;
    }
    // Interior block boundaries, in m: block b spans [cut_{b-1}, cut_b).
    PetscInt sum = 0;
    for (size_t b = 0; b + 1 < ranges[a].size(); ++b) {
      sum += ranges[a][b];
      cuts_[a].push_back(lo[a] + (hi[a] - lo[a]) * (double)sum / (double)total);
    }
  }
}

PetscMPIInt Decomposition::owner(const double x[3]) const {
  PetscMPIInt rank = 0, stride = 1;
  for (int a = 0; a < 3; ++a) {
    const std::vector<double> &cuts = cuts_[a];
    const PetscMPIInt block = (PetscMPIInt)(std::upper_bound(cuts.begin(), cuts.end(), x[a]) - cuts.begin());
    rank += block * stride;
    stride *= (PetscMPIInt)cuts.size() + 1;
  }
  return rank;
}

void Decomposition::blockOf(PetscMPIInt rank, int block[3]) const {
  for (int a = 0; a < 3; ++a) {
    block[a] = rank % blocks(a);
    rank /= blocks(a);
  }
}

PetscMPIInt Decomposition::rankOf(const int block[3]) const {
  return (PetscMPIInt)(block[0] + blocks(0) * (block[1] + blocks(1) * block[2]));
}

void Decomposition::blockBounds(const int block[3], double lo[3], double hi[3]) const {
  for (int a = 0; a < 3; ++a) {
    const std::vector<double> &cuts = cuts_[a];
    lo[a] = block[a] == 0 ? lo_[a] : cuts[(size_t)block[a] - 1];
    hi[a] = block[a] == blocks(a) - 1 ? hi_[a] : cuts[(size_t)block[a]];
  }
}

void ParticleSet::resizeGhosts(PetscInt ghosts) {
  ghost = ghosts;
  const size_t n = (size_t)(local + ghost);
  for (std::vector<PetscReal> *v : {&position, &velocity, &angular_velocity, &force, &torque})
    resizeWithSlack(*v, 3 * n);
  resizeWithSlack(radius, n);
  resizeWithSlack(mass, n);
  resizeWithSlack(id, n);
  resizeWithSlack(species, n);
}

void ParticleSet::releaseHistory() {
  std::vector<PetscInt>().swap(history_start);
  std::vector<PetscInt64>().swap(history_key);
  std::vector<PetscReal>().swap(history_state);
}

void ParticleSet::removeOwned(const std::vector<char> &remove) {
  const size_t n = (size_t)local;
  size_t kept = 0;
  auto compact = [&](auto &v, size_t width) {
    if (v.size() < width * n) return; // a field the scene does not use
    kept = 0;
    for (size_t p = 0; p < n; ++p) {
      if (remove[p]) continue;
      if (kept != p) std::copy_n(&v[width * p], width, &v[width * kept]);
      ++kept;
    }
    v.resize(width * kept);
  };
  for (std::vector<PetscReal> *v : {&position, &velocity, &angular_velocity, &force, &torque}) compact(*v, 3);
  compact(radius, 1);
  compact(mass, 1);
  compact(id, 1);
  compact(species, 1);
  compact(external_force, kExternalWidth);
  for (std::vector<PetscReal> &scalar : scalars) compact(scalar, 1);
  if (!history_start.empty()) { // the kept particles' entries, in order
    const size_t W = (size_t)history_width;
    size_t entries = 0, q = 0;
    for (size_t p = 0; p < n; ++p) {
      const size_t begin = (size_t)history_start[p], end = (size_t)history_start[p + 1];
      history_start[q] = (PetscInt)entries;
      if (remove[p]) continue;
      for (size_t e = begin; e < end; ++e, ++entries) {
        history_key[entries] = history_key[e];
        std::copy_n(&history_state[W * e], W, &history_state[W * entries]);
      }
      ++q;
    }
    history_start[q] = (PetscInt)entries;
    history_start.resize(q + 1);
    history_key.resize(entries);
    history_state.resize(W * entries);
  }
  local = (PetscInt)kept;
  ghost = 0;
}

ParticleStore::~ParticleStore() { DMDestroy(&swarm_); }

PetscErrorCode ParticleStore::create(MPI_Comm comm, int dim, PetscInt history_slots, PetscInt history_width,
                                     bool external_force, const std::vector<std::string> &scalar_fields) {
  PetscFunctionBeginUser;
  dim_ = dim;
  history_slots_ = history_slots;
  history_width_ = history_slots > 0 ? history_width : 0;
  external_force_ = external_force;
  PetscCheck(scalar_fields.size() <= NewParticle{}.scalars.size(), comm, PETSC_ERR_SUP,
             "ParticleStore: at most %d scalar fields", (int)NewParticle{}.scalars.size());
  scalar_fields_ = scalar_fields;
  PetscCall(DMCreate(comm, &swarm_));
  PetscCall(PetscObjectSetName((PetscObject)swarm_, "particles"));
  PetscCall(DMSetType(swarm_, DMSWARM));
  PetscCall(DMSetDimension(swarm_, dim));
  PetscCall(DMSwarmSetType(swarm_, DMSWARM_BASIC));
  PetscCall(DMSwarmInitializeFieldRegister(swarm_));
  // Every field registered, with its bytes per point (for bytes()).
  bytes_per_point_ = 0;
  auto field = [&](const char *name, PetscInt components, PetscDataType type) -> PetscErrorCode {
    size_t size;
    PetscFunctionBeginUser;
    PetscCall(PetscDataTypeGetSize(type, &size));
    bytes_per_point_ += (std::size_t)components * size;
    PetscCall(DMSwarmRegisterPetscDatatypeField(swarm_, name, components, type));
    PetscFunctionReturn(0);
  };
  PetscCall(field("DMSwarmPIC_coor", 3, PETSC_REAL));
  PetscCall(field("velocity", 3, PETSC_REAL));
  PetscCall(field("angular_velocity", 3, PETSC_REAL));
  PetscCall(field("force", 3, PETSC_REAL));
  PetscCall(field("torque", 3, PETSC_REAL));
  PetscCall(field("radius", 1, PETSC_REAL));
  PetscCall(field("mass", 1, PETSC_REAL));
  PetscCall(field("id", 1, PETSC_INT64));
  PetscCall(field("species", 1, PETSC_INT));
  if (external_force) PetscCall(field("external_force", (PetscInt)kExternalWidth, PETSC_REAL));
  for (const std::string &name : scalar_fields) PetscCall(field(name.c_str(), 1, PETSC_REAL));
  if (history_slots > 0) {
    PetscCall(field("history_key", history_slots, PETSC_INT64));
    PetscCall(field("history_state", history_width * history_slots, PETSC_REAL));
  }
  PetscCall(DMSwarmFinalizeFieldRegister(swarm_));
  PetscCall(DMSwarmSetLocalSizes(swarm_, 0, kSwarmBuffer));
  // DMSwarm's own fields (the point's id and rank), registered by DMSwarmInitializeFieldRegister
  // (readable once the local sizes are set).
  for (const char *name : {DMSwarmField_pid, DMSwarmField_rank}) {
    PetscInt components;
    PetscDataType type;
    void *data;
    size_t size;
    PetscCall(DMSwarmGetField(swarm_, name, &components, &type, &data));
    PetscCall(DMSwarmRestoreField(swarm_, name, &components, &type, &data));
    PetscCall(PetscDataTypeGetSize(type, &size));
    bytes_per_point_ += (std::size_t)components * size;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode ParticleStore::localCount(PetscInt *count) const {
  PetscFunctionBeginUser;
  PetscCall(DMSwarmGetLocalSize(swarm_, count));
  PetscFunctionReturn(0);
}

PetscErrorCode ParticleStore::globalCount(PetscInt *count) const {
  PetscFunctionBeginUser;
  PetscCall(DMSwarmGetSize(swarm_, count));
  PetscFunctionReturn(0);
}

namespace {
// The fields behind ParticleArrays, in one place so get and restore cannot disagree.
template <class F>
PetscErrorCode forEachField(ParticleArrays *a, bool history, bool external, const std::vector<std::string> &scalars,
                            F &&f) {
  PetscFunctionBeginUser;
  PetscCall(f("DMSwarmPIC_coor", (void **)&a->position));
  PetscCall(f("velocity", (void **)&a->velocity));
  PetscCall(f("angular_velocity", (void **)&a->angular_velocity));
  PetscCall(f("force", (void **)&a->force));
  PetscCall(f("torque", (void **)&a->torque));
  PetscCall(f("radius", (void **)&a->radius));
  PetscCall(f("mass", (void **)&a->mass));
  PetscCall(f("id", (void **)&a->id));
  PetscCall(f("species", (void **)&a->species));
  if (external) PetscCall(f("external_force", (void **)&a->external_force));
  a->scalars.resize(scalars.size());
  for (size_t s = 0; s < scalars.size(); ++s) PetscCall(f(scalars[s].c_str(), (void **)&a->scalars[s]));
  if (history) {
    PetscCall(f("history_key", (void **)&a->history_key));
    PetscCall(f("history_state", (void **)&a->history_state));
  }
  PetscFunctionReturn(0);
}
} // namespace

PetscErrorCode ParticleStore::getArrays(ParticleArrays *arrays) {
  PetscFunctionBeginUser;
  PetscCall(DMSwarmGetLocalSize(swarm_, &arrays->count));
  arrays->history_slots = history_slots_;
  arrays->history_width = history_width_;
  PetscCall(forEachField(arrays, history_slots_ > 0, external_force_, scalar_fields_, [&](const char *name, void **data) {
    return DMSwarmGetField(swarm_, name, nullptr, nullptr, data);
  }));
  PetscFunctionReturn(0);
}

PetscErrorCode ParticleStore::restoreArrays(ParticleArrays *arrays) {
  PetscFunctionBeginUser;
  PetscCall(forEachField(arrays, history_slots_ > 0, external_force_, scalar_fields_, [&](const char *name, void **data) {
    return DMSwarmRestoreField(swarm_, name, nullptr, nullptr, data);
  }));
  arrays->count = 0;
  PetscFunctionReturn(0);
}

PetscErrorCode ParticleStore::moveInto(ParticleSet *set, bool append) {
  ParticleArrays a;
  PetscFunctionBeginUser;
  PetscCall(getArrays(&a));
  const size_t n = (size_t)a.count, K = (size_t)history_slots_, W = (size_t)history_width_;
  const size_t first = append ? (size_t)set->local : 0; // where the swarm's particles go
  if (!append) set->releaseHistory();
  set->local = (PetscInt)(first + n);
  set->history_slots = history_slots_;
  set->history_width = history_width_;
  set->resizeGhosts(0);
  std::copy(a.position, a.position + 3 * n, set->position.begin() + 3 * first);
  std::copy(a.velocity, a.velocity + 3 * n, set->velocity.begin() + 3 * first);
  std::copy(a.angular_velocity, a.angular_velocity + 3 * n, set->angular_velocity.begin() + 3 * first);
  std::copy(a.force, a.force + 3 * n, set->force.begin() + 3 * first);
  std::copy(a.torque, a.torque + 3 * n, set->torque.begin() + 3 * first);
  std::copy(a.radius, a.radius + n, set->radius.begin() + first);
  std::copy(a.mass, a.mass + n, set->mass.begin() + first);
  std::copy(a.id, a.id + n, set->id.begin() + first);
  std::copy(a.species, a.species + n, set->species.begin() + first);
  if (K > 0) { // the slots in use, in slot order, after the set's entries
    std::vector<PetscInt> &start = set->history_start;
    start.resize(first + 1, 0);
    start.resize(first + n + 1);
    for (size_t p = 0; p < n; ++p)
      start[first + p + 1] = start[first + p] + (PetscInt)std::count_if(a.history_key + K * p, a.history_key + K * (p + 1),
                                                                        [](PetscInt64 key) { return key != kFreeSlot; });
    set->history_key.reserve((size_t)start[first + n]);
    set->history_state.reserve(W * (size_t)start[first + n]);
    for (size_t q = 0; q < K * n; ++q) {
      if (a.history_key[q] == kFreeSlot) continue;
      set->history_key.push_back(a.history_key[q]);
      set->history_state.insert(set->history_state.end(), a.history_state + W * q, a.history_state + W * (q + 1));
    }
  }
  if (!append) set->external_force.clear();
  if (external_force_)
    set->external_force.insert(set->external_force.end(), a.external_force, a.external_force + kExternalWidth * n);
  set->scalars.resize(scalar_fields_.size());
  for (size_t s = 0; s < scalar_fields_.size(); ++s) {
    if (!append) set->scalars[s].clear();
    set->scalars[s].insert(set->scalars[s].end(), a.scalars[s], a.scalars[s] + n);
  }
  PetscCall(restoreArrays(&a));
  // The set holds them now: the swarm keeps only its buffer until the next migration.
  PetscCall(DMSwarmSetLocalSizes(swarm_, 0, kSwarmBuffer));
  PetscFunctionReturn(0);
}

PetscErrorCode ParticleStore::writeFrom(const ParticleSet &set, const std::vector<char> *leaving) {
  ParticleArrays a;
  PetscFunctionBeginUser;
  std::vector<size_t> chosen; // the set's particles the swarm gets, in order
  for (size_t p = 0; p < (size_t)set.local; ++p)
    if (!leaving || (*leaving)[p]) chosen.push_back(p);
  PetscCall(DMSwarmSetLocalSizes(swarm_, (PetscInt)chosen.size(), kSwarmBuffer));
  PetscCall(getArrays(&a));
  const size_t n = chosen.size(), K = (size_t)history_slots_, W = (size_t)history_width_;
  auto put = [&](const auto &from, auto *to, size_t width) {
    for (size_t q = 0; q < n; ++q) std::copy_n(&from[width * chosen[q]], width, &to[width * q]);
  };
  put(set.position, a.position, 3);
  put(set.velocity, a.velocity, 3);
  put(set.angular_velocity, a.angular_velocity, 3);
  put(set.force, a.force, 3);
  put(set.torque, a.torque, 3);
  put(set.radius, a.radius, 1);
  put(set.mass, a.mass, 1);
  put(set.id, a.id, 1);
  put(set.species, a.species, 1);
  if (K > 0) { // the set's entries in use into the first slots
    std::fill_n(a.history_key, K * n, kFreeSlot);
    std::fill_n(a.history_state, W * K * n, 0.0);
    for (size_t q = 0; q < n && !set.history_start.empty(); ++q) {
      const size_t p = chosen[q];
      size_t k = 0;
      for (PetscInt e = set.history_start[p]; e < set.history_start[p + 1]; ++e) {
        if (set.history_key[(size_t)e] == kFreeSlot) continue;
        PetscCheck(k < K, PETSC_COMM_SELF, PETSC_ERR_PLIB, "ParticleStore::writeFrom: more contacts than slots");
        a.history_key[K * q + k] = set.history_key[(size_t)e];
        std::copy_n(&set.history_state[W * (size_t)e], W, &a.history_state[W * (K * q + k)]);
        ++k;
      }
    }
  }
  if (external_force_) put(set.external_force, a.external_force, kExternalWidth);
  for (size_t s = 0; s < scalar_fields_.size(); ++s) put(set.scalars[s], a.scalars[s], 1);
  PetscCall(restoreArrays(&a));
  PetscFunctionReturn(0);
}

PetscErrorCode rankOffset(MPI_Comm comm, PetscInt64 mine, PetscInt64 *before) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  *before = 0;
  PetscCallMPI(MPI_Exscan(&mine, before, 1, MPIU_INT64, MPI_SUM, comm));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) *before = 0; // MPI_Exscan leaves rank 0's result undefined
  PetscFunctionReturn(0);
}

PetscErrorCode ParticleStore::setNextId(PetscInt64 next_id) {
  PetscFunctionBeginUser;
  PetscCall(DMSwarmSetLocalSizes(swarm_, 0, kSwarmBuffer)); // the set holds the particles
  next_id_ = next_id;
  PetscFunctionReturn(0);
}

PetscErrorCode ParticleStore::add(const std::vector<NewParticle> &particles,
                                  const Decomposition &decomposition) {
  MPI_Comm comm;
  PetscFunctionBeginUser;
  PetscCall(PetscObjectGetComm((PetscObject)swarm_, &comm));
  const PetscInt64 mine = (PetscInt64)particles.size();
  PetscInt64 before = 0, total = 0;
  PetscCall(rankOffset(comm, mine, &before));
  PetscCallMPI(MPI_Allreduce(&mine, &total, 1, MPIU_INT64, MPI_SUM, comm));

  PetscInt old_count;
  PetscCall(DMSwarmGetLocalSize(swarm_, &old_count));
  PetscCall(DMSwarmAddNPoints(swarm_, (PetscInt)particles.size()));
  ParticleArrays a;
  PetscCall(getArrays(&a));
  for (size_t n = 0; n < particles.size(); ++n) {
    const PetscInt p = old_count + (PetscInt)n;
    for (int c = 0; c < 3; ++c) {
      a.position[3 * p + c] = particles[n].position[c];
      a.velocity[3 * p + c] = particles[n].velocity[c];
      a.angular_velocity[3 * p + c] = particles[n].angular_velocity[c];
      a.force[3 * p + c] = 0.0;
      a.torque[3 * p + c] = 0.0;
    }
    a.radius[p] = particles[n].radius;
    a.mass[p] = particles[n].mass;
    a.id[p] = next_id_ + before + (PetscInt64)n;
    a.species[p] = particles[n].species;
    if (external_force_)
      for (size_t c = 0; c < kExternalWidth; ++c) a.external_force[kExternalWidth * (size_t)p + c] = 0.0;
    for (size_t s = 0; s < scalar_fields_.size(); ++s) a.scalars[s][p] = particles[n].scalars[s];
    for (PetscInt k = 0; k < history_slots_; ++k) {
      a.history_key[history_slots_ * p + k] = kFreeSlot;
      for (PetscInt c = 0; c < history_width_; ++c) a.history_state[history_width_ * (history_slots_ * p + k) + c] = 0.0;
    }
  }
  PetscCall(restoreArrays(&a));
  next_id_ += total;
  PetscCall(migrate(decomposition));
  PetscFunctionReturn(0);
}

PetscErrorCode ParticleStore::migrate(const Decomposition &decomposition) {
  PetscInt count, *owner;
  PetscReal *position;
  PetscFunctionBeginUser;
  PetscCall(DMSwarmGetLocalSize(swarm_, &count));
  PetscCall(DMSwarmGetField(swarm_, "DMSwarmPIC_coor", nullptr, nullptr, (void **)&position));
  PetscCall(DMSwarmGetField(swarm_, DMSwarmField_rank, nullptr, nullptr, (void **)&owner));
  for (PetscInt p = 0; p < count; ++p) owner[p] = decomposition.owner(&position[3 * p]);
  PetscCall(DMSwarmRestoreField(swarm_, DMSwarmField_rank, nullptr, nullptr, (void **)&owner));
  PetscCall(DMSwarmRestoreField(swarm_, "DMSwarmPIC_coor", nullptr, nullptr, (void **)&position));
  PetscCall(DMSwarmMigrate(swarm_, PETSC_TRUE));
  PetscFunctionReturn(0);
}

} // namespace tsunagi::dem

namespace tsunagi::dem {

std::size_t ParticleStore::bytes() const {
  PetscInt local = 0;
  if (!swarm_ || DMSwarmGetLocalSize(swarm_, &local)) return 0;
  return (std::size_t)(local + kSwarmBuffer) * bytes_per_point_;
}

std::size_t ParticleSet::bytes() const {
  return bytesOf(position) + bytesOf(velocity) + bytesOf(angular_velocity) + bytesOf(force) + bytesOf(torque) +
         bytesOf(radius) + bytesOf(mass) + bytesOf(id) + bytesOf(species) + bytesOf(history_start) +
         bytesOf(history_key) + bytesOf(history_state) + bytesOf(external_force) + bytesOf(scalars);
}

} // namespace tsunagi::dem
