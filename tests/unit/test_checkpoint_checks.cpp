// The checkpoint's plain checks (core/checkpoint_verify.h, core/checkpoint_case.h): the
// checksum is the same however the values are split, and counts and headers that are not
// whole, finite or consistent are refused.
#include "core/checkpoint_case.h"
#include "core/checkpoint_verify.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

using namespace tsunagi;

TEST_CASE("Checkpoint checksum: any split into parts, any bit changed", "[unit][checkpoint]") {
  std::vector<double> v(1000);
  for (size_t i = 0; i < v.size(); ++i) v[i] = std::sin(0.1 * (double)i);
  const std::uint64_t whole = checksumOfValues(0, v.data(), v.size());
  // Three "ranks" of uneven size, added in another order.
  const std::uint64_t parts = checksumOfValues(700, v.data() + 700, 300) + checksumOfValues(0, v.data(), 13) +
                              checksumOfValues(13, v.data() + 13, 687);
  CHECK(parts == whole);
  // Two values swapped, or one bit flipped, change it.
  std::vector<double> swapped = v;
  std::swap(swapped[3], swapped[4]);
  CHECK(checksumOfValues(0, swapped.data(), swapped.size()) != whole);
  std::vector<double> flipped = v;
  flipped[500] = std::nextafter(flipped[500], 2.0);
  CHECK(checksumOfValues(0, flipped.data(), flipped.size()) != whole);
  std::string kind;
  std::uint64_t parsed = 0;
  REQUIRE(parseChecksumText(checksumText("field", whole), &kind, &parsed));
  CHECK(kind == "field");
  CHECK(parsed == whole);
  CHECK_FALSE(parseChecksumText("field 12", &kind, &parsed));
  CHECK_FALSE(parseChecksumText("other 0123456789abcdef", &kind, &parsed));
}

TEST_CASE("Checkpoint counts: whole, finite, non-negative, adding up", "[unit][checkpoint]") {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  CHECK(checkRankCounts("/dem/x", {2, 3, 4}, 2, 7) == "");
  CHECK(checkRankCounts("/dem/x", {2, 0, 0}, 2, 0) == "");
  for (double bad : {nan, inf, -1.0, 1e300, 2.5})
    CHECK(checkRankCounts("/dem/x", {2, 3, bad}, 2, 7).find("has the count") != std::string::npos);
  CHECK(checkRankCounts("/dem/x", {2, 3, 5}, 2, 7).find("counts 8 values, but /dem/x holds 7") != std::string::npos);
  CHECK(checkRankCounts("/dem/x", {1, 7}, 2, 7).find("1 counts for the 2 ranks") != std::string::npos);
  CHECK(checkStatedCount("/a", {nan, 1}).find("stated count of nan") != std::string::npos);
  CHECK(checkStatedCount("/a", {}).find("is empty") != std::string::npos);
  CHECK(checkStatedCount("/a", {1, 5}) == "");
}

TEST_CASE("Checkpoint header: format, version, ranks", "[unit][checkpoint]") {
  CheckpointHeader h;
  h.has_format = h.has_version = h.has_ranks = true;
  h.format = kCheckpointFormat;
  h.version = kCheckpointVersion;
  h.ranks = 2;
  CHECK(checkCheckpointHeader(h) == "");
  h.version = 1;
  CHECK(checkCheckpointHeader(h).find("predates checkpoint checksums") != std::string::npos);
  h.version = kCheckpointVersion;
  for (double bad : {0.0, -1.0, 1.5, std::numeric_limits<double>::quiet_NaN(), 1e12}) {
    h.ranks = bad;
    CHECK(checkCheckpointHeader(h).find("number of ranks") != std::string::npos);
  }
  h.format = "other";
  CHECK(checkCheckpointHeader(h).find("not a Tsunagi checkpoint") != std::string::npos);
}

TEST_CASE("Checkpoint case: what a restart may change", "[unit][checkpoint]") {
  const std::string written = checkpointCaseOf("# help\n-fluid_grid 16,16\n# -dem_seed (not set)\n-end_time 1\n"
                                               "-output_every 0.5\n# PETSc options given for the solvers and the "
                                               "run:\n-log_view\n");
  CHECK(written == "-fluid_grid 16,16\n-dem_seed (not set)\n");
  CHECK(checkpointCaseDifference(written, checkpointCaseOf("-fluid_grid 16,16\n-end_time 3\n# -dem_seed (not set)\n"))
        == "");
  CHECK(checkpointCaseDifference(written, checkpointCaseOf("-fluid_grid 16,20\n# -dem_seed (not set)\n")) ==
        "-fluid_grid is 16,20 here and 16,16 in the checkpoint");
  CHECK(checkpointCaseDifference(written, checkpointCaseOf("-fluid_grid 16,16\n-dem_seed 3\n")) ==
        "-dem_seed is 3 here and (not set) in the checkpoint");
  CHECK(digestOf("a") != digestOf("b"));
}
