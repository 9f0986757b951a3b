// The Mindlin tangential laws (contact/mindlin_incremental.h, contact/mindlin_deresiewicz.h,
// the total spring of contact/tangential.h): the incremental law's steps against the total
// spring's where they must agree (constant overlap) and differ (loading at rest, unloading
// with the rescale), its Coulomb limit; the Mindlin–Deresiewicz law's sticking stiffness
// 8 G* a and its partial slip against Cattaneo–Mindlin's closed form; the registry's names
// and refusals.
#include "dem/contact/registry.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace tsunagi::dem;
using Catch::Matchers::Contains;

namespace {
// Steel on a rigid plane, R = 1 mm: E* = E/(1 - ν²), G* = G/(2 - ν).
ContactPair steelPair() {
  const double young = 2.08e11, poisson = 0.3, shear = young / (2 * (1 + poisson));
  ContactPair pair;
  pair.radius = 1e-3;
  pair.mass = 3.3e-5;
  pair.young = young / (1 - poisson * poisson);
  pair.shear = shear / (2 - poisson);
  return pair;
}
double hertzForce(const ContactPair &pair, double overlap) {
  return 4.0 / 3.0 * pair.young * std::sqrt(pair.radius) * std::pow(overlap, 1.5);
}
const double kNormal[3] = {0, 0, 1};

TangentialModel build(const std::string &name, double mu, int slots = 8) {
  NormalContactInput input;
  input.normal = "hertz";
  input.damping = "tsuji";
  TangentialParameters p;
  p.friction = mu;
  p.slots = slots;
  std::string message;
  const std::optional<NormalContact> normal = createNormalContact(input, &message);
  const std::optional<TangentialModel> model = createTangentialContact(name, p, *normal, "hertz", &message);
  REQUIRE(model);
  return *model;
}
} // namespace

TEST_CASE("Mindlin laws: registry names, state sizes, refusals", "[unit][contact]") {
  CHECK(tangentialModelNames() == std::vector<std::string>{"mindlin", "mindlin_total", "mindlin_deresiewicz", "linear"});
  CHECK(std::holds_alternative<MindlinIncremental>(build("mindlin", 0.3)));
  CHECK(tangentialStateSize(build("mindlin", 0.3)) == 4);
  CHECK(tangentialStateSize(build("mindlin_total", 0.3)) == 3);
  CHECK(tangentialStateSize(build("mindlin_deresiewicz", 0.3, 16)) == 50);
  CHECK(batchedTangentialState(build("mindlin_deresiewicz", 0.3)) == 0); // the scalar loop only
  // Each model declares the options it reads.
  auto names = [](const std::string &model) {
    std::vector<std::string> list;
    for (const auto &option : tangentialModelOptions(model)) list.push_back(option.name);
    return list;
  };
  CHECK(names("mindlin") == std::vector<std::string>{"-dem_friction", "-dem_tangential_restitution"});
  CHECK(names("mindlin_deresiewicz") == std::vector<std::string>{"-dem_friction", "-dem_tangential_slots"});
  CHECK(names("linear") ==
        std::vector<std::string>{"-dem_friction", "-dem_tangential_restitution", "-dem_tangential_stiffness_ratio"});
  CHECK(names("hooke").empty());
  TangentialParameters p;
  p.restitution = 0.5;
  std::string message;
  CHECK_FALSE(MindlinDeresiewicz::create(p, &message));
  CHECK_THAT(message, Contains("no tangential dashpot"));
  p.restitution = 1.0;
  p.slots = 7;
  CHECK_FALSE(MindlinDeresiewicz::create(p, &message));
  CHECK_THAT(message, Contains("must be even"));
}

