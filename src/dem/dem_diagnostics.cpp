// DemSolver's diagnostics and particle output: the monitored sums (energies, contacts,
// stress, moisture), each particle's contact count and the contact graph from the lists,
// and the particles' HDF5 files with their XDMF index.
#include "dem/contact_loops.h"

#include <petscviewerhdf5.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace tsunagi::dem {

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
  forEachWallKind([&](const auto &walls, const std::vector<WallCandidate> &candidates, CandidateHistory &, size_t,
                      int) { forEachWallContact(walls, candidates, wall, ignore); });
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
        forEachWallKind([&](const auto &walls, const std::vector<WallCandidate> &candidates, CandidateHistory &,
                            size_t, int) { forEachWallContact(walls, candidates, wall, ignore); });
      },
      contact_->normal);
  PetscCallMPI(MPI_Allreduce(&sum, energy, 1, MPI_DOUBLE, MPI_SUM, comm_));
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
  std::vector<double> body_impulse;
  for (const BodyWall &b : body_walls_) body_impulse.insert(body_impulse.end(), b.impulse, b.impulse + 3);
  d->body_impulse.assign(body_impulse.size(), 0.0);
  if (!body_impulse.empty())
    PetscCallMPI(MPI_Allreduce(body_impulse.data(), d->body_impulse.data(), (PetscMPIInt)body_impulse.size(),
                               MPI_DOUBLE, MPI_SUM, comm_));
  d->mesh_impulse.assign(meshes_.impulses().size(), 0.0);
  if (!meshes_.empty())
    PetscCallMPI(MPI_Allreduce(meshes_.impulses().data(), d->mesh_impulse.data(), (PetscMPIInt)d->mesh_impulse.size(),
                               MPI_DOUBLE, MPI_SUM, comm_));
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
