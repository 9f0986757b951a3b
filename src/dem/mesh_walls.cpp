#include "dem/mesh_walls.h"

#include "core/indexed_options.h"
#include "core/stl_reader.h"

#include <algorithm>
#include <cmath>

namespace tsunagi::dem {

namespace {

const IndexedOptions kMeshes = {"-dem_wall_mesh",
                                {"file", "scale", "offset", "velocity", "omega", "axis", "axis_point"},
                                "mesh walls"};


double norm(const std::array<double, 3> &v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// R(θ) u about the unit axis k: u cos θ + (k × u) sin θ + k (k·u)(1 - cos θ).
std::array<double, 3> rotate(const std::array<double, 3> &k, double theta, const double u[3]) {
  const double c = std::cos(theta), s = std::sin(theta), along = k[0] * u[0] + k[1] * u[1] + k[2] * u[2];
  const double kxu[3] = {k[1] * u[2] - k[2] * u[1], k[2] * u[0] - k[0] * u[2], k[0] * u[1] - k[1] * u[0]};
  std::array<double, 3> r;
  for (size_t a = 0; a < 3; ++a) r[a] = u[a] * c + kxu[a] * s + k[a] * along * (1 - c);
  return r;
}

PetscErrorCode readMesh(OptionRegistry &options, MPI_Comm comm, int number, MeshSpec *mesh) {
  PetscFunctionBeginUser;
  MeshSpec &m = *mesh;
  auto name = [&](const char *suffix) { return kMeshes.name(number, suffix); };
  PetscCall(options.getString(name("file"), "",
                              "STL file (binary or ASCII) of mesh wall N (N = 1, 2, ... without gaps): a surface the "
                              "particles touch on either side (a hopper, a drum, a mixer's blades); its triangles "
                              "are walls, named meshN in -dem_wall_temperatures",
                              &m.file));
  PetscReal scale = 1;
  PetscCall(options.getReal(name("scale"), 1, "", "factor from mesh N's file units to metres (0.001 for mm)", &scale,
                            Bound::leftOpen(0, 1e6)));
  std::vector<PetscReal> offset, velocity, axis, point;
  PetscCall(options.getRealArray(name("offset"), {0, 0, 0}, "m", "shift of mesh N after the scaling", 3, 3, &offset,
                                 Bound::coordinate()));
  PetscCall(options.getRealArray(name("velocity"), {0, 0, 0}, "m/s", "constant velocity of mesh N", 3, 3, &velocity,
                                 Bound::velocity()));
  PetscCall(options.getReal(name("omega"), 0, "rad/s",
                            "constant rotation rate of mesh N about -dem_wall_mesh<N>_axis (right-handed)", &m.rate,
                            Bound::closed(-1e5, 1e5)));
  PetscCall(options.getRealArray(name("axis"), {0, 0, 1}, "", "rotation axis of mesh N", 3, 3, &axis,
                                 Bound::closed(-1, 1)));
  PetscCall(options.getRealArray(name("axis_point"), {0, 0, 0}, "m",
                                 "a point of mesh N's rotation axis at t = 0 (after the shift; it moves with the "
                                 "velocity)",
                                 3, 3, &point, Bound::coordinate()));
  if (options.helpRequested() && !kMeshes.given(number, "file")) PetscFunctionReturn(0);
  PetscCheck(!m.file.empty(), comm, PETSC_ERR_USER_INPUT, "Mesh wall %d has options but no %s (its STL file)", number,
             name("file").c_str());
  for (size_t a = 0; a < 3; ++a) m.velocity[a] = velocity[a], m.axis[a] = axis[a], m.axis_point[a] = point[a];
  const double length = norm(m.axis);
  PetscCheck(length > 0, comm, PETSC_ERR_USER_INPUT, "%s is 0,0,0: give the direction of mesh %d's rotation axis",
             name("axis").c_str(), number);
  for (double &a : m.axis) a /= length;
  StlSurface surface;
  PetscCall(readStl(comm, m.file, name("file"), scale, offset, &surface));
  if (surface.degenerate > 0)
    PetscCall(PetscPrintf(comm, "Mesh wall %d (%s): %zu triangles of zero area left out\n", number, m.file.c_str(),
                          surface.degenerate));
  m.vertices = surface.triangles;
  for (const std::array<double, 9> &t : m.vertices)
    for (size_t v = 0; v < 3; ++v) {
      double d[3], along = 0, r2 = 0;
      for (size_t a = 0; a < 3; ++a) d[a] = t[3 * v + a] - m.axis_point[a], along += d[a] * m.axis[a];
      for (size_t a = 0; a < 3; ++a) r2 += (d[a] - along * m.axis[a]) * (d[a] - along * m.axis[a]);
      m.arm = std::max(m.arm, std::sqrt(r2));
    }
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode MeshWalls::read(OptionRegistry &options, MPI_Comm comm, int dim, const std::vector<BodySpec> &bodies) {
  PetscFunctionBeginUser;
  const int count = kMeshes.count();
  for (int number = 1; number <= count; ++number) {
    MeshSpec m;
    PetscCall(readMesh(options, comm, number, &m));
    m.name = "mesh" + std::to_string(number);
    meshes_.push_back(m);
  }
  for (const BodySpec &b : bodies) {
    MeshSpec m;
    m.spec = b;
    m.name = b.name;
    m.body = true;
    m.file = b.file;
    m.vertices = b.mesh->triangles();
    meshes_.push_back(m);
  }
  if (count == 0 && options.helpRequested()) {
    MeshSpec example;
    PetscCall(readMesh(options, comm, 1, &example));
  }
  PetscCall(kMeshes.refuseGaps(comm, count));
  PetscCheck(meshes_.empty() || dim == 3, comm, PETSC_ERR_USER_INPUT,
             "Mesh walls (-dem_wall_mesh<N>_file) are 3D surfaces: this scene is 2D (-dem_dim 2); use plane, box or "
             "cylinder walls");
  for (size_t k = 0; k < meshes_.size(); ++k) {
    first_.push_back(triangles_.size());
    moves_ = moves_ || meshes_[k].moves();
    for (size_t t = 0; t < meshes_[k].vertices.size(); ++t) {
      TriangleWall w;
      w.mesh = (int)k;
      triangles_.push_back(w);
    }
  }
  first_.push_back(triangles_.size());
  axis_now_.resize(meshes_.size());
  impulses_.assign(6 * meshes_.size(), 0.0);
  place(0.0);
  PetscFunctionReturn(0);
}

void MeshWalls::place(double time) {
  time_ = time;
  for (size_t k = 0; k < meshes_.size(); ++k) {
    const MeshSpec &m = meshes_[k];
    if (!m.moves() && bins_time_ >= 0) continue; // in place since the first call
    std::array<double, 3> omega, p;
    const std::array<double, 3> shift = m.shiftAt(time), velocity = m.velocityAt(time);
    for (size_t a = 0; a < 3; ++a) omega[a] = m.rate * m.axis[a], p[a] = m.axis_point[a] + shift[a];
    axis_now_[k] = p;
    const double theta = m.rate * time;
    for (size_t t = 0; t < m.vertices.size(); ++t) {
      TriangleWall &w = triangles_[first_[k] + t];
      std::array<double, 3> *corner[3] = {&w.a, &w.b, &w.c};
      for (size_t v = 0; v < 3; ++v) {
        double u[3];
        for (size_t a = 0; a < 3; ++a) u[a] = m.vertices[t][3 * v + a] - m.axis_point[a];
        const std::array<double, 3> turned = theta != 0 ? rotate(m.axis, theta, u) : std::array<double, 3>{u[0], u[1], u[2]};
        for (size_t a = 0; a < 3; ++a) (*corner[v])[a] = p[a] + turned[a];
      }
      w.velocity = velocity;
      w.omega = omega;
      w.axis_point = p;
    }
  }
}

double MeshWalls::movedSinceBins() const {
  if (bins_time_ < 0) return INFINITY;
  const double elapsed = std::fabs(time_ - bins_time_);
  double most = 0;
  for (const MeshSpec &m : meshes_) { // the shift since, and the chord 2 R sin(ω Δt / 2) of the farthest vertex
    const std::array<double, 3> now = m.shiftAt(time_), then = m.shiftAt(bins_time_);
    most = std::max(most, norm({now[0] - then[0], now[1] - then[1], now[2] - then[2]}) +
                              2 * m.arm * std::fabs(std::sin(0.5 * std::min(std::fabs(m.rate) * elapsed, M_PI))));
  }
  return most;
}

void MeshWalls::makeBins(const std::array<double, 3> &lo, const std::array<double, 3> &hi, double reach) {
  if (bins_time_ >= 0 && movedSinceBins() == 0 && reach <= bins_reach_) return;
  bins_time_ = time_;
  bins_reach_ = reach;
  // Cells of at least the reach, at most 48 along an axis: a large triangle then falls in
  // the cells along its plane, not in every cell of its bounding box.
  size_t total = 1;
  for (size_t a = 0; a < 3; ++a) {
    const double extent = std::max(hi[a] - lo[a], reach);
    cells_[a] = reach > 0 ? std::max(1, (int)std::min(48.0, extent / reach)) : 48;
    width_[a] = extent / cells_[a];
    lo_[a] = lo[a];
    total *= (size_t)cells_[a];
  }
  const double half_diagonal = 0.5 * norm(width_);
  std::vector<std::pair<int, int>> pairs; // (cell, triangle)
  for (size_t t = 0; t < triangles_.size(); ++t) {
    const TriangleWall &w = triangles_[t];
    int from[3], to[3];
    for (size_t a = 0; a < 3; ++a) {
      const double low = std::min({w.a[a], w.b[a], w.c[a]}) - reach, high = std::max({w.a[a], w.b[a], w.c[a]}) + reach;
      from[a] = std::max(0, (int)std::floor((low - lo_[a]) / width_[a]));
      to[a] = std::min(cells_[a] - 1, (int)std::floor((high - lo_[a]) / width_[a]));
    }
    double n[3], e1[3], e2[3];
    for (size_t a = 0; a < 3; ++a) e1[a] = w.b[a] - w.a[a], e2[a] = w.c[a] - w.a[a];
    n[0] = e1[1] * e2[2] - e1[2] * e2[1], n[1] = e1[2] * e2[0] - e1[0] * e2[2], n[2] = e1[0] * e2[1] - e1[1] * e2[0];
    const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (double &c : n) c /= length;
    for (int k = from[2]; k <= to[2]; ++k)
      for (int j = from[1]; j <= to[1]; ++j)
        for (int i = from[0]; i <= to[0]; ++i) {
          const int index[3] = {i, j, k};
          double distance = 0;
          for (size_t a = 0; a < 3; ++a) distance += (lo_[a] + (index[a] + 0.5) * width_[a] - w.a[a]) * n[a];
          if (std::fabs(distance) <= half_diagonal + reach)
            pairs.push_back({(k * cells_[1] + j) * cells_[0] + i, (int)t});
        }
  }
  start_.assign(total + 1, 0);
  for (const auto &p : pairs) ++start_[(size_t)p.first + 1];
  for (size_t c = 0; c < total; ++c) start_[c + 1] += start_[c];
  entries_.resize(pairs.size());
  std::vector<int> next(start_.begin(), start_.end() - 1);
  for (const auto &p : pairs) entries_[(size_t)next[(size_t)p.first]++] = p.second; // triangles in order
}

std::size_t MeshWalls::bytes() const {
  std::size_t vertices = 0;
  for (const MeshSpec &m : meshes_) vertices += m.vertices.capacity() * sizeof(m.vertices[0]);
  return vertices + triangles_.capacity() * sizeof(TriangleWall) + (start_.capacity() + entries_.capacity()) * sizeof(int);
}

} // namespace tsunagi::dem
