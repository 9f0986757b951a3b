// Liquid bridge models (contact/liquid_bridge.h) against closed forms written here another
// way, and the power-law squeeze film against a quadrature of its Reynolds problem.
#include "dem/contact/liquid_bridge.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace tsunagi::dem;

namespace {
constexpr double kPi = 3.14159265358979323846;

// Rabinovich et al. 2005 through the wetted-edge gap H = s sqrt(1 + 2V/(π R s²)):
// d_sp = (H - s)/2, α = sqrt((H - s)/R) (the same closed form, another algebra).
struct Reference {
  double first, second; // meniscus and wetted-perimeter terms, N
};
Reference rabinovich(double radius, double gamma, double theta, double volume, double s) {
  const double h = s * std::sqrt(1 + 2 * volume / (kPi * radius * s * s));
  const double d_sp = 0.5 * (h - s), alpha = std::sqrt((h - s) / radius);
  return {2 * kPi * radius * gamma * std::cos(theta) / (1 + s / (2 * d_sp)),
          2 * kPi * radius * gamma * std::sin(alpha) * std::sin(theta + alpha)};
}

// The power-law squeeze film between a sphere of radius R and a plane at gap s, approach
// speed v, from its physics: the flux r v/2 through the film h = s + r²/(2R) (per unit
// circumference) fixes the pressure gradient G by the power-law plane-Poiseuille flow
// q = (2n/(2n+1)) (G/K)^{1/n} (h/2)^{(2n+1)/n}; p(r) = ∫_r^∞ G and F = ∫ 2π r p dr, both by the
// trapezoidal rule on a logarithmic grid from 1e-6 to 1e5 of sqrt(2 R s).
double squeezeFilmQuadrature(double n, double k, double radius, double s, double v) {
  const double scale = std::sqrt(2 * radius * s);
  const int points = 200000;
  const double lo = std::log(1e-6 * scale), hi = std::log(1e5 * scale), step = (hi - lo) / (points - 1);
  std::vector<double> r(points), g(points), p(points, 0.0);
  for (int i = 0; i < points; ++i) {
    r[i] = std::exp(lo + step * i);
    const double h = s + r[i] * r[i] / (2 * radius), q = r[i] * v / 2;
    g[i] = k * std::pow(q * (2 * n + 1) / (2 * n), n) * std::pow(h / 2, -(2 * n + 1));
  }
  for (int i = points - 2; i >= 0; --i) // dp = -G dr, dr = r d(ln r)
    p[i] = p[i + 1] + 0.5 * step * (g[i] * r[i] + g[i + 1] * r[i + 1]);
  double force = 0;
  for (int i = 0; i + 1 < points; ++i)
    force += 0.5 * step * (2 * kPi * r[i] * r[i] * p[i] + 2 * kPi * r[i + 1] * r[i + 1] * p[i + 1]);
  return force;
}
} // namespace

TEST_CASE("Liquid bridge: Rabinovich and Lambert forces against the closed form", "[unit][bridge]") {
  const double gamma = 0.072, r_eff = 0.5e-3, radius = 2 * r_eff; // equal spheres of R = 1 mm
  for (double theta_deg : {0.0, 40.0, 120.0})
    for (double volume : {1e-13, 1e-12, 1e-10}) {
      std::string message;
      const auto rab = LiquidBridge::create(CapillaryLaw::rabinovich, gamma, theta_deg, 1.0, &message);
      const auto lam = LiquidBridge::create(CapillaryLaw::lambert, gamma, theta_deg, 1.0, &message);
      REQUIRE(rab);
      REQUIRE(lam);
      const double theta = theta_deg * kPi / 180;
      const double s_c = rab->ruptureDistance(volume);
      CHECK(s_c == Approx((1 + theta / 2) * std::cbrt(volume)).epsilon(1e-14));
      for (double fraction : {1e-4, 1e-3, 0.01, 0.1, 0.3, 0.6, 1.0}) {
        const double s = fraction * s_c;
        const Reference ref = rabinovich(radius, gamma, theta, volume, s);
        // Relative to the terms' size: at 120° they nearly cancel at some gaps.
        const double size = std::fabs(ref.first) + std::fabs(ref.second);
        CHECK(std::fabs(rab->force(r_eff, s, volume) - (ref.first + ref.second)) < 1e-10 * size);
        CHECK(std::fabs(lam->force(r_eff, s, volume) - ref.first) < 1e-10 * std::fabs(ref.first));
      }
      // In contact: the limit s -> 0, H -> sqrt(2V/(π R)), α -> (2V/(π R³))^{1/4}.
      const double alpha0 = std::pow(2 * volume / (kPi * radius * radius * radius), 0.25);
      const double contact = 2 * kPi * radius * gamma * (std::cos(theta) + std::sin(alpha0) * std::sin(theta + alpha0));
      CHECK(std::fabs(rab->force(r_eff, 0.0, volume) - contact) < 1e-12 * 2 * kPi * radius * gamma);
      CHECK(rab->force(r_eff, -1e-6, volume) == rab->force(r_eff, 0.0, volume)); // overlap: the contact value
      CHECK(LiquidBridge::fillingAngle(r_eff, volume) == Approx(alpha0).epsilon(1e-14));
    }
}

