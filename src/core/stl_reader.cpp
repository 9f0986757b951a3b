#include "core/stl_reader.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>

namespace tsunagi {

namespace {

bool degenerate(const std::array<double, 9> &t) {
  const double u[3] = {t[3] - t[0], t[4] - t[1], t[5] - t[2]}, v[3] = {t[6] - t[0], t[7] - t[1], t[8] - t[2]};
  const double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  return !(n[0] * n[0] + n[1] * n[1] + n[2] * n[2] > 0);
}

std::string keep(const std::array<double, 9> &t, size_t number, StlSurface *surface) {
  for (double x : t)
    if (!std::isfinite(x)) return "triangle " + std::to_string(number) + " has a coordinate that is not a finite number";
  if (degenerate(t)) ++surface->degenerate;
  else surface->triangles.push_back(t);
  return "";
}

uint32_t littleEndianUint32(const unsigned char *p) {
  return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

float littleEndianFloat(const unsigned char *p) {
  const uint32_t bits = littleEndianUint32(p);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

std::string parseBinary(const std::string &bytes, size_t count, StlSurface *surface) {
  const auto *data = reinterpret_cast<const unsigned char *>(bytes.data());
  for (size_t k = 0; k < count; ++k) {
    const unsigned char *record = data + 84 + 50 * k + 12; // past the normal
    std::array<double, 9> t;
    for (size_t c = 0; c < 9; ++c) t[c] = littleEndianFloat(record + 4 * c);
    const std::string problem = keep(t, k + 1, surface);
    if (!problem.empty()) return problem;
  }
  return "";
}

std::string parseAscii(const std::string &text, StlSurface *surface) {
  std::istringstream in(text);
  std::string word;
  in >> word;
  if (word != "solid") return "it is neither binary STL (84 + 50 n bytes) nor ASCII STL (starting with 'solid')";
  std::getline(in, word); // the solid's name
  size_t number = 0;
  auto expect = [&](const char *wanted) {
    return (in >> word) && word == wanted;
  };
  while (in >> word) {
    if (word == "endsolid") return "";
    ++number;
    const std::string where = " in triangle " + std::to_string(number);
    if (word != "facet") return "'" + word + "'" + where + " where 'facet' or 'endsolid' belongs";
    double normal[4];
    if (!expect("normal") || !(in >> normal[0] >> normal[1] >> normal[2])) return "a bad 'facet normal' line" + where;
    if (!expect("outer") || !expect("loop")) return "no 'outer loop'" + where;
    std::array<double, 9> t;
    for (int v = 0; v < 3; ++v)
      if (!expect("vertex") || !(in >> t[(size_t)(3 * v)] >> t[(size_t)(3 * v + 1)] >> t[(size_t)(3 * v + 2)]))
        return "vertex " + std::to_string(v + 1) + where + " is not 'vertex x y z' (a facet has three)";
    if (!expect("endloop") || !expect("endfacet")) return "no 'endloop' and 'endfacet' after three vertices" + where;
    const std::string problem = keep(t, number, surface);
    if (!problem.empty()) return problem;
  }
  return "it ends without 'endsolid' (a truncated file?)";
}

} // namespace

std::string parseStl(const std::string &path, StlSurface *surface) {
  *surface = StlSurface();
  std::ifstream file(path, std::ios::binary);
  if (!file) return "it cannot be opened";
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  std::string problem;
  if (bytes.size() >= 84) {
    const size_t count = littleEndianUint32(reinterpret_cast<const unsigned char *>(bytes.data()) + 80);
    if (bytes.size() == 84 + 50 * count) problem = parseBinary(bytes, count, surface);
    else problem = parseAscii(bytes, surface);
  } else {
    problem = parseAscii(bytes, surface);
  }
  if (problem.empty() && surface->triangles.empty()) problem = "it has no triangle of non-zero area";
  return problem;
}

PetscErrorCode readStl(MPI_Comm comm, const std::string &path, const std::string &option, double scale,
                       const std::vector<PetscReal> &offset, StlSurface *surface) {
  PetscFunctionBeginUser;
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  std::string problem;
  if (rank == 0) problem = parseStl(path, surface);
  unsigned long sizes[3] = {problem.size(), surface->triangles.size(), surface->degenerate};
  PetscCallMPI(MPI_Bcast(sizes, 3, MPI_UNSIGNED_LONG, 0, comm));
  problem.resize(sizes[0]);
  PetscCallMPI(MPI_Bcast(problem.data(), (PetscMPIInt)sizes[0], MPI_CHAR, 0, comm));
  PetscCheck(problem.empty(), comm, PETSC_ERR_USER_INPUT, "%s '%s': %s", option.c_str(), path.c_str(),
             problem.c_str());
  surface->triangles.resize(sizes[1]);
  surface->degenerate = sizes[2];
  PetscCallMPI(MPI_Bcast(surface->triangles.data(), (PetscMPIInt)(9 * sizes[1]), MPI_DOUBLE, 0, comm));
  for (std::array<double, 9> &t : surface->triangles)
    for (size_t k = 0; k < 9; ++k) t[k] = t[k] * scale + offset[k % 3];
  PetscFunctionReturn(0);
}

} // namespace tsunagi
