#include "fluid/boundary.h"

#include "fluid/stencil.h"

#include <algorithm>
#include <cmath>

namespace tsunagi::fluid {

const char *sideName(int axis, bool high) {
  static const char *names[6] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
  return names[2 * axis + (high ? 1 : 0)];
}

namespace {
const char *typeName(BoundaryType t) {
  switch (t) {
  case BoundaryType::Wall: return "wall";
  case BoundaryType::Slip: return "slip";
  case BoundaryType::Moving: return "moving";
  case BoundaryType::Inlet: return "inlet";
  case BoundaryType::Outlet: return "outlet";
  case BoundaryType::Periodic: return "periodic";
  }
  return "?";
}

// Reads the expression option `name` into `profile` (left empty when not given); a bad
// expression is refused, naming the option.
PetscErrorCode readProfile(OptionRegistry &options, const std::string &name, const char *help, Expression *profile) {
  PetscFunctionBeginUser;
  std::string text;
  PetscBool given = PETSC_FALSE;
  PetscCall(options.getString(name, "", help, &text, &given));
  if (given) {
    std::string error;
    PetscCheck(Expression::compile(text, *profile, error), PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "%s: %s",
               name.c_str(), error.c_str());
  }
  PetscFunctionReturn(0);
}

// The tangential axes of a side, in increasing order (one in 2D, two in 3D).
int tangentialAxes(int dim, int axis, int out[2]) {
  int n = 0;
  for (int a = 0; a < dim; ++a)
    if (a != axis) out[n++] = a;
  return n;
}
} // namespace

std::array<double, 3> SideCondition::velocityAt(int dim, int axis, double x, double y, double z, double t,
                                                const double *face_size) const {
  if (type != BoundaryType::Inlet && type != BoundaryType::Moving) return {0, 0, 0};
  // Share of the point (0 or 1) or of the face (by length along each tangential axis) that
  // lies in the jet patch.
  double in_jet = 0.0;
  if (has_jet) {
    const double p[3] = {x, y, z};
    int tangential[2] = {0, 0};
    const int n = tangentialAxes(dim, axis, tangential);
    const double half[2] = {0.5 * jet_width, n == 2 && jet_depth > 0 ? 0.5 * jet_depth : INFINITY};
    in_jet = 1.0;
    for (int c = 0; c < n; ++c) {
      const double offset = p[tangential[c]] - jet_centre[(size_t)c];
      if (std::isinf(half[c])) continue; // a slot: the whole second axis
      if (!face_size) {
        if (std::fabs(offset) > half[c]) in_jet = 0.0;
        continue;
      }
      const double h = face_size[tangential[c]];
      const double covered = std::min(offset + 0.5 * h, half[c]) - std::max(offset - 0.5 * h, -half[c]);
      in_jet *= std::clamp(covered / h, 0.0, 1.0);
    }
  }
  const double factor = profile.empty() ? 1.0 : profile.evaluate(x, y, z, t);
  const double jet_factor = in_jet == 0.0 || jet_profile.empty() ? 1.0 : jet_profile.evaluate(x, y, z, t);
  std::array<double, 3> v;
  for (int a = 0; a < 3; ++a)
    v[(size_t)a] = in_jet * jet_factor * jet_velocity[(size_t)a] + (1.0 - in_jet) * factor * velocity[(size_t)a];
  return v;
}

bool BoundaryConditions::hasOutlet(int dim) const {
  for (int s = 0; s < 2 * dim; ++s)
    if (sides[s].type == BoundaryType::Outlet) return true;
  return false;
}

PetscErrorCode readBoundaryConditions(OptionRegistry &options, int dim, BoundaryConditions *bc,
                                      std::array<bool, 3> *periodic) {
  PetscFunctionBeginUser;
  const bool list_all = options.helpRequested();
  for (int axis = 0; axis < dim; ++axis) {
    for (int high = 0; high < 2; ++high) {
      SideCondition &side = bc->sides[2 * axis + high];
      const std::string prefix = std::string("-fluid_bc_") + sideName(axis, high);
      std::string type;
      PetscCall(options.getChoice(prefix, "wall", {"wall", "slip", "moving", "inlet", "outlet", "periodic"},
                                  "boundary condition on this face of the box", &type));
      for (BoundaryType t : {BoundaryType::Wall, BoundaryType::Slip, BoundaryType::Moving,
                             BoundaryType::Inlet, BoundaryType::Outlet, BoundaryType::Periodic})
        if (type == typeName(t)) side.type = t;

      // Each type reads only its own options, so one given for another type is reported
      // as unused instead of being silently ignored.
      const bool inlet = side.type == BoundaryType::Inlet, moving = side.type == BoundaryType::Moving;
      if (inlet || moving || list_all) {
        std::vector<PetscReal> v;
        PetscCall(options.getRealArray(prefix + "_velocity", {0, 0, 0}, "m/s",
                                       "velocity of an inlet or a moving wall (ux,uy,uz)", 3, 3, &v,
                                       Bound::velocity()));
        for (int a = 0; a < 3; ++a) side.velocity[a] = v[a];
        PetscCheck(!moving || side.velocity[axis] == 0, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
                   "%s_velocity has a normal component %s m/s: a moving wall moves in its own "
                   "plane; set it to 0 or use an inlet",
                   prefix.c_str(), formatReal(side.velocity[axis]).c_str());
      }
      if (inlet || list_all) {
        PetscBool given = PETSC_FALSE;
        PetscCall(readProfile(options, prefix + "_profile",
                              "inlet profile: expression of x,y,z,t multiplying the inlet "
                              "velocity, e.g. \"6*x*(1-x)\"",
                              &side.profile));
        PetscBool superficial = PETSC_FALSE;
        PetscCall(options.getBool(prefix + "_superficial", superficial,
                                  "the inlet's normal velocity is superficial (volume flux per area): the "
                                  "gas enters at it divided by the void fraction of the cells at the inlet, "
                                  "for particles resting on the inlet (a distributor)",
                                  &superficial));
        side.superficial = superficial == PETSC_TRUE;
        std::vector<PetscReal> jet;
        PetscCall(options.getRealArray(prefix + "_jet_velocity", {}, "m/s",
                                       "velocity inside a rectangular jet patch of the inlet (ux,uy,uz)",
                                       3, 3, &jet, Bound::velocity(), &given));
        side.has_jet = given;
        if (given || list_all) {
          if (given)
            for (int a = 0; a < 3; ++a) side.jet_velocity[a] = jet[a];
          std::vector<PetscReal> centre;
          PetscCall(options.getRealArray(prefix + "_jet_centre", {}, "m",
                                         "centre of the jet patch along the face's axes (1 value "
                                         "in 2D, 2 in 3D)",
                                         (size_t)dim - 1, (size_t)dim - 1, &centre, Bound::coordinate(), &given));
          PetscCheck(given || list_all, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
                     "%s_jet_velocity needs %s_jet_centre (the jet's position on the face)",
                     prefix.c_str(), prefix.c_str());
          for (size_t c = 0; c < centre.size(); ++c) side.jet_centre[c] = centre[c];
          PetscCall(options.getReal(prefix + "_jet_width", 0, "m", "width of the jet patch",
                                    &side.jet_width, Bound::lengthOrZero()));
          PetscCheck(side.jet_width > 0 || list_all, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
                     "%s_jet_width must be > 0 m for a jet", prefix.c_str());
          PetscCall(readProfile(options, prefix + "_jet_profile",
                                "expression of x,y,z,t multiplying the jet velocity (the patch's "
                                "counterpart of _profile; default 1), e.g. a gas pulse of 0.1 s "
                                "from t = 0.5 s with 2 ms ramps: "
                                "\"(tanh((t-0.5)/0.002)-tanh((t-0.6)/0.002))/2\"",
                                &side.jet_profile));
          if (dim == 3)
            PetscCall(options.getReal(prefix + "_jet_depth", 0, "m",
                                      "extent of the jet patch along the face's second axis (0: "
                                      "the whole face, a slot)",
                                      &side.jet_depth, Bound::lengthOrZero()));
        }
      }
      if (side.type == BoundaryType::Outlet || list_all)
        PetscCall(options.getReal(prefix + "_pressure", 0, "Pa", "pressure at an outlet",
                                  &side.pressure, Bound::closed(-1e9, 1e9)));
    }
    const BoundaryType lo = bc->sides[2 * axis].type, hi = bc->sides[2 * axis + 1].type;
    PetscCheck((lo == BoundaryType::Periodic) == (hi == BoundaryType::Periodic), PETSC_COMM_WORLD,
               PETSC_ERR_USER_INPUT,
               "Inconsistent boundary types: -fluid_bc_%s is %s but -fluid_bc_%s is %s; a "
               "periodic direction needs periodic on both sides",
               sideName(axis, false), typeName(lo), sideName(axis, true), typeName(hi));
    (*periodic)[axis] = lo == BoundaryType::Periodic;
  }
  bool has_inlet = false;
  for (int s = 0; s < 2 * dim; ++s) has_inlet = has_inlet || bc->sides[s].type == BoundaryType::Inlet;
  PetscCheck(!has_inlet || bc->hasOutlet(dim), PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "Inconsistent boundary types: there is an inlet but no outlet, so the gas that "
             "enters cannot leave; make one face an outlet (-fluid_bc_<side> outlet)");
  PetscFunctionReturn(0);
}

namespace {

// Calls f(p, mirror_of(p), m) for every point p of the ghosted view that lies in the ghost
// layer beyond side (axis, high), m = 1, 2 counting outwards.
template <class F>
void forGhostLayer(const ArrayView &view, int axis, bool high, PetscInt boundary_index, bool on_face,
                   F &&f) {
  // For face-located data the boundary itself is an entry (boundary_index) and the mirror of
  // ghost b +/- m is b -/+ m; for cell-located data the boundary lies between entries.
  PetscInt lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    lo[a] = view.start[a];
    hi[a] = view.start[a] + view.size[a];
  }
  for (PetscInt m = 1; m <= 2; ++m) {
    PetscInt ghost, mirror;
    if (on_face) {
      ghost = high ? boundary_index + m : boundary_index - m;
      mirror = high ? boundary_index - m : boundary_index + m;
    } else {
      ghost = high ? boundary_index + m - 1 : boundary_index - m;
      mirror = high ? boundary_index - m : boundary_index + m - 1;
    }
    if (ghost < lo[axis] || ghost >= hi[axis] || mirror < lo[axis] || mirror >= hi[axis]) continue;
    PetscInt from[3] = {lo[0], lo[1], lo[2]}, to[3] = {hi[0], hi[1], hi[2]};
    from[axis] = ghost;
    to[axis] = ghost + 1;
    std::array<PetscInt, 3> p, q;
    for (PetscInt k = from[2]; k < to[2]; ++k)
      for (PetscInt j = from[1]; j < to[1]; ++j)
        for (PetscInt i = from[0]; i < to[0]; ++i) {
          p = {i, j, k};
          q = p;
          q[axis] = mirror;
          f(p, q);
        }
  }
}

} // namespace

