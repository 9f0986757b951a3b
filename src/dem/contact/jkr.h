#pragma once
// JKR adhesive elastic contact (Johnson, Kendall & Roberts 1971, Proc. R. Soc. Lond. A
// 324:301), in the form of Johnson's Contact Mechanics (1985, §5.5) with E* and R*
// (contact_pair.h) and w the work of adhesion (J/m², 2γ for two like surfaces of energy γ):
//   δ(a) = a²/R* - sqrt(2π w a / E*)                   overlap at contact radius a
//   F(a) = 4 E* a³ / (3 R*) - sqrt(8π w E* a³)         normal force, repulsive positive
// The first term of F is Hertz's force at the radius a, the second the attraction. A pair
// snaps into contact when the surfaces meet (δ = 0, a = (2π w R*² / E*)^{1/3},
// F = -(8/9) F_c) and, once touched, holds across a gap until δ falls to
//   δ_c = -3 a_c²/R*,   a_c = (π w R*² / (8 E*))^{1/3},   F = -(5/9) F_c
// where dδ/da = 0 (the separation of a displacement-driven contact, as a DEM impact is).
// Under load the largest pull is the pull-off force F_c = (3/2) π w R*.
// Coulomb's limit takes the load F + 2 F_c (Thornton & Yin 1991, Powder Technol. 65:153),
// which stays positive while the contact holds; the tangential, damping and rolling laws
// see the overlap a²/R* of the Hertz contact of the same radius (Mindlin's k_t = 8 G* a).
// Energy lost per impact without damping: the work of separation from δ = 0 to δ_c, so a
// pair sticks below v_s = sqrt(2 W / m*) (Thornton & Ning 1998, Powder Technol. 99:154;
// tests/regression/dem_jkr.py).
#include "dem/contact/normal.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

namespace tsunagi::dem {

struct JkrNormal {
  static constexpr double exponent = 1.5; // Hertz's family: its damping and tangential laws
  static constexpr bool material_stiffness = true;
  static constexpr bool adhesive = true;
  static constexpr const char *default_tangential = "mindlin";
  static ModelOptions<NormalParameters> options() { return detail::adhesionWorkOptions(); }
  static std::optional<JkrNormal> create(const NormalParameters &parameters, std::string *message) {
    if (!detail::checkAdhesionWork(parameters.adhesion_work, "jkr", message)) return std::nullopt;
    return JkrNormal(parameters.adhesion_work);
  }

  // The contact radius a (m) at overlap δ >= δ_c: b = sqrt(a) is the larger real root of
  // b⁴ + p b + q = 0 with p = -k R*, q = -R* δ, k = sqrt(2π w/E*), by Ferrari's method: m
  // the positive root of the resolvent m³ + R* δ m - p²/8 = 0 (Cardano; its discriminant is
  // >= 0 for δ >= δ_c, 0 at δ_c, the quartic's double root), then
  // b = (s + sqrt(-2m - 2p/s))/2 with s = sqrt(2m). The forms chosen avoid cancellation:
  // under load m is small, from m = -Q/(u² + P/3 + P²/(9u²)) (u, -P/(3u) Cardano's terms).
  double contactRadius(const ContactPair &pair, double overlap) const {
    const double r = pair.radius, kr = std::sqrt(2 * M_PI * w_ / pair.young) * r;
    const double big_p = r * overlap, half_q = kr * kr / 16; // resolvent m³ + P m + Q, -Q/2
    const double disc = std::max(half_q * half_q + big_p * big_p * big_p / 27, 0.0);
    const double u = std::cbrt(half_q + std::sqrt(disc));
    const double m = big_p >= 0 ? 2 * half_q / (u * u + big_p / 3 + big_p * big_p / (9 * u * u)) : u - big_p / (3 * u);
    const double s = std::sqrt(2 * m);
    const double b = 0.5 * (s + std::sqrt(std::max(2 * kr / s - 2 * m, 0.0)));
    return b * b;
  }
  double kappa(const ContactPair &pair) const { return 4.0 / 3.0 * pair.young * std::sqrt(pair.radius); }
  double force(const ContactPair &pair, double overlap) const {
    const double a = contactRadius(pair, overlap);
    return 4 * pair.young * a * a * a / (3 * pair.radius) - pull(pair, a);
  }
  double attraction(const ContactPair &pair, double overlap) const { return pull(pair, contactRadius(pair, overlap)); }
  double reach(const ContactPair &pair) const {
    const double a_c = std::cbrt(M_PI * w_ * pair.radius * pair.radius / (8 * pair.young));
    return 3 * a_c * a_c / pair.radius;
  }
  double contactOverlap(const ContactPair &pair, double overlap) const {
    const double a = contactRadius(pair, overlap);
    return a * a / pair.radius;
  }
  double frictionLoad(const ContactPair &pair, double, double f) const { return f + 2 * pullOffForce(pair); }
  // F_c = (3/2) π w R*, N.
  double pullOffForce(const ContactPair &pair) const { return 1.5 * M_PI * w_ * pair.radius; }
  // 2 E* a, Hertz's dF/dδ at the same contact radius: the step's bound (JKR's own dF/dδ is
  // smaller, and infinite at δ_c where the contact breaks).
  double stiffness(const ContactPair &pair, double overlap) const {
    return 2 * pair.young * contactRadius(pair, overlap);
  }
  // ∫ F dδ from the snap-in at δ = 0, through a: U(a) - U(a_0) with
  // U(a) = 8 E* a⁵/(15 R*²) - (4/3) sqrt(2π w E*) a^{7/2}/R* + π w a².
  double energy(const ContactPair &pair, double overlap) const {
    auto u = [&](double a) {
      const double e = pair.young, r = pair.radius;
      return 8 * e * std::pow(a, 5) / (15 * r * r) - 4.0 / 3.0 * std::sqrt(2 * M_PI * w_ * e) * std::pow(a, 3.5) / r +
             M_PI * w_ * a * a;
    };
    return u(contactRadius(pair, overlap)) - u(contactRadius(pair, 0.0));
  }
  // Hertz's at the impact speed: the adhesion's pull lengthens the contact, so the step
  // this gives errs short.
  double contactTime(const ContactPair &pair, double impact_speed) const {
    return hertzContactTime(pair, impact_speed);
  }

private:
  explicit JkrNormal(double w) : w_(w) {}
  double pull(const ContactPair &pair, double a) const { return std::sqrt(8 * M_PI * w_ * pair.young * a * a * a); }
  double w_; // work of adhesion, J/m²
};

} // namespace tsunagi::dem
