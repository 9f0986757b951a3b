#pragma once
// Normal elastic contact laws F_n = κ δ^n.
//
// δ is the overlap (m; R1 + R2 - distance for two spheres, R - distance for a plane) and
// F_n the elastic normal force (N), repulsive positive. Each model gives
//   force(pair, δ)      F_n                                    N
//   stiffness(pair, δ)  dF_n/dδ, for time-step limits          N/m
//   energy(pair, δ)     ∫_0^δ F_n dδ', the elastic energy        J
//   kappa(pair)         κ, the constant the damping laws use   N/m^n
//   exponent            n, so a damping law can refuse a law it is not calibrated for
// The models are valid for δ >= 0 and return 0 for δ < 0 (no contact); they do not check
// their arguments (the pair and the parameters were validated when they were built).
// Parameters are validated once by create(), which returns no model and a message naming
// the value when a parameter is invalid.
//
// `adhesive` laws also pull, and hold a contact that has touched until the gap exceeds
// reach(pair); they give (the composition in registry.h uses these)
//   attraction(pair, δ)        the pulling part of F_n, >= 0                       N
//   reach(pair)                the gap at which a touched contact breaks, >= 0     m
//   contactOverlap(pair, δ)    a²/R* of their contact radius a: the overlap the
//                              damping, tangential and rolling laws see              m
//   frictionLoad(pair, δ, f)   the normal load of the Coulomb limit at force f      N
// and are valid for δ > -reach(pair) once touched.
#include "dem/contact/contact_pair.h"
#include "dem/contact/model_options.h"
#include "dem/contact/time_step.h"

#include <cmath>
#include <optional>
#include <string>

namespace tsunagi::dem {

// Parameters of the normal models; each model reads only its own (its options()). Every
// model also states:
//   material_stiffness  whether its stiffness comes from the materials (E*, R*) or is a
//                       parameter of the scene (then -dem_stiffness_scale and coarse
//                       graining scale the parameter, and species of different coarse-grain
//                       factors have no similarity rule);
//   default_tangential  the tangential law a scene gets without -dem_contact_tangential;
//   contactTime(pair, v) the duration of an undamped impact at closing speed v (s), for the
//                       DEM step.
struct NormalParameters {
  double stiffness = 1e4;   // k_n of "linear", N/m
  double adhesion_work = 0; // w of the adhesive laws, J/m^2 (0: not given)
};

namespace detail {
// The option of the adhesive laws' work of adhesion w (J/m²), and its check (w > 0: the
// default 0 means not given).
inline ModelOptions<NormalParameters> adhesionWorkOptions() {
  return {{"-dem_adhesion_work", &NormalParameters::adhesion_work, "J/m^2",
           "work of adhesion w of the adhesive contact laws (jkr, dmt; 2 gamma for like surfaces of surface "
           "energy gamma): pull-off force 3/2 pi w R* (jkr), 2 pi w R* (dmt)",
           Bound::closed(0, 1e3)}};
}
inline bool checkAdhesionWork(double w, const char *law, std::string *message) {
  if (w > 0 && std::isfinite(w)) return true;
  if (message)
    *message = std::string(law) + " contact: the work of adhesion -dem_adhesion_work = " + showValue(w) +
               " J/m^2 must be > 0 (give it; -dem_contact_normal hertz has no adhesion)";
  return false;
}
} // namespace detail

// Linear spring (Cundall & Strack 1979, Géotechnique 29:47):
//   F_n = k_n δ,   κ = k_n [N/m],   dF_n/dδ = k_n.
// k_n is a model parameter, not a material property; choose it from an allowed overlap,
// e.g. k_n ≈ m* v_max² / δ_max² for a largest impact speed v_max.
struct LinearNormal {
  static constexpr double exponent = 1.0;
  static constexpr bool material_stiffness = false;
  static constexpr bool adhesive = false;
  // Frictionless unless asked: the codes its users come from name the tangential law with
  // the normal one (LAMMPS gran/hooke/history), and the analytic tests of linear springs
  // (restitution, head-on impacts) are frictionless.
  static constexpr const char *default_tangential = "none";
  static ModelOptions<NormalParameters> options() {
    return {{"-dem_stiffness", &NormalParameters::stiffness, "N/m", "spring constant of the linear contact law",
             Bound::leftOpen(0, 1e12)}};
  }

  static std::optional<LinearNormal> create(const NormalParameters &parameters,
                                            std::string *message) {
    const double k = parameters.stiffness;
    if (!(k > 0) || !std::isfinite(k)) {
      if (message)
        *message =
            "linear normal stiffness k_n = " + detail::showValue(k) + " N/m must be > 0 and finite";
      return std::nullopt;
    }
    return LinearNormal(k);
  }

  double kappa(const ContactPair &) const { return k_n_; }
  double force(const ContactPair &, double overlap) const {
    return overlap < 0 ? 0.0 : k_n_ * overlap;
  }
  double stiffness(const ContactPair &, double) const { return k_n_; }
  double energy(const ContactPair &, double overlap) const {
    return overlap < 0 ? 0.0 : 0.5 * k_n_ * overlap * overlap;
  }
  double contactTime(const ContactPair &pair, double) const { return linearContactTime(pair, k_n_, 0.0); }

private:
  explicit LinearNormal(double k_n) : k_n_(k_n) {}
  double k_n_;
};

// Hertz (1882, J. reine angew. Math. 92:156) elastic contact of two spheres:
//   F_n = κ δ^{3/2},   κ = (4/3) E* sqrt(R*) [N/m^{3/2}],   dF_n/dδ = (3/2) κ sqrt(δ),
//   energy (2/5) κ δ^{5/2}
// with E* [Pa] and R* [m] the effective modulus and radius of the pair (contact_pair.h).
// No parameters: everything comes from the materials.
struct HertzNormal {
  static constexpr double exponent = 1.5;
  static constexpr bool material_stiffness = true;
  static constexpr bool adhesive = false;
  static constexpr const char *default_tangential = "mindlin";
  static ModelOptions<NormalParameters> options() { return {}; }

  static std::optional<HertzNormal> create(const NormalParameters &, std::string *) {
    return HertzNormal();
  }

  double kappa(const ContactPair &pair) const {
    return 4.0 / 3.0 * pair.young * std::sqrt(pair.radius);
  }
  double force(const ContactPair &pair, double overlap) const {
    return overlap < 0 ? 0.0 : kappa(pair) * overlap * std::sqrt(overlap);
  }
  double stiffness(const ContactPair &pair, double overlap) const {
    return overlap < 0 ? 0.0 : 1.5 * kappa(pair) * std::sqrt(overlap);
  }
  double energy(const ContactPair &pair, double overlap) const { return 0.4 * overlap * force(pair, overlap); }
  double contactTime(const ContactPair &pair, double impact_speed) const {
    return hertzContactTime(pair, impact_speed);
  }
};

} // namespace tsunagi::dem
