#include "core/bodies.h"

#include "core/stl_reader.h"

#include "core/expression_samples.h"
#include "core/indexed_options.h"
#include "core/run_loop.h"

#include <algorithm>
#include <cmath>

namespace tsunagi {

namespace {

const IndexedOptions kBodies = {"-body",
                                 {"shape", "box", "centre", "radius", "axis", "length", "file", "scale", "offset",
                                  "velocity",
                                  "velocity_profile", "spin", "temperature", "name"},
                                 "bodies"};

bool given(int number, const char *suffix) { return kBodies.given(number, suffix); }

// ∫_a^b f by adaptive Simpson's rule to an absolute tolerance `tol`.
double adaptiveSimpson(const Expression &f, double a, double b, double fa, double fm, double fb, double whole,
                       double tol, int depth) {
  const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f.evaluate(0, 0, 0, lm), frm = f.evaluate(0, 0, 0, rm);
  const double left = (m - a) / 6 * (fa + 4 * flm + fm), right = (b - m) / 6 * (fm + 4 * frm + fb);
  if (depth <= 0 || std::fabs(left + right - whole) <= 15 * tol) return left + right + (left + right - whole) / 15;
  return adaptiveSimpson(f, a, m, fa, flm, fm, left, tol / 2, depth - 1) +
         adaptiveSimpson(f, m, b, fm, frm, fb, right, tol / 2, depth - 1);
}

double length3(const double v[3]) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// -body<N>_file, _scale, _offset: a mesh body's closed surface, read and checked here.
PetscErrorCode readMeshOptions(OptionRegistry &options, MPI_Comm comm, int dim, BodySpec *body) {
  PetscFunctionBeginUser;
  BodySpec &b = *body;
  PetscReal scale = 1;
  std::vector<PetscReal> offset;
  PetscCall(options.getString(b.option("file"), "",
                              "closed STL surface (binary or ASCII) of body N as a mesh (3D): the solid it encloses",
                              &b.file));
  PetscCall(options.getReal(b.option("scale"), 1, "", "factor from body N's mesh units to metres (0.001 for mm)",
                            &scale, Bound::leftOpen(0, 1e6)));
  PetscCall(options.getRealArray(b.option("offset"), {0, 0, 0}, "m", "shift of body N's mesh after the scaling", 3,
                                 3, &offset, Bound::coordinate()));
  if (b.shape != BodySpec::Shape::Mesh || (options.helpRequested() && !given(b.number, "shape")))
    PetscFunctionReturn(0);
  PetscCheck(dim == 3, comm, PETSC_ERR_USER_INPUT, "Body %d is a mesh, a 3D surface: this scene is 2D", b.number);
  PetscCheck(!b.file.empty(), comm, PETSC_ERR_USER_INPUT, "Body %d is a mesh: give its STL file (%s)", b.number,
             b.option("file").c_str());
  StlSurface surface;
  PetscCall(readStl(comm, b.file, b.option("file"), scale, offset, &surface));
  auto mesh = std::make_shared<ClosedMesh>();
  const std::string problem = mesh->build(surface.triangles);
  PetscCheck(problem.empty(), comm, PETSC_ERR_USER_INPUT,
             "%s '%s': %s; a body's mesh must enclose a solid (a surface that is only a wall for the particles goes "
             "in -dem_wall_mesh<N>_file)",
             b.option("file").c_str(), b.file.c_str(), problem.c_str());
  b.mesh = mesh;
  PetscFunctionReturn(0);
}

PetscErrorCode readShape(OptionRegistry &options, MPI_Comm comm, int dim, BodySpec *body) {
  PetscFunctionBeginUser;
  BodySpec &b = *body;
  const size_t n = (size_t)dim;
  std::vector<PetscReal> box, centre, axis;
  PetscBool has_box = PETSC_FALSE, has_centre = PETSC_FALSE, has_radius = PETSC_FALSE, has_axis = PETSC_FALSE,
            has_length = PETSC_FALSE;
  PetscCall(options.getRealArray(b.option("box"), {}, "m",
                                 "corners of body N as a box: x0,y0,x1,y1 in 2D, x0,y0,z0,x1,y1,z1 in 3D", 0, 2 * n,
                                 &box, Bound::coordinate(), &has_box));
  PetscCall(options.getRealArray(b.option("centre"), {}, "m",
                                 "centre of body N as a sphere, or the point of its axis where a cylinder starts "
                                 "(x,y in 2D, x,y,z in 3D)",
                                 0, n, &centre, Bound::coordinate(), &has_centre));
  PetscCall(options.getOptionalReal(b.option("radius"), "m", "radius of body N as a sphere or a cylinder", &b.radius,
                                    &has_radius, Bound::length()));
  PetscCall(options.getRealArray(b.option("axis"), {0, 0, 1}, "",
                                 "axis of body N as a cylinder (3D; in 2D a cylinder is a circle about z)", 3, 3,
                                 &axis, Bound::closed(-1, 1), &has_axis));
  PetscCall(options.getReal(b.option("length"), 0, "m",
                            "length of body N as a cylinder along its axis from -body<N>_centre (0: endless)",
                            &b.length, Bound::lengthOrZero(), &has_length));
  PetscCall(readMeshOptions(options, comm, dim, &b));
  if (options.helpRequested() && !given(b.number, "shape")) PetscFunctionReturn(0);
  const char *shape = b.shape == BodySpec::Shape::Box      ? "box"
                      : b.shape == BodySpec::Shape::Sphere ? "sphere"
                      : b.shape == BodySpec::Shape::Mesh   ? "mesh"
                                                           : "cylinder";
  auto refuseExtra = [&](bool has, const char *suffix) -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCheck(!has, comm, PETSC_ERR_USER_INPUT, "%s is given but body %d is a %s, which does not use it",
               b.option(suffix).c_str(), b.number, shape);
    PetscFunctionReturn(0);
  };
  if (b.shape == BodySpec::Shape::Mesh) {
    for (const char *s : {"box", "centre", "radius", "axis", "length"}) PetscCall(refuseExtra(given(b.number, s), s));
    PetscFunctionReturn(0);
  }
  for (const char *s : {"file", "scale", "offset"}) PetscCall(refuseExtra(given(b.number, s), s));
  if (b.shape == BodySpec::Shape::Box) {
    PetscCheck(has_box && box.size() == 2 * n, comm, PETSC_ERR_USER_INPUT,
               "Body %d is a box: give %s with %d numbers (the corners)", b.number, b.option("box").c_str(),
               2 * dim);
    for (size_t a = 0; a < n; ++a) {
      b.lo[a] = box[a];
      b.hi[a] = box[n + a];
      PetscCheck(b.lo[a] < b.hi[a], comm, PETSC_ERR_USER_INPUT,
                 "%s: the first corner must be below the second along every axis (axis %d: %g, %g)",
                 b.option("box").c_str(), (int)a, (double)b.lo[a], (double)b.hi[a]);
    }
    if (dim == 2) b.lo[2] = -INFINITY, b.hi[2] = INFINITY;
    for (const char *s : {"centre", "radius", "axis", "length"}) PetscCall(refuseExtra(given(b.number, s), s));
    PetscFunctionReturn(0);
  }
  PetscCall(refuseExtra(has_box, "box"));
  PetscCheck(has_centre && centre.size() == n && has_radius, comm, PETSC_ERR_USER_INPUT,
             "Body %d is a %s: give %s (%d numbers) and %s", b.number, shape, b.option("centre").c_str(), dim,
             b.option("radius").c_str());
  for (size_t a = 0; a < n; ++a) b.centre[a] = centre[a];
  if (b.shape == BodySpec::Shape::Sphere) {
    for (const char *s : {"axis", "length"}) PetscCall(refuseExtra(given(b.number, s), s));
    PetscFunctionReturn(0);
  }
  if (dim == 2) {
    PetscCheck(!has_axis && !has_length, comm, PETSC_ERR_USER_INPUT,
               "Body %d: in 2D a cylinder is a circle about z; drop %s and %s", b.number, b.option("axis").c_str(),
               b.option("length").c_str());
    PetscFunctionReturn(0);
  }
  const double norm = length3(axis.data());
  PetscCheck(norm > 1e-12, comm, PETSC_ERR_USER_INPUT, "%s: the axis must not be zero", b.option("axis").c_str());
  for (int a = 0; a < 3; ++a) b.axis[(size_t)a] = axis[(size_t)a] / norm;
  PetscFunctionReturn(0);
}

PetscErrorCode readMotion(OptionRegistry &options, MPI_Comm comm, int dim, BodySpec *body) {
  PetscFunctionBeginUser;
  BodySpec &b = *body;
  std::vector<PetscReal> velocity;
  std::string profile;
  PetscBool has_velocity = PETSC_FALSE, has_profile = PETSC_FALSE;
  PetscCall(options.getRealArray(b.option("velocity"), {}, "m/s",
                                 "translation velocity of body N (ux,uy in 2D, ux,uy,uz in 3D; default: at rest), "
                                 "times -body<N>_velocity_profile",
                                 0, (size_t)dim, &velocity, Bound::velocity(), &has_velocity));
  PetscCall(options.getString(b.option("velocity_profile"), "",
                              "expression of t multiplying the velocity of body N (default 1), e.g. sin(2*pi*t) "
                              "for an oscillation; the body's displacement is the velocity times its integral from 0",
                              &profile, &has_profile));
  PetscBool has_spin = PETSC_FALSE;
  PetscCall(options.getReal(b.option("spin"), 0, "rad/s",
                            "rotation rate of body N as a cylinder about its own axis (right-handed; in 2D about z): "
                            "its surface moves, its shape stays; the particles see a turning wall",
                            &b.spin, Bound::closed(-1e5, 1e5), &has_spin));
  if (options.helpRequested() && !given(b.number, "shape")) PetscFunctionReturn(0);
  PetscCheck(!has_spin || b.shape == BodySpec::Shape::Cylinder, comm, PETSC_ERR_USER_INPUT,
             "%s: only a cylinder spins (about its axis); body %d is not one", b.option("spin").c_str(), b.number);
  PetscCheck(!has_velocity || velocity.size() == (size_t)dim, comm, PETSC_ERR_USER_INPUT,
             "%s: give %d components", b.option("velocity").c_str(), dim);
  for (size_t a = 0; a < velocity.size(); ++a) b.velocity[a] = velocity[a];
  if (!has_profile) PetscFunctionReturn(0);
  PetscCheck(has_velocity, comm, PETSC_ERR_USER_INPUT, "%s is given without %s, which it multiplies",
             b.option("velocity_profile").c_str(), b.option("velocity").c_str());
  std::string error;
  PetscCheck(Expression::compile(profile, b.profile, error), comm, PETSC_ERR_USER_INPUT, "%s: %s",
             b.option("velocity_profile").c_str(), error.c_str());
  PetscReal end_time;
  PetscCall(readEndTime(options, &end_time));
  const ExpressionCheck check = {b.option("velocity_profile"), &b.profile, "a velocity factor", "",
                                 Bound::closed(-1e4, 1e4), 0};
  BadSample bad;
  const double origin[3] = {0, 0, 0};
  PetscCheck(!dependsOnPosition(b.profile), comm, PETSC_ERR_USER_INPUT,
             "%s '%s': a body moves as a whole, the profile is of t alone (not x, y, z)",
             b.option("velocity_profile").c_str(), profile.c_str());
  for (double t : sampleTimes(b.profile, end_time)) noteSample(check, origin, t, b.profile.evaluate(0, 0, 0, t), &bad);
  PetscCall(refuseBadSample(comm, check, bad));
  PetscFunctionReturn(0);
}

PetscErrorCode readOne(OptionRegistry &options, MPI_Comm comm, int dim, int number, BodySpec *body) {
  PetscFunctionBeginUser;
  BodySpec &b = *body;
  b.number = number;
  std::string shape;
  PetscCall(options.getChoice(b.option("shape"), "box", {"box", "cylinder", "sphere", "mesh"},
                              "shape of solid body N (N = 1, 2, ... without gaps), which the gas flows around "
                              "(volume penalization, docs/physics.md 7): box (-body<N>_box), cylinder "
                              "(-body<N>_centre, _radius, _axis, _length), sphere (-body<N>_centre, _radius) or "
                              "mesh (-body<N>_file, a closed STL surface; 3D)",
                              &shape));
  b.shape = shape == "sphere"     ? BodySpec::Shape::Sphere
            : shape == "cylinder" ? BodySpec::Shape::Cylinder
            : shape == "mesh"     ? BodySpec::Shape::Mesh
                                  : BodySpec::Shape::Box;
  PetscCall(options.getString(b.option("name"), "body" + std::to_string(number),
                              "label of body N: its monitor columns are LABEL_force_x, LABEL_force_y[, LABEL_force_z]",
                              &b.name));
  PetscBool heated = PETSC_FALSE;
  PetscCall(options.getOptionalReal(b.option("temperature"), "K",
                                    "temperature at which body N is held (needs -heat): the gas in it relaxes to it, "
                                    "with the same no-slip layer as the velocity (docs/physics.md 7), and in a scene "
                                    "with particles its wall conducts to them at it",
                                    &b.temperature, &heated, Bound::temperature()));
  if (!heated) b.temperature = NAN;
  PetscCall(readShape(options, comm, dim, &b));
  PetscCall(readMotion(options, comm, dim, &b));
  if (options.helpRequested() && !given(number, "shape")) PetscFunctionReturn(0);
  PetscCheck(given(number, "shape"), comm, PETSC_ERR_USER_INPUT, "Body %d: give its shape (%s box|cylinder|sphere|mesh)",
             number, b.option("shape").c_str());
  PetscCall(checkMonitorLabel(comm, b.option("name"), b.name));
  PetscFunctionReturn(0);
}

} // namespace

