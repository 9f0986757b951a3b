// The rolling-resistance and cohesion registries (contact/rolling_registry.h,
// contact/cohesion_registry.h): the names users choose the models by, the message for an
// unknown one, the options each model declares (names, units, bounds, the defaults they
// start from), the history each keeps and how much it cuts the step, a bad parameter
// refused with its value, and the models built through the registry against their closed
// forms (the torque through visitRolling, the attraction with its rescaling and coarse-grain
// similarity rule).
#include "dem/contact/cohesion_registry.h"
#include "dem/contact/rolling_registry.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace tsunagi::dem;
using Catch::Matchers::Contains;

namespace {
template <class Parameters> std::vector<std::string> optionNames(const ModelOptions<Parameters> &options) {
  std::vector<std::string> names;
  for (const ModelOption<Parameters> &option : options) names.push_back(option.name);
  return names;
}

// A normal law of constant stiffness k_n (N/m): what the epsd spring reads of it.
struct ConstantStiffness {
  double k_n;
  double stiffness(const ContactPair &, double) const { return k_n; }
};
} // namespace

TEST_CASE("Rolling registry: names, options, history, refusals", "[unit][contact]") {
  CHECK(rollingModelNames() == std::vector<std::string>{"constant", "epsd"});
  CHECK(rollingModelSummaries() == "constant: directional torque mu_r R* F_n; epsd: elastic-plastic spring-dashpot");

  std::string message;
  RollingParameters p;
  CHECK_FALSE(createRollingModel("spin", p, &message));
  CHECK_THAT(message, Contains("unknown rolling resistance model 'spin'") && Contains("constant, epsd"));

  CHECK(optionNames(rollingModelOptions("constant")) == std::vector<std::string>{"-dem_rolling_friction"});
  const ModelOptions<RollingParameters> epsd_options = rollingModelOptions("epsd");
  REQUIRE(optionNames(epsd_options) == std::vector<std::string>{"-dem_rolling_friction", "-dem_rolling_damping"});
  CHECK(rollingModelOptions("spin").empty());
  for (const ModelOption<RollingParameters> &option : epsd_options) {
    INFO(option.name);
    CHECK(std::string(option.unit).empty()); // both dimensionless
    CHECK_FALSE(std::string(option.help).empty());
    CHECK(option.bound.lo == 0);
    CHECK(option.bound.hi == 10);
  }
  CHECK(std::get<double RollingParameters::*>(epsd_options[0].field) == &RollingParameters::friction);
  CHECK(std::get<double RollingParameters::*>(epsd_options[1].field) == &RollingParameters::damping_ratio);
  CHECK(p.friction == 0.05); // the defaults of -dem_rolling_friction and -dem_rolling_damping
  CHECK(p.damping_ratio == 0.3);

  p.friction = 0.8;
  const std::optional<RollingModel> constant = createRollingModel("constant", p, &message);
  const std::optional<RollingModel> epsd = createRollingModel("epsd", p, &message);
  REQUIRE(constant);
  REQUIRE(epsd);
  CHECK(std::holds_alternative<ConstantRollingResistance>(*constant));
  CHECK(std::holds_alternative<ElasticPlasticRolling>(*epsd));
  CHECK(rollingStateSize(*constant) == 0);
  CHECK(rollingStateSize(*epsd) == 3); // the spring torque M_k
  CHECK(rollingStepSpeedup(*constant) == 1.0);
  CHECK(rollingStepSpeedup(*epsd) == Approx(2.37 * 0.8).epsilon(1e-15));
  p.friction = 0.05;
  CHECK(rollingStepSpeedup(*createRollingModel("epsd", p, &message)) == 1.0);

  // A bad parameter comes back with its value and what it is.
  p.damping_ratio = -0.5;
  CHECK_FALSE(createRollingModel("epsd", p, &message));
  CHECK_THAT(message, Contains("eta_r") && Contains("-0.5"));
  CHECK(createRollingModel("constant", p, &message)); // constant reads no damping
  p.friction = std::nan("");
  CHECK_FALSE(createRollingModel("constant", p, &message));
  CHECK_THAT(message, Contains("mu_r") && Contains("nan"));
}

TEST_CASE("Rolling registry: the torque through visitRolling", "[unit][contact]") {
  // A sphere (m = 0.01 kg, R = 0.005 m) on a wall, F_n = 2 N, rolling at 3 rad/s about y.
  ContactPair pair;
  pair.radius = 0.005;
  const RollingBodies bodies{0.01, 0.005, 0.0, 0.0, true};
  const double normal[3] = {0, 0, 1}, omega[3] = {0, 3, 0}, dt = 1e-6, f_n = 2.0, mu_r = 0.1, eta_r = 0.3;
  const ConstantStiffness law{1e5};
  RollingParameters p;
  p.friction = mu_r;
  p.damping_ratio = eta_r;
  std::string message;
  double state[3] = {0, 0, 0}, m[3];

  // Constant: -mu_r R F_n along omega (the stopping torque I omega/dt, I = (2/5) m R^2, is larger).
  visitRolling(*createRollingModel("constant", p, &message), [&](const auto &model) {
    model.contactTorque(law, pair, 1e-5, f_n, bodies, normal, omega, dt, state, m);
  });
  CHECK(m[1] == Approx(-mu_r * 0.005 * f_n).epsilon(1e-14));
  CHECK(m[0] == 0);
  CHECK(m[2] == 0);
  CHECK(state[1] == 0); // no history

  // epsd, one step from rest: M_k = -k_r omega dt, k_r = 2.25 k_n mu_r^2 R^2, and the dashpot
  // -C_r omega, C_r = eta_r 2 sqrt(I_r k_r), I_r = (7/5) m R^2 about the contact point.
  visitRolling(*createRollingModel("epsd", p, &message), [&](const auto &model) {
    model.contactTorque(law, pair, 1e-5, f_n, bodies, normal, omega, dt, state, m);
  });
  const double k_r = 2.25 * 1e5 * mu_r * mu_r * 0.005 * 0.005, i_r = 1.4 * 0.01 * 0.005 * 0.005;
  CHECK(state[1] == Approx(-k_r * 3 * dt).epsilon(1e-14));
  CHECK(m[1] == Approx(-k_r * 3 * dt - eta_r * 2 * std::sqrt(i_r * k_r) * 3).epsilon(1e-14));
}

