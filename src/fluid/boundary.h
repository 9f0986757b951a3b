#pragma once
// Boundary conditions per face of the box, and the ghost fills that impose them.
//
// Types (option -fluid_bc_<side>, side = xlo xhi ylo yhi zlo zhi):
//   wall     no-slip, u = 0
//   slip     free-slip: u.n = 0, zero normal gradient of the tangential velocity
//   moving   no-slip wall moving in its own plane (lid): u = -fluid_bc_<side>_velocity
//   inlet    velocity inlet: u = velocity * profile(x,y,z,t), or inside a rectangular jet
//            patch the jet velocity * jet_profile(x,y,z,t) (a pulse, a pulsed jet)
//   outlet   pressure outlet: p = -fluid_bc_<side>_pressure, zero normal gradient of u
//   periodic both sides of the axis must say so
// The normal velocity on wall/slip/moving/inlet faces is fixed (the pressure sees a zero
// Neumann condition there); on an outlet it is an unknown and the pressure is Dirichlet.
// Ghost values beyond the boundary are mirror images: odd about the wall value for
// no-slip (second-order wall value), even for slip and outlet.
#include "core/expression.h"
#include "core/options.h"
#include "fluid/mac_grid.h"

#include <array>
#include <string>

namespace tsunagi::fluid {

enum class BoundaryType { Wall, Slip, Moving, Inlet, Outlet, Periodic };

struct SideCondition {
  BoundaryType type = BoundaryType::Wall;
  std::array<PetscReal, 3> velocity = {0, 0, 0}; // m/s, inlet and moving wall
  Expression profile;                             // dimensionless multiplier (inlet); empty = 1
  bool has_jet = false;
  std::array<PetscReal, 3> jet_velocity = {0, 0, 0}; // m/s
  std::array<PetscReal, 2> jet_centre = {0, 0};      // m, along the side's tangential axes
  PetscReal jet_width = 0, jet_depth = 0;            // m; depth 0 = the whole second axis
  Expression jet_profile;                            // dimensionless multiplier of the jet; empty = 1
  PetscReal pressure = 0;                            // Pa, outlet
  // Inlet: the given normal velocity is superficial (volume flux per area, ε u), so the face
  // velocity is it divided by the face void fraction (a bed resting on its distributor).
  bool superficial = false;

  bool fixesNormalVelocity() const {
    return type != BoundaryType::Outlet && type != BoundaryType::Periodic;
  }
  // Velocity imposed at a point of this side (axis `axis`) at time t. With `face_size` (the
  // face's extent along each axis, m), the mean over a boundary face centred there: a jet
  // patch then counts with the share of the face it covers, so that the jet's volume flux
  // is the same on any grid (a jet narrower than a cell, or off the face centres, is spread
  // over the faces it overlaps instead of being missed by their centres).
  std::array<double, 3> velocityAt(int dim, int axis, double x, double y, double z, double t,
                                   const double *face_size = nullptr) const;
};

struct BoundaryConditions {
  std::array<SideCondition, 6> sides; // index 2 * axis + (high side ? 1 : 0)
  const SideCondition &side(int axis, bool high) const { return sides[2 * axis + (high ? 1 : 0)]; }
  bool hasOutlet(int dim) const;
};

const char *sideName(int axis, bool high);

// Reads and checks -fluid_bc_* for a grid of dimension `dim`; sets periodic[axis].
PetscErrorCode readBoundaryConditions(OptionRegistry &options, int dim,
                                      BoundaryConditions *conditions, std::array<bool, 3> *periodic);

// Refuses an inlet or moving-wall profile that is not finite, or gives a speed above 1e4 m/s,
// at a boundary face centre at a sample time over [0, -end_time] (expression_samples.h).
PetscErrorCode checkBoundaryProfiles(OptionRegistry &options, const GridSpec &spec, const BoundaryConditions &bc);

// Sets the fixed normal velocity on boundary faces of component d (global, owned view);
// on a superficial inlet divided by the face void fraction of `eps` (ghosted; null: ε = 1).
void setBoundaryFaces(const MacGrid &grid, const BoundaryConditions &bc, double time, int d,
                      const ArrayView &u, const ArrayView *eps = nullptr);
// Fills the ghosts of component d beyond non-periodic boundaries (local, ghosted view).
void fillVelocityGhosts(const MacGrid &grid, const BoundaryConditions &bc, double time, int d,
                        const ArrayView &u);

// Largest |u_d| on the boundary itself (the wall or inlet value, from a filled ghosted view):
// the mean of the first ghost and its mirror, for the tangential component d.
double maxBoundaryTangentialSpeed(const MacGrid &grid, int d, const ArrayView &u);

enum class CellGhostRule {
  ZeroGradient, // void fraction, passive cell fields
  Pressure      // zero gradient at walls/inlets, Dirichlet value at outlets
};
// Fills ghosts of a cell field; for Pressure, `scale` converts the outlet pressure (Pa) to
// the field's unit (1/density for the kinematic pressure).
void fillCellGhosts(const MacGrid &grid, const BoundaryConditions &bc, CellGhostRule rule,
                    double scale, const ArrayView &field);

} // namespace tsunagi::fluid
