// What set a time step (core/step_limits.h): the limit's name without its values, and the
// counts summary.json reports.
#include "core/step_limits.h"

#include <catch2/catch.hpp>

using namespace tsunagi;

TEST_CASE("A step limit's key is its name without values or advice", "[unit][step_limits]") {
  CHECK(stepLimitKey("CFL limit (-fluid_cfl 0.5)") == "CFL limit");
  CHECK(stepLimitKey("5 x contact-time limit (0.2 of the shortest contact time 1e-05 s; -dem_dt_fraction) "
                     "(-coupling_interval DEM steps per gas step)") == "5 x contact-time limit");
  CHECK(stepLimitKey("contact-conduction limit 0.5 C/sum(H) = 1.2e-05 s of the most conductive particle") ==
        "contact-conduction limit 0.5 C/sum(H)");
  CHECK(stepLimitKey("no limit at rest") == "no limit at rest");
  CHECK(stepLimitKey("") == "");
}

TEST_CASE("Step limits are counted per key", "[unit][step_limits]") {
  StepLimitCount count;
  CHECK(count.json().str().find("limit") == std::string::npos);
  count.add("CFL limit");
  count.add("viscous limit", 3);
  count.add("CFL limit");
  CHECK(count.json().str().find("\"viscous limit\": 3") != std::string::npos);
  CHECK(count.json().str().find("\"CFL limit\": 2") != std::string::npos);
}
