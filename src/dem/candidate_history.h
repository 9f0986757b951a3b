#pragma once
// The contact candidates of the particles with the walls, and the contact history each
// candidate of a list (neighbour-list pair or wall candidate) keeps (DemSolver's lists).
#include <petscsys.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace tsunagi::dem {

// Particle p may touch wall w (an index into planes_, boxes_, cylinders_, spheres_ or the
// meshes' triangles) before the next build.
struct WallCandidate {
  PetscInt particle, wall;
};
// The contact history of each candidate (neighbour-list pair, wall candidate), in the
// order of its list: W = history_width_ reals each, and whether it was in contact at the
// last force evaluation (a contact that ends has its history zeroed).
struct CandidateHistory {
  std::vector<PetscReal> state;
  std::vector<char> touching;
  std::size_t bytes() const { return state.capacity() * sizeof(PetscReal) + touching.capacity(); }
  void reset(size_t candidates, PetscInt width) {
    state.assign(candidates * (size_t)width, 0.0);
    touching.assign(width > 0 ? candidates : 0, 0);
  }
  // Candidate c is in contact: its history (null when the models keep none).
  PetscReal *touch(size_t c, PetscInt width) {
    if (width == 0) return nullptr;
    touching[c] = 1;
    return &state[c * (size_t)width];
  }
  // Candidate c is not in contact: a contact that ended forgets its history.
  void release(size_t c, PetscInt width) {
    if (width == 0 || !touching[c]) return;
    touching[c] = 0;
    std::fill_n(&state[c * (size_t)width], width, 0.0);
  }
};

} // namespace tsunagi::dem
