#include "dem/halo.h"

#include "core/block_layout.h"
#include "core/memory.h"
#include "core/strongest_axis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace tsunagi::dem {

namespace {

// Why a layout does not fit, or "" when it does.
std::string layoutProblem(const BlockLayoutRequest &r, const std::array<int, 3> &blocks) {
  char text[256];
  for (int a = 0; a < 3; ++a) {
    if (a >= r.dim) {
      if (blocks[a] != 1) return "a 2D scene has one block along z";
      continue;
    }
    const double width = r.length[a] / blocks[a];
    if ((blocks[a] > 1 || r.periodic[a]) && width < r.ghost_width) {
      std::snprintf(text, sizeof text, "its %d blocks along %c would be %.4g m wide, less than the ghost width",
                    blocks[a], 'x' + a, width);
      return text;
    }
    if (r.uncut[a] && blocks[a] > 1)
      return std::string("Lees-Edwards shear needs its flow direction ") + char('x' + a) + " in one block";
    if (r.periodic[a] && r.length[a] < 2 * r.ghost_width) {
      std::snprintf(text, sizeof text, "the periodic length along %c, %.4g m, is under twice the ghost width",
                    'x' + a, r.length[a]);
      return text;
    }
  }
  return "";
}

bool bestLayout(const BlockLayoutRequest &r, int ranks, std::array<int, 3> *best) {
  const int gravity_axis = strongestAxis(r.gravity.data(), r.dim);
  return leastCutLayout(
      r.dim, ranks, r.length, [&](const std::array<int, 3> &blocks) { return layoutProblem(r, blocks).empty(); },
      [&](const std::array<int, 3> &blocks, const std::array<int, 3> &so_far) {
        return gravity_axis >= 0 && blocks[(size_t)gravity_axis] < so_far[(size_t)gravity_axis]; // fewer cuts across gravity
      },
      best);
}

// Squared distance from point x to the box [lo, hi].
inline double distanceToBox2(const double x[3], const double lo[3], const double hi[3]) {
  double d2 = 0;
  for (int a = 0; a < 3; ++a) {
    const double d = x[a] < lo[a] ? lo[a] - x[a] : (x[a] > hi[a] ? x[a] - hi[a] : 0.0);
    d2 += d * d;
  }
  return d2;
}

// One copy that this rank sends: which owned particle, and what the receiver must know of
// it that does not change between builds.
struct GhostRecord {
  PetscInt64 root, id, species;
  PetscReal shift[3], radius, mass;
};

// A neighbouring block as seen from this rank: its rank, the shift that carries this
// rank's particles next to it, and its extent (outer faces of non-periodic axes open, so
// that a particle pushed slightly through a wall is still found).
struct NeighbourBlock {
  PetscMPIInt rank;
  double shift[3], lo[3], hi[3];
};

} // namespace

