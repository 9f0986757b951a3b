// The coupled default layout of the gas grid over MPI ranks: one rank along gravity.
#include "dem/halo.h"
#include "fluid/grid_size.h"

#include <catch2/catch.hpp>

using namespace tsunagi::fluid;

namespace {

GridSpec grid(std::array<PetscInt, 3> cells, int dim) {
  GridSpec spec;
  spec.dim = dim;
  spec.cells = cells;
  return spec;
}

} // namespace

TEST_CASE("The gas layout puts every rank across the vertical", "[unit][grid]") {
  // The jet bed, 15 x 90 cells, gravity along y: 2 and 3 ranks side by side.
  CHECK(layoutAcross(grid({15, 90, 1}, 2), 1, 2).processors == std::array<PetscInt, 3>{2, 1, 0});
  CHECK(layoutAcross(grid({15, 90, 1}, 2), 1, 3).processors == std::array<PetscInt, 3>{3, 1, 0});
  // 3D 9 x 36 x 9: 4 ranks as 2 x 2 (4 x 1 leaves fewer than 3 cells a rank); of the two equal
  // layouts of 2 ranks, the one with fewer ranks along the lower axis.
  CHECK(layoutAcross(grid({9, 36, 9}, 3), 1, 4).processors == std::array<PetscInt, 3>{2, 1, 2});
  CHECK(layoutAcross(grid({9, 36, 9}, 3), 1, 2).processors == std::array<PetscInt, 3>{1, 1, 2});
  // A wide flat box cuts the longer side: 40 x 10 x 8 cells over 2 ranks, gravity along z.
  CHECK(layoutAcross(grid({40, 10, 8}, 3), 2, 2).processors == std::array<PetscInt, 3>{2, 1, 1});
}

TEST_CASE("The gas layout leaves PETSc to decide when the vertical cut is too thin", "[unit][grid]") {
  // 15 cells across cannot give 6 ranks 3 cells each; one rank: nothing to lay out.
  CHECK(layoutAcross(grid({15, 90, 1}, 2), 1, 6).processors == std::array<PetscInt, 3>{0, 0, 0});
  CHECK(layoutAcross(grid({15, 90, 1}, 2), 1, 1).processors == std::array<PetscInt, 3>{0, 0, 0});
  // A prime rank count in 3D needs one axis to take all: 7 ranks over 9 x 9 (3 cells each fails).
  CHECK(layoutAcross(grid({9, 36, 9}, 3), 1, 7).processors == std::array<PetscInt, 3>{0, 0, 0});
  CHECK(layoutAcross(grid({30, 36, 9}, 3), 1, 7).processors == std::array<PetscInt, 3>{7, 1, 1});
}

TEST_CASE("The DEM's blocks: the least cut area that fits, ties across gravity", "[unit][grid]") {
  // core/block_layout.h serves both layouts; here the DEM's rule (dem/halo.h chooseBlocks).
  tsunagi::dem::BlockLayoutRequest r;
  r.dim = 3;
  r.length = {0.1, 0.3, 0.1};
  r.ghost_width = 0.01;
  r.gravity = {0, -9.81, 0};
  std::array<int, 3> blocks;
  std::string message;
  r.ranks = 4; // least area: a tall box is cut across its height (three faces of 0.01 m²)
  REQUIRE(tsunagi::dem::chooseBlocks(r, &blocks, &message));
  CHECK(blocks == std::array<int, 3>{1, 4, 1});
  r.ranks = 2; // one cut: across the height has the smallest face
  REQUIRE(tsunagi::dem::chooseBlocks(r, &blocks, &message));
  CHECK(blocks == std::array<int, 3>{1, 2, 1}); // 0.1 x 0.1 = 0.01 m² against 0.03 m² for the others
  r.length = {0.1, 0.1, 0.1}; // a cube: every cut ties, and the one across gravity is avoided
  REQUIRE(tsunagi::dem::chooseBlocks(r, &blocks, &message));
  CHECK(blocks[1] == 1);
  r.ranks = 20; // blocks at least the ghost width wide: 0.1 m / 10 = 0.01 fits, 20 along one does not
  REQUIRE(tsunagi::dem::chooseBlocks(r, &blocks, &message));
  CHECK(blocks[0] * blocks[1] * blocks[2] == 20);
  for (int a = 0; a < 3; ++a) CHECK(0.1 / blocks[(size_t)a] >= 0.01);
  r.ranks = 2000; // cannot be cut so finely: refused with the largest rank count that fits
  CHECK_FALSE(tsunagi::dem::chooseBlocks(r, &blocks, &message));
  CHECK(message.find("Run on at most") != std::string::npos);
}