double BodySpec::travelTime(double t) const {
  if (profile.empty()) return t;
  if (profile.isTimeIndependent()) return profile.evaluate(0, 0, 0, 0) * t;
  if (t == 0) return 0;
  const double f0 = profile.evaluate(0, 0, 0, 0), fm = profile.evaluate(0, 0, 0, 0.5 * t),
               f1 = profile.evaluate(0, 0, 0, t);
  const double whole = t / 6 * (f0 + 4 * fm + f1);
  return adaptiveSimpson(profile, 0, t, f0, fm, f1, whole, 1e-12 * std::fabs(t), 40);
}

std::array<double, 3> BodySpec::velocityAt(double t) const {
  const double f = profile.empty() ? 1.0 : profile.evaluate(0, 0, 0, t);
  return {f * velocity[0], f * velocity[1], f * velocity[2]};
}

std::array<double, 3> BodySpec::velocityAt(const double x[3], double t) const {
  std::array<double, 3> v = velocityAt(t);
  if (spin == 0) return v;
  const std::array<double, 3> shift = shiftAt(t);
  double r[3];
  for (int a = 0; a < 3; ++a) r[a] = x[a] - centre[(size_t)a] - shift[(size_t)a];
  const double w[3] = {spin * axis[0], spin * axis[1], spin * axis[2]};
  v[0] += w[1] * r[2] - w[2] * r[1];
  v[1] += w[2] * r[0] - w[0] * r[2];
  v[2] += w[0] * r[1] - w[1] * r[0];
  return v;
}

