// Per-contact output (-dem_contact_output): what contact_output.h describes.
#include "dem/contact_output.h"

#include "dem/contact_loops.h"

#include <petscviewerhdf5.h>

#include <algorithm>
#include <sstream>
#include <tuple>

namespace tsunagi::dem {

ContactOutput::ContactOutput() {
  layout_.index_bytes = (int)sizeof(PetscInt);
  for (const char *name : {"id1", "id2", "wall", "overlap", "sliding"}) layout_.attributes.push_back({name, std::string("/") + name, 1});
  for (const char *name : {"point", "normal", "normal_force", "tangential_force"})
    layout_.attributes.push_back({name, std::string("/") + name, 3});
}

void ContactOutput::keep(double dt, PetscInt builds,
                         const std::array<const std::vector<PetscReal> *, kContactLists> &springs) {
  kept_ = true;
  dt_ = dt;
  builds_ = builds;
  for (size_t list = 0; list < springs.size(); ++list) {
    if (springs[list]) springs_[list] = *springs[list];
    else springs_[list].clear();
  }
}

std::size_t ContactOutput::bytes() const {
  std::size_t sum = 0;
  for (const std::vector<PetscReal> &s : springs_) sum += s.capacity() * sizeof(PetscReal);
  return sum;
}

namespace {

// The file's key of each record, 0..N-1 over the ranks: the particle pairs first, by (id1,
// id2), then the wall contacts, by (id1, wall). `records` come sorted so within this rank;
// the count of each particle's contacts goes into the particles' id order, whose running
// sum there gives each particle's first key, which comes back to the particle's rank.
PetscErrorCode contactKeys(MPI_Comm comm, const std::vector<ContactRecord> &records,
                           const std::vector<PetscInt64> &owned_ids, std::vector<PetscInt64> *keys) {
  PetscFunctionBeginUser;
  const size_t n = owned_ids.size();
  std::vector<PetscReal> counts(2 * n, 0.0); // per particle: pairs, wall contacts it is body 1 of
  for (const ContactRecord &r : records) counts[2 * (size_t)r.first + (r.wall >= 0 ? 1 : 0)] += 1;
  KeyOrder particles;
  PetscCall(particles.build(comm, owned_ids, "particle ids"));
  std::vector<PetscReal> ordered;
  PetscCall(particles.apply(2, counts.data(), &ordered));
  PetscReal block[2] = {0, 0}, before[2] = {0, 0}, total[2];
  for (size_t k = 0; k < ordered.size(); k += 2) block[0] += ordered[k], block[1] += ordered[k + 1];
  PetscCallMPI(MPI_Exscan(block, before, 2, MPIU_REAL, MPI_SUM, comm));
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) before[0] = before[1] = 0; // MPI_Exscan leaves rank 0's undefined
  PetscCallMPI(MPI_Allreduce(block, total, 2, MPIU_REAL, MPI_SUM, comm));
  std::vector<PetscReal> first(ordered.size());
  PetscReal running[2] = {before[0], total[0] + before[1]}; // the wall contacts after every pair
  for (size_t k = 0; k < ordered.size(); k += 2)
    for (int kind = 0; kind < 2; ++kind) {
      first[k + (size_t)kind] = running[kind];
      running[kind] += ordered[k + (size_t)kind];
    }
  std::vector<PetscReal> next;
  PetscCall(particles.unapply(2, first.data(), &next));
  keys->clear();
  for (const ContactRecord &r : records) keys->push_back((PetscInt64)next[2 * (size_t)r.first + (r.wall >= 0 ? 1 : 0)]++);
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode ContactOutput::write(MPI_Comm comm, const std::string &dir, PetscInt index, double time,
                                    std::vector<ContactRecord> records, const std::vector<PetscInt64> &owned_ids,
                                    const std::string &walls, OutputEntry *entry) const {
  PetscFunctionBeginUser;
  auto order_of = [&](const ContactRecord &r) {
    return std::make_tuple(r.wall >= 0, owned_ids[(size_t)r.first], r.wall >= 0 ? (PetscInt64)r.wall : r.second);
  };
  std::sort(records.begin(), records.end(),
            [&](const ContactRecord &a, const ContactRecord &b) { return order_of(a) < order_of(b); });
  std::vector<PetscInt64> keys;
  PetscCall(contactKeys(comm, records, owned_ids, &keys));
  KeyOrder order;
  PetscCall(order.build(comm, keys, "contact keys"));

  // Each dataset in the records' order: width reals per contact.
  auto column = [&](PetscInt width, auto &&value) {
    std::vector<PetscReal> data;
    data.reserve((size_t)width * records.size());
    for (const ContactRecord &r : records)
      for (PetscInt c = 0; c < width; ++c) data.push_back(value(r, c));
    return data;
  };
  struct Dataset {
    const char *name;
    PetscInt width;
    std::vector<PetscReal> data;
  };
  const std::vector<Dataset> datasets = {
      {"id1", 1, column(1, [&](const ContactRecord &r, PetscInt) { return (PetscReal)owned_ids[(size_t)r.first]; })},
      {"id2", 1, column(1, [](const ContactRecord &r, PetscInt) { return (PetscReal)r.second; })},
      {"wall", 1, column(1, [](const ContactRecord &r, PetscInt) { return (PetscReal)r.wall; })},
      {"point", 3, column(3, [](const ContactRecord &r, PetscInt c) { return r.point[c]; })},
      {"normal", 3, column(3, [](const ContactRecord &r, PetscInt c) { return r.normal[c]; })},
      {"overlap", 1, column(1, [](const ContactRecord &r, PetscInt) { return r.overlap; })},
      {"normal_force", 3, column(3, [](const ContactRecord &r, PetscInt c) { return r.normal_force[c]; })},
      {"tangential_force", 3, column(3, [](const ContactRecord &r, PetscInt c) { return r.tangential_force[c]; })},
      {"sliding", 1, column(1, [](const ContactRecord &r, PetscInt) { return r.sliding ? 1.0 : 0.0; })}};
  const std::vector<PetscReal> ends = column(6, [](const ContactRecord &r, PetscInt c) { return r.ends[c]; });

  const std::string name = outputFileName("contacts", index);
  PetscViewer viewer;
  PetscCall(PetscViewerHDF5Open(comm, (dir + "/" + name).c_str(), FILE_MODE_WRITE, &viewer));
  for (const Dataset &d : datasets) PetscCall(order.write(viewer, d.name, d.width, d.data.data()));
  PetscCall(order.write(viewer, layout_.points.c_str() + 1, 6, ends.data(), 3)); // 2N x 3
  // Segment k joins nodes 2k and 2k + 1: this rank's block of it, N x 2.
  std::vector<PetscInt> nodes(2 * (size_t)order.orderedCount());
  for (size_t k = 0; k < nodes.size(); ++k) nodes[k] = 2 * order.orderedStart() + (PetscInt)k;
  IS segments;
  PetscCall(ISCreateGeneral(comm, (PetscInt)nodes.size(), nodes.data(), PETSC_USE_POINTER, &segments));
  PetscCall(ISSetBlockSize(segments, 2));
  PetscCall(PetscObjectSetName((PetscObject)segments, layout_.segments.c_str() + 1));
  PetscCall(agreeOnWrite(comm, ISView(segments, viewer)));
  PetscCall(ISDestroy(&segments));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "time", PETSC_REAL, &time));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer, "/", "walls", PETSC_STRING, walls.empty() ? "none" : walls.c_str()));
  PetscCall(PetscViewerDestroy(&viewer));
  entry->contacts_file = name;
  entry->contacts = order.globalCount();
  PetscFunctionReturn(0);
}