TEST_CASE("Liquid bridge: unequal spheres use R = 2 R*, the scale multiplies the force", "[unit][bridge]") {
  std::string message;
  const auto one = LiquidBridge::create(CapillaryLaw::rabinovich, 0.05, 20, 1.0, &message);
  const auto scaled = LiquidBridge::create(CapillaryLaw::rabinovich, 0.05, 20, 0.25, &message);
  REQUIRE(one);
  REQUIRE(scaled);
  const double r1 = 1e-3, r2 = 3e-3, r_eff = r1 * r2 / (r1 + r2), volume = 5e-12, s = 2e-5;
  const Reference ref = rabinovich(2 * r_eff, 0.05, 20 * kPi / 180, volume, s);
  CHECK(one->force(r_eff, s, volume) == Approx(ref.first + ref.second).epsilon(1e-12));
  CHECK(scaled->force(r_eff, s, volume) == Approx(0.25 * one->force(r_eff, s, volume)).epsilon(1e-14));
}

TEST_CASE("Lubrication: Newtonian 6 pi mu R*^2 v / s and its floor", "[unit][bridge]") {
  std::string message;
  const auto lub = Lubrication::create(LubricationLiquid::newtonian, 1e-3, 1.0, 0.01, true, &message);
  REQUIRE(lub);
  const double r_eff = 0.5e-3, mu = 1e-3;
  for (double s : {1e-6, 1e-5, 1e-4})
    for (double v : {-0.3, 0.01, 2.0}) {
      const double gap = lub->effectiveGap(r_eff, s);
      CHECK(gap == std::max(s, 0.01 * r_eff));
      CHECK(lub->normalForce(r_eff, gap, v) == Approx(6 * kPi * mu * r_eff * r_eff * v / gap).epsilon(1e-14));
      CHECK(lub->normalCoefficient(r_eff, gap, std::fabs(v)) ==
            Approx(6 * kPi * mu * r_eff * r_eff / gap).epsilon(1e-14));
    }
  CHECK(lub->effectiveGap(r_eff, -1e-6) == 0.01 * r_eff); // in contact: the floor
  // Goldman-Cox-Brenner coefficients, and their floor at 0 where the expansion fails.
  const double s = 1e-5;
  // A Newtonian liquid's coefficients do not depend on the speed.
  for (double speed : {0.0, 1e-3, 1.0}) {
    CHECK(lub->tangentialCoefficient(r_eff, s, speed) ==
          Approx(6 * kPi * mu * r_eff * (8.0 / 15.0 * std::log(r_eff / s) + 0.9588)).epsilon(1e-14));
    CHECK(lub->rotationalCoefficient(r_eff, s, speed) ==
          Approx(8 * kPi * mu * r_eff * r_eff * r_eff * (0.4 * std::log(r_eff / s) + 0.3817)).epsilon(1e-14));
  }
  CHECK(lub->tangentialCoefficient(r_eff, 7 * r_eff, 1.0) == 0.0);
  const auto no_shear = Lubrication::create(LubricationLiquid::newtonian, 1e-3, 1.0, 0.01, false, &message);
  REQUIRE(no_shear);
  CHECK(no_shear->tangentialCoefficient(r_eff, s, 1.0) == 0.0);
  CHECK(no_shear->rotationalCoefficient(r_eff, s, 1.0) == 0.0);
}

