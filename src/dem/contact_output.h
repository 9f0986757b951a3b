#pragma once
// Per-contact output (-dem_contact_output), as LIGGGHTS' compute pair/local or LAMMPS' dump
// local give it, for force chains and fabric tensors: at each particle output, every contact
// in force (overlap > 0) between two particles and between a particle and a wall, in
// contacts_NNNNNN.h5 beside particles_NNNNNN.h5, and contacts.xmf, which ParaView opens as a
// time series of line segments.
//
// The file. N contacts, in this order: the particle pairs sorted by (id1, id2), then the
// wall contacts sorted by (id1, wall); the same file on any number of ranks. SI units.
//   id1 (N)              body 1: a particle id; of a pair the smaller one
//   id2 (N)              body 2's particle id, -1 for a wall
//   wall (N)             the wall's index (below), -1 for a pair
//   point (N x 3)        the contact point, m: the middle of the overlap, x1 + (r1 - δ/2) n
//   normal (N x 3)       unit normal from body 1 to body 2 (to the wall)
//   overlap (N)          δ, m (> 0)
//   normal_force (N x 3) the normal force on body 1, N: -F_n n, F_n repulsive positive
//                        (elastic + damping, less a cohesion model's attraction)
//   tangential_force (N x 3)  the friction force on body 1, N (0 without friction)
//   sliding (N)          1 where the contact slides (the Coulomb limit |F_t| = μ F_n caps
//                        the friction), 0 where it sticks (and without friction)
//   segment_points (2N x 3)  per contact body 1's centre, then body 2's (for a wall
//                        contact the contact point), m: the segments ParaView draws
//   segments (N x 2)     the segment of contact k, nodes 2k and 2k + 1 (integers)
// Body 2's force is the opposite of body 1's. Attributes: `time` (s) and `walls`, one line
// per wall: its index and what it is. The walls' indices run over the box faces that are
// not periodic (x-, x+, y-, y+, z-, z+ in that order, less the periodic ones; no z faces in
// 2D), then -dem_wall_planes, -dem_wall_boxes and -dem_wall_cylinders in the order given.
// Positions are in the periodic box as in the particle file: body 1's centre wrapped, the
// rest of the contact moved with it (a segment across a periodic face ends outside the box).
//
// Where the numbers come from. A contact is written by the rank that computes it (the one
// that owns body 1: buildLists keeps a pair joining two ranks on the rank of the smaller
// id), so each once. It is not copied out of the force loop (the batched kernel keeps no
// per-contact record, and the option costs nothing when off): each force evaluation keeps
// the tangential springs it starts from, and the output recomputes the contacts of the
// last evaluation from the records that evaluation read (positions, the velocities of the
// half step, spins) and those springs, through the functions the scalar pair kernel and the
// wall loop use (contact_loops.h). The forces are therefore the ones that moved the
// particles, to round-off (the same arithmetic; the compiler may fuse its multiply-adds
// otherwise, and the batched kernel is a vectorized copy of it, the same physics to
// round-off). Liquid bridges are not covered (refused). A restart
// has the checkpoint's forces but not the state they came from: its first output, at the
// restart time, writes no contacts file; the following ones do.
#include "core/output.h"

#include <petscsys.h>

#include <array>
#include <string>
#include <vector>

namespace tsunagi::dem {

// The contact lists: the pairs, then the walls of each kind (DemSolver::forEachWallKind).
constexpr size_t kContactLists = 6;

// One contact in force, as recorded on the rank that computes it.
struct ContactRecord {
  PetscInt first = 0;     // body 1: index of an owned particle
  PetscInt64 second = -1; // body 2's particle id, -1 for a wall
  PetscInt wall = -1;     // the wall's index, -1 for a particle
  double ends[6] = {};    // body 1's centre, then body 2's (a wall: the contact point), m
  double point[3] = {}, normal[3] = {}, overlap = 0, normal_force[3] = {}, tangential_force[3] = {};
  bool sliding = false;
};

// What the output keeps of each force evaluation, and the writer of the files.
class ContactOutput {
public:
  ContactOutput();
  // At the start of a force evaluation over dt, after list build number `builds`: the
  // springs of the candidates of the contact lists (pairs, planes, boxes, cylinders, spheres, triangles),
  // each history_width reals per candidate; none without friction.
  void keep(double dt, PetscInt builds, const std::array<const std::vector<PetscReal> *, kContactLists> &springs);
  // Whether the kept inputs are those of the current records: no list was built since
  // (a restart builds them), and some evaluation was kept at all.
  bool current(PetscInt builds) const { return kept_ && builds == builds_; }
  double dt() const { return dt_; }
  const std::vector<PetscReal> &springs(int list) const { return springs_[(size_t)list]; }
  const XdmfContacts &layout() const { return layout_; }
  std::size_t bytes() const; // the springs kept
  // Writes dir/contacts_<index>.h5 (collective) from this rank's records, whose `first` are
  // indices into `owned_ids` (this rank's particle ids, 0..N-1 over the ranks), and names it
  // in `entry` with its contact count. `walls`: the file's walls attribute.
  PetscErrorCode write(MPI_Comm comm, const std::string &dir, PetscInt index, double time,
                       std::vector<ContactRecord> records, const std::vector<PetscInt64> &owned_ids,
                       const std::string &walls, OutputEntry *entry) const;

private:
  bool kept_ = false;
  double dt_ = 0;
  PetscInt builds_ = -1;
  std::array<std::vector<PetscReal>, kContactLists> springs_;
  XdmfContacts layout_;
};

} // namespace tsunagi::dem