std::array<double, 3> BodySpec::shiftAt(double t) const {
  if (!moves()) return {0, 0, 0};
  const double s = travelTime(t);
  return {s * velocity[0], s * velocity[1], s * velocity[2]};
}

double BodySpec::signedDistance(const double x[3], const std::array<double, 3> &shift) const {
  double p[3];
  switch (shape) {
  case Shape::Box: {
    // Outside: the length of the positive parts of q; inside: the largest (least negative) q.
    double outside = 0, inside = -INFINITY;
    for (int a = 0; a < 3; ++a) {
      const double c = 0.5 * (lo[(size_t)a] + hi[(size_t)a]) + shift[(size_t)a];
      const double half = 0.5 * (hi[(size_t)a] - lo[(size_t)a]);
      const double q = std::isinf(half) ? -INFINITY : std::fabs(x[a] - c) - half;
      if (q > 0) outside += q * q;
      inside = std::max(inside, q);
    }
    return outside > 0 ? std::sqrt(outside) : inside;
  }
  case Shape::Sphere:
    for (int a = 0; a < 3; ++a) p[a] = x[a] - centre[(size_t)a] - shift[(size_t)a];
    return length3(p) - radius;
  case Shape::Mesh:
    for (int a = 0; a < 3; ++a) p[a] = x[a] - shift[(size_t)a];
    return mesh->signedDistance(p);
  case Shape::Cylinder: {
    for (int a = 0; a < 3; ++a) p[a] = x[a] - centre[(size_t)a] - shift[(size_t)a];
    const double s = p[0] * axis[0] + p[1] * axis[1] + p[2] * axis[2];
    double radial[3];
    for (int a = 0; a < 3; ++a) radial[a] = p[a] - s * axis[(size_t)a];
    const double dr = length3(radial) - radius;
    if (length == 0) return dr;
    const double ds = std::fabs(s - 0.5 * length) - 0.5 * length;
    return std::min(std::max(dr, ds), 0.0) + std::hypot(std::max(dr, 0.0), std::max(ds, 0.0));
  }
  }
  return INFINITY;
}

PetscErrorCode readBodies(OptionRegistry &options, MPI_Comm comm, int dim, std::vector<BodySpec> *bodies) {
  PetscFunctionBeginUser;
  bodies->clear();
  const int count = kBodies.count();
  for (int number = 1; number <= count; ++number) {
    BodySpec b;
    PetscCall(readOne(options, comm, dim, number, &b));
    for (const BodySpec &q : *bodies)
      PetscCheck(q.name != b.name, comm, PETSC_ERR_USER_INPUT, "Bodies %d and %d have the same label '%s'", q.number,
                 b.number, b.name.c_str());
    bodies->push_back(b);
  }
  if (count == 0 && options.helpRequested()) { // the reference lists body 1's options
    BodySpec example;
    PetscCall(readOne(options, comm, dim, 1, &example));
  }
  PetscCall(kBodies.refuseGaps(comm, count));
  PetscFunctionReturn(0);
}

} // namespace tsunagi
