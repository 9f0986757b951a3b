#pragma once
// Triangulated surfaces from STL files, the format CAD tools export for DEM walls (hoppers,
// drums, mixers). Both encodings are read:
//   binary: an 80-byte header, a little-endian uint32 count n, then n records of 50 bytes
//   (a normal and three vertices as float32, and a 2-byte attribute); the file is exactly
//   84 + 50 n bytes long, which is how it is told from ASCII;
//   ASCII: "solid name", then per triangle "facet normal nx ny nz / outer loop / vertex x y z
//   (three times) / endloop / endfacet", and "endsolid".
// The stored normals are not used (exporters disagree on them): a wall's contact needs only
// the vertices. Triangles of zero area (CAD slivers) are left out and counted.
// A small reader of our own: the format is two short layouts, and no Debian package offers a
// reader that would save more than it costs as a dependency.
#include <petscsys.h>

#include <array>
#include <string>
#include <vector>

namespace tsunagi {

struct StlSurface {
  std::vector<std::array<double, 9>> triangles; // the vertices a, b, c of each, in the file's units
  size_t degenerate = 0;                        // triangles of zero area left out
};

// Parses `path`; returns "" or what is wrong with the file (for a message that names it).
std::string parseStl(const std::string &path, StlSurface *surface);

// parseStl on rank 0, the surface broadcast, each coordinate then x scale + offset (the file's
// units to metres, then a shift); a bad file is one error on every rank, naming `option`.
PetscErrorCode readStl(MPI_Comm comm, const std::string &path, const std::string &option, double scale,
                       const std::vector<PetscReal> &offset, StlSurface *surface);

} // namespace tsunagi