TEST_CASE("Incremental Mindlin spring: against the total spring, rescale, Coulomb limit", "[unit][contact]") {
  const ContactPair pair = steelPair();
  const MindlinIncremental incremental = std::get<MindlinIncremental>(build("mindlin", 0.3));
  const MindlinCoulombDamped total = std::get<MindlinCoulombDamped>(build("mindlin_total", 0.3));
  const double overlap = 1e-6, f_n = hertzForce(pair, overlap), k_t = 8 * pair.shear * std::sqrt(pair.radius * overlap);
  const double v_t[3] = {0.01, -0.02, 0}, dt = 1e-8;
  double state[4] = {0, 0, 0, 0}, xi[3] = {0, 0, 0}, f[3], g[3];

  SECTION("at constant overlap the two are the same spring") {
    for (int s = 0; s < 20; ++s) {
      CHECK_FALSE(incremental.force(pair, overlap, f_n, kNormal, v_t, dt, state, f));
      total.force(pair, overlap, f_n, kNormal, v_t, dt, xi, g);
    }
    for (int c = 0; c < 3; ++c) CHECK(f[c] == Approx(g[c]).epsilon(1e-12));
    CHECK(f[0] == Approx(-k_t * 20 * v_t[0] * dt).epsilon(1e-12));
    CHECK(state[3] == overlap);
  }
  SECTION("loading at rest keeps the force; the total spring's grows with k_t") {
    incremental.force(pair, overlap, f_n, kNormal, v_t, dt, state, f);
    total.force(pair, overlap, f_n, kNormal, v_t, dt, xi, g);
    const double at_rest[3] = {0, 0, 0};
    incremental.force(pair, 4 * overlap, hertzForce(pair, 4 * overlap), kNormal, at_rest, dt, state, f);
    total.force(pair, 4 * overlap, hertzForce(pair, 4 * overlap), kNormal, at_rest, dt, xi, g);
    CHECK(f[0] == Approx(-k_t * v_t[0] * dt).epsilon(1e-14));
    CHECK(g[0] == Approx(-2 * k_t * v_t[0] * dt).epsilon(1e-14)); // k_t ∝ sqrt(δ)
  }
  SECTION("unloading scales the force by k_t/k_t,old = sqrt(δ/δ_old)") {
    incremental.force(pair, overlap, f_n, kNormal, v_t, dt, state, f);
    const double before = f[0], at_rest[3] = {0, 0, 0};
    incremental.force(pair, 0.25 * overlap, hertzForce(pair, 0.25 * overlap), kNormal, at_rest, dt, state, f);
    CHECK(f[0] == Approx(0.5 * before).epsilon(1e-14));
  }
  SECTION("sliding caps the force at mu F_n and the spring carries it") {
    const double fast[3] = {3.0, 4.0, 0}; // 5 m/s
    CHECK(incremental.force(pair, overlap, f_n, kNormal, fast, 1e-6, state, f));
    CHECK(std::hypot(f[0], f[1]) == Approx(0.3 * f_n).epsilon(1e-12));
    CHECK(f[0] / f[1] == Approx(0.75).epsilon(1e-12));
    for (int c = 0; c < 3; ++c) CHECK(state[c] == f[c]);
  }
}

TEST_CASE("Mindlin-Deresiewicz law: sticking stiffness and Cattaneo-Mindlin partial slip", "[unit][contact]") {
  const ContactPair pair = steelPair();
  const double mu = 0.3, overlap = 1e-6, f_n = hertzForce(pair, overlap), a = std::sqrt(pair.radius * overlap);
  SECTION("a small displacement at first touch: k_t = 8 G* a") {
    const MindlinDeresiewicz model = std::get<MindlinDeresiewicz>(build("mindlin_deresiewicz", mu, 8));
    std::vector<double> state((size_t)model.stateSize(), 0.0);
    const double v_t[3] = {1e-4, 0, 0};
    double f[3];
    CHECK_FALSE(model.force(pair, overlap, f_n, kNormal, v_t, 1e-8, state.data(), f));
    CHECK(f[0] == Approx(-8 * pair.shear * a * 1e-12).epsilon(1e-12));
  }
  SECTION("monotonic loading at constant overlap: Q = mu P [1 - (1 - 16 G* a xi / (3 mu P))^(3/2)]") {
    const MindlinDeresiewicz model = std::get<MindlinDeresiewicz>(build("mindlin_deresiewicz", mu, 32));
    std::vector<double> state((size_t)model.stateSize(), 0.0);
    const double full_slip = 3 * mu * f_n / (16 * pair.shear * a); // ξ where the whole contact slips
    const int steps = 1000;
    const double v_t[3] = {1.0, 0, 0}, dt = 1.2 * full_slip / steps;
    double worst = 0, f[3];
    bool slid = false;
    for (int s = 1; s <= steps; ++s) {
      slid = model.force(pair, overlap, f_n, kNormal, v_t, dt, state.data(), f);
      const double xi = s * dt, ratio = std::min(xi / full_slip, 1.0);
      const double q = mu * f_n * (1 - std::pow(1 - ratio, 1.5));
      worst = std::max(worst, std::abs(-f[0] - q) / (mu * f_n));
    }
    CHECK(worst < 0.02); // 32 slots: the midpoint rule on a ring of width a/32
    CHECK(slid);         // past 3 mu P / (16 G* a) the whole contact slides
    CHECK(-f[0] == Approx(mu * f_n).epsilon(1e-12));
  }
}
