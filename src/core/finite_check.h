#pragma once
// Finding the first value of a scene's state that is not finite (NaN or ±inf), the same on
// any number of ranks: each rank proposes the lowest-keyed such value it holds, where a
// key is a rank-independent global order (a category, then a particle id or a grid index,
// then the quantity), and agree() picks the lowest over all ranks and hands its
// description to every rank.
#include <petscvec.h>

#include <cstdint>
#include <string>

namespace tsunagi {

// A value of the state that is not finite.
struct NonFinite {
  bool found = false;
  std::string quantity; // e.g. "the gas velocity u_x", "the particle temperature"
  std::string where;    // e.g. "at cell (3,4,0) (x=0.35,0.45,0.05 m)"
  double value = 0;     // NaN or ±inf
};

// "NaN", "+inf" or "-inf".
std::string nonFiniteName(double value);

// Index of the first entry of a[0..n) that is not finite, or n: one cheap pass when all are.
PetscInt firstNonFinite(const PetscReal *a, PetscInt n, PetscInt stride = 1);

// After a linear solve stopped by KSP_DIVERGED_NANORINF: this rank's first entry of the
// right-hand side `rhs` that is not finite, or whose square overflows the solver's norms
// (beyond sqrt(DBL_MAX)), as a local index (-1: none here) and its value, and whether any rank
// has one (if none, the solver failed for another reason). Collective.
PetscErrorCode findUnsolvableEntry(Vec rhs, PetscInt *first, double *value, bool *anywhere);

class NonFiniteSearch {
public:
  // Keys below 2^60 within each category (0..14); a lower category comes first.
  static std::int64_t key(int category, std::int64_t index) { return ((std::int64_t)category << 59) + index; }
  // Keeps the proposal if its key is the lowest this rank has proposed.
  void propose(std::int64_t key, const std::string &quantity, const std::string &where, double value);
  // Collective: the proposal with the lowest key over the ranks of `comm`, on every rank.
  PetscErrorCode agree(MPI_Comm comm, NonFinite *result) const;

private:
  std::int64_t key_ = INT64_MAX; // INT64_MAX: nothing proposed
  NonFinite best_;
};

} // namespace tsunagi
