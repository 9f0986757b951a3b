// The initial particles against the walls: none may overlap a wall by more than -dem_source_overlap
// of its radius, nor start inside a mesh body.
#include "dem/dem_solver.h"
#include "dem/sources.h"

namespace tsunagi::dem {

PetscErrorCode DemSolver::checkSeedsClearOfWalls(const std::vector<ParticleSeed> &seeds, double tolerance,
                                                 double r_max) {
  PetscFunctionBeginUser;
  const std::vector<PlaneWall> user_planes(planes_.begin() + (std::ptrdiff_t)box_faces_, planes_.end());
  for (size_t q = 0; q < seeds.size(); ++q) {
    const ParticleSeed &s = seeds[q];
    double overlap, n[3];
    auto check = [&](const auto &walls, const char *kind) -> PetscErrorCode {
      PetscFunctionBeginUser;
      for (size_t w = 0; w < walls.size(); ++w)
        PetscCheck(!walls[w].contact(s.x, s.radius * (1 - tolerance), &overlap, n), comm_, PETSC_ERR_USER_INPUT,
                   "Initial particles: particle %d at (%g, %g, %g) m, radius %g m, overlaps %s %d (by %.3g of its "
                   "radius); move the particles or the wall",
                   (int)q + 1, s.x[0], s.x[1], s.x[2], s.radius, kind, (int)w + 1, overlap / s.radius);
      PetscFunctionReturn(0);
    };
    PetscCall(check(user_planes, "plane wall (-dem_wall_planes)"));
    PetscCall(check(boxes_, "box wall (-dem_wall_boxes)"));
    PetscCall(check(cylinders_, "cylinder wall (-dem_wall_cylinders)"));
    PetscCall(check(spheres_, "sphere body (-body<N>_shape sphere)"));
  }
  if (!meshes_.empty()) { // the triangles near each, through the meshes' bins
    meshes_.makeBins({box_.lo[0], box_.lo[1], box_.lo[2]}, {box_.hi[0], box_.hi[1], box_.hi[2]}, r_max);
    const std::vector<TriangleWall> &triangles = meshes_.triangles();
    for (size_t q = 0; q < seeds.size(); ++q) {
      const ParticleSeed &s = seeds[q];
      size_t hit = triangles.size();
      double overlap = 0, n[3];
      meshes_.forEachNearTriangle(s.x, [&](size_t t) {
        if (hit == triangles.size() && triangles[t].contact(s.x, s.radius * (1 - tolerance), &overlap, n)) hit = t;
      });
      for (size_t k = 0; k < meshes_.count(); ++k) { // and not inside a mesh body's solid
        const MeshSpec &m = meshes_.mesh(k);
        PetscCheck(!m.body || m.spec.signedDistance(s.x, {0, 0, 0}) > s.radius * (1 - tolerance), comm_,
                   PETSC_ERR_USER_INPUT,
                   "Initial particles: particle %d at (%g, %g, %g) m, radius %g m, is inside body '%s' or overlaps it "
                   "(-body%d_file); move the particles or the body",
                   (int)q + 1, s.x[0], s.x[1], s.x[2], s.radius, m.name.c_str(), m.spec.number);
      }
      PetscCheck(hit == triangles.size(), comm_, PETSC_ERR_USER_INPUT,
                 "Initial particles: particle %d at (%g, %g, %g) m, radius %g m, overlaps triangle %d of mesh wall %d "
                 "(-dem_wall_mesh%d_file, by %.3g of its radius); move the particles or the mesh",
                 (int)q + 1, s.x[0], s.x[1], s.x[2], s.radius, (int)hit + 1, triangles[hit].mesh + 1,
                 triangles[hit].mesh + 1, overlap / s.radius);
    }
  }
  PetscFunctionReturn(0);
}

} // namespace tsunagi::dem
