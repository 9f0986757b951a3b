#pragma once
// DMT adhesive elastic contact (Derjaguin, Muller & Toporov 1975, J. Colloid Interface Sci.
// 53:314): Hertz's profile with a constant attraction from the surface forces outside the
// contact, for stiff, small spheres (Tabor's parameter below about 0.1), with E* and R*
// (contact_pair.h) and w the work of adhesion (J/m²):
//   F_n = (4/3) E* sqrt(R*) δ^{3/2} - 2π w R*     for δ > 0, 0 for δ <= 0,
// the pull-off force F_c = 2π w R*. The contact forms and breaks at δ = 0 (no reach, no
// hysteresis): without damping an impact returns all its energy, so DMT pairs stick only
// through the damping law. Coulomb's limit takes the load F + 2 F_c, as for jkr; the other
// laws see the overlap δ itself.
#include "dem/contact/normal.h"

#include <cmath>
#include <optional>
#include <string>

namespace tsunagi::dem {

struct DmtNormal {
  static constexpr double exponent = 1.5;
  static constexpr bool material_stiffness = true;
  static constexpr bool adhesive = true;
  static constexpr const char *default_tangential = "mindlin";
  static ModelOptions<NormalParameters> options() { return detail::adhesionWorkOptions(); }
  static std::optional<DmtNormal> create(const NormalParameters &parameters, std::string *message) {
    if (!detail::checkAdhesionWork(parameters.adhesion_work, "dmt", message)) return std::nullopt;
    return DmtNormal(parameters.adhesion_work);
  }

  double kappa(const ContactPair &pair) const { return hertz_.kappa(pair); }
  double force(const ContactPair &pair, double overlap) const {
    return overlap > 0 ? hertz_.force(pair, overlap) - pullOffForce(pair) : 0.0;
  }
  double attraction(const ContactPair &pair, double overlap) const { return overlap > 0 ? pullOffForce(pair) : 0.0; }
  double reach(const ContactPair &) const { return 0.0; }
  double contactOverlap(const ContactPair &, double overlap) const { return overlap; }
  double frictionLoad(const ContactPair &pair, double, double f) const { return f + 2 * pullOffForce(pair); }
  double pullOffForce(const ContactPair &pair) const { return 2 * M_PI * w_ * pair.radius; }
  double stiffness(const ContactPair &pair, double overlap) const { return hertz_.stiffness(pair, overlap); }
  double energy(const ContactPair &pair, double overlap) const {
    return overlap > 0 ? hertz_.energy(pair, overlap) - pullOffForce(pair) * overlap : 0.0;
  }
  double contactTime(const ContactPair &pair, double impact_speed) const {
    return hertz_.contactTime(pair, impact_speed);
  }

private:
  explicit DmtNormal(double w) : w_(w) {}
  HertzNormal hertz_;
  double w_; // work of adhesion, J/m²
};

} // namespace tsunagi::dem
