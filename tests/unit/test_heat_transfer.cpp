// Heat-transfer laws (coupling/heat_transfer.h) against a recorded case and closed forms.
//
//   (a) Ranz–Marshall: the single hot particle of CFDEMcoupling-PFM's HeatTransferRanzMarshall
//       tutorial (validation/reference/ranz_marshall_single_particle.csv): Re, Pr, Nu, h and the
//       lumped time constant τ against the values its header lists, and its T(t) column
//       against the lumped solution with that τ;
//   (b) Gunn: the conduction limit Nu = 2 at ε = 1, Re = 0, and one value worked out by hand;
//   (c) Gunn at ε = 1 against Ranz–Marshall at Re = 100, Pr = 0.7: a band computed below;
//   (d) names: known names build their law, unknown ones are refused with the list;
//       RanzMarshall::create refuses coefficients outside [0.3, 1.8];
//   (e) the mass-transfer analogy: Sh(ε, Re, Sc) = Nu(ε, Re, Pr) at Sc = Pr.
// Each reference number is written out here, computed independently of heat_transfer.h.
#include "coupling/drying.h"
#include "coupling/heat_transfer.h"
#include "reference_data.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace tsunagi::coupling;
using Catch::Matchers::Contains;

using tsunagi::testing::relativeError;

TEST_CASE("Heat transfer: Ranz-Marshall single particle against the CFDEMcoupling case",
          "[unit][heat]") {
  // Inputs of the case (the file's header, from the tutorial's in.liggghts_run).
  const double d = 2 * 0.0018;               // m (rp = 0.0018)
  const double rho_g = 1.1854, mu_g = 1.85e-5; // kg/m³, Pa s
  const double k_g = 0.026, cp_g = 1007;     // W/(m K), J/(kg K)
  const double u = 6.0, eps = 0.997576;      // m/s, - (the tutorial's Re = ρ ε v d / μ)
  const double rho_p = 8850, cp_p = 55.0354860;
  const double t_gas = 298.15, t_particle0 = 373.15; // K

  // The listed values are printed to 6-7 significant digits: relative tolerance 2e-6 (Pr =
  // 0.71652 is 1.07e-6 from 0.716519231 by rounding, the largest of the five).
  const double re = reynolds(eps, d, u, rho_g, mu_g);
  const double pr = prandtl(cp_g, mu_g, k_g);
  const double nu = RanzMarshall{}.nusselt(eps, re, pr);
  const double h = heatTransferCoefficient(nu, k_g, d);
  // τ = m c_p / (h A) = (ρ_p π d³/6) c_p / (h π d²) = ρ_p c_p d / (6 h).
  const double tau = rho_p * cp_p * d / (6.0 * h);
  INFO("Re " << re << ", Pr " << pr << ", Nu " << nu << ", h " << h << ", tau " << tau);
  CHECK(relativeError(re, 1380.6797) < 2e-6);
  CHECK(relativeError(pr, 0.71652) < 2e-6);
  CHECK(relativeError(nu, 21.94988) < 2e-6);
  CHECK(relativeError(h, 158.5269) < 2e-6);
  CHECK(relativeError(tau, 1.84346) < 2e-6);
  // The registered law is the published one, and the visitor gives the struct's value.
  CHECK(nusselt(*createHeatTransferLaw("ranz_marshall", nullptr), eps, re, pr) == nu);

  // T(t) = T_g - (T_g - T_0) exp(-t/τ): the file gives T to 4 decimals, so each row is within
  // half a unit of the last digit (5e-5 K) of the curve; 6e-5 K allows for the rounding of τ.
  // For scale: Pr^0.33 instead of Pr^⅓ in Nu would move T(1 s) by 0.024 K.
  const tsunagi::testing::ReferenceTable table("ranz_marshall_single_particle.csv");
  CHECK(table.size() == 13);
  for (size_t row = 0; row < table.size(); ++row) {
    const double t = table.number(row, "t_s"), temperature = table.number(row, "T_particle_K");
    const double lumped = t_gas - (t_gas - t_particle0) * std::exp(-t / tau);
    INFO("t = " << t << " s: file " << temperature << " K, lumped " << lumped << " K");
    CHECK(std::abs(temperature - lumped) < 6e-5);
  }
}