TEST_CASE("Lubrication: the power-law squeeze film against its Reynolds problem", "[unit][bridge]") {
  CHECK(Lubrication::powerLawPrefactor(1.0) == Approx(6 * kPi).epsilon(1e-13));
  std::string message;
  const double r_eff = 0.5e-3, s = 5e-6, k = 0.02, v = 0.05;
  // n >= 0.8: the quadrature's cut-off at 1e5 sqrt(2 R s) misses r^{1-3n} of the force, < 1e-6.
  for (double n : {0.8, 1.0, 1.5, 2.0}) {
    const auto lub = Lubrication::create(LubricationLiquid::power_law, k, n, 0.001, false, &message);
    REQUIRE(lub);
    const double quadrature = squeezeFilmQuadrature(n, k, r_eff, s, v);
    INFO("n = " << n);
    CHECK(lub->normalForce(r_eff, s, v) == Approx(quadrature).epsilon(1e-4));
    CHECK(lub->normalForce(r_eff, s, -v) == Approx(-quadrature).epsilon(1e-4));
  }
  // n = 1 is the Newtonian force with K = μ.
  const auto power = Lubrication::create(LubricationLiquid::power_law, 2e-3, 1.0, 0.01, false, &message);
  const auto newton = Lubrication::create(LubricationLiquid::newtonian, 2e-3, 1.0, 0.01, false, &message);
  REQUIRE(power);
  REQUIRE(newton);
  CHECK(power->normalForce(r_eff, s, v) == Approx(newton->normalForce(r_eff, s, v)).epsilon(1e-13));
}

namespace {
// The Couette stress K (w/h)^n of a surface sliding at w over the film h(r) = s + r²/(2R*),
// integrated over the disc out to where h reaches `edge`: ∫ K (w/h)^n 2π r dr by the
// trapezoidal rule in ln r from 1e-7 sqrt(2 R* s) (the disc inside misses < 1e-13 of it).
double couetteQuadrature(double n, double k, double r_eff, double s, double w, double edge) {
  const int points = 400000;
  const double r_max = std::sqrt(2 * r_eff * (edge - s));
  const double lo = std::log(1e-7 * std::sqrt(2 * r_eff * s)), hi = std::log(r_max), step = (hi - lo) / (points - 1);
  double sum = 0;
  for (int i = 0; i < points; ++i) {
    const double r = std::exp(lo + step * i), h = s + r * r / (2 * r_eff);
    const double term = k * std::pow(w / h, n) * 2 * kPi * r * r; // dr = r d(ln r)
    sum += (i == 0 || i == points - 1) ? 0.5 * term : term;
  }
  return sum * step;
}
} // namespace

