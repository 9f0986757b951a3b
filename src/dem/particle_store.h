#pragma once
// Particles on a PETSc DMSwarm (BASIC type), distributed by position.
//
// Fields, one entry per particle (SoA, as DMSwarm stores them):
//   DMSwarmPIC_coor  3 reals  position, m (this name lets DMSwarmViewFieldsXDMF view a BASIC swarm)
//   velocity         3 reals  m/s
//   angular_velocity 3 reals  rad/s
//   force, torque    3 reals  N, N m (accumulators, zeroed every step)
//   radius, mass     1 real   m, kg
//   id               1 int64  global identity: DMSwarm_pid is never filled in PETSc 3.18
//   species          1 int    material of the particle (index into the -dem_young ... lists)
//   external_force   8 reals  only when the scene asks (the coupled scene): a force F (N, 3),
//                             and a linear drag coefficient β (kg/s) with the velocity u it
//                             pulls towards (m/s, 3), and one unused (kExternalWidth); the
//                             particle feels F + β (u - v)
//   scalar fields    1 real each, only those a scene asks for, by name (create()): the
//                             temperature (K) with -heat, the moisture (kg/kg) with -mass
//   history_key      K int64  contact history slots: the id of the contact partner (a wall w
//                             is -(w+1)); kFreeSlot when unused
//   history_state    WK reals what each contact model keeps per contact, W reals a slot (the
//                             tangential spring, m; the rolling spring torque, N m; ...)
// In 2D (dim = 2) the z entries stay at the plane's z and spin has only its z component.
//
// Ownership: a particle lives on the rank whose subdomain of the Decomposition holds its
// centre. The swarm holds particles only on their way to their rank (add, then migrate,
// then moveInto a ParticleSet, which then owns them; at a later migration only those that
// leave the rank go through it): in between it keeps no copy, only its buffer. migrate() sets DMSwarm_rank from the position and calls DMSwarmMigrate (BASIC
// migration sends each point straight to that rank however far it moved; it does not keep
// the order of the points). The PIC layer on a DMDA is not used: in 3.18 it silently loses
// points that jump more than one subdomain (docs/design.md §12).
#include <petscdmswarm.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace tsunagi::dem {

// The box the particles live in, cut into the per-rank blocks of a cell DMDA (x fastest in
// the rank numbering, as DMDA numbers its ranks).
class Decomposition {
public:
  // `ranges[a]` are the cell counts per rank along axis a (DMDAGetOwnershipRanges) and
  // `cells[a]` the total; lo/hi the box. Axes beyond dim have one block.
  Decomposition(int dim, const std::array<double, 3> &lo, const std::array<double, 3> &hi,
                const std::array<std::vector<PetscInt>, 3> &ranges);
  // Rank owning the point (points outside the box go to the nearest block).
  PetscMPIInt owner(const double x[3]) const;
  int dim() const { return dim_; }
  // Blocks along axis a (1 beyond dim).
  int blocks(int a) const { return (int)cuts_[a].size() + 1; }
  // Block coordinates of a rank and the rank of block coordinates (x fastest).
  void blockOf(PetscMPIInt rank, int block[3]) const;
  PetscMPIInt rankOf(const int block[3]) const;
  // The extent of a block, m.
  void blockBounds(const int block[3], double lo[3], double hi[3]) const;
  double lo(int a) const { return lo_[a]; }
  double hi(int a) const { return hi_[a]; }

private:
  int dim_;
  std::array<double, 3> lo_, hi_;
  std::array<std::vector<double>, 3> cuts_; // block boundaries along each axis
};

// Raw views of the fields of the local particles; valid between get and restore.
struct ParticleArrays {
  PetscInt count = 0;
  PetscReal *position = nullptr, *velocity = nullptr, *angular_velocity = nullptr;
  PetscReal *force = nullptr, *torque = nullptr;
  PetscReal *radius = nullptr, *mass = nullptr;
  PetscInt64 *id = nullptr;
  PetscInt *species = nullptr;
  PetscReal *external_force = nullptr; // null when not registered
  std::vector<PetscReal *> scalars;    // the store's scalar fields, in their order
  PetscInt history_slots = 0, history_width = 0;
  PetscInt64 *history_key = nullptr;
  PetscReal *history_state = nullptr;
};

constexpr PetscInt64 kFreeSlot = INT64_MIN;

// Σ of `mine` over the lower ranks (0 on rank 0): where this rank's items start in rank order.
PetscErrorCode rankOffset(MPI_Comm comm, PetscInt64 mine, PetscInt64 *before);

// Reals of the external_force field per particle: F (3), β (1), u (3), at these offsets, and
// one unused, so that the record is 8 wide: GCC 12 vectorizes the kick's loop over a
// stride-8 record, not over a stride-7 one (measured: the kick took a third of a dilute
// bed's step). Checkpoints hold the 7 in use (kExternalUsed).
constexpr size_t kExternalWidth = 8, kExternalUsed = 7, kExternalF = 0, kExternalBeta = 3, kExternalU = 4;