void setBoundaryFaces(const MacGrid &grid, const BoundaryConditions &bc, double time, int d,
                      const ArrayView &u, const ArrayView *eps) {
  const int dim = grid.dim();
  const IndexBox box = grid.ownedFaces(d);
  for (int high = 0; high < 2; ++high) {
    const SideCondition &side = bc.side(d, high);
    if (!side.fixesNormalVelocity()) continue;
    const PetscInt b = high ? grid.spec().cells[d] : 0;
    if (b < box.lo[d] || b >= box.hi[d]) continue;
    IndexBox face = box;
    face.lo[d] = b;
    face.hi[d] = b + 1;
    // The mean over each face (a jet by the share of the face it covers: its flux is kept).
    const double size[3] = {grid.spacing(0), grid.spacing(1), dim == 3 ? grid.spacing(2) : 1.0};
    forEachIndex(face, [&](PetscInt i, PetscInt j, PetscInt k) {
      std::array<PetscInt, 3> p = {i, j, k};
      const double x = grid.facePosition(d, 0, i), y = grid.facePosition(d, 1, j),
                   z = dim == 3 ? grid.facePosition(d, 2, k) : 0.0;
      const double value = side.velocityAt(dim, d, x, y, z, time, size)[d];
      u(p) = side.superficial && eps ? value / faceVoidFraction(*eps, p, d) : value;
    });
  }
}