bool chooseBlocks(const BlockLayoutRequest &request, std::array<int, 3> *blocks, std::string *message) {
  char text[512];
  const bool requested = request.requested[0] > 0 && request.requested[1] > 0 && request.requested[2] > 0;
  if (requested) {
    const std::array<int, 3> &b = request.requested;
    if (b[0] * b[1] * b[2] != request.ranks) {
      std::snprintf(text, sizeof text, "-dem_processors %d,%d,%d makes %d blocks for %d MPI ranks", b[0], b[1], b[2],
                    b[0] * b[1] * b[2], request.ranks);
      *message = text;
      return false;
    }
    for (int a = 0; a < 3; ++a)
      if (request.uncut[a] && b[a] > 1) {
        std::snprintf(text, sizeof text,
                      "-dem_processors %d,%d,%d cuts %c, the flow direction of the Lees-Edwards shear, which must "
                      "stay in one block: cut the other axes",
                      b[0], b[1], b[2], 'x' + a);
        *message = text;
        return false;
      }
    const std::string problem = layoutProblem(request, b);
    if (!problem.empty()) {
      std::snprintf(text, sizeof text,
                    "-dem_processors %d,%d,%d does not fit the particle box: %s d_max + skin = %.4g m. "
                    "Use fewer blocks along that axis.",
                    b[0], b[1], b[2], problem.c_str(), request.ghost_width);
      *message = text;
      return false;
    }
    *blocks = b;
    return true;
  }
  if (bestLayout(request, request.ranks, blocks)) return true;
  int fits = 1;
  for (int n = request.ranks - 1; n > 1; --n) {
    std::array<int, 3> ignored;
    if (bestLayout(request, n, &ignored)) {
      fits = n;
      break;
    }
  }
  std::snprintf(text, sizeof text,
                "The particle box (%.4g x %.4g x %.4g m) cannot be cut into %d blocks that are each at least "
                "the ghost width d_max + skin = %.4g m wide (with periodic lengths at least twice that). "
                "Run on at most %d rank%s.",
                request.length[0], request.length[1], request.dim == 3 ? request.length[2] : 0.0, request.ranks,
                request.ghost_width, fits, fits == 1 ? "" : "s");
  *message = text;
  return false;
}

GhostExchange::~GhostExchange() {
  PetscSFDestroy(&sf_);
  if (triple_ != MPI_DATATYPE_NULL) MPI_Type_free(&triple_);
  if (record_ != MPI_DATATYPE_NULL) MPI_Type_free(&record_);
}

