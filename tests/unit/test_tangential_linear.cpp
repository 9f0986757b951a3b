// The linear tangential spring with a Coulomb limit (LinearSpringCoulomb,
// contact/linear_tangential.h) and its registration (contact/registry.h): the force of a
// sticking spring is -k_t ξ with ξ the accumulated displacement, k_t = r k_n; sliding caps
// it at μ F_n and resets the spring to k_t |ξ| = μ F_n, from where it unloads elastically;
// the spring stays in the tangent plane; the dashpot's rebound of a stuck mass is e_t; and
// the registry builds it only for the linear normal law.
#include "dem/contact/linear_tangential.h"
#include "dem/contact/registry.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace tsunagi::dem;
using Catch::Matchers::Contains;

namespace {
double norm3(const double a[3]) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// The linear normal contact k_n with the linear dashpot at e = 0.9.
NormalContact linearContact(double k_n) {
  NormalContactInput input;
  input.normal = "linear";
  input.damping = "linear_dashpot";
  input.normal_params.stiffness = k_n;
  input.restitution = 0.9;
  return *createNormalContact(input, nullptr);
}
} // namespace

TEST_CASE("Linear tangential spring: stick, slip, reset, damping, registry", "[unit][contact]") {
  const double k_n = 2e5, ratio = 2.0 / 7.0, k_t = ratio * k_n, mu = 0.3;
  const NormalContact normal = linearContact(k_n);
  TangentialParameters p;
  p.friction = mu;
  p.stiffness_ratio = ratio;
  std::string message;
  const std::optional<TangentialModel> built = createTangentialContact("linear", p, normal, "linear", &message);
  REQUIRE(built);
  REQUIRE(std::holds_alternative<LinearSpringCoulomb>(*built));
  const LinearSpringCoulomb model = std::get<LinearSpringCoulomb>(*built);
  CHECK(model.stiffness() == k_t); // k_n taken from the normal law, times the ratio
  CHECK(model.dampingRatio() == 0.0);
  ContactPair pair;
  pair.radius = 0.5e-3;
  pair.mass = 1e-3;
  const double f_n = 1.0, limit = mu * f_n;
  const double normal_z[3] = {0, 0, 1};

  SECTION("stick: F = -k_t xi, xi the accumulated displacement") {
    double xi[3] = {0, 0, 0}, f[3];
    const double v_t[3] = {0.3, -0.4, 0}, dt = 1e-6; // 0.5 m/s
    const int steps = 10;
    for (int s = 0; s < steps; ++s) CHECK_FALSE(model.force(pair, 1e-6, f_n, normal_z, v_t, dt, xi, f));
    for (int c = 0; c < 2; ++c) {
      CHECK(xi[c] == Approx(steps * v_t[c] * dt).epsilon(1e-12));
      CHECK(f[c] == Approx(-k_t * steps * v_t[c] * dt).epsilon(1e-12));
    }
    CHECK(norm3(f) < limit); // 0.29 mu F_n
  }

  SECTION("slip: capped at mu F_n, spring reset to the limit, then unloads elastically") {
    double xi[3] = {0, 0, 0}, f[3];
    const double v_t[3] = {1.0, 0, 0}, dt = 1e-6;
    int slid_at = -1;
    for (int s = 0; s < 20 && slid_at < 0; ++s)
      if (model.force(pair, 1e-6, f_n, normal_z, v_t, dt, xi, f)) slid_at = s;
    // The spring reaches mu F_n / k_t = 5.25e-6 m in the 6th step (index 5).
    CHECK(slid_at == 5);
    CHECK(norm3(f) == Approx(limit).epsilon(1e-12));
    CHECK(f[0] < 0); // against the slip
    CHECK(k_t * norm3(xi) == Approx(limit).epsilon(1e-12)); // reset, not left at 6e-6 m
    // Further sliding keeps it at the limit; a reversal unloads the spring by k_t v dt.
    model.force(pair, 1e-6, f_n, normal_z, v_t, dt, xi, f);
    CHECK(f[0] == Approx(-limit).epsilon(1e-12));
    const double back[3] = {-1.0, 0, 0};
    CHECK_FALSE(model.force(pair, 1e-6, f_n, normal_z, back, dt, xi, f));
    CHECK(f[0] == Approx(-limit + k_t * 1e-6).epsilon(1e-12));
    // With no normal force there is no friction.
    CHECK(model.force(pair, 1e-6, 0.0, normal_z, v_t, dt, xi, f));
    CHECK(norm3(f) == 0.0);
  }

  SECTION("the spring is kept in the tangent plane") {
    double xi[3] = {2e-7, 0, 1e-7}, f[3];
    const double zero[3] = {0, 0, 0};
    model.force(pair, 1e-6, f_n, normal_z, zero, 1e-6, xi, f);
    CHECK(xi[2] == 0.0);
    CHECK(xi[0] == 2e-7);
    CHECK(f[0] == Approx(-k_t * 2e-7).epsilon(1e-14));
  }

  SECTION("damping: gamma_t = 2 zeta sqrt(m* k_t); a stuck mass m* rebounds with e_t") {
    for (double e_t : {0.8, 0.3}) {
      INFO("e_t = " << e_t);
      TangentialParameters damped_p = p;
      damped_p.restitution = e_t;
      damped_p.friction = 1e6; // stuck throughout
      const auto damped = std::get<LinearSpringCoulomb>(*createTangentialContact("linear", damped_p, normal,
                                                                                "linear", &message));
      const double log_e = std::log(e_t), pi = 3.14159265358979323846;
      const double zeta = -log_e / std::sqrt(log_e * log_e + pi * pi);
      CHECK(damped.dampingRatio() == Approx(zeta).epsilon(1e-14));
      const double gamma = 2 * zeta * std::sqrt(pair.mass * k_t);
      CHECK(damped.coefficient(pair) == Approx(gamma).epsilon(1e-14));
      double xi[3] = {1e-7, 0, 0}, f[3];
      const double v_t[3] = {0.2, 0, 0};
      damped.force(pair, 1e-6, f_n, normal_z, v_t, 0.0, xi, f);
      CHECK(f[0] == Approx(-k_t * 1e-7 - gamma * 0.2).epsilon(1e-12));
      // A mass m* hits the stuck spring at u0 and leaves it (xi back to 0) at -e_t u0:
      // velocity Verlet at 1/4000 of the period, the dashpot fed the half-step velocity.
      const double omega = std::sqrt(k_t / pair.mass), dt = 2 * pi / omega / 4000, u0 = 0.1;
      double x[3] = {0, 0, 0}, u = u0, a = 0;
      for (int s = 0; s < 8000; ++s) {
        const double u_half = u + 0.5 * dt * a;
        const double v[3] = {u_half, 0, 0}; // the mass's point moves at u relative to the wall
        damped.force(pair, 1e-6, f_n, normal_z, v, dt, x, f);
        a = f[0] / pair.mass; // f is the force on the moving body
        u = u_half + 0.5 * dt * a;
        if (x[0] <= 0 && u < 0) break;
      }
      CHECK(-u / u0 == Approx(e_t).epsilon(3e-3));
    }
  }

  SECTION("invalid parameters and the registry") {
    for (double r : {0.0, -1.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
      TangentialParameters bad = p;
      bad.stiffness_ratio = r;
      CHECK_FALSE(createTangentialContact("linear", bad, normal, "linear", &message));
      CHECK_THAT(message, Contains("k_t/k_n") && Contains(detail::showValue(r)));
    }
    TangentialParameters bad = p;
    bad.friction = -0.1;
    CHECK_FALSE(createTangentialContact("linear", bad, normal, "linear", &message));
    CHECK_THAT(message, Contains("friction"));
    bad = p;
    bad.restitution = 0;
    CHECK_FALSE(createTangentialContact("linear", bad, normal, "linear", &message));
    CHECK_THAT(message, Contains("tangential damping"));

    CHECK(tangentialModelNames() == std::vector<std::string>{"mindlin", "mindlin_total", "mindlin_deresiewicz", "linear"});
    NormalContactInput hertz_input;
    hertz_input.normal = "hertz";
    hertz_input.damping = "tsuji";
    const NormalContact hertz = *createNormalContact(hertz_input, nullptr);
    CHECK_FALSE(createTangentialContact("linear", p, hertz, "hertz", &message));
    CHECK_THAT(message, Contains("'linear' needs") && Contains("use tangential: mindlin"));
    CHECK_FALSE(createTangentialContact("mindlin", p, normal, "linear", &message));
    CHECK_THAT(message, Contains("'mindlin' needs") && Contains("use tangential: linear"));
    CHECK_FALSE(createTangentialContact("hooke", p, normal, "linear", &message));
    CHECK_THAT(message, Contains("mindlin, mindlin_total, mindlin_deresiewicz, linear"));
    CHECK(createTangentialContact("mindlin", p, hertz, "hertz", &message));
  }
}