void fillVelocityGhosts(const MacGrid &grid, const BoundaryConditions &bc, double time, int d,
                        const ArrayView &u) {
  const int dim = grid.dim();
  for (int axis = 0; axis < dim; ++axis) {
    if (grid.spec().periodic[axis]) continue;
    for (int high = 0; high < 2; ++high) {
      const SideCondition &side = bc.side(axis, high);
      const PetscInt n = grid.spec().cells[axis];
      if (axis == d) {
        // Normal component: the boundary face is an entry. Odd reflection about the fixed
        // boundary value keeps the upwind stencil second order; outlets extrapolate flat.
        const bool fixed = side.fixesNormalVelocity();
        forGhostLayer(u, axis, high, high ? n : 0, true,
                      [&](const std::array<PetscInt, 3> &p, const std::array<PetscInt, 3> &q) {
                        std::array<PetscInt, 3> b = p;
                        b[axis] = high ? n : 0;
                        u(p) = fixed ? 2.0 * u(b) - u(q) : u(b);
                      });
      } else {
        // Tangential component: the boundary lies half a cell beyond the last entry.
        const bool no_slip = side.type == BoundaryType::Wall || side.type == BoundaryType::Moving ||
                             side.type == BoundaryType::Inlet;
        const double wall = grid.spec().origin[axis] + (high ? grid.spec().extent[axis] : 0.0);
        forGhostLayer(u, axis, high, high ? n : 0, false,
                      [&](const std::array<PetscInt, 3> &p, const std::array<PetscInt, 3> &q) {
                        if (!no_slip) {
                          u(p) = u(q);
                          return;
                        }
                        double x[3] = {0, 0, 0};
                        for (int a = 0; a < dim; ++a) x[a] = grid.facePosition(d, a, p[a]);
                        x[axis] = wall;
                        const double v = side.velocityAt(dim, axis, x[0], x[1], x[2], time)[d];
                        u(p) = 2.0 * v - u(q);
                      });
      }
    }
  }
}

