#include "fluid/probe.h"

#include "core/output.h"
#include "fluid/stencil.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

namespace tsunagi::fluid {

PetscErrorCode readProbeLines(OptionRegistry &options, const GridSpec &grid, std::vector<ProbeLine> *probes) {
  std::vector<std::string> items;
  PetscFunctionBeginUser;
  PetscCall(options.getStringArray("-probe_line",
                                   "line probes name,x0,y0,z0,x1,y1,z1,n (groups of eight, all probes in this one option) sampled "
                                   "at the end of the run into probe_<name>.csv",
                                   &items));
  PetscCheck(items.size() % 8 == 0, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "-probe_line takes groups of 8 values name,x0,y0,z0,x1,y1,z1,n; got %zu values",
             items.size());
  for (size_t g = 0; g < items.size(); g += 8) {
    ProbeLine probe;
    probe.name = items[g];
    bool name_ok = !probe.name.empty();
    for (char c : probe.name) name_ok = name_ok && (std::isalnum((unsigned char)c) || c == '_' || c == '-');
    PetscCheck(name_ok, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
               "-probe_line: the name '%s' must be letters, digits, '_' or '-' (it names a file)",
               probe.name.c_str());
    for (const ProbeLine &other : *probes)
      PetscCheck(other.name != probe.name, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
                 "-probe_line: two probes are named '%s'", probe.name.c_str());
    double coordinates[6];
    for (int c = 0; c < 6; ++c) {
      const std::string &text = items[g + 1 + c];
      char *end = nullptr;
      coordinates[c] = std::strtod(text.c_str(), &end);
      PetscCheck(!text.empty() && *end == '\0' && std::isfinite(coordinates[c]), PETSC_COMM_WORLD,
                 PETSC_ERR_USER_INPUT, "-probe_line %s: coordinate '%s' is not a number",
                 probe.name.c_str(), text.c_str());
    }
    for (int a = 0; a < 3; ++a) {
      probe.start[a] = coordinates[a];
      probe.end[a] = coordinates[3 + a];
    }
    const std::string &count = items[g + 7];
    char *end = nullptr;
    const long n = std::strtol(count.c_str(), &end, 10);
    PetscCheck(!count.empty() && *end == '\0' && n >= 2 && n <= 1000000, PETSC_COMM_WORLD,
               PETSC_ERR_USER_INPUT, "-probe_line %s: the point count '%s' must be an integer in [2, 1e6]",
               probe.name.c_str(), count.c_str());
    probe.points = (PetscInt)n;
    for (int a = 0; a < grid.dim; ++a) {
      const double lo = grid.origin[a], hi = grid.origin[a] + grid.extent[a];
      const double tolerance = 1e-12 * grid.extent[a];
      for (double x : {probe.start[a], probe.end[a]})
        PetscCheck(x >= lo - tolerance && x <= hi + tolerance, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
                   "-probe_line %s: coordinate %g along axis %d lies outside the box [%g, %g]",
                   probe.name.c_str(), x, a, lo, hi);
    }
    probes->push_back(probe);
  }
  PetscFunctionReturn(0);
}

namespace {

// Multilinear interpolation of a staggered field at x. `offset[a]` is 0 where the field
// sits on low faces along a, 0.5 where it sits at cell centres; ghosts supply the values
// beyond the boundary (mirror images), so the wall value comes out right.
double interpolate(const MacGrid &grid, const ArrayView &f, const double offset[3], const double x[3]) {
  const int dim = grid.dim();
  PetscInt base[3] = {0, 0, 0};
  double weight[3] = {0, 0, 0};
  for (int a = 0; a < dim; ++a) {
    const double s = (x[a] - grid.spec().origin[a]) / grid.spacing(a) - offset[a];
    PetscInt i0 = (PetscInt)std::floor(s);
    // Keep the last face as a right end point rather than step beyond it.
    const PetscInt last = grid.spec().cells[a] - (offset[a] == 0.0 ? 1 : 0);
    if (i0 > last) i0 = last;
    if (offset[a] == 0.0 && i0 < 0) i0 = 0;
    base[a] = i0;
    weight[a] = std::fmin(1.0, std::fmax(0.0, s - i0));
  }
  double value = 0.0;
  const int corners = 1 << dim;
  for (int corner = 0; corner < corners; ++corner) {
    Index p = {base[0], base[1], base[2]};
    double w = 1.0;
    for (int a = 0; a < dim; ++a) {
      const int bit = (corner >> a) & 1;
      p[a] += bit;
      w *= bit ? weight[a] : 1.0 - weight[a];
    }
    if (w != 0.0) value += w * f(p);
  }
  return value;
}

} // namespace

PetscErrorCode FluidSolver::sample(const std::vector<std::array<double, 3>> &points,
                                   std::vector<std::string> *names, std::vector<double> *values) {
  PetscFunctionBeginUser;
  const int dim = grid_.dim();
  *names = {"u", "v"};
  if (dim == 3) names->push_back("w");
  names->push_back("p");
  names->push_back("void_fraction");
  const size_t nf = names->size();

  PetscCall(updateVelocityGhosts(velocity_, time_));
  Vec p_local;
  PetscCall(DMGetLocalVector(grid_.cellDM(), &p_local));
  PetscCall(DMGlobalToLocal(grid_.cellDM(), pressure_field_, INSERT_VALUES, p_local));
  ArrayView u[3], p, eps;
  for (int d = 0; d < dim; ++d) PetscCall(grid_.getReadView(grid_.faceDM(d), local_[d], true, &u[d]));
  PetscCall(grid_.getView(grid_.cellDM(), p_local, true, &p));
  fillCellGhosts(grid_, bc_, CellGhostRule::Pressure, 1.0, p);
  PetscCall(grid_.getReadView(grid_.cellDM(), void_fraction_local_, true, &eps));

  // Each point is evaluated by the one rank that owns the cell containing it.
  std::vector<double> local(points.size() * nf, 0.0);
  const IndexBox box = grid_.ownedCells();
  for (size_t n = 0; n < points.size(); ++n) {
    const double x[3] = {points[n][0], points[n][1], dim == 3 ? points[n][2] : 0.0};
    bool mine = true;
    for (int a = 0; a < dim; ++a) {
      PetscInt c = (PetscInt)std::floor((x[a] - grid_.spec().origin[a]) / grid_.spacing(a));
      c = std::min(std::max(c, (PetscInt)0), grid_.spec().cells[a] - 1);
      mine = mine && c >= box.lo[a] && c < box.hi[a];
    }
    if (!mine) continue;
    double *out = &local[n * nf];
    for (int d = 0; d < dim; ++d) {
      double offset[3] = {0.5, 0.5, 0.5};
      offset[d] = 0.0;
      out[d] = interpolate(grid_, u[d], offset, x);
    }
    const double centre[3] = {0.5, 0.5, 0.5};
    out[dim] = interpolate(grid_, p, centre, x);
    out[dim + 1] = interpolate(grid_, eps, centre, x);
  }
  PetscCall(grid_.restoreReadView(void_fraction_local_, &eps));
  PetscCall(grid_.restoreView(p_local, &p));
  PetscCall(DMRestoreLocalVector(grid_.cellDM(), &p_local));
  for (int d = 0; d < dim; ++d) PetscCall(grid_.restoreReadView(local_[d], &u[d]));

  values->assign(local.size(), 0.0);
  PetscCallMPI(MPI_Reduce(local.data(), values->data(), (int)local.size(), MPI_DOUBLE, MPI_SUM, 0, comm_));
  PetscFunctionReturn(0);
}

PetscErrorCode writeProbeLines(FluidSolver &fluid, const std::vector<ProbeLine> &probes,
                               const std::string &dir) {
  PetscFunctionBeginUser;
  for (const ProbeLine &probe : probes) {
    std::vector<std::array<double, 3>> points(probe.points);
    for (PetscInt n = 0; n < probe.points; ++n) {
      const double s = (double)n / (double)(probe.points - 1);
      for (int a = 0; a < 3; ++a) points[n][a] = probe.start[a] + s * (probe.end[a] - probe.start[a]);
    }
    std::vector<std::string> names;
    std::vector<double> values;
    PetscCall(fluid.sample(points, &names, &values));
    std::vector<std::string> columns = {"x", "y", "z"};
    columns.insert(columns.end(), names.begin(), names.end());
    CsvWriter csv;
    PetscCall(csv.open(PetscObjectComm((PetscObject)fluid.grid().cellDM()),
                       dir + "/probe_" + probe.name + ".csv", columns));
    for (PetscInt n = 0; n < probe.points; ++n) {
      std::vector<double> row = {points[n][0], points[n][1], points[n][2]};
      row.insert(row.end(), values.begin() + n * names.size(), values.begin() + (n + 1) * names.size());
      PetscCall(csv.writeRow(row));
    }
    PetscCall(csv.close());
  }
  PetscFunctionReturn(0);
}

} // namespace tsunagi::fluid
