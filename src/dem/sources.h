#pragma once
// Particle sources: the initial particle sets of a scene, as plain functions (no PETSc, no
// MPI, no output). Every function validates its input and returns false with a message
// saying what was wrong, which value, and what to do; on failure `*out` is left unchanged.
// `error` may be null.
//
// Units: SI (m, m/s). Sizes are drawn as diameters d; a seed stores the radius r = d/2.
//
// Determinism: a source with the same input and seed gives bit-identical particles on every
// machine with IEEE-754 doubles. Random numbers come from std::mt19937_64 (whose output
// sequence the C++ standard fixes) through detail::uniform01 (own conversion, not
// std::uniform_real_distribution, whose algorithm is implementation-defined); normal
// variates use the polar form of Box–Muller (Box & Muller 1958, Ann. Math. Stat. 29:610;
// Marsaglia & Bray 1964, SIAM Rev. 6:260), and log/exp are detail::portableLog/portableExp,
// built from + - * / and frexp/ldexp only, because libm's log/exp may differ in the last bit
// between libraries and between CPU code paths of one library. sources.cpp turns off the
// contraction of a * b + c into FMA instructions (pragmas for GCC and clang), which GCC does by
// default in C++ wherever the target has FMA. Checked: one hash of lattice and random packings
// of every distribution, in 2D and 3D, equal with g++ 12 and clang++ 14, -O0 to -O3, with and
// without -march=haswell/native. Not kept under -ffast-math or clang's -ffp-contract=fast
// (which overrides the pragma), nor with x87 (32-bit x86) arithmetic.
//
// 2D (Region::dim = 2): particles are still spheres, but all centres lie in the plane
// z = (lo[2] + hi[2]) / 2 and only x and y are bounded by the region (the z extent is not
// checked against the diameters). A solid fraction in 2D is the area fraction of the circles
// (the spheres' equatorial sections) in the x-y rectangle: sum(pi r^2) / (Lx Ly).
#include <cstdint>
#include <iosfwd>
#include <random>
#include <string>
#include <vector>

namespace tsunagi::dem {

struct ParticleSeed {
  double x[3] = {0, 0, 0}; // centre, m
  double radius = 0;       // m
  double v[3] = {0, 0, 0}; // velocity, m/s
  double w[3] = {0, 0, 0}; // angular velocity, rad/s
  int species = 0;         // material index (-dem_young etc. list one value per species)
};

// A distribution of particle diameters (m), by number. Build it with parse(), which
// validates it; sample() draws one diameter from a caller-owned generator seeded by the user.
//   kind        name        parameters (in order)            meaning
//   Mono        "mono"      d                                 every diameter d
//   Uniform     "uniform"   d_min, d_max                      d uniform in [d_min, d_max]
//   Normal      "normal"    mean, std_dev, d_min, d_max       N(mean, std_dev^2) truncated
//                                                             to [d_min, d_max] (rejection)
//   LogNormal   "lognormal" median, sigma_g, d_min, d_max     ln d ~ N(ln median, ln^2 sigma_g)
//                                                             truncated to [d_min, d_max];
//                                                             sigma_g > 1 is the geometric
//                                                             standard deviation
//   Discrete    "discrete"  d1, f1, d2, f2, ...               diameter d_i with number
//                                                             fraction f_i (sum f_i = 1)
// Truncation bounds need 0 < d_min < d_max, and the interval must hold at least 0.1 % of the
// untruncated distribution (so rejection sampling stays cheap).
struct SizeDistribution {
  enum class Kind { Mono, Uniform, Normal, LogNormal, Discrete } kind = Kind::Mono;

  double diameter = 0;            // Mono
  double d_min = 0, d_max = 0;    // Uniform bounds; truncation of Normal and LogNormal
  double mean = 0, std_dev = 0;   // Normal
  double median = 0, sigma_g = 0; // LogNormal
  std::vector<double> diameters;  // Discrete: the diameters ...
  std::vector<double> fractions;  // ... and their number fractions

  // The kind names accepted by parse(), in the order of Kind.
  static const std::vector<std::string> &kindNames();