double maxBoundaryTangentialSpeed(const MacGrid &grid, int d, const ArrayView &u) {
  double speed = 0.0;
  for (int axis = 0; axis < grid.dim(); ++axis) {
    if (axis == d || grid.spec().periodic[axis]) continue;
    for (int high = 0; high < 2; ++high)
      forGhostLayer(u, axis, high, high ? grid.spec().cells[axis] : 0, false,
                    [&](const std::array<PetscInt, 3> &p, const std::array<PetscInt, 3> &q) {
                      const PetscInt m = std::abs(p[axis] - q[axis]);
                      if (m == 1) speed = std::fmax(speed, std::fabs(0.5 * (u(p) + u(q))));
                    });
  }
  return speed;
}

void fillCellGhosts(const MacGrid &grid, const BoundaryConditions &bc, CellGhostRule rule,
                    double scale, const ArrayView &field) {
  for (int axis = 0; axis < grid.dim(); ++axis) {
    if (grid.spec().periodic[axis]) continue;
    for (int high = 0; high < 2; ++high) {
      const SideCondition &side = bc.side(axis, high);
      const bool dirichlet = rule == CellGhostRule::Pressure && side.type == BoundaryType::Outlet;
      const double value = scale * side.pressure;
      forGhostLayer(field, axis, high, high ? grid.spec().cells[axis] : 0, false,
                    [&](const std::array<PetscInt, 3> &p, const std::array<PetscInt, 3> &q) {
                      field(p) = dirichlet ? 2.0 * value - field(q) : field(q);
                    });
    }
  }
}

} // namespace tsunagi::fluid
