#include "core/options.h"
#include "core/output.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace tsunagi;

namespace {
// Runs f with the options database holding exactly `text`; errors come back as codes.
template <class F> PetscErrorCode withOptions(const char *text, F &&f) {
  PetscOptionsClear(nullptr);
  PetscOptionsInsertString(nullptr, text);
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode code = f();
  PetscPopErrorHandler();
  PetscOptionsClear(nullptr);
  return code;
}
} // namespace

TEST_CASE("formatReal round-trips", "[unit]") {
  for (double x : {0.1, 1.0 / 3.0, 1e-300, 6.02214076e23, -2.5, 0.0}) {
    const std::string s = formatReal(x);
    CHECK(std::strtod(s.c_str(), nullptr) == x);
  }
  CHECK(formatReal(0.1) == "0.1");
}

TEST_CASE("Bound describes and checks intervals", "[unit]") {
  CHECK(Bound::positive().contains(1e-30));
  CHECK_FALSE(Bound::positive().contains(0.0));
  CHECK(Bound::nonNegative().contains(0.0));
  CHECK_FALSE(Bound::leftOpen(0, 1).contains(0.0));
  CHECK(Bound::leftOpen(0, 1).contains(1.0));
  CHECK_FALSE(Bound::any().contains(NAN));
  CHECK(Bound::leftOpen(0, 1).describe() == "in (0, 1]");
  CHECK(Bound::positive().describe() == "> 0");
}

TEST_CASE("Physical bounds hold real values and refuse absurd ones", "[unit]") {
  // Each: the smallest and largest a real case meets, in; a unit mistake or 1e300, out.
  CHECK(Bound::length().contains(1e-9));
  CHECK(Bound::length().contains(1e4));
  CHECK_FALSE(Bound::length().contains(0.0));
  CHECK_FALSE(Bound::length().contains(1e300));
  CHECK(Bound::lengthOrZero().contains(0.0));
  CHECK_FALSE(Bound::lengthOrZero().contains(1.1e4));
  CHECK(Bound::coordinate().contains(-1e4));
  CHECK_FALSE(Bound::coordinate().contains(-1.1e4));
  CHECK(Bound::density().contains(22.6e3)); // osmium
  CHECK(Bound::density().contains(0.09));   // hydrogen
  CHECK_FALSE(Bound::density().contains(0.0));
  CHECK_FALSE(Bound::density().contains(1e40));
  CHECK(Bound::viscosity().contains(0.0)); // inviscid
  CHECK(Bound::viscosity().contains(1.8e-5));
  CHECK_FALSE(Bound::viscosity().contains(1e30));
  CHECK(Bound::temperature().contains(2000.0));
  CHECK_FALSE(Bound::temperature().contains(0.0));
  CHECK_FALSE(Bound::temperature().contains(2e4));
  CHECK(Bound::modulus().contains(1.2e12)); // diamond
  CHECK_FALSE(Bound::modulus().contains(1e14));
  CHECK(Bound::velocity().contains(-343.0));
  CHECK_FALSE(Bound::velocity().contains(2e4));
  CHECK(Bound::time().contains(0.0));
  CHECK_FALSE(Bound::time().contains(1e9));
  CHECK(Bound::length().describe() == "in [1e-09, 10000]");
  CHECK(Bound::density().describe() == "in (0, 100000]");
}

TEST_CASE("Options are read, validated and reported as unused", "[unit]") {
  SECTION("a value in range is read") {
    PetscReal v = 0;
    const PetscErrorCode code = withOptions("-viscosity 0.5", [&] {
      OptionRegistry o(PETSC_COMM_SELF);
      return o.getReal("-viscosity", 1.0, "Pa s", "help", &v, Bound::positive());
    });
    CHECK(code == 0);
    CHECK(v == 0.5);
  }
  SECTION("a value out of range is refused") {
    PetscReal v = 0;
    const PetscErrorCode code = withOptions("-viscosity -1", [&] {
      OptionRegistry o(PETSC_COMM_SELF);
      return o.getReal("-viscosity", 1.0, "Pa s", "help", &v, Bound::positive());
    });
    CHECK(code == PETSC_ERR_USER_INPUT);
  }
  SECTION("an unknown choice is refused") {
    std::string v;
    const PetscErrorCode code = withOptions("-limiter vanlear", [&] {
      OptionRegistry o(PETSC_COMM_SELF);
      return o.getChoice("-limiter", "vanleer", {"vanleer", "minmod"}, "help", &v);
    });
    CHECK(code == PETSC_ERR_USER_INPUT);
  }
  SECTION("a wrong array length is refused") {
    std::vector<PetscReal> v;
    const PetscErrorCode code = withOptions("-extent 1,2,3,4", [&] {
      OptionRegistry o(PETSC_COMM_SELF);
      return o.getRealArray("-extent", {1, 1}, "m", "help", 2, 3, &v);
    });
    CHECK(code == PETSC_ERR_USER_INPUT);
  }
  SECTION("an option nobody read stops the run") {
    const PetscErrorCode code = withOptions("-viscosity 1 -viscosty 2", [&] {
      OptionRegistry o(PETSC_COMM_SELF);
      PetscReal v;
      PetscCall(o.getReal("-viscosity", 1.0, "Pa s", "help", &v));
      return o.checkAllUsed();
    });
    CHECK(code == PETSC_ERR_USER_INPUT);
  }
  SECTION("every option read passes the check") {
    const PetscErrorCode code = withOptions("-viscosity 1 -quiet", [&] {
      OptionRegistry o(PETSC_COMM_SELF);
      PetscReal v;
      PetscBool q;
      PetscCall(o.getReal("-viscosity", 1.0, "Pa s", "help", &v));
      PetscCall(o.getBool("-quiet", PETSC_FALSE, "help", &q));
      PetscCheck(q, PETSC_COMM_SELF, PETSC_ERR_PLIB, "flag not read");
      return o.checkAllUsed();
    });
    CHECK(code == 0);
  }
}

TEST_CASE("JsonObject nests and quotes", "[unit]") {
  JsonObject inner;
  inner.set("a", 1.5).set("name", "x\"y");
  JsonObject outer;
  outer.set("inner", inner).set("n", (PetscInt)3);
  const std::string s = outer.str();
  CHECK(s.find("\"a\": 1.5") != std::string::npos);
  CHECK(s.find("\"name\": \"x\\\"y\"") != std::string::npos);
  CHECK(s.find("\"n\": 3") != std::string::npos);
}