// --- DemSolver's part: the option, the inputs kept, the records --------------------------

PetscErrorCode DemSolver::readContactOutput(OptionRegistry &options) {
  PetscFunctionBeginUser;
  PetscBool on = PETSC_FALSE;
  PetscCall(options.getBool("-dem_contact_output", on,
                            "at each particle output also write every contact in force, particle-particle and "
                            "particle-wall, to contacts_NNNNNN.h5 (ids, contact point, unit normal, overlap, normal "
                            "and tangential force, sliding; SI units) and contacts.xmf, which ParaView shows as line "
                            "segments between the particle centres (to the contact point for a wall)",
                            &on));
  if (!on) PetscFunctionReturn(0);
  PetscCheck(!bridge_, comm_, PETSC_ERR_SUP,
             "-dem_contact_output does not cover liquid bridges (-dem_cohesion liquid_bridge): their forces would be "
             "missing from the contact files; leave one of the two out");
  contact_output_ = std::make_unique<ContactOutput>();
  PetscFunctionReturn(0);
}

const XdmfContacts *DemSolver::contactLayout() const {
  return contact_output_ ? &contact_output_->layout() : nullptr;
}

void DemSolver::keepContactInputs(double dt) {
  std::array<const std::vector<PetscReal> *, kContactLists> springs = {};
  if (tangential_) {
    springs[0] = &pair_history_.state;
    forEachWallKind([&](const auto &, const std::vector<WallCandidate> &, CandidateHistory &history, size_t,
                        int list) { springs[(size_t)list] = &history.state; });
  }
  contact_output_->keep(dt, list_builds_, springs);
}