// The particles a rank works on between two neighbour-list builds: its own (`local`, first)
// followed by ghost copies of particles of other ranks and of periodic images (`ghost`).
// Plain contiguous arrays, so that the force loop indexes owned and ghost particles alike;
// the DMSwarm of the ParticleStore carries the owned particles to their ranks when the
// neighbour list is rebuilt (ParticleStore::writeFrom, migrate, moveInto).
// Per-particle contact history exists for the owned particles only, and only while a list
// build carries it across migration and the re-sort (between builds each contact's history
// sits with its list candidate): a contact between an owned particle and a ghost is computed
// on the rank that owns the partner with the smaller id, which is also the partner that
// keeps the history (dem_lists.cpp). The set holds it compactly (the contacts in force, in
// the order of their slots); the swarm, whose fields have one width, in history_slots slots.
struct ParticleSet {
  PetscInt local = 0, ghost = 0;
  PetscInt history_slots = 0, history_width = 0;
  std::vector<PetscReal> position, velocity, angular_velocity, force, torque; // 3 (local + ghost)
  std::vector<PetscReal> radius, mass;                                        // local + ghost
  std::vector<PetscInt64> id;                                                 // local + ghost
  std::vector<PetscInt> species;                                              // local + ghost
  // Owned particle p's contacts are entries history_start[p] .. history_start[p + 1] (at
  // most history_slots): the partner's key (kFreeSlot: an entry not used) and history_width
  // reals of state each. All three empty between builds.
  std::vector<PetscInt> history_start;  // local + 1
  std::vector<PetscInt64> history_key;  // one per entry
  std::vector<PetscReal> history_state; // history_width per entry
  std::vector<PetscReal> external_force; // kExternalWidth per owned particle; empty when not used
  std::vector<std::vector<PetscReal>> scalars; // per scalar field of the store, one per owned particle

  PetscInt total() const { return local + ghost; }
  // Keeps the owned particles and makes room for `ghosts` ghost entries after them.
  void resizeGhosts(PetscInt ghosts);
  // Frees the per-particle history (its memory too).
  void releaseHistory();
  // Drops the owned particles that `remove` marks (one flag per owned particle), keeping the
  // others in their order; no ghosts after.
  void removeOwned(const std::vector<char> &remove);
  std::size_t bytes() const; // of the arrays' capacities
};

struct NewParticle {
  std::array<double, 3> position, velocity;
  double radius, mass;
  std::array<double, 3> angular_velocity = {0, 0, 0}; // rad/s
  PetscInt species = 0;
  std::array<double, 6> scalars = {0, 0, 0, 0, 0, 0}; // the store's scalar fields, in their order
};

class ParticleStore {
public:
  ParticleStore() = default;
  ParticleStore(const ParticleStore &) = delete;
  ParticleStore &operator=(const ParticleStore &) = delete;
  ~ParticleStore();

  // `history_slots`: contacts a particle can remember at once (0: no contact history), each
  // with `history_width` reals of state.
  PetscErrorCode create(MPI_Comm comm, int dim, PetscInt history_slots = 0, PetscInt history_width = 3,
                        bool external_force = false, const std::vector<std::string> &scalar_fields = {});
  // Adds particles given on this rank (ids continue after the largest id in use, numbered
  // in rank order, so the numbering does not depend on the rank count), then migrates them.
  PetscErrorCode add(const std::vector<NewParticle> &particles, const Decomposition &decomposition);
  PetscErrorCode migrate(const Decomposition &decomposition);
  PetscErrorCode localCount(PetscInt *count) const;
  PetscErrorCode globalCount(PetscInt *count) const;
  PetscErrorCode getArrays(ParticleArrays *arrays);
  PetscErrorCode restoreArrays(ParticleArrays *arrays);
  // Moves the swarm's particles into `set` as its owned ones, after those it has (`append`)
  // or in their place, with no ghosts, leaving the swarm empty. writeFrom fills the swarm
  // with the owned particles of `set` that `leaving` marks (all when null), for a migration.
  PetscErrorCode moveInto(ParticleSet *set, bool append = false);
  PetscErrorCode writeFrom(const ParticleSet &set, const std::vector<char> *leaving = nullptr);
  // A restart: `set` holds this rank's particles, and the next added particle gets id
  // `next_id`; the swarm is emptied.
  PetscErrorCode setNextId(PetscInt64 next_id);
  PetscInt64 nextId() const { return next_id_; }
  PetscInt historySlots() const { return history_slots_; }
  DM swarm() const { return swarm_; }
  int dim() const { return dim_; }
  // Bytes of the swarm's fields (DMSwarm's own included) for the points it holds now and
  // the buffer kept beyond them.
  std::size_t bytes() const;

private:
  DM swarm_ = nullptr;
  int dim_ = 3;
  PetscInt history_slots_ = 0, history_width_ = 0;
  bool external_force_ = false;
  std::vector<std::string> scalar_fields_;
  PetscInt64 next_id_ = 0;
  std::size_t bytes_per_point_ = 0; // of all the swarm's fields
  // Points DMSwarm keeps allocated beyond the local size, so that a few arrivals in a
  // migration do not reallocate every field.
  static constexpr PetscInt kSwarmBuffer = 64;
};

} // namespace tsunagi::dem
