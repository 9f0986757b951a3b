#include "dem/neighbor_list.h"

#include "core/memory.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace tsunagi::dem {

void NeighborList::clear() {
  offsets.clear();
  partners.clear();
  shift.clear();
  skin = 0;
  reference_positions.clear();
}

namespace {

using detail::NeighborPairRecord;
using detail::NeighborScratch;

// Cells are made this much (relative) larger than the largest cutoff, so that rounding in
// a cell index can never put two particles closer than the cutoff two cells apart.
constexpr double cell_margin = 1e-9;

// The cell grid of one build. Axes at and beyond dim have one cell and no extent.
struct CellGrid {
  int dim = 3;
  int n_cells[3] = {1, 1, 1};
  double lo[3] = {};
  double length[3] = {};       // hi - lo, m
  double inv_length[3] = {};   // 1 / length (0 on an unused axis), 1/m
  bool periodic[3] = {};       // periodic and in use
  bool pair_image[3] = {};     // periodic with < 3 cells: image chosen per pair
  double image_length[3] = {}; // length on periodic axes, 0 elsewhere: shift = m image_length
  bool anyPeriodic() const { return periodic[0] || periodic[1] || periodic[2]; }
};

CellGrid makeGrid(const SearchBox &box, double max_cutoff, int n) {
  CellGrid g;
  g.dim = box.dim == 2 ? 2 : 3;
  const double cell_min = max_cutoff * (1 + cell_margin);
  // A cap on the number of cells keeps memory and empty-cell visits O(n) when the box is
  // much bigger than the particles need; the cells then are simply bigger.
  const double max_cells = std::max(4.0 * n, 64.0);
  double cells[3] = {1, 1, 1};
  for (int a = 0; a < g.dim; ++a) {
    g.lo[a] = box.lo[a];
    g.length[a] = box.hi[a] - box.lo[a];
    assert(g.length[a] > 0 && "SearchBox needs hi > lo on every axis in use");
    if (!(g.length[a] > 0))
      continue; // precondition broken: one cell, no wrap
    g.inv_length[a] = 1 / g.length[a];
    g.periodic[a] = box.periodic[a];
    const double c = cell_min > 0 ? std::floor(g.length[a] / cell_min) : max_cells;
    cells[a] = std::clamp(c, 1.0, max_cells);
  }
  while (cells[0] * cells[1] * cells[2] > max_cells) {
    const int a = static_cast<int>(std::max_element(cells, cells + 3) - cells);
    cells[a] = std::max(1.0, std::floor(cells[a] / 2));
  }
  for (int a = 0; a < 3; ++a) {
    g.n_cells[a] = static_cast<int>(cells[a]);
    g.pair_image[a] = g.periodic[a] && g.n_cells[a] < 3;
    g.image_length[a] = g.periodic[a] ? g.length[a] : 0;
  }
  return g;
}

// Cell coordinate along axis a of coordinate x, and its image count k (x lies k box lengths
// above the box; 0 on a non-periodic axis, where x is clamped into the edge cells instead).
inline void locate(const CellGrid &g, int a, double x, int *cell, int *image) {
  double t = (x - g.lo[a]) * g.inv_length[a]; // in box lengths
  int k = 0;
  if (g.periodic[a] && !(t >= 0 && t < 1)) {
    if (!std::isfinite(t)) {
      t = 0;
    } else {
      const double f = std::clamp(std::floor(t), -1e9, 1e9);
      k = static_cast<int>(f);
      t -= f;
    }
  }
  const int nc = g.n_cells[a];
  const double c = t * nc;
  *cell = !(c > 0) ? 0 : c >= nc ? nc - 1 : static_cast<int>(c); // NaN goes to cell 0
  *image = k;
}

// Finds the pairs of the cell-sorted particles and records those within their cutoff.
// Dim: axes in use; PairImage: some periodic axis has fewer than 3 cells and chooses its
// image per pair.
template <int Dim, bool PairImage> struct PairFinder {
  const CellGrid &grid;
  const double *xr;                   // sorted x, y, z, radius
  const int *index;                   // original index of each sorted particle
  const int *image;                   // 3 per sorted particle; null without periodic axes
  const unsigned char *image_in_cell; // 1 for a cell holding a particle with k != 0
  const int *cell_start;
  double skin;
  std::vector<NeighborPairRecord> *pairs;
  std::vector<int> *pair_image; // null without periodic axes
  int *count; // count[i + 1] += 1 per pair under i

  // The cell loop. Cell (cx, cy, cz) visits the rows of cells at the half-stencil offsets
  // (dy, dz) = (1, 0), (-1, 1), (0, 1), (1, 1), each with x offsets -1..1, and its own row
  // with x offsets 0..1 (its own particles only as q > p); in 2D the first two. Consecutive
  // cells of a row are consecutive in the sorted arrays, so each row is one contiguous range
  // of candidates (two where it wraps around a periodic x boundary): a few long loops
  // instead of many short ones.
  void run() const {
    const int nx = grid.n_cells[0], ny = grid.n_cells[1], nz = grid.n_cells[2];
    constexpr int n_rows = Dim == 3 ? 5 : 2;
    static constexpr int row_offset[5][2] = {{0, 0}, {1, 0}, {-1, 1}, {0, 1}, {1, 1}};
    for (int cz = 0; cz < nz; ++cz) {
      for (int cy = 0; cy < ny; ++cy) {
        for (int cx = 0; cx < nx; ++cx) {
          const int cell = cx + nx * (cy + ny * cz);
          if (cell_start[cell] == cell_start[cell + 1])
            continue;
          for (int k = 0; k < n_rows; ++k) {
            int wrap[3] = {0, 0, 0};
            int row_y = 0, row_z = 0;
            if (!neighborCell(1, cy, row_offset[k][0], &row_y, &wrap[1]) ||
                !neighborCell(2, cz, row_offset[k][1], &row_z, &wrap[2]))
              continue;
            const int row = nx * (row_y + ny * row_z);
            const bool own_row = k == 0;
            // The x cells of the row, as runs of consecutive cells with the same wrap.
            int first = 0, last = -2;
            for (int ox = own_row ? 0 : -1; ox <= 1; ++ox) {
              int c = 0, w = 0;
              if (!neighborCell(0, cx, ox, &c, &w))
                continue;
              if (c == last + 1 && w == wrap[0]) {
                last = c;
                continue;
              }
              if (last >= 0)
                visitRun(cell, row, first, last, own_row && first == cx, wrap);
              first = last = c;
              wrap[0] = w;
            }
            if (last >= 0)
              visitRun(cell, row, first, last, own_row && first == cx, wrap);
          }
        }
      }
    }
  }

  // The cell at offset o in {-1, 0, 1} from cell c along axis a, and its wrap (the box
  // lengths to add to a position in that cell to bring it next to cell c); false when there
  // is none (beyond a wall, or on an axis with fewer than 3 cells, whose cells are
  // enumerated as along a wall while a periodic one chooses its image per pair instead).
  bool neighborCell(int a, int c, int o, int *cell, int *wrap) const {
    const int nc = grid.n_cells[a];
    int b = c + o, w = 0;
    if (b < 0 || b >= nc) {
      if (!grid.periodic[a] || grid.pair_image[a])
        return false;
      w = b < 0 ? -1 : 1;
      b -= w * nc;
    }
    *cell = b;
    *wrap = w;
    return true;
  }

  // Tests the particles of `cell` against those of cells first..last of `row`, whose wrap
  // is wrap[]; when the run starts with the cell itself, only its q > p.
  void visitRun(int cell, int row, int first, int last, bool starts_with_own,
                const int *wrap) const {
    const int begin = cell_start[cell], end = cell_start[cell + 1];
    const int q_begin = cell_start[row + first], q_end = cell_start[row + last + 1];
    if constexpr (PairImage) {
      for (int p = begin; p < end; ++p)
        for (int q = starts_with_own ? p + 1 : q_begin; q < q_end; ++q)
          test(p, q, wrap);
    } else {
      bool outside = image_in_cell[cell];
      for (int c = first; c <= last; ++c)
        outside = outside || image_in_cell[row + c];
      outside ? visitRange<true>(begin, end, q_begin, q_end, starts_with_own, wrap)
              : visitRange<false>(begin, end, q_begin, q_end, starts_with_own, wrap);
    }
  }

  // The arithmetic of test() for a range with a known wrap: the image is
  // m = wrap + k_p - k_q, and its shift m L is formed once for the range and redone per
  // pair only where some particle lies outside the box (Outside).
  template <bool Outside>
  void visitRange(int begin, int end, int q_begin, int q_end, bool starts_with_own,
                  const int *wrap) const {
    double wrap_shift[3];
    for (int a = 0; a < 3; ++a)
      wrap_shift[a] = wrap[a] * grid.image_length[a];
    const double *__restrict x = xr;
    const double s = skin;
    for (int p = begin; p < end; ++p) {
      const double xp0 = x[4 * p], xp1 = x[4 * p + 1], xp2 = x[4 * p + 2];
      const double rp = x[4 * p + 3];
      for (int q = starts_with_own ? p + 1 : q_begin; q < q_end; ++q) {
        const double *xq = x + 4 * q;
        double sh[3] = {wrap_shift[0], wrap_shift[1], wrap_shift[2]};
        int m[3] = {wrap[0], wrap[1], wrap[2]};
        if constexpr (Outside) {
          const int *kp = image + 3 * p, *kq = image + 3 * q;
          if (kp[0] != kq[0] || kp[1] != kq[1] || kp[2] != kq[2]) {
            for (int a = 0; a < Dim; ++a) {
              m[a] = wrap[a] + kp[a] - kq[a];
              sh[a] = m[a] * grid.image_length[a];
            }
          }
        }
        const double d0 = (xq[0] - xp0) + sh[0];
        const double d1 = (xq[1] - xp1) + sh[1];
        double d2 = d0 * d0 + d1 * d1;
        if constexpr (Dim == 3) {
          const double d2_z = (xq[2] - xp2) + sh[2];
          d2 += d2_z * d2_z;
        }
        const double cutoff = (rp + xq[3]) + s;
        if (d2 < cutoff * cutoff)
          record(p, q, m);
      }
    }
  }

  // Tests sorted particles p and q, with wrap[] the wrap of q's cell as seen from p's. The
  // separation is computed from p's side as (x_q - x_p) + m L, which is exactly the negative
  // of the same expression from q's side (IEEE subtraction and std::lround are
  // antisymmetric), so which cell visits which does not change the result.
  void test(int p, int q, const int *wrap) const {
    const double *xp = xr + 4 * p;
    const double *xq = xr + 4 * q;
    int m[3] = {0, 0, 0};
    double d2 = 0;
    for (int a = 0; a < Dim; ++a) {
      const double dx = xq[a] - xp[a];
      if (grid.pair_image[a])
        m[a] = -static_cast<int>(std::lround(dx / grid.length[a]));
      else
        m[a] = wrap[a] + image[3 * p + a] - image[3 * q + a];
      const double d = dx + m[a] * grid.image_length[a];
      d2 += d * d;
    }
    const double cutoff = (xp[3] + xq[3]) + skin;
    if (d2 < cutoff * cutoff)
      record(p, q, m);
  }

  // Lists the pair under its lower original index, with the image seen from that side.
  void record(int p, int q, const int *m) const {
    const int ip = index[p], iq = index[q];
    const int sign = ip < iq ? 1 : -1;
    pairs->push_back({std::min(ip, iq), std::max(ip, iq)});
    if (pair_image)
      for (int a = 0; a < 3; ++a)
        pair_image->push_back(sign * m[a]);
    ++count[std::min(ip, iq) + 1];
  }
};

template <int Dim, bool PairImage>
void findPairs(const CellGrid &g, NeighborScratch *s, double skin, int *count) {
  const bool periodic = g.anyPeriodic();
  const PairFinder<Dim, PairImage> finder{g,
                                          s->sorted_xr.data(),
                                          s->sorted_index.data(),
                                          periodic ? s->sorted_image.data() : nullptr,
                                          s->image_in_cell.data(),
                                          s->cell_start.data(),
                                          skin,
                                          &s->pairs,
                                          periodic ? &s->pair_image : nullptr,
                                          count};
  finder.run();
}

// A vector that has grown by doubling holds up to twice what it needs: keep an eighth more
// than its size (a later build that finds a few more pairs still does not reallocate).
template <class T> void trimCapacity(std::vector<T> *v) {
  const size_t wanted = v->size() + v->size() / 8 + 16;
  if (v->capacity() <= wanted + v->size() / 8)
    return;
  std::vector<T> fitted;
  fitted.reserve(wanted);
  fitted.insert(fitted.end(), v->begin(), v->end());
  v->swap(fitted);
}

// Counting sort of the particles into cells: count, prefix sum, scatter. The scatter is
// stable, so within a cell the particles keep their index order; the sorted copy of the
// positions and radii is what the pair loops stream through.
void sortIntoCells(const CellGrid &g, const double *x, const double *radius, int n,
                   NeighborScratch *s) {
  const int n_cells = g.n_cells[0] * g.n_cells[1] * g.n_cells[2];
  const bool periodic = g.anyPeriodic(); // otherwise every image count k is 0
  resizeWithSlack(s->particle_cell, n);
  if (periodic)
    s->particle_image.assign(3 * static_cast<size_t>(n), 0);
  else
    s->particle_image.clear();
  s->cell_start.assign(n_cells + 1, 0);
  s->image_in_cell.assign(n_cells, 0);
  for (int i = 0; i < n; ++i) {
    int c[3] = {0, 0, 0}, k_none[3] = {0, 0, 0};
    int *k = periodic ? &s->particle_image[3 * static_cast<size_t>(i)] : k_none;
    for (int a = 0; a < g.dim; ++a)
      locate(g, a, x[3 * i + a], &c[a], &k[a]);
    const int cell = c[0] + g.n_cells[0] * (c[1] + g.n_cells[1] * c[2]);
    s->particle_cell[i] = cell;
    ++s->cell_start[cell + 1];
    if (k[0] | k[1] | k[2])
      s->image_in_cell[cell] = 1;
  }
  for (int c = 0; c < n_cells; ++c)
    s->cell_start[c + 1] += s->cell_start[c];
  s->cursor.assign(s->cell_start.begin(), s->cell_start.end() - 1);
  resizeWithSlack(s->sorted_xr, 4 * static_cast<size_t>(n));
  resizeWithSlack(s->sorted_index, n);
  resizeWithSlack(s->sorted_image, periodic ? 3 * static_cast<size_t>(n) : 0);
  for (int i = 0; i < n; ++i) {
    const int p = s->cursor[s->particle_cell[i]]++;
    for (int a = 0; a < 3; ++a)
      s->sorted_xr[4 * p + a] = x[3 * i + a];
    if (periodic)
      for (int a = 0; a < 3; ++a)
        s->sorted_image[3 * p + a] = s->particle_image[3 * i + a];
    s->sorted_xr[4 * p + 3] = radius[i];
    s->sorted_index[p] = i;
  }
}

// The CSR list from the pair records: offsets (holding the count of each row at i + 1) to
// prefix sums, a scatter of the records into their rows, then each (short) row sorted. The
// shifts only with some periodic axis.
void fillRows(const CellGrid &g, int n, NeighborScratch *s, NeighborList *list) {
  int *offsets = list->offsets.data();
  for (int i = 0; i < n; ++i)
    offsets[i + 1] += offsets[i];
  const size_t n_pairs = s->pairs.size();
  const bool periodic = g.anyPeriodic();
  resizeWithSlack(list->partners, n_pairs);
  list->shift.assign(periodic ? 3 * n_pairs : 0, 0.0); // a sequential fill; only images are scattered
  s->cursor.assign(list->offsets.begin(), list->offsets.end() - 1);
  int *partners = list->partners.data();
  double *shift = list->shift.data();
  int *cursor = s->cursor.data();
  for (size_t r = 0; r < n_pairs; ++r) {
    const NeighborPairRecord &pair = s->pairs[r];
    const int p = cursor[pair.i]++;
    partners[p] = pair.j;
    if (!periodic)
      continue;
    const int *image = &s->pair_image[3 * r];
    if (image[0] | image[1] | image[2])
      for (int a = 0; a < 3; ++a)
        shift[3 * p + a] = image[a] * g.image_length[a];
  }
  for (int i = 0; i < n; ++i) { // insertion sort: rows hold a handful of partners
    for (int p = offsets[i] + 1; p < offsets[i + 1]; ++p) {
      const int j = partners[p];
      if (partners[p - 1] < j)
        continue;
      double shift_j[3] = {0, 0, 0};
      if (periodic)
        for (int a = 0; a < 3; ++a)
          shift_j[a] = shift[3 * p + a];
      int q = p;
      for (; q > offsets[i] && partners[q - 1] > j; --q) {
        partners[q] = partners[q - 1];
        if (periodic)
          for (int a = 0; a < 3; ++a)
            shift[3 * q + a] = shift[3 * (q - 1) + a];
      }
      partners[q] = j;
      if (periodic)
        for (int a = 0; a < 3; ++a)
          shift[3 * q + a] = shift_j[a];
    }
  }
}

} // namespace

