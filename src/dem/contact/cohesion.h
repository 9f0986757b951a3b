#pragma once
// Cohesion sub-models: attractive normal forces added to the contact's repulsive one, and
// the rescaling of an attraction when the contact stiffness is reduced.
//
// Sign convention as normal.h: forces along the normal, repulsive positive; an attraction
// is returned as its magnitude and subtracted by the contact loop.
//
// Constant adhesion (the adhesion of the dynamic adhesion force model, Kobayashi, Tanaka,
// Shimada & Kawaguchi 2013, Powder Technol. 248:143):
//   F_c = F_ad   while the surface gap s = -δ is below the cut-off s_c (δ > -s_c),   0 beyond,
// with F_ad [N] a parameter (e.g. the van der Waals force at contact A R*/(6 h_min²)) and
// s_c >= 0 [m] the cut-off (0: in contact only). A pair leaving contact at speed v_out
// then escapes only if m* v_out²/2 > F_ad s_c.
// With a linear spring k, a linear dashpot of restitution e and this force, the motion in
// contact is a damped oscillation about δ0 = F_ad/k: a pair approaching at v rebounds only
// if the overlap comes back to 0. Successive extrema of δ - δ0 shrink by exactly e, so the
// critical sticking velocity solves e x_max(v_c) = δ0, x_max the first maximum of δ - δ0
// (tests/regression/dem_cohesion.py evaluates this closed form; the runs agree to 0.3 %).
// It scales as v_c ∝ F_ad/sqrt(m* k); the estimate F_ad sqrt(1 - e²)/(e sqrt(m* k)) of
// docs/physics.md §1 is 41 % low at e = 0.5.
//
// Stiffness scaling. A reduced stiffness k_R = s k_O (linear) or E_R = s E_O (Hertz)
// lengthens the contact and the DEM step, but v_c ∝ F_ad/sqrt(m* k) grows as s^{-1/2}: soft
// particles stick too little. Rescaling the attraction restores it:
//   none  F_R = F_O
//   dafm  F_R = F_O s^{1/2}      (Kobayashi et al. 2013: v_c unchanged; derived for the linear
//                                  spring, so refused with Hertz)
//   rps   F_R = F_O s^{1/2}      linear,   F_R = F_O s^{2/5}   Hertz
//         (reduced particle stiffness, Washino, Chan & Tanaka 2018, Powder Technol. 325:37:
//         the energy a pair must shed to separate, F^{5/3} K^{-2/3} for Hertz with
//         K = (4/3) E* sqrt(R*), kept unchanged; that the paper prints these exponents is
//         not confirmed, see docs/physics.md §2. With Tsuji damping the impact is
//         self-similar under this rule (overlaps and times scale as s^{-2/5}, speeds not),
//         so v_c is unchanged exactly: dem_cohesion.py measures 0.08 % at s = 1e-2, 1e-4.)
//
// Each model states what cohesion_registry.h needs to build it by name: its one-line summary,
// the options it reads (into CohesionParameters), the cut-off it takes unless
// -dem_adhesion_range is given (defaultRange()), and create() from the parameters, which
// applies the attraction's rescaling and its coarse-grain similarity rule and refuses invalid
// values with a message.
#include "dem/contact/contact_pair.h"
#include "dem/contact/model_options.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace tsunagi::dem {

// What the cohesion models read; each reads its own, and all the cut-off s_c.
struct CohesionParameters {
  double adhesion_force = 0;     // F_ad of "constant", N, at the original stiffness
  double hamaker = 0;            // A of "vdw", J
  double min_separation = 4e-10; // h_min of "vdw", m
  double range = 0;              // s_c, m (-dem_adhesion_range; its default is the model's defaultRange())
  double attraction_scale = 1;   // λ of -dem_cohesion_scaling (set by the solver, not an option)
  double coarse_grain = 1;       // l of -dem_coarse_grain (set by the solver, not an option)
};

// The cut-off every pair attraction reads, after its own options (its default follows them).
inline ModelOptions<CohesionParameters> cohesionRangeOptions() {
  return {{"-dem_adhesion_range", &CohesionParameters::range, "m",
           "surface gap up to which the attraction acts (constant: default 0, in contact only; vdw: the cut-off, "
           "default 100 h_min)",
           Bound::lengthOrZero()}};
}

struct ConstantAdhesion {
  static constexpr const char *summary = "a constant adhesion force, the setting of the dynamic adhesion force model";
  static ModelOptions<CohesionParameters> options() {
    return {{"-dem_adhesion_force", &CohesionParameters::adhesion_force, "N",
             "adhesion force F_ad of the particles at their original stiffness", Bound::closed(0, 1e3)}};
  }
  static double defaultRange(const CohesionParameters &) { return 0.0; } // in contact only
  // F_ad λ l² within l s_c (the coarse-grain rule of dem_input.cpp: F_ad goes as l²).
  static std::optional<ConstantAdhesion> create(const CohesionParameters &p, std::string *message) {
    const double l = p.coarse_grain;
    return create(p.adhesion_force * p.attraction_scale * l * l, p.range * l, message);
  }
  static std::optional<ConstantAdhesion> create(double force, double range, std::string *message) {
    if (!(force >= 0) || !std::isfinite(force)) {
      if (message) *message = "adhesion force F_ad = " + detail::showValue(force) + " N must be >= 0 and finite";
      return std::nullopt;
    }
    if (!(range >= 0) || !std::isfinite(range)) {
      if (message) *message = "adhesion cut-off s_c = " + detail::showValue(range) + " m must be >= 0 and finite";
      return std::nullopt;
    }
    return ConstantAdhesion(force, range);
  }
  // The attraction (N, >= 0) at overlap δ (m; a gap is δ < 0).
  double force(const ContactPair &, double overlap) const { return overlap > -range_ ? force_ : 0.0; }
  // s_c: the largest gap at which the attraction acts, m.
  double range() const { return range_; }

private:
  ConstantAdhesion(double force, double range) : force_(force), range_(range) {}
  double force_, range_;
};