  static bool parse(const std::string &kind, const std::vector<double> &parameters,
                    SizeDistribution *out, std::string *error);
  // True if the fields describe a valid distribution (parse() output always is).
  bool validate(std::string *error) const;
  double sample(std::mt19937_64 &rng) const; // diameter, m
  double maxDiameter() const;
  // One line for the input echo, e.g. "lognormal: median 0.001 m, sigma_g 1.5, in [...] m".
  std::string describe() const;
};

// An axis-aligned box [lo, hi] (m). dim = 2: see the top of this file.
struct Region {
  double lo[3] = {0, 0, 0};
  double hi[3] = {0, 0, 0};
  int dim = 3;
};

// A simple cubic lattice (square in 2D) of spacing s = maxDiameter() * (1 + gap), gap >= 0,
// filling the region: n_a = floor(L_a / s) sites along each bounded axis a (to within a
// relative 1e-12, so L = 10 s gives 10), the block of sites centred in the region, site centres
// at lo_a + (L_a - n_a s)/2 + (i + 1/2) s, ordered with x fastest, then y, then z. Each site
// gets a diameter drawn from the distribution (seeded by `seed`) and zero velocity; since every
// diameter is at most s, no two particles overlap and all lie inside the region.
bool latticeSource(const Region &region, const SizeDistribution &sizes, double gap, uint64_t seed,
                   std::vector<ParticleSeed> *out, std::string *error);

// Random sequential addition (RSA; Feder 1980, J. Theor. Biol. 87:237; Talbot, Tarjus,
// Van Tassel & Viot 2000, Colloids Surf. A 165:287) at a target solid fraction phi in (0, 1):
//  1. diameters are drawn until their total volume (area in 2D) reaches phi times the region's,
//     keeping the last one only if that brings the total closer to the target (so the achieved
//     fraction is within half a particle of the target);
//  2. they are placed largest first (the output is in that order), each at uniformly random
//     centres in [lo + r, hi - r] until one overlaps no particle placed before (test through a
//     cell grid of cell size >= maxDiameter()); touching is allowed, overlap is not.
// Every particle lies fully inside the region; velocities are zero.
// Limits: RSA of equal spheres jams at phi = 0.383 in 3D (Talbot, Schaaf & Tarjus 1991,
// Mol. Phys. 72:1397: 0.3841; Torquato, Uche & Stillinger 2006, Phys. Rev. E 74:061308:
// 0.38278) and of equal discs at 0.547 in 2D (Feder 1980), approached only as
// t^(-1/d) in the number of trials t. A monodisperse target at or above the limit is refused
// at once; any other run gives up, with the fraction it reached, after
// random_packing_trials_per_particle trials per particle asked for. Measured with equal sizes
// (a failure costs about 1.5 s per 5000 particles asked for): a cube 20 d wide reaches about
// 0.34 in 3D, 10 d about 0.32, 6 d about 0.29 (particles pack loosely against the walls);
// a square 100 d wide reaches about 0.535 in 2D. The message names the fraction reached.
// For denser beds use a lattice source and let the bed settle under gravity.
constexpr double random_packing_trials_per_particle = 2000;
bool randomPackingSource(const Region &region, const SizeDistribution &sizes, double solid_fraction,
                         uint64_t seed, std::vector<ParticleSeed> *out, std::string *error);

// Exactly `count` >= 1 particles (source_count.cpp), rank-independent as the sources above:
//  - latticeSourceCount: the lattice of latticeSource (same sites and diameters), the first
//    `count` sites in layers across axis `up` (0, 1, 2) from its low end (from_low; from the
//    high end otherwise), i.e. bottom up against gravity, each layer in latticeSource's order
//    (x fastest, then y, then z, skipping `up`); the output is in that order. Refused, naming
//    the sites the region holds, if count is more;
//  - randomPackingCount: `count` diameters drawn as randomPackingSource draws them, placed as
//    it places them (step 2) in the whole region. Refused at once if their volume is at or
//    above the monodisperse RSA limit times the region's (0.383 3D, 0.547 2D, whatever the
//    distribution: a denser polydisperse packing is not attempted), and after the trial
//    budget, with the fraction reached and a count to ask for, if they do not fit.
bool latticeSourceCount(const Region &region, const SizeDistribution &sizes, double gap, uint64_t seed, long count,
                        int up, bool from_low, std::vector<ParticleSeed> *out, std::string *error);
bool randomPackingCount(const Region &region, const SizeDistribution &sizes, long count, uint64_t seed,
                        std::vector<ParticleSeed> *out, std::string *error);

// Particles read from a CSV file. The first line that is neither blank nor a comment ('#' as
// its first non-blank character) is the header, naming the columns, comma-separated, in any
// order: x, y, z, r (m) are required, vx, vy, vz (m/s) and wx, wy, wz (angular velocity, rad/s)
// optional (0 when absent); any other or repeated name is an error. Every later non-blank, non-comment line is one particle with
// exactly one number per column (C-locale syntax, e.g. 1.5e-3; surrounding spaces allowed).
// A row with the wrong number of fields, a field that is not a finite number, or r <= 0 is an
// error naming the file and line number; so is a file without a header or without rows.
// A UTF-8 byte-order mark before the header (as spreadsheets write) is skipped; a line with a
// NUL byte (a UTF-16 or binary file) is an error; control bytes in a quoted field show as \xNN.
bool fileSource(const std::string &path, std::vector<ParticleSeed> *out, std::string *error);
// The same, read from a stream; `path` only names it in the messages (fileSource opens the
// file and calls this; the fuzz harness in tests/fuzz feeds it bytes).
bool csvSource(std::istream &in, const std::string &path, std::vector<ParticleSeed> *out, std::string *error);

// Checks a set against a box: every particle inside it (along x, y, z in 3D; along x, y in 2D,
// where its centre must also lie in the plane z = (lo[2] + hi[2]) / 2), and no pair
// overlapping. `tolerance` >= 0 is relative to the radius: a particle may stick out of the box
// by at most tolerance * r (and lie off the 2D plane by at most that), and a pair may overlap,
// r_i + r_j - |x_i - x_j|, by at most tolerance * min(r_i, r_j). On failure the message names
// the first offending particle (lowest index) and its position, or the first overlapping pair
// (lowest first index, then lowest second) with both positions and the overlap. Radii must be
// positive and all values finite. Overlaps are found through a cell grid, O(N).
bool checkSeeds(const std::vector<ParticleSeed> &seeds, const Region &box, double tolerance,
                std::string *error);

namespace detail {
// Monodisperse RSA jamming limits (see randomPackingSource).
constexpr double rsa_limit_3d = 0.383;
constexpr double rsa_limit_2d = 0.547;
// True if the region is usable (dim 2 or 3, lo < hi on its bounded axes); else a message.
bool checkRegion(const Region &region, std::string *error);
// Volume (3D) or x-y area (2D) of the region, and of a particle of diameter d.
double regionMeasure(const Region &region);
double particleMeasure(double d, int dim);
// Step 2 of randomPackingSource: `diameters`, largest first, placed in that order at uniform
// random centres drawn from `rng` until each overlaps none before it (a cell grid of cells
// >= cell_size, at least the largest diameter); gives up after
// random_packing_trials_per_particle trials per particle with a message naming the fraction
// reached of the `asked` one and advising a fraction (by_count: a particle count) to ask for.
bool placeLargestFirst(const Region &region, const std::vector<double> &diameters, double cell_size, double asked,
                       bool by_count, std::mt19937_64 &rng, std::vector<ParticleSeed> *out, std::string *error);
// Uniform double in [0, 1): the top 53 bits of one 64-bit draw, times 2^-53.
inline double uniform01(std::mt19937_64 &rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}
// Standard normal variate, polar Box–Muller (Marsaglia & Bray 1964); one of the pair is used.
double standardNormal(std::mt19937_64 &rng);
// Natural logarithm and exponential from + - * / and frexp/ldexp only (bit-reproducible);
// relative error below 1e-15 for finite positive x (log) and |x| < 700 (exp).
double portableLog(double x);
double portableExp(double x);
} // namespace detail

} // namespace tsunagi::dem