PetscErrorCode GhostExchange::build(MPI_Comm comm, const Decomposition &decomposition,
                                    const bool periodic[3], double width, ParticleSet *set,
                                    const ShearImages *shear) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (triple_ == MPI_DATATYPE_NULL) {
    PetscCallMPI(MPI_Type_contiguous(3, MPIU_REAL, &triple_));
    PetscCallMPI(MPI_Type_commit(&triple_));
  }
  const int dim = decomposition.dim();
  int mine[3];
  decomposition.blockOf(rank, mine);

  // The neighbouring blocks, each (rank, shift) once: along an axis the offsets -1, 0, +1
  // reach distinct (block, shift) pairs even with one or two blocks on a periodic axis.
  std::vector<NeighbourBlock> neighbours;
  for (int dz = (dim == 3 ? -1 : 0); dz <= (dim == 3 ? 1 : 0); ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        const int offset[3] = {dx, dy, dz};
        int block[3];
        NeighbourBlock n;
        bool exists = true;
        for (int a = 0; a < 3; ++a) {
          const int count = decomposition.blocks(a);
          const double length = decomposition.hi(a) - decomposition.lo(a);
          block[a] = mine[a] + offset[a];
          n.shift[a] = 0;
          if (block[a] < 0 || block[a] >= count) {
            if (!periodic[a] || a >= dim) {
              exists = false;
              break;
            }
            // Below the first block: this rank's particles appear one length higher.
            n.shift[a] = block[a] < 0 ? length : -length;
            block[a] = (block[a] + count) % count;
          }
        }
        if (!exists) continue;
        // Lees-Edwards: the images above slide by +offset, those below by -offset (x is one
        // block, so the three x offsets of each y image cover the slid copies of the box).
        if (shear && n.shift[1] != 0) n.shift[0] += n.shift[1] > 0 ? shear->offset : -shear->offset;
        n.rank = decomposition.rankOf(block);
        decomposition.blockBounds(block, n.lo, n.hi);
        for (int a = 0; a < 3; ++a) {
          if (periodic[a] && a < dim) continue;
          if (block[a] == 0) n.lo[a] = -INFINITY;
          if (block[a] == decomposition.blocks(a) - 1) n.hi[a] = INFINITY;
        }
        neighbours.push_back(n);
      }

  std::map<PetscMPIInt, std::vector<GhostRecord>> sends;
  for (const NeighbourBlock &n : neighbours) sends[n.rank]; // every neighbour rank gets a message
  const double width2 = width * width;
  for (PetscInt p = 0; p < set->local; ++p) {
    const PetscReal *x = &set->position[3 * p];
    for (const NeighbourBlock &n : neighbours) {
      const double image[3] = {x[0] + n.shift[0], x[1] + n.shift[1], x[2] + n.shift[2]};
      if (distanceToBox2(image, n.lo, n.hi) >= width2) continue;
      GhostRecord r;
      r.root = p;
      r.id = set->id[p];
      r.species = set->species[p];
      for (int a = 0; a < 3; ++a) r.shift[a] = n.shift[a];
      r.radius = set->radius[p];
      r.mass = set->mass[p];
      sends[n.rank].push_back(r);
    }
  }

  // Counts, then the records, with each neighbour rank (the relation is symmetric).
  const size_t partners = sends.size();
  std::vector<long long> send_counts, recv_counts(partners);
  std::vector<MPI_Request> requests;
  requests.reserve(2 * partners);
  for (const auto &[other, records] : sends) send_counts.push_back((long long)records.size());
  size_t k = 0;
  for (const auto &entry : sends) {
    requests.emplace_back();
    PetscCallMPI(MPI_Irecv(&recv_counts[k], 1, MPI_LONG_LONG, entry.first, 71, comm, &requests.back()));
    requests.emplace_back();
    PetscCallMPI(MPI_Isend(&send_counts[k], 1, MPI_LONG_LONG, entry.first, 71, comm, &requests.back()));
    ++k;
  }
  PetscCallMPI(MPI_Waitall((int)requests.size(), requests.data(), MPI_STATUSES_IGNORE));
  long long total = 0;
  for (long long c : recv_counts) total += c;
  std::vector<GhostRecord> received((size_t)total);
  requests.clear();
  k = 0;
  long long start = 0;
  for (const auto &[other, records] : sends) {
    requests.emplace_back();
    PetscCallMPI(MPI_Irecv(received.data() + start, (int)(recv_counts[k] * (long long)sizeof(GhostRecord)), MPI_BYTE,
                           other, 72, comm, &requests.back()));
    requests.emplace_back();
    PetscCallMPI(MPI_Isend(records.data(), (int)(records.size() * sizeof(GhostRecord)), MPI_BYTE, other, 72, comm,
                           &requests.back()));
    start += recv_counts[k];
    ++k;
  }
  PetscCallMPI(MPI_Waitall((int)requests.size(), requests.data(), MPI_STATUSES_IGNORE));

  // Ghosts in the order of their source ranks, then as sent.
  set->resizeGhosts((PetscInt)total);
  resizeWithSlack(shift_, 3 * (size_t)total);
  std::vector<PetscSFNode> remote((size_t)total);
  k = 0;
  start = 0;
  for (const auto &entry : sends) {
    for (long long q = start; q < start + recv_counts[k]; ++q) {
      const GhostRecord &r = received[(size_t)q];
      const size_t g = (size_t)(set->local + q);
      set->id[g] = r.id;
      set->species[g] = (PetscInt)r.species;
      set->radius[g] = r.radius;
      set->mass[g] = r.mass;
      for (int a = 0; a < 3; ++a) shift_[3 * (size_t)q + a] = r.shift[a];
      remote[(size_t)q].rank = entry.first;
      remote[(size_t)q].index = (PetscInt)r.root;
    }
    start += recv_counts[k];
    ++k;
  }
  PetscCall(PetscSFDestroy(&sf_));
  PetscCall(PetscSFCreate(comm, &sf_));
  PetscCall(PetscSFSetGraph(sf_, set->local, (PetscInt)total, nullptr, PETSC_COPY_VALUES, remote.data(),
                            PETSC_COPY_VALUES));
  PetscCall(PetscSFSetUp(sf_));
  shear_velocity_ = shear ? shear->velocity : 0.0;
  PetscCall(updateGhosts(set));
  PetscFunctionReturn(0);
}

