// The walls of moving -body<N>_* bodies (core/bodies.h): their place and velocity at each step,
// and the list builds their motion calls for.
#include "dem/dem_solver.h"

#include <cmath>

namespace tsunagi::dem {

void DemSolver::placeBodyWall(const BodyWall &b, const std::array<double, 3> &shift,
                              const std::array<double, 3> &velocity) {
  if (b.kind == BodyWall::Kind::Cylinder) {
    CylinderWall &w = cylinders_[b.index];
    for (size_t c = 0; c < 3; ++c) w.point[c] = b.base_lo[c] + shift[c];
    w.velocity = velocity;
    return;
  }
  if (b.kind == BodyWall::Kind::Sphere) {
    SphereWall &w = spheres_[b.index];
    for (size_t c = 0; c < 3; ++c) w.centre[c] = b.base_lo[c] + shift[c];
    w.velocity = velocity;
    return;
  }
  BoxWall &w = boxes_[b.index];
  for (size_t c = 0; c < 3; ++c) {
    w.lo[c] = b.base_lo[c] + shift[c];
    w.hi[c] = b.base_hi[c] + shift[c];
  }
  w.velocity = velocity;
}

void DemSolver::moveBodyWalls(double time) {
  for (BodyWall &b : body_walls_) {
    if (!b.spec.moves()) continue;
    b.shift = b.spec.shiftAt(time);
    placeBodyWall(b, b.shift, b.spec.velocityAt(time));
  }
}

bool DemSolver::bodyWallsMovedFar() const {
  // A particle near a wall at the build was within the skin of it, and moves at most half the
  // skin before the next: the wall may move the other half.
  for (const BodyWall &b : body_walls_) {
    double moved2 = 0;
    for (size_t c = 0; c < 3; ++c) moved2 += (b.shift[c] - b.shift_at_build[c]) * (b.shift[c] - b.shift_at_build[c]);
    if (moved2 > 0.25 * skin_ * skin_) return true;
  }
  return false;
}

} // namespace tsunagi::dem
