// Agglomerates: the connected components of the contact graph (contacts in force and liquid
// bridges), across ranks.
//
// Each particle starts labelled with its id. A round joins the rank's local graph (owned
// particles, ghosts, the pairs this rank computes) by union-find and gives every local
// component the smallest label among its members; the owners then take the smallest of
// their ghosts' labels and send theirs back to the ghosts. Rounds repeat until no owned
// label changes on any rank: a component spread over k ranks in a chain settles in about
// k rounds, and every particle ends with the smallest id of its agglomerate on any number
// of ranks (labels are ids, so the result does not depend on the decomposition).
// Volumes: each rank sums its owned particles' volume per label and sends the sums to the
// label's home rank (label mod size), which adds them up and answers with the totals.
#include "dem/dem_solver.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace tsunagi::dem {

namespace {
PetscInt findRoot(std::vector<PetscInt> &parent, PetscInt p) {
  while (parent[(size_t)p] != p) {
    parent[(size_t)p] = parent[(size_t)parent[(size_t)p]]; // path halving
    p = parent[(size_t)p];
  }
  return p;
}
} // namespace

PetscErrorCode DemSolver::findAgglomerates(Agglomerates *result) {
  PetscFunctionBeginUser;
  if (!forces_current_) PetscCall(computeForces(0.0)); // the graph of the current positions
  const PetscInt n = set_.local, total = set_.total();
  std::vector<PetscInt> edges;
  contactGraphEdges(&edges);
  std::vector<PetscInt> parent((size_t)total);
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t e = 0; e < edges.size(); e += 2) {
    const PetscInt a = findRoot(parent, edges[e]), b = findRoot(parent, edges[e + 1]);
    if (a != b) parent[(size_t)std::max(a, b)] = std::min(a, b);
  }
  std::vector<PetscReal> label((size_t)total), smallest((size_t)total);
  for (PetscInt p = 0; p < n; ++p) label[(size_t)p] = (PetscReal)set_.id[(size_t)p]; // exact below 2^53
  PetscCall(halo_.updateGhostValues(set_, label.data()));
  for (int round = 0;; ++round) {
    std::fill(smallest.begin(), smallest.end(), INFINITY);
    for (PetscInt p = 0; p < total; ++p) {
      PetscReal &m = smallest[(size_t)findRoot(parent, p)];
      m = std::min(m, label[(size_t)p]);
    }
    int changed = 0;
    for (PetscInt p = 0; p < total; ++p) {
      const PetscReal m = smallest[(size_t)findRoot(parent, p)];
      if (p < n && m < label[(size_t)p]) changed = 1;
      label[(size_t)p] = m;
    }
    PetscCall(halo_.returnGhostMinima(set_, label.data()));
    for (PetscInt p = 0; p < n && !changed; ++p)
      if (label[(size_t)p] < smallest[(size_t)findRoot(parent, p)]) changed = 1; // a ghost brought a smaller one
    PetscCall(halo_.updateGhostValues(set_, label.data()));
    int any = 0;
    PetscCallMPI(MPI_Allreduce(&changed, &any, 1, MPI_INT, MPI_LOR, comm_));
    if (!any) break;
    PetscCheck(round < 100000, comm_, PETSC_ERR_PLIB, "agglomerates: the labels did not settle");
  }

  // Volume and particle count per label, summed on the label's home rank.
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(comm_, &size));
  std::unordered_map<long long, std::pair<double, double>> local; // label -> (volume, count)
  double volume_here = 0;
  for (PetscInt p = 0; p < n; ++p) {
    const double r = set_.radius[(size_t)p], v = 4.0 / 3.0 * M_PI * r * r * r;
    auto &entry = local[(long long)label[(size_t)p]];
    entry.first += v;
    entry.second += 1;
    volume_here += v;
  }
  std::vector<std::vector<double>> outgoing((size_t)size);
  for (const auto &[key, entry] : local)
    outgoing[(size_t)(key % size)].insert(outgoing[(size_t)(key % size)].end(),
                                          {(double)key, entry.first, entry.second});
  std::vector<int> send_counts((size_t)size), recv_counts((size_t)size), send_displs((size_t)size),
      recv_displs((size_t)size);
  std::vector<double> send, recv;
  for (int r = 0; r < size; ++r) {
    send_counts[(size_t)r] = (int)outgoing[(size_t)r].size();
    send_displs[(size_t)r] = (int)send.size();
    send.insert(send.end(), outgoing[(size_t)r].begin(), outgoing[(size_t)r].end());
  }
  PetscCallMPI(MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, comm_));
  int received = 0;
  for (int r = 0; r < size; ++r) recv_displs[(size_t)r] = received, received += recv_counts[(size_t)r];
  recv.resize((size_t)received);
  PetscCallMPI(MPI_Alltoallv(send.data(), send_counts.data(), send_displs.data(), MPI_DOUBLE, recv.data(),
                             recv_counts.data(), recv_displs.data(), MPI_DOUBLE, comm_));
  std::unordered_map<long long, std::pair<double, double>> home;
  for (size_t e = 0; e < recv.size(); e += 3) {
    auto &entry = home[(long long)recv[e]];
    entry.first += recv[e + 1];
    entry.second += recv[e + 2];
  }
  double all_volume = 0;
  PetscCallMPI(MPI_Allreduce(&volume_here, &all_volume, 1, MPI_DOUBLE, MPI_SUM, comm_));
  double stats[2] = {0, 0}; // agglomerates of >= 2 particles, the largest share
  for (const auto &[key, entry] : home) {
    if (entry.second >= 2) stats[0] += 1;
    stats[1] = std::max(stats[1], entry.first / all_volume);
  }
  // The totals back, in the order the entries came.
  std::vector<double> answer(recv.size());
  for (size_t e = 0; e < recv.size(); e += 3) {
    answer[e] = recv[e];
    answer[e + 1] = home[(long long)recv[e]].first;
    answer[e + 2] = 0;
  }
  PetscCallMPI(MPI_Alltoallv(answer.data(), recv_counts.data(), recv_displs.data(), MPI_DOUBLE, send.data(),
                             send_counts.data(), send_displs.data(), MPI_DOUBLE, comm_));
  std::unordered_map<long long, double> volume_of;
  for (size_t e = 0; e < send.size(); e += 3) volume_of[(long long)send[e]] = send[e + 1];
  double global[2];
  PetscCallMPI(MPI_Allreduce(&stats[0], &global[0], 1, MPI_DOUBLE, MPI_SUM, comm_));
  PetscCallMPI(MPI_Allreduce(&stats[1], &global[1], 1, MPI_DOUBLE, MPI_MAX, comm_));
  result->label.assign(label.begin(), label.begin() + n);
  result->share.resize((size_t)n);
  for (PetscInt p = 0; p < n; ++p) result->share[(size_t)p] = volume_of[(long long)label[(size_t)p]] / all_volume;
  result->count = (PetscInt)global[0];
  result->largest_share = global[1];
  PetscFunctionReturn(0);
}

} // namespace tsunagi::dem