namespace {
// What a pair and a wall contact share: body 1 is particle p (record `hot`), the normal is
// set, `lever` = r_p - δ/2.
void completeRecord(const double *hot_p, double overlap, double f_net, double lever, ContactRecord *r) {
  r->overlap = overlap;
  for (int c = 0; c < 3; ++c) {
    r->ends[c] = hot_p[c];
    r->point[c] = hot_p[c] + lever * r->normal[c];
    r->normal_force[c] = -f_net * r->normal[c];
  }
}
} // namespace

template <class NormalLaw> void DemSolver::recordContacts(const NormalLaw &law, std::vector<ContactRecord> *records) {
  const double *hot = hot_.data();
  const PetscInt W = history_width_, S = moduli_.species;
  const std::vector<PetscReal> &springs = contact_output_->springs(0);
  // The pairs as pairForces' visit takes them (its range, so the same overlaps), each once:
  // the list holds a pair joining two ranks only on the rank that owns the smaller id.
  forEachPairContact(
      [&](PetscInt i, PetscInt j, int q, const double normal[3], double overlap) {
        // A gap within the cohesion's range, or touching at a point (an adhesive law's contact
        // held across a gap is not recorded).
        if (!(overlap > 0)) return;
        const double *hi = &hot[kHot * i], *hj = &hot[kHot * j];
        const double approach = (hi[kHotV] - hj[kHotV]) * normal[0] + (hi[kHotV + 1] - hj[kHotV + 1]) * normal[1] +
                                (hi[kHotV + 2] - hj[kHotV + 2]) * normal[2];
        const ContactPair pair = recordPair(hot, kHot * i, kHot * j, S, moduli_.young_pp.data(), moduli_.shear_pp.data());
        const double f = law.force(pair, overlap, approach);
        const double attraction = cohesion_ ? cohesion_->force(pair, overlap) : 0.0;
        // Body 1 is the particle with the smaller id, the history's keeper.
        const bool i_first = hi[kHotId] < hj[kHotId];
        const PetscInt p = i_first ? i : j, o = i_first ? j : i;
        const double sign = i_first ? 1.0 : -1.0;
        ContactRecord r;
        r.first = p;
        r.second = (PetscInt64)hot[kHot * o + kHotId];
        for (int c = 0; c < 3; ++c) r.normal[c] = sign * normal[c], r.ends[3 + c] = hot[kHot * o + kHotX + c];
        const double lever_p = hot[kHot * p + kHotR] - 0.5 * overlap, lever_o = hot[kHot * o + kHotR] - 0.5 * overlap;
        completeRecord(&hot[kHot * p + kHotX], overlap, f - attraction, lever_p, &r);
        if (tangential_) {
          double spring[kMaxTangentialState], f_o[3], n_x_f[3];
          std::copy_n(&springs[(size_t)(W * q)], tangentialStateSize(*tangential_), spring);
          r.sliding = tangentialForce(pair, p, o, spring, r.normal, law.contactOverlap(pair, overlap), lever_p, lever_o,
                                      law.frictionLoad(pair, overlap, f) + friction_restore_ * attraction,
                                      contact_output_->dt(), nullptr, f_o, n_x_f);
          for (int c = 0; c < 3; ++c) r.tangential_force[c] = -f_o[c];
        }
        records->push_back(r);
      },
      [](auto...) {}, cohesion_range_);
  forEachWallKind([&](const auto &walls, const std::vector<WallCandidate> &candidates, CandidateHistory &,
                      size_t first, int list) {
    recordWallContacts(law, walls, candidates, list, (PetscInt)first, records);
  });
}

template <class NormalLaw, class Shape>
void DemSolver::recordWallContacts(const NormalLaw &law, const std::vector<Shape> &walls,
                                   const std::vector<WallCandidate> &candidates, int list, PetscInt first_wall,
                                   std::vector<ContactRecord> *records) {
  const std::vector<PetscReal> &springs = contact_output_->springs(list);
  const PetscInt W = history_width_;
  // As wallForces takes them (its range: the same overlaps).
  forEachWallContact(
      walls, candidates,
      [&](size_t c, PetscInt p, const double n[3], double overlap) {
        if (!(overlap > 0)) return;
        const WallContact contact = wallContact(law, walls[(size_t)candidates[c].wall], p, n, overlap);
        ContactRecord r;
        r.first = p;
        r.wall = first_wall + candidates[c].wall;
        for (int k = 0; k < 3; ++k) r.normal[k] = -n[k]; // from the particle to the wall
        const double lever = set_.radius[p] - 0.5 * overlap;
        completeRecord(&hot_[kHot * p + kHotX], overlap, contact.f_net, lever, &r);
        for (int k = 0; k < 3; ++k) r.ends[3 + k] = r.point[k];
        if (tangential_) {
          double spring[kMaxTangentialState], f_o[3], n_x_f[3];
          std::copy_n(&springs[(size_t)W * c], tangentialStateSize(*tangential_), spring);
          r.sliding = tangentialForce(contact.pair, p, -1, spring, r.normal, law.contactOverlap(contact.pair, overlap),
                                      lever, 0.0, contact.f_friction,
                                      contact_output_->dt(), Shape::moves ? contact.motion : nullptr, f_o, n_x_f);
          for (int k = 0; k < 3; ++k) r.tangential_force[k] = -f_o[k];
        }
        records->push_back(r);
      },
      [](size_t) {}, wall_cohesion_range_);
}