TEST_CASE("Heat transfer: Gunn's conduction limit and a value worked by hand", "[unit][heat]") {
  // ε = 1, Re = 0: (7 - 10 + 5)(1 + 0) + (0.13)·0 = 2 exactly, Ranz–Marshall's constant.
  CHECK(Gunn{}.nusselt(1.0, 0.0, 0.7) == 2.0);
  CHECK(RanzMarshall{}.nusselt(1.0, 0.0, 0.7) == 2.0);
  // Finite at Re = 0 in a bed as well: ε = 0.4 gives 7 - 4 + 0.8 = 3.8.
  CHECK(Gunn{}.nusselt(0.4, 0.0, 0.7) == Approx(3.8).epsilon(1e-14));

  // ε = 0.5, Re = 100, Pr = 0.7 (python3, double precision):
  //   7 - 10·0.5 + 5·0.25      = 3.25
  //   1.33 - 2.4·0.5 + 1.2·0.25 = 0.43
  //   Pr^⅓ = 0.7^(1/3) = 0.887904001743,  Re^0.2 = 10^0.4 = 2.511886431510,
  //   Re^0.7 = 10^1.4 = 25.118864315096
  //   3.25 (1 + 0.7·2.511886431510·0.887904001743) = 3.25·2.561219810122 = 8.323964382897
  //   0.43·25.118864315096·0.887904001743 = 0.43·22.303140144603 = 9.590350262179
  //   Nu = 17.914314645076
  CHECK(relativeError(Gunn{}.nusselt(0.5, 100.0, 0.7), 17.914314645076) < 1e-12);
}

TEST_CASE("Heat transfer: Gunn at eps = 1 against Ranz-Marshall", "[unit][heat]") {
  // Both are 2 + (convective part)·Pr^⅓ at ε = 1. At Re = 100:
  //   Gunn: 2·0.7·10^0.4 + 0.13·10^1.4 = 3.516641 + 3.265452 = 6.782093
  //   Ranz–Marshall: 0.6·10 = 6
  // so Gunn - RM = 0.782093·0.887904 = 0.694424 on RM = 2 + 6·0.887904 = 7.327424:
  // Gunn lies 9.477 % above Ranz–Marshall (8.021848 vs 7.327424).
  // Band: 0.09477 ± 5e-4. Its half-width is below the shift that Pr^0.33 in only one of the
  // two laws would cause (Gunn with it: 0.09575; Ranz–Marshall with it: 0.09382), so the band
  // holds the two laws to the same exponent and to their coefficients.
  const double gunn = Gunn{}.nusselt(1.0, 100.0, 0.7);
  const double rm = RanzMarshall{}.nusselt(1.0, 100.0, 0.7);
  const double difference = gunn / rm - 1.0;
  INFO("Gunn " << gunn << ", Ranz-Marshall " << rm << ", relative difference " << difference);
  CHECK(difference > 0.09427);
  CHECK(difference < 0.09527);
  // Gunn at ε = 1 is the closed form of the header comment.
  const double pr3 = std::cbrt(0.7);
  CHECK(relativeError(gunn, 2.0 * (1.0 + 0.7 * std::pow(100.0, 0.2) * pr3) +
                                0.13 * std::pow(100.0, 0.7) * pr3) < 1e-12);
}

TEST_CASE("Heat transfer: laws chosen by name", "[unit][heat]") {
  const std::vector<std::string> expected = {"ranz_marshall", "gunn"};
  CHECK(heatTransferNames() == expected);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    std::string message;
    const std::optional<HeatTransferLaw> law = createHeatTransferLaw(expected[i], &message);
    REQUIRE(law);
    CHECK(law->index() == i);
    CHECK(message.empty());
  }
  // Registered with the published coefficient.
  const HeatTransferLaw rm = *createHeatTransferLaw("ranz_marshall", nullptr);
  CHECK(std::get<RanzMarshall>(rm).coefficient == 0.6);
  const HeatTransferLaw gunn = *createHeatTransferLaw("gunn", nullptr);
  // Not ==: the two calls are compiled apart, and the compiler may contract a * b + c into an
  // FMA in one and not the other (they differ in the last bit in the sanitizer build).
  CHECK(relativeError(nusselt(gunn, 0.6, 50.0, 0.8), Gunn{}.nusselt(0.6, 50.0, 0.8)) < 1e-14);

  std::string message;
  CHECK_FALSE(createHeatTransferLaw("whitaker", &message));
  CHECK_THAT(message, Contains("unknown heat-transfer law 'whitaker'"));
  for (const std::string &name : expected)
    CHECK_THAT(message, Contains(name));
  CHECK_FALSE(createHeatTransferLaw("", nullptr)); // no message asked for: no crash

  // The coefficient: [0.3, 1.8] accepted (ends included), 0.1, 2.0 and NaN refused.
  for (double c : {0.1, 2.0, std::nan("")}) {
    INFO("coefficient " << c);
    std::string refused;
    CHECK_FALSE(RanzMarshall::create(c, &refused));
    CHECK_THAT(refused, Contains("Ranz-Marshall coefficient"));
    CHECK_THAT(refused, Contains("[0.3, 1.8]"));
  }
  for (double c : {0.3, 0.6, 1.1, 1.8}) {
    INFO("coefficient " << c);
    std::string accepted;
    const auto law = RanzMarshall::create(c, &accepted);
    REQUIRE(law);
    CHECK(law->coefficient == c);
    CHECK(accepted.empty());
  }
  // Nu = 2 + 1.8·√100·1 = 20 with the packed-bed coefficient at Pr = 1.
  CHECK(RanzMarshall::create(1.8, nullptr)->nusselt(0.4, 100.0, 1.0) == Approx(20.0));
  CHECK_FALSE(RanzMarshall::create(2.0, nullptr)); // no message asked for: no crash
}

