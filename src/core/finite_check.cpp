#include "core/finite_check.h"

#include <cfloat>
#include <cmath>

namespace tsunagi {

std::string nonFiniteName(double value) {
  if (std::isnan(value)) return "NaN";
  return value > 0 ? "+inf" : "-inf";
}

PetscInt firstNonFinite(const PetscReal *a, PetscInt n, PetscInt stride) {
  // First without a branch per entry (|x| <= max is false for NaN and ±inf), which the
  // compiler vectorizes; the entry itself only when there is one.
  int all_finite = 1;
  for (PetscInt i = 0; i < n; ++i) all_finite &= std::fabs(a[i * stride]) <= DBL_MAX;
  if (all_finite) return n;
  for (PetscInt i = 0; i < n; ++i)
    if (!std::isfinite(a[i * stride])) return i;
  return n;
}

PetscErrorCode findUnsolvableEntry(Vec rhs, PetscInt *first, double *value, bool *anywhere) {
  const PetscScalar *b;
  PetscInt n;
  PetscFunctionBeginUser;
  PetscCall(VecGetLocalSize(rhs, &n));
  PetscCall(VecGetArrayRead(rhs, &b));
  const double largest = std::sqrt(DBL_MAX);
  *first = -1;
  for (PetscInt i = 0; i < n && *first < 0; ++i)
    if (!(std::fabs(b[i]) < largest)) *first = i, *value = b[i];
  PetscCall(VecRestoreArrayRead(rhs, &b));
  int any = *first >= 0;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &any, 1, MPI_INT, MPI_MAX, PetscObjectComm((PetscObject)rhs)));
  *anywhere = any != 0;
  PetscFunctionReturn(0);
}

void NonFiniteSearch::propose(std::int64_t key, const std::string &quantity, const std::string &where,
                              double value) {
  if (key >= key_) return;
  key_ = key;
  best_ = {true, quantity, where, value};
}

PetscErrorCode NonFiniteSearch::agree(MPI_Comm comm, NonFinite *result) const {
  PetscFunctionBeginUser;
  std::int64_t lowest = key_;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &lowest, 1, MPI_INT64_T, MPI_MIN, comm));
  *result = NonFinite{};
  if (lowest == INT64_MAX) PetscFunctionReturn(0);
  // Keys are unique (each value lives on one rank): its owner sends the description.
  PetscMPIInt rank, size, owner;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  owner = key_ == lowest ? rank : size;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &owner, 1, MPI_INT, MPI_MIN, comm));
  std::string text = best_.quantity + '\n' + best_.where;
  int length = (int)text.size();
  double value = best_.value;
  PetscCallMPI(MPI_Bcast(&length, 1, MPI_INT, owner, comm));
  PetscCallMPI(MPI_Bcast(&value, 1, MPI_DOUBLE, owner, comm));
  text.resize((size_t)length);
  PetscCallMPI(MPI_Bcast(text.data(), length, MPI_CHAR, owner, comm));
  const size_t cut = text.find('\n');
  *result = {true, text.substr(0, cut), text.substr(cut + 1), value};
  PetscFunctionReturn(0);
}

} // namespace tsunagi
