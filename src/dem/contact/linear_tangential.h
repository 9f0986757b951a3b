#pragma once
// Linear tangential spring with a Coulomb limit for the linear normal spring (Cundall &
// Strack 1979, Géotechnique 29:47; LAMMPS gran/hooke/history, LIGGGHTS model hooke with
// tangential history, MFiX's linear spring-dashpot):
//   ξ ← ξ + v_t Δt   (the tangential spring, m, kept in the current tangent plane)
//   F_t = -k_t ξ - γ_t v_t,   k_t = r k_n   [N/m],   |F_t| <= μ F_n
// with r = -dem_tangential_stiffness_ratio. Where the trial force exceeds μ F_n the contact
// slides: F_t is scaled to μ F_n and the spring reset to carry all of it, ξ = -F_t/k_t
// (the total force capped, as MindlinCoulombDamped does; tangential.h, the same step).
//
// r = 2/7 by default: MFiX's default (KT_FAC = 2/7) and LAMMPS's when Kt is given as NULL,
// common in the literature since it makes the stuck contact point oscillate at the normal
// frequency: for solid spheres the contact point's tangential mass is (2/7) m*
// (1/m_t = Σ 1/m_i + R_i²/I_i = (7/2)/m*), so ω_t = sqrt(k_t/m_t) = sqrt(3.5 k_t/m*) =
// sqrt(3.5 r) ω_n, ω_n = sqrt(k_n/m*). LIGGGHTS' model hooke uses r = 1 (ktToKnUser off);
// r > 2/7 makes the tangential oscillation the faster one, and the DEM step is cut to
// resolve it (DemSolver::stableTimeStep). Without damping and without slip a sphere's oblique
// impact returns its contact point's tangential velocity times cos(π sqrt(3.5 r)), -1 at
// r = 2/7 (tests/regression/dem_linear_friction.py).
//
// Damping (e_t < 1, -dem_tangential_restitution): the linear dashpot of the normal law with
// k_t, γ_t = 2 ζ_t sqrt(m* k_t), ζ_t = -ln e_t / sqrt(π² + ln² e_t) (damping.h), so a mass
// m* on the stuck spring rebounds with e_t. With e_t = e and r = 1 this is LIGGGHTS'
// γ_t = γ_n (tangential_damping on); LAMMPS' default is γ_t = γ_n/2.
//
// k_n is the linear law's, after -dem_stiffness_scale and coarse graining (k l): k_t scales
// with it. History: the spring ξ, 3 reals, as the Mindlin spring's.
#include "dem/contact/contact_pair.h"
#include "dem/contact/damping.h"
#include "dem/contact/tangential.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

namespace tsunagi::dem {

struct LinearSpringCoulomb {
  static constexpr double normal_exponent = 1.0; // k_t is a ratio of the linear law's k_n
  static constexpr int fixed_state = 3;          // the spring ξ
  int stateSize() const { return fixed_state; }
  static ModelOptions<TangentialParameters> options() {
    return frictionOptions() + dashpotOptions() +
           ModelOptions<TangentialParameters>{
               {"-dem_tangential_stiffness_ratio", &TangentialParameters::stiffness_ratio, "",
                "k_t/k_n of -dem_contact_tangential linear (default 2/7, MFiX's and LAMMPS' for Kt NULL: the stuck "
                "contact point then oscillates at the normal frequency; LIGGGHTS' hooke uses 1). Above 2/7 the DEM "
                "step shrinks by sqrt(3.5 k_t/k_n)",
                Bound::leftOpen(0, 10)}};
  }
  // How much faster than the linear normal spring the stuck contact point oscillates, at
  // least 1: sqrt(k_t/m_t), m_t = (2/7) m* for solid spheres, is sqrt(3.5 k_t/k_n) times it.
  double stepSpeedup() const { return std::max(1.0, std::sqrt(3.5 * ratio_)); }

  static std::optional<LinearSpringCoulomb> create(const TangentialParameters &p, std::string *message) {
    auto fail = [&](const std::string &text) -> std::optional<LinearSpringCoulomb> {
      if (message) *message = text;
      return std::nullopt;
    };
    if (!(p.friction >= 0) || !std::isfinite(p.friction))
      return fail("friction coefficient mu = " + detail::showValue(p.friction) + " must be >= 0");
    if (!(p.stiffness_ratio > 0) || !std::isfinite(p.stiffness_ratio))
      return fail("tangential stiffness ratio k_t/k_n = " + detail::showValue(p.stiffness_ratio) +
                  " must be > 0 and finite");
    if (!(p.normal_stiffness > 0) || !std::isfinite(p.normal_stiffness))
      return fail("linear tangential spring: the normal stiffness k_n = " + detail::showValue(p.normal_stiffness) +
                  " N/m must be > 0 and finite");
    if (!detail::checkRestitution(p.restitution, "tangential damping", message)) return std::nullopt;
    const std::optional<LinearDashpot> dashpot = LinearDashpot::create(p.restitution, message);
    if (!dashpot) return std::nullopt;
    return LinearSpringCoulomb(p.friction, p.stiffness_ratio, p.stiffness_ratio * p.normal_stiffness,
                               p.restitution, dashpot->dampingRatio());
  }
  double friction() const { return mu_; }
  double stiffnessRatio() const { return ratio_; }
  double stiffness() const { return k_t_; } // k_t, N/m
  double restitution() const { return e_; }
  double dampingRatio() const { return zeta_; } // ζ_t
  // γ_t (N s/m) of a pair of reduced mass m*.
  double coefficient(const ContactPair &pair) const { return 2.0 * zeta_ * std::sqrt(pair.mass * k_t_); }

  // As MindlinCoulomb::force: advances the spring `xi` (3 reals, in/out) by `v_t` (velocity
  // of the other body's contact point relative to this one's, in the tangent plane) over
  // `dt`, and returns in `f` the tangential force on the OTHER body (the first gets -f), and
  // whether the contact slides. The overlap is not read (k_t is constant).
  [[gnu::always_inline]] bool force(const ContactPair &pair, double, double normal_force, const double normal[3],
                                    const double v_t[3], double dt, double xi[3], double f[3]) const {
    const bool damped = zeta_ > 0;
    const double gamma = damped ? coefficient(pair) : 0.0;
    return detail::coulombSpringStep(mu_, k_t_, damped, gamma, normal_force, normal, v_t, dt, xi, f);
  }

private:
  LinearSpringCoulomb(double mu, double ratio, double k_t, double e, double zeta)
      : mu_(mu), ratio_(ratio), k_t_(k_t), e_(e), zeta_(zeta) {}
  double mu_, ratio_, k_t_, e_, zeta_;
};

} // namespace tsunagi::dem
