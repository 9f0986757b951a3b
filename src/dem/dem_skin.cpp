// The fixed neighbour-list skin, checked against the particles it is for.
#include "dem/dem_solver.h"

#include "core/options.h"

namespace tsunagi::dem {

PetscErrorCode DemSolver::checkSkin(double r_max) const {
  PetscFunctionBeginUser;
  // A list holds the pairs within d + skin: a skin wider than a diameter lists pairs that
  // cannot touch for many steps, the list growing as the skin cubed (a skin of the box's
  // size lists every pair).
  const double d_max = 2 * r_max;
  PetscCheck(skin_fixed_ <= d_max || r_max == 0, comm_, PETSC_ERR_USER_INPUT,
             "-dem_skin = %s m is more than the largest particle diameter, %s m: give at most %s m (a tenth of it, "
             "%s m, is typical), or 0 to have it chosen at each list build",
             formatReal(skin_fixed_).c_str(), formatReal(d_max).c_str(), formatReal(d_max).c_str(),
             formatReal(0.1 * d_max).c_str());
  PetscFunctionReturn(0);
}

} // namespace tsunagi::dem