// Van der Waals attraction of two spheres (Hamaker 1937, Physica 4:1058, in the close-approach
// limit h << R*, the form of Kobayashi et al. 2013 and of LIGGGHTS-PFM's cohesion models):
//   F_vdW = A R* / (6 h²),   h = max(s, h_min)   for gaps s = -δ below the cut-off s_c,
//   F_vdW = A R* / (6 h_min²)                      in contact (δ > 0), 0 beyond s_c,
// with A [J] the Hamaker constant, h_min [m] the minimum separation (about 0.4 nm: the
// interatomic distance at contact) and R* [m] the pair's effective radius (a plane: R* = R).
// `scale` multiplies the whole force (-dem_cohesion_scaling); its range is not rescaled.
struct VanDerWaals {
  static constexpr const char *summary = "van der Waals, Hamaker A R*/(6 h^2)";
  static ModelOptions<CohesionParameters> options() {
    return {{"-dem_hamaker", &CohesionParameters::hamaker, "J", "Hamaker constant A of the particles' material",
             Bound::closed(0, 1e-17)},
            {"-dem_vdw_min_separation", &CohesionParameters::min_separation, "m",
             "minimum separation h_min of the van der Waals force (its value in contact)", Bound::leftOpen(0, 1e-6)}};
  }
  static double defaultRange(const CohesionParameters &p) { return 100 * p.min_separation; }
  // A l³ λ, h_min l and s_c l (the coarse-grain rule of dem_input.cpp: A goes as l³).
  static std::optional<VanDerWaals> create(const CohesionParameters &p, std::string *message) {
    const double l = p.coarse_grain;
    return create(p.hamaker * l * l * l, p.min_separation * l, p.range * l, p.attraction_scale, message);
  }
  static std::optional<VanDerWaals> create(double hamaker, double min_separation, double range, double scale,
                                           std::string *message) {
    auto fail = [&](const std::string &text) {
      if (message) *message = text;
      return std::nullopt;
    };
    if (!(hamaker >= 0) || !std::isfinite(hamaker))
      return fail("Hamaker constant A = " + detail::showValue(hamaker) + " J must be >= 0 and finite");
    if (!(min_separation > 0) || !std::isfinite(min_separation))
      return fail("minimum separation h_min = " + detail::showValue(min_separation) + " m must be > 0 and finite");
    if (!(range > min_separation) || !std::isfinite(range))
      return fail("van der Waals cut-off s_c = " + detail::showValue(range) +
                  " m must be finite and above the minimum separation h_min = " + detail::showValue(min_separation) +
                  " m (-dem_adhesion_range)");
    return VanDerWaals(hamaker * scale, min_separation, range);
  }
  double force(const ContactPair &pair, double overlap) const {
    if (!(overlap > -range_)) return 0.0;
    const double h = std::max(-overlap, h_min_);
    return a_ * pair.radius / (6.0 * h * h);
  }
  double range() const { return range_; }

private:
  VanDerWaals(double scaled_hamaker, double h_min, double range) : a_(scaled_hamaker), h_min_(h_min), range_(range) {}
  double a_, h_min_, range_;
};

// The names of -dem_cohesion_scaling, in registration order.
inline const std::vector<std::string> &cohesionScalingNames() {
  static const std::vector<std::string> names = {"none", "dafm", "rps"};
  return names;
}

// The factor on an attraction for stiffness scale s = k_R/k_O (or E_R/E_O) in (0, 1] with
// the normal law of exponent `normal_exponent` (1 linear, 1.5 Hertz); no factor and a
// message if the scaling is unknown or does not fit the law.
inline std::optional<double> attractionScale(const std::string &scaling, double stiffness_scale,
                                             double normal_exponent, std::string *message) {
  if (!(stiffness_scale > 0 && stiffness_scale <= 1)) {
    if (message) *message = "stiffness scale " + detail::showValue(stiffness_scale) + " must be in (0, 1]";
    return std::nullopt;
  }
  const bool linear = normal_exponent == 1.0, hertz = normal_exponent == 1.5;
  if (scaling == "none") return 1.0;
  if (scaling == "dafm") {
    if (!linear) {
      if (message)
        *message = "-dem_cohesion_scaling dafm is derived for the linear spring (v_c ∝ F_ad/sqrt(m k)); with "
                   "-dem_contact_normal hertz use rps";
      return std::nullopt;
    }
    return std::sqrt(stiffness_scale);
  }
  if (scaling == "rps" && (linear || hertz)) return linear ? std::sqrt(stiffness_scale) : std::pow(stiffness_scale, 0.4);
  if (message)
    *message = scaling == "rps" ? "-dem_cohesion_scaling rps has a rule for linear and Hertz contacts only"
                                : "unknown cohesion scaling '" + scaling + "' (none, dafm, rps)";
  return std::nullopt;
}

} // namespace tsunagi::dem
