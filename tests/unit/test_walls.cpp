// Wall geometry (walls.h): the cylinder's contact against points placed by hand.
#include "dem/walls.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace tsunagi::dem;

namespace {
CylinderWall cylinder(bool inside, double omega = 0) {
  CylinderWall w;
  w.point = {1, 2, 3};
  w.axis = {0, 0, 1};
  w.radius = 0.5;
  w.length = 2;
  w.inside = inside;
  w.omega = omega;
  return w;
}
} // namespace

TEST_CASE("Cylinder wall, inside: overlap with the mantle, open ends", "[unit][walls]") {
  const CylinderWall w = cylinder(true);
  double overlap, n[3];
  // 0.45 from the axis along +x with r = 0.1: 0.05 into the mantle, pushed back towards the axis.
  const double x[3] = {1.45, 2, 4};
  REQUIRE(w.contact(x, 0.1, &overlap, n));
  CHECK(overlap == Approx(0.05).epsilon(1e-12));
  CHECK(n[0] == Approx(-1));
  CHECK(n[1] == Approx(0).margin(1e-15));
  CHECK(n[2] == Approx(0).margin(1e-15));
  // Off a diagonal: the normal is radial.
  const double y[3] = {1 + 0.42 / std::sqrt(2.0), 2 + 0.42 / std::sqrt(2.0), 3.5};
  REQUIRE(w.contact(y, 0.1, &overlap, n));
  CHECK(overlap == Approx(0.02).epsilon(1e-12));
  CHECK(n[0] == Approx(-1 / std::sqrt(2.0)));
  CHECK(n[1] == Approx(-1 / std::sqrt(2.0)));
  // Clear of the mantle, and beyond the open ends.
  const double clear[3] = {1.3, 2, 4};
  CHECK_FALSE(w.contact(clear, 0.1, &overlap, n));
  const double beyond[3] = {1.45, 2, 5.2};
  CHECK_FALSE(w.contact(beyond, 0.1, &overlap, n));
}

TEST_CASE("Cylinder wall, outside: mantle, end disc, rim and a centre inside", "[unit][walls]") {
  const CylinderWall w = cylinder(false);
  double overlap, n[3];
  const double mantle[3] = {1.55, 2, 4};
  REQUIRE(w.contact(mantle, 0.1, &overlap, n));
  CHECK(overlap == Approx(0.05).epsilon(1e-12));
  CHECK(n[0] == Approx(1));
  const double end[3] = {1.2, 2, 5.05}; // above the top disc (z = 5)
  REQUIRE(w.contact(end, 0.1, &overlap, n));
  CHECK(overlap == Approx(0.05).epsilon(1e-12));
  CHECK(n[2] == Approx(1));
  // Beyond the rim (x 0.56 from the axis, z 0.03 above the top): the nearest point is the rim.
  const double rim[3] = {1.56, 2, 5.03};
  REQUIRE(w.contact(rim, 0.1, &overlap, n));
  const double d = std::hypot(0.06, 0.03);
  CHECK(overlap == Approx(0.1 - d).epsilon(1e-12));
  CHECK(n[0] == Approx(0.06 / d));
  CHECK(n[2] == Approx(0.03 / d));
  const double far[3] = {1.7, 2, 4};
  CHECK_FALSE(w.contact(far, 0.1, &overlap, n));
  // A centre inside the solid, nearer the mantle than the ends: out radially.
  const double deep[3] = {1.4, 2, 4};
  REQUIRE(w.contact(deep, 0.1, &overlap, n));
  CHECK(overlap == Approx(0.2).epsilon(1e-12));
  CHECK(n[0] == Approx(1));
  // Nearer the bottom end: out through it.
  const double low[3] = {1.1, 2, 3.05};
  REQUIRE(w.contact(low, 0.1, &overlap, n));
  CHECK(overlap == Approx(0.15).epsilon(1e-12));
  CHECK(n[2] == Approx(-1));
}

TEST_CASE("Cylinder wall: the surface velocity of a turning cylinder", "[unit][walls]") {
  const CylinderWall w = cylinder(true, 3.0);
  double v[3], omega[3];
  const double bottom[3] = {1, 1.5, 4}; // 0.5 below the axis
  w.velocityAt(bottom, v);
  CHECK(v[0] == Approx(1.5)); // ω ẑ × (-0.5 ŷ) = +1.5 x̂
  CHECK(v[1] == Approx(0).margin(1e-15));
  CHECK(v[2] == Approx(0).margin(1e-15));
  w.angularVelocity(omega);
  CHECK(omega[2] == 3.0);
  const PlaneWall plane{{0, 0, 0}, {0, 1, 0}};
  plane.velocityAt(bottom, v);
  CHECK((v[0] == 0 && v[1] == 0 && v[2] == 0));
}
