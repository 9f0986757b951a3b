#pragma once
// DEM neighbour search: a Verlet (half) neighbour list built with linked cells.
//
// Plain kernels on arrays: no MPI, no PETSc, no I/O, and they cannot fail (the
// preconditions below are the caller's to check when it validates its input).
//
// Which pairs are listed. Particle j is a neighbour of i when their minimum-image
// separation d_ij = |(x_j - x_i) + shift| satisfies
//   d_ij < cutoff_ij = r_i + r_j + skin                                              (m)
// (strictly less, compared as squares, evaluated in exactly this order, so a pair is in or
// out regardless of how the search found it). Each pair is listed once, under its lower index
// (i < j), with `shift` the periodic image vector to add to x_j (shift = m L along a periodic
// axis of length L, m an integer; 0 along the other axes). All n particles are treated
// alike: ghost copies from other ranks are simply appended by the caller, and a pair of an
// owned particle and a ghost then sits under whichever index is lower. Within a row,
// partners are in ascending order, so the list depends only on the positions, radii, box
// and skin (not on the cell layout).
//
// Minimum image. Along a periodic axis the image is the nearest one,
// m = -lround((x_j - x_i) / L); a tie (separation exactly L/2) goes the way std::lround
// rounds, half away from zero. Only that image is listed, so a particle that touches two
// images of another, or its own image, is missed: keep every periodic length at least
// 2 (2 r_max + skin) for the list to hold every contact. Positions may lie outside the box
// on a periodic axis (up to 1e9 box lengths away): they are wrapped for the cell search and
// the wrap is folded into `shift`; a build is a little faster with them wrapped already.
//
// Preconditions: hi > lo on every axis in use (periodic or not), radii >= 0, skin >= 0,
// finite positions (a NaN position pairs with nothing), fewer than 2^31 pairs. With dim = 2, z and
// the z limits of the box are ignored: separations and shifts have no z part.
#include <vector>

namespace tsunagi::dem {

// The region particles live in.
struct SearchBox {
  double lo[3] = {}, hi[3] = {}; // m
  bool periodic[3] = {};         // periodic axes wrap (minimum image)
  int dim = 3;                   // 2: z ignored (all z equal)
};

namespace detail {
// One pair as the cell search finds it: the lower index and the higher index (its image
// counts m, when some axis is periodic, in NeighborScratch::pair_image).
struct NeighborPairRecord {
  int i, j;
};

// Work arrays of buildNeighborList, kept between builds so that a rebuild allocates
// nothing once the sizes have settled.
struct NeighborScratch {
  // The image arrays stay empty when no axis is periodic (every k and m is 0).
  std::vector<double> sorted_xr;   // 4 per particle in cell order: x, y, z, radius
  std::vector<int> sorted_index;   // original index of each sorted particle
  std::vector<int> sorted_image;   // 3 per sorted particle: k with x = wrapped x + k L
  std::vector<int> particle_cell;  // cell of each particle, original order
  std::vector<int> particle_image; // 3 per particle, original order
  std::vector<int> cell_start;     // particles of cell c: sorted [cell_start[c], cell_start[c+1])
  std::vector<unsigned char> image_in_cell; // 1 for a cell with some k != 0
  std::vector<NeighborPairRecord> pairs;
  std::vector<int> pair_image;     // 3 per pair: its m, seen from the lower index
  std::vector<int> cursor;
};
} // namespace detail

// Half neighbour list in CSR form: for particle i, partners[offsets[i] .. offsets[i+1]) are
// the j > i within cutoff_ij = r_i + r_j + skin, in ascending order; shift[3 p .. 3 p + 3)
// is the image vector (m) to ADD to x_j, j = partners[p], so that (x_j - x_i) + shift is
// the minimum-image separation. With no periodic axis every shift is 0 and `shift` is left
// empty.
struct NeighborList {
  std::vector<int> offsets; // n + 1 after a build
  std::vector<int> partners;
  std::vector<double> shift;               // 3 per pair, m; empty without periodic axes
  double skin = 0;                         // m
  std::vector<double> reference_positions; // 3n: positions when built (for needsRebuild)
  // false: a build leaves reference_positions empty, for a caller that keeps its own and
  // does not call needsRebuild (3 reals a particle less).
  bool keep_reference_positions = true;

  // Empties the list (keeping its memory); needsRebuild is then true for any n.
  void clear();

  int size() const { return static_cast<int>(partners.size()); } // number of pairs
  // Bytes of the list and its build scratch (their capacities).
  std::size_t bytes() const;

private:
  detail::NeighborScratch scratch_;
  friend void buildNeighborList(const double *, const double *, int, const SearchBox &, double,
                                NeighborList *);
};

// Builds the half list of the n particles at x (3n, m: x0 y0 z0 x1 ...) with radii
// radius (n, m) in box, with the given skin (m).
//
// Linked cells. Particles are counting-sorted into cells no smaller than the largest
// cutoff, 2 r_max + skin, so every neighbour of a particle lies in its own cell or one of
// the 26 (3D) / 8 (2D) cells around it. Each cell then visits itself and the standard half
// stencil: the 13 (3D) / 4 (2D) neighbours at offsets (dx, dy, dz) with dz > 0, or dz = 0
// and dy > 0, or dz = dy = 0 and dx > 0. Of the offsets o and -o exactly one is in the
// stencil, so every pair of neighbouring cells is visited from one side only: each
// candidate pair is examined once (half the distance checks of a full stencil), no pair
// can come out twice, and the result is the half list that a force loop using Newton's
// third law wants. The stencil cells of one (dy, dz) are consecutive along x, hence
// consecutive in the sorted arrays: one contiguous range of candidates per row. A periodic
// axis with fewer than 3 cells has no distinct left and right neighbour cells; along it
// the cells are visited as along a wall (each pair of cells once) and the image is chosen
// per pair from the coordinates. Positions outside the box on a non-periodic axis are
// clamped into the edge cells, which keeps their neighbours within one cell.
//
// Cost: O(n + n_cells + n_pairs) time and memory, with n_cells <= max(4 n, 64) (larger
// cells are used when the box is much bigger than the particles need). Distances are
// compared squared (no sqrt), nothing is allocated per pair, and the work arrays are reused
// between builds of the same list. For a cache-friendly list the caller should keep
// particle indices roughly in spatial order (e.g. sort them by cell now and then).
void buildNeighborList(const double *x, const double *radius, int n, const SearchBox &box,
                       double skin, NeighborList *list);

// True when the list cannot be trusted for the positions x: some particle moved more than
// skin/2 since the list was built (Verlet criterion; two particles then may have closed
// their gap by more than the skin), measuring displacement with the minimum image on
// periodic axes (a particle that wrapped by whole box lengths has not moved). Also true
// when the list was built for a different n or was cleared. The box must be the one the
// list was built with, and the radii must not have changed (a caller that changes them
// rebuilds). Needs keep_reference_positions.
bool needsRebuild(const double *x, int n, const SearchBox &box, const NeighborList &list);

} // namespace tsunagi::dem