TEST_CASE("Cohesion registry: names, options, cut-off, refusals", "[unit][contact]") {
  CHECK(cohesionModelNames() == std::vector<std::string>{"constant", "vdw"});
  CHECK(cohesionModelSummaries() == "constant: a constant adhesion force, the setting of the dynamic adhesion force "
                                    "model; vdw: van der Waals, Hamaker A R*/(6 h^2)");

  std::string message;
  CohesionParameters p;
  CHECK_FALSE(createCohesion("glue", p, &message));
  CHECK_THAT(message, Contains("unknown cohesion model 'glue'") && Contains("constant, vdw"));
  CHECK(cohesionModelOptions("liquid_bridge").empty()); // bridges are not a pair attraction

  const ModelOptions<CohesionParameters> constant = cohesionModelOptions("constant");
  REQUIRE(optionNames(constant) == std::vector<std::string>{"-dem_adhesion_force"});
  CHECK(std::string(constant[0].unit) == "N");
  const ModelOptions<CohesionParameters> vdw = cohesionModelOptions("vdw");
  REQUIRE(optionNames(vdw) == std::vector<std::string>{"-dem_hamaker", "-dem_vdw_min_separation"});
  CHECK(std::string(vdw[0].unit) == "J");
  CHECK(std::string(vdw[1].unit) == "m");
  CHECK(vdw[1].bound.lo_open); // h_min > 0
  const ModelOptions<CohesionParameters> range = cohesionRangeOptions();
  REQUIRE(optionNames(range) == std::vector<std::string>{"-dem_adhesion_range"});
  CHECK(std::string(range[0].unit) == "m");
  for (const auto *list : {&constant, &vdw, &range})
    for (const ModelOption<CohesionParameters> &option : *list) CHECK_FALSE(std::string(option.help).empty());

  // The cut-off's default follows the model: 0 (contact only), 100 h_min for van der Waals.
  p.min_separation = 3e-10;
  CHECK(cohesionDefaultRange("constant", p) == 0.0);
  CHECK(cohesionDefaultRange("vdw", p) == Approx(3e-8).epsilon(1e-15));
  p.range = 7e-9;
  CHECK(cohesionDefaultRange("liquid_bridge", p) == 7e-9);

  // A cut-off within the minimum separation is refused, naming the option to change.
  p.hamaker = 1e-19;
  p.range = 2e-10;
  CHECK_FALSE(createCohesion("vdw", p, &message));
  CHECK_THAT(message, Contains("-dem_adhesion_range") && Contains("2e-10"));
  p.adhesion_force = -1e-3;
  CHECK_FALSE(createCohesion("constant", p, &message));
  CHECK_THAT(message, Contains("F_ad") && Contains("-0.001"));
}

TEST_CASE("Cohesion registry: rescaling and coarse-grain similarity", "[unit][contact]") {
  // lambda = 0.5 (-dem_cohesion_scaling), l = 2 (-dem_coarse_grain).
  CohesionParameters p;
  p.attraction_scale = 0.5;
  p.coarse_grain = 2;
  ContactPair pair;
  pair.radius = 1e-3;
  std::string message;

  // Constant: F_ad lambda l^2 out to the gap l s_c.
  p.adhesion_force = 1e-3;
  p.range = 1e-6;
  const std::optional<Cohesion> constant = createCohesion("constant", p, &message);
  REQUIRE(constant);
  CHECK(std::holds_alternative<ConstantAdhesion>(constant->model));
  CHECK(constant->range() == Approx(2e-6).epsilon(1e-15));
  CHECK(constant->force(pair, 1e-7) == Approx(1e-3 * 0.5 * 4).epsilon(1e-15));
  CHECK(constant->force(pair, -1.9e-6) == Approx(2e-3).epsilon(1e-15));
  CHECK(constant->force(pair, -2.1e-6) == 0.0);

  // van der Waals: A l^3 lambda R*/(6 h^2), h = max(gap, l h_min), out to l s_c.
  p.hamaker = 1e-19;
  p.min_separation = 4e-10;
  p.range = 4e-8;
  const std::optional<Cohesion> vdw = createCohesion("vdw", p, &message);
  REQUIRE(vdw);
  const double a = 1e-19 * 8 * 0.5;
  CHECK(vdw->range() == Approx(8e-8).epsilon(1e-15));
  CHECK(vdw->force(pair, 1e-7) == Approx(a * 1e-3 / (6 * 8e-10 * 8e-10)).epsilon(1e-14));
  CHECK(vdw->force(pair, -2e-8) == Approx(a * 1e-3 / (6 * 2e-8 * 2e-8)).epsilon(1e-14));
  CHECK(vdw->force(pair, -8.1e-8) == 0.0);
}