TEST_CASE("Lubrication: power-law tangential and rolling forces, the hypothesis of liquid_bridge.h",
          "[unit][bridge]") {
  std::string message;
  const double r_eff = 0.5e-3, k = 0.02;
  const double edge_t = std::exp(0.9588 * 15.0 / 8.0) * r_eff, edge_r = std::exp(0.3817 * 2.5) * r_eff;
  SECTION("n = 1 is Goldman, Cox and Brenner's, and n -> 1 tends to it") {
    const auto power = Lubrication::create(LubricationLiquid::power_law, k, 1.0, 0.01, true, &message);
    const auto newton = Lubrication::create(LubricationLiquid::newtonian, k, 1.0, 0.01, true, &message);
    REQUIRE(power);
    REQUIRE(newton);
    for (double s : {5e-6, 1e-4, 1e-3, 2.9e-3}) {
      INFO("s = " << s);
      const double c_t = newton->tangentialCoefficient(r_eff, s, 0.3);
      const double c_r = newton->rotationalCoefficient(r_eff, s, 40.0);
      CHECK(power->tangentialCoefficient(r_eff, s, 0.3) == Approx(c_t).epsilon(1e-14));
      CHECK(power->rotationalCoefficient(r_eff, s, 40.0) == Approx(c_r).epsilon(1e-14));
      for (double n : {1 - 1e-7, 1 + 1e-7}) {
        const auto near = Lubrication::create(LubricationLiquid::power_law, k, n, 0.01, true, &message);
        REQUIRE(near);
        // 1e-7 off n = 1 moves a coefficient by about 1e-7 ln(w s / ...): within 1e-5.
        CHECK(near->tangentialCoefficient(r_eff, s, 0.3) == Approx(c_t).epsilon(1e-5));
        CHECK(near->rotationalCoefficient(r_eff, s, 40.0) == Approx(c_r).epsilon(1e-5));
      }
    }
    // The Newtonian forms vanish at the films' edges, as the hypothesis's integral does.
    const double near_t = newton->tangentialCoefficient(r_eff, edge_t * (1 - 1e-9), 1.0);
    const double near_r = newton->rotationalCoefficient(r_eff, edge_r * (1 - 1e-9), 1.0);
    CHECK(near_t < 1e-8 * newton->tangentialCoefficient(r_eff, 5e-6, 1.0));
    CHECK(near_r < 1e-8 * newton->rotationalCoefficient(r_eff, 5e-6, 1.0));
  }
  for (double n : {0.5, 0.8, 1.5, 2.0}) {
    INFO("n = " << n);
    const auto lub = Lubrication::create(LubricationLiquid::power_law, k, n, 0.01, true, &message);
    REQUIRE(lub);
    for (double s : {5e-6, 1e-4}) {
      INFO("s = " << s);
      const double w = 0.05, omega = 30.0;
      // The Couette stress over the film is 5/8 of the force (the pressure adds 3/5 of it).
      const double f_t = lub->tangentialCoefficient(r_eff, s, w) * w;
      CHECK(5.0 / 8.0 * f_t == Approx(couetteQuadrature(n, k, r_eff, s, w, edge_t)).epsilon(1e-6));
      // Rolling: the surface moves at R* ω; the stress acts at the lever R*.
      const double m_r = lub->rotationalCoefficient(r_eff, s, omega) * omega;
      const double rolling_couette = r_eff * couetteQuadrature(n, k, r_eff, s, r_eff * omega, edge_r);
      CHECK(5.0 / 8.0 * m_r == Approx(rolling_couette).epsilon(1e-6));
      // A power-law Stokes flow in a fixed geometry: force ∝ speed^n.
      const double thrice = std::pow(3.0, n);
      CHECK(lub->tangentialCoefficient(r_eff, s, 3 * w) * 3 * w == Approx(thrice * f_t).epsilon(1e-13));
      CHECK(lub->rotationalCoefficient(r_eff, s, 3 * omega) * 3 * omega == Approx(thrice * m_r).epsilon(1e-13));
    }
    // At rest and beyond the film's edge: no force (and no 0 * inf).
    CHECK(lub->tangentialCoefficient(r_eff, 5e-6, 0.0) == 0.0);
    CHECK(lub->rotationalCoefficient(r_eff, 5e-6, 0.0) == 0.0);
    CHECK(lub->tangentialCoefficient(r_eff, 1.01 * edge_t, 0.1) == 0.0);
    CHECK(lub->rotationalCoefficient(r_eff, 1.01 * edge_r, 0.1) == 0.0);
  }
  // n > 1: the gap carries the force, F_T ∝ s^{1-n} as s -> 0 (thin-film theory).
  const auto thick = Lubrication::create(LubricationLiquid::power_law, k, 2.0, 1e-6, true, &message);
  REQUIRE(thick);
  const double ratio =
      thick->tangentialCoefficient(r_eff, 1e-9, 0.1) / thick->tangentialCoefficient(r_eff, 1e-8, 0.1);
  CHECK(ratio == Approx(10.0).epsilon(1e-4));
}

TEST_CASE("Liquid bridge and lubrication: create() refuses invalid parameters", "[unit][bridge]") {
  std::string message;
  CHECK_FALSE(LiquidBridge::create(CapillaryLaw::rabinovich, 0.0, 0, 1, &message));
  CHECK(message.find("surface tension") != std::string::npos);
  CHECK_FALSE(LiquidBridge::create(CapillaryLaw::rabinovich, 0.07, 180, 1, &message));
  CHECK(message.find("[0, 180)") != std::string::npos);
  CHECK_FALSE(LiquidBridge::create(CapillaryLaw::rabinovich, 0.07, -5, 1, &message));
  CHECK_FALSE(Lubrication::create(LubricationLiquid::newtonian, -1e-3, 1, 0.01, true, &message));
  CHECK(message.find("viscosity") != std::string::npos);
  CHECK_FALSE(Lubrication::create(LubricationLiquid::power_law, 1e-3, 0.3, 0.01, false, &message));
  CHECK(message.find("1/3") != std::string::npos);
  CHECK_FALSE(Lubrication::create(LubricationLiquid::newtonian, 1e-3, 1, 0.0, true, &message));
  CHECK(message.find("s_min") != std::string::npos);
}