TEST_CASE("Heat transfer: Sherwood equals Nusselt at Sc = Pr", "[unit][heat]") {
  const RanzMarshall rm_packed = *RanzMarshall::create(1.1, nullptr);
  for (double eps : {0.4, 0.7, 1.0})
    for (double re : {0.0, 1.0, 100.0, 1e4})
      for (double x : {0.7, 1.0, 600.0}) { // Pr of a gas; Sc of water vapour in air ~0.6, of a liquid ~600
        INFO("eps " << eps << ", Re " << re << ", Sc = Pr = " << x);
        CHECK(RanzMarshall{}.sherwood(eps, re, x) == RanzMarshall{}.nusselt(eps, re, x));
        CHECK(rm_packed.sherwood(eps, re, x) == rm_packed.nusselt(eps, re, x));
        CHECK(Gunn{}.sherwood(eps, re, x) == Gunn{}.nusselt(eps, re, x));
        CHECK(std::isfinite(Gunn{}.nusselt(eps, re, x)));
      }
  // And it is a function of Sc: at Sc ≠ Pr it differs, as (Sc/Pr)^⅓ on the convective part.
  CHECK(RanzMarshall{}.sherwood(1.0, 100.0, 8.0) - 2.0 ==
        Approx(2.0 * (RanzMarshall{}.nusselt(1.0, 100.0, 1.0) - 2.0)).epsilon(1e-12));
}

TEST_CASE("Drying: water's saturation pressure against the steam tables; the drying curve", "[unit][heat]") {
  // IAPWS-95 saturation pressures (Wagner & Pruss 2002; the steam tables): 3169.9 Pa at 25 °C,
  // 19946 Pa at 60 °C, 101418 Pa at 100 °C. Antoine's two-constant fit stays within 0.5 %.
  CHECK(WaterVapour::saturationPressure(298.15) == Approx(3169.9).epsilon(0.005));
  CHECK(WaterVapour::saturationPressure(333.15) == Approx(19946.0).epsilon(0.005));
  CHECK(WaterVapour::saturationPressure(373.15) == Approx(101418.0).epsilon(0.005));
  // Y_s = 0.622 p_s / (p - 0.378 p_s): 0.0200 kg/kg at 25 °C and 1 atm (psychrometric chart:
  // 0.0201 kg per kg of dry air is a humidity ratio, Y/(1-Y) = 0.0204 here).
  const double y = WaterVapour::saturationMassFraction(298.15, 101325.0);
  CHECK(y / (1 - y) == Approx(0.0201).epsilon(0.02));
  CHECK(WaterVapour::saturationMassFraction(380.0, 101325.0) == 1.0); // boiling
  std::string message;
  const auto curve = DryingModel::create(0.1, 0.02, 2.45e6, 101325.0, &message);
  REQUIRE(curve);
  CHECK(curve->rateFraction(0.3) == 1.0);
  CHECK(curve->rateFraction(0.1) == 1.0);
  CHECK(curve->rateFraction(0.06) == Approx(0.5));
  CHECK(curve->rateFraction(0.01) == 0.0);
  CHECK_FALSE(DryingModel::create(0.05, 0.1, 2.45e6, 101325.0, &message));
  CHECK_THAT(message, Contains("critical"));
}
