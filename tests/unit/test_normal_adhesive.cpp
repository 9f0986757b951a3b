// The adhesive normal laws (contact/jkr.h, contact/dmt.h) against JKR and DMT theory: the
// JKR curve's landmarks (snap-in at δ = 0 with F = -(8/9) F_c, the largest pull F_c at
// a = a_0 / 4^{1/3}, separation at δ_c = -3 a_c²/R* with F = -(5/9) F_c), the contact radius
// against δ(a) = a²/R* - sqrt(2π w a/E*), the energy as ∫ F dδ, DMT's pull-off 2π w R*,
// and how the composition (registry.h) uses them.
#include "dem/contact/registry.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace tsunagi::dem;
using Catch::Matchers::Contains;

namespace {
// Glass-like spheres of R* = 50 µm, E* = 1 GPa, work of adhesion 0.1 J/m².
ContactPair adhesivePair() {
  ContactPair pair;
  pair.radius = 5e-5;
  pair.young = 1e9;
  pair.shear = 4e8;
  pair.mass = 1e-9;
  return pair;
}
constexpr double kWork = 0.1;

NormalContact build(const std::string &normal, double work, double restitution = 1.0) {
  NormalContactInput input;
  input.normal = normal;
  input.damping = "tsuji";
  input.restitution = restitution;
  input.normal_params.adhesion_work = work;
  std::string message;
  return *createNormalContact(input, &message);
}
} // namespace

TEST_CASE("jkr: the landmarks of the JKR curve", "[unit]") {
  const ContactPair pair = adhesivePair();
  const JkrNormal jkr = *JkrNormal::create([] { NormalParameters p; p.adhesion_work = kWork; return p; }(), nullptr);
  const double r = pair.radius, e = pair.young, f_c = 1.5 * M_PI * kWork * r;
  CHECK(jkr.pullOffForce(pair) == Approx(f_c).epsilon(1e-14));
  // Snap-in: a³ = 2π w R*²/E*, F = -(8/9) F_c.
  CHECK(jkr.contactRadius(pair, 0.0) == Approx(std::cbrt(2 * M_PI * kWork * r * r / e)).epsilon(1e-12));
  CHECK(jkr.force(pair, 0.0) == Approx(-8.0 / 9.0 * f_c).epsilon(1e-10));
  // Separation at δ_c with F = -(5/9) F_c.
  const double a_c = std::cbrt(M_PI * kWork * r * r / (8 * e)), delta_c = -3 * a_c * a_c / r;
  CHECK(jkr.reach(pair) == Approx(-delta_c).epsilon(1e-14));
  CHECK(jkr.force(pair, delta_c * (1 - 1e-9)) == Approx(-5.0 / 9.0 * f_c).epsilon(1e-3));
  // The largest pull along the curve, between δ_c and a load: F_c.
  double least = 0;
  for (int i = 0; i <= 20000; ++i) least = std::min(least, jkr.force(pair, delta_c * (1 - i / 10000.0)));
  CHECK(least == Approx(-f_c).epsilon(1e-6));
  // a(δ) inverts δ(a), on the loaded branch too.
  for (double a : {1.05 * a_c, 2 * a_c, 10 * a_c, 100 * a_c}) {
    const double delta = a * a / r - std::sqrt(2 * M_PI * kWork * a / e);
    CHECK(jkr.contactRadius(pair, delta) == Approx(a).epsilon(1e-10));
    CHECK(jkr.contactOverlap(pair, delta) == Approx(a * a / r).epsilon(1e-9));
  }
  // Far into load the pull is a small part: Hertz's force at the same δ, within 1 %.
  const double deep = 0.01 * r;
  CHECK(jkr.force(pair, deep) == Approx(4.0 / 3.0 * e * std::sqrt(r) * std::pow(deep, 1.5)).epsilon(0.01));
}

TEST_CASE("jkr: the energy is the work of the force", "[unit]") {
  const ContactPair pair = adhesivePair();
  const NormalContact contact = build("jkr", kWork);
  const JkrNormal &jkr = std::get<JkrNormal>(contact.normal);
  CHECK(jkr.energy(pair, 0.0) == 0.0);
  const double delta_c = -jkr.reach(pair);
  for (double delta : {0.5 * delta_c, 0.2 * -delta_c, 5 * -delta_c, 50 * -delta_c}) {
    const double h = 1e-6 * std::abs(delta);
    const double derivative = (jkr.energy(pair, delta + h) - jkr.energy(pair, delta - h)) / (2 * h);
    CHECK(derivative == Approx(jkr.force(pair, delta)).epsilon(1e-5));
  }
  // The work lost in one undamped impact, -∫_{δ_c}^0 F dδ, by quadrature against energy().
  double work = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) work -= jkr.force(pair, delta_c * (i + 0.5) / n) * (-delta_c / n);
  CHECK(jkr.energy(pair, delta_c) == Approx(work).epsilon(1e-3)); // W > 0: separating costs work
}

TEST_CASE("dmt: Hertz with a constant pull-off force 2 pi w R*", "[unit]") {
  const ContactPair pair = adhesivePair();
  const NormalContact contact = build("dmt", kWork);
  const DmtNormal &dmt = std::get<DmtNormal>(contact.normal);
  const double f_c = 2 * M_PI * kWork * pair.radius, delta = 1e-7;
  CHECK(dmt.pullOffForce(pair) == Approx(f_c));
  CHECK(dmt.force(pair, delta) == Approx(4.0 / 3.0 * pair.young * std::sqrt(pair.radius) * std::pow(delta, 1.5) - f_c));
  CHECK(dmt.force(pair, -1e-9) == 0.0);
  CHECK(dmt.reach(pair) == 0.0);
}

TEST_CASE("adhesive laws in the composition", "[unit]") {
  const ContactPair pair = adhesivePair();
  const NormalContact jkr = build("jkr", kWork, 0.3), hertz = build("hertz", 0);
  CHECK(jkr.adhesive());
  CHECK_FALSE(hertz.adhesive());
  CHECK(hertz.reach(pair) == 0.0);
  // Tsuji damping that allows no attraction clips only the repulsive part: a contact
  // opening fast still pulls with the law's attraction, no more.
  const double delta_c = -jkr.reach(pair);
  const double opening = jkr.force(pair, 0.5 * delta_c, -1e3);
  const double attraction = jkr.visit([&](const auto &law) { return law.attraction(pair, 0.5 * delta_c); });
  CHECK(opening == Approx(-attraction));
  // Coulomb's load: F + 2 F_c (Thornton & Yin 1991), positive wherever the contact holds.
  const double f = std::get<JkrNormal>(jkr.normal).force(pair, delta_c * 0.999);
  const double load = jkr.visit([&](const auto &law) { return law.frictionLoad(pair, delta_c, f); });
  CHECK(load == Approx(f + 3 * M_PI * kWork * pair.radius));
  CHECK(load > 0);
  // Without the work of adhesion the laws are refused with a message naming the option.
  for (const char *name : {"jkr", "dmt"}) {
    NormalContactInput input;
    input.normal = name;
    input.damping = "tsuji";
    std::string message;
    CHECK_FALSE(createNormalContact(input, &message));
    CHECK_THAT(message, Contains("-dem_adhesion_work"));
  }
  // The linear dashpot is not calibrated for them (F ∝ δ^{3/2} family).
  NormalContactInput input;
  input.normal = "jkr";
  input.damping = "linear_dashpot";
  input.normal_params.adhesion_work = kWork;
  std::string message;
  CHECK_FALSE(createNormalContact(input, &message));
}
