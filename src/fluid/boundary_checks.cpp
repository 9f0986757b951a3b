// The boundary profiles' values over the boundary and the run, checked before any work.
#include "core/expression_samples.h"
#include "core/run_loop.h"
#include "fluid/boundary.h"

#include <algorithm>
#include <cmath>

namespace tsunagi::fluid {
namespace {

constexpr double kMaxBoundarySpeed = 1e4; // m/s, as Bound::velocity()

// Checks the speed that `side` (with only the expression under check left in it) imposes at
// the centres of the boundary faces at every sample time; a time between the first and the
// last sees every `stride`-th face, so that a fine 3D face costs about 2e6 evaluations.
void sampleSide(const GridSpec &spec, int axis, bool high, const SideCondition &side, const ExpressionCheck &check,
                const std::vector<double> &times, BadSample *bad) {
  int tangential[2] = {0, 0}, n = 0;
  for (int a = 0; a < spec.dim; ++a)
    if (a != axis) tangential[n++] = a;
  double face_size[3] = {0, 0, 0};
  for (int a = 0; a < spec.dim; ++a) face_size[a] = spec.extent[a] / (double)spec.cells[a];
  const long along = (long)spec.cells[tangential[0]], across = n == 2 ? (long)spec.cells[tangential[1]] : 1;
  const long faces = along * across;
  const long budget = 2000000;
  for (size_t k = 0; k < times.size() && !bad->found; ++k) {
    const long stride = std::max(1L, (k < 2 ? 2 : (long)times.size()) * faces / budget);
    for (long f = 0; f < faces && !bad->found; f += stride) {
      double x[3] = {0, 0, 0};
      x[axis] = spec.origin[axis] + (high ? spec.extent[axis] : 0.0);
      const long index[2] = {f % along, f / along};
      for (int c = 0; c < n; ++c)
        x[tangential[c]] = spec.origin[tangential[c]] + ((double)index[c] + 0.5) * face_size[tangential[c]];
      const std::array<double, 3> v = side.velocityAt(spec.dim, axis, x[0], x[1], x[2], times[k], face_size);
      noteSample(check, x, times[k], std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), bad);
    }
  }
}

} // namespace

PetscErrorCode checkBoundaryProfiles(OptionRegistry &options, const GridSpec &spec, const BoundaryConditions &bc) {
  PetscFunctionBeginUser;
  PetscReal end_time;
  PetscCall(readEndTime(options, &end_time));
  for (int axis = 0; axis < spec.dim; ++axis)
    for (int high = 0; high < 2; ++high) {
      const SideCondition &side = bc.side(axis, high);
      if (side.type != BoundaryType::Inlet && side.type != BoundaryType::Moving) continue;
      const std::string prefix = std::string("-fluid_bc_") + sideName(axis, high);
      const std::string quantity = side.type == BoundaryType::Inlet ? "an inlet speed" : "a wall speed";
      // The profile on its own (no jet), then the jet on its own.
      SideCondition base = side, jet = side;
      base.has_jet = false;
      jet.profile = Expression();
      jet.velocity = {0, 0, 0};
      for (const auto &[condition, name] : {std::pair{&base, "_profile"}, std::pair{&jet, "_jet_profile"}}) {
        const Expression &e = condition == &base ? side.profile : side.jet_profile;
        if (e.empty() || (condition == &jet && !side.has_jet)) continue;
        const ExpressionCheck check = {prefix + name, &e, quantity, "m/s", Bound::closed(0, kMaxBoundarySpeed),
                                       spec.dim};
        BadSample bad;
        sampleSide(spec, axis, high, *condition, check, sampleTimes(e, end_time), &bad);
        PetscCall(refuseBadSample(PETSC_COMM_WORLD, check, bad));
      }
    }
  PetscFunctionReturn(0);
}

} // namespace tsunagi::fluid