std::string DemSolver::wallNames() const {
  std::ostringstream out;
  auto point = [](const std::array<double, 3> &x) {
    return "(" + formatReal(x[0]) + ", " + formatReal(x[1]) + ", " + formatReal(x[2]) + ")";
  };
  size_t w = 0;
  for (size_t k = 0; k < planes_.size(); ++k, ++w) {
    const PlaneWall &plane = planes_[k];
    out << w << ": plane through " << point(plane.point) << " with normal " << point(plane.normal);
    if (k < box_faces_) {
      int axis = 0;
      while (plane.normal[(size_t)axis] == 0) ++axis;
      out << ", the box face " << (char)('x' + axis) << (plane.normal[(size_t)axis] > 0 ? "-" : "+") << "\n";
    } else {
      out << ", -dem_wall_planes " << k - box_faces_ + 1 << "\n";
    }
  }
  for (size_t k = 0; k < boxes_.size(); ++k, ++w)
    out << w << ": box from " << point(boxes_[k].lo) << " to " << point(boxes_[k].hi) << ", -dem_wall_boxes " << k + 1
        << "\n";
  for (size_t k = 0; k < cylinders_.size(); ++k, ++w) {
    const CylinderWall &c = cylinders_[k];
    out << w << ": cylinder from " << point(c.point) << " along " << point(c.axis) << ", radius "
        << formatReal(c.radius) << " m, length " << formatReal(c.length) << " m, particles "
        << (c.inside ? "inside" : "outside") << ", turning at " << formatReal(c.omega) << " rad/s, -dem_wall_cylinders "
        << k + 1 << "\n";
  }
  for (size_t k = 0; k < spheres_.size(); ++k, ++w)
    out << w << ": sphere about " << point(spheres_[k].centre) << ", radius " << formatReal(spheres_[k].radius)
        << " m, a body's\n";
  for (size_t k = 0, first = w; k < meshes_.count(); ++k) {
    const size_t triangles = meshes_.mesh(k).vertices.size();
    out << first << "-" << first + triangles - 1 << ": the triangles of mesh " << k + 1 << " ("
        << meshes_.mesh(k).file << ", in its order), -dem_wall_mesh" << k + 1 << "_file\n";
    first += triangles;
  }
  return out.str();
}

PetscErrorCode DemSolver::writeContacts(const std::string &dir, PetscInt index, double time, OutputEntry *entry) {
  PetscFunctionBeginUser;
  if (!contact_output_->current(list_builds_)) {
    PetscCall(PetscPrintf(comm_,
                          "tsunagi: note: no contacts file at t = %s s: a restart has the forces of the checkpoint "
                          "but not the contact state they came from; the contacts files go on from the next output\n",
                          formatReal(time).c_str()));
    PetscFunctionReturn(0);
  }
  std::vector<ContactRecord> records;
  contact_->visit([&](const auto &law) { recordContacts(law, &records); });
  // Into the periodic box, as the particle output: body 1's centre wrapped, the contact with it.
  for (ContactRecord &r : records) {
    double centre[3] = {r.ends[0], r.ends[1], r.ends[2]};
    wrapPeriodic(centre, 1);
    for (int c = 0; c < 3; ++c) {
      const double shift = centre[c] - r.ends[c];
      if (shift == 0) continue;
      r.ends[c] = centre[c];
      r.ends[3 + c] += shift;
      r.point[c] += shift;
    }
  }
  const std::vector<PetscInt64> ids(set_.id.begin(), set_.id.begin() + set_.local);
  PetscCall(contact_output_->write(comm_, dir, index, time, std::move(records), ids, wallNames(), entry));
  PetscFunctionReturn(0);
}

} // namespace tsunagi::dem