void buildNeighborList(const double *x, const double *radius, int n, const SearchBox &box,
                       double skin, NeighborList *list) {
  NeighborScratch &s = list->scratch_;
  n = std::max(n, 0);

  double r_max = 0;
  for (int i = 0; i < n; ++i)
    r_max = std::max(r_max, radius[i]);
  const CellGrid g = makeGrid(box, 2 * r_max + skin, n);
  sortIntoCells(g, x, radius, n, &s);

  // Pairs, counted per lower index i into offsets[i + 1].
  list->offsets.assign(n + 1, 0);
  s.pairs.clear();
  s.pair_image.clear();
  s.pairs.reserve(4 * static_cast<size_t>(n)); // no-op once a build has sized it
  const bool pair_image = g.pair_image[0] || g.pair_image[1] || g.pair_image[2];
  int *count = list->offsets.data();
  if (g.dim == 2)
    pair_image ? findPairs<2, true>(g, &s, skin, count) : findPairs<2, false>(g, &s, skin, count);
  else
    pair_image ? findPairs<3, true>(g, &s, skin, count) : findPairs<3, false>(g, &s, skin, count);
  trimCapacity(&s.pairs);
  trimCapacity(&s.pair_image);
  fillRows(g, n, &s, list);

  list->skin = skin;
  if (list->keep_reference_positions)
    list->reference_positions.assign(x, x + 3 * static_cast<size_t>(n));
  else
    list->reference_positions.clear();
}