PetscErrorCode GhostExchange::updateGhosts(ParticleSet *set, double shear_drift) {
  PetscFunctionBeginUser;
  const size_t owned = 3 * (size_t)set->local;
  std::vector<PetscReal> *fields[] = {&set->position, &set->velocity, &set->angular_velocity};
  for (std::vector<PetscReal> *f : fields)
    PetscCall(PetscSFBcastBegin(sf_, triple_, f->data(), f->data() + owned, MPI_REPLACE));
  for (std::vector<PetscReal> *f : fields)
    PetscCall(PetscSFBcastEnd(sf_, triple_, f->data(), f->data() + owned, MPI_REPLACE));
  PetscReal *ghost_position = set->position.data() + owned;
  for (size_t q = 0; q < 3 * (size_t)set->ghost; ++q) ghost_position[q] += shift_[q];
  if (shear_velocity_ != 0 || shear_drift != 0) {
    PetscReal *ghost_velocity = set->velocity.data() + owned;
    for (size_t g = 0; g < (size_t)set->ghost; ++g) {
      const double y_shift = shift_[3 * g + 1];
      if (y_shift == 0) continue;
      const double sign = y_shift > 0 ? 1.0 : -1.0;
      ghost_position[3 * g] += sign * shear_drift;
      ghost_velocity[3 * g] += sign * shear_velocity_;
    }
  }
  PetscFunctionReturn(0);
}

PetscErrorCode GhostExchange::updateGhostValues(const ParticleSet &set, PetscReal *values) {
  PetscFunctionBeginUser;
  PetscCall(PetscSFBcastBegin(sf_, MPIU_REAL, values, values + set.local, MPI_REPLACE));
  PetscCall(PetscSFBcastEnd(sf_, MPIU_REAL, values, values + set.local, MPI_REPLACE));
  PetscFunctionReturn(0);
}

PetscErrorCode GhostExchange::returnGhostValues(const ParticleSet &set, PetscReal *values) {
  PetscFunctionBeginUser;
  PetscCall(PetscSFReduceBegin(sf_, MPIU_REAL, values + set.local, values, MPI_SUM));
  PetscCall(PetscSFReduceEnd(sf_, MPIU_REAL, values + set.local, values, MPI_SUM));
  PetscFunctionReturn(0);
}

PetscErrorCode GhostExchange::returnGhostMinima(const ParticleSet &set, PetscReal *values) {
  PetscFunctionBeginUser;
  PetscCall(PetscSFReduceBegin(sf_, MPIU_REAL, values + set.local, values, MPI_MIN));
  PetscCall(PetscSFReduceEnd(sf_, MPIU_REAL, values + set.local, values, MPI_MIN));
  PetscFunctionReturn(0);
}

PetscErrorCode GhostExchange::returnGhostRecords(const ParticleSet &set, PetscInt width, PetscReal *records) {
  PetscFunctionBeginUser;
  if (width != record_width_) { // one width a run in practice: made once
    if (record_ != MPI_DATATYPE_NULL) PetscCallMPI(MPI_Type_free(&record_));
    PetscCallMPI(MPI_Type_contiguous((PetscMPIInt)width, MPIU_REAL, &record_));
    PetscCallMPI(MPI_Type_commit(&record_));
    record_width_ = width;
  }
  PetscReal *ghosts = records + (size_t)width * (size_t)set.local;
  PetscCall(PetscSFReduceBegin(sf_, record_, ghosts, records, MPI_SUM));
  PetscCall(PetscSFReduceEnd(sf_, record_, ghosts, records, MPI_SUM));
  PetscFunctionReturn(0);
}

} // namespace tsunagi::dem

namespace tsunagi::dem {

std::size_t GhostExchange::bytes() const { return bytesOf(shift_); }

} // namespace tsunagi::dem