bool needsRebuild(const double *x, int n, const SearchBox &box, const NeighborList &list) {
  n = std::max(n, 0);
  if (list.offsets.size() != static_cast<size_t>(n) + 1 ||
      list.reference_positions.size() != 3 * static_cast<size_t>(n))
    return true;
  const int dim = box.dim == 2 ? 2 : 3;
  double length[3] = {0, 0, 0}, half_length[3] = {0, 0, 0};
  for (int a = 0; a < dim; ++a) {
    if (!box.periodic[a])
      continue;
    length[a] = box.hi[a] - box.lo[a];
    half_length[a] = 0.5 * length[a];
  }
  const double half_skin = 0.5 * list.skin;
  const double limit = half_skin * half_skin;
  const double *x0 = list.reference_positions.data();
  for (int i = 0; i < n; ++i) {
    double d2 = 0;
    for (int a = 0; a < dim; ++a) {
      double d = x[3 * i + a] - x0[3 * i + a];
      // Minimum image; the rounding is needed only for a particle that wrapped.
      if (length[a] > 0 && std::abs(d) > half_length[a])
        d -= length[a] * std::round(d / length[a]);
      d2 += d * d;
    }
    if (!(d2 <= limit))
      return true; // NaN counts as moved
  }
  return false;
}

} // namespace tsunagi::dem

namespace tsunagi::dem {

std::size_t NeighborList::bytes() const {
  const detail::NeighborScratch &s = scratch_;
  return bytesOf(offsets) + bytesOf(partners) + bytesOf(shift) + bytesOf(reference_positions) +
         bytesOf(s.sorted_xr) + bytesOf(s.sorted_index) + bytesOf(s.sorted_image) + bytesOf(s.particle_cell) +
         bytesOf(s.particle_image) + bytesOf(s.cell_start) + bytesOf(s.image_in_cell) + bytesOf(s.pairs) +
         bytesOf(s.pair_image) + bytesOf(s.cursor);
}

} // namespace tsunagi::dem
