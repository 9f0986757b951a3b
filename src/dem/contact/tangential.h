#pragma once
// Tangential contact force: an elastic spring with a Coulomb limit (Cundall & Strack 1979,
// Géotechnique 29:47), the spring stiffness of Mindlin (1949, J. Appl. Mech. 16:259) for
// two elastic spheres in no-slip contact:
//   k_t = 8 G* sqrt(R* δ)   [N/m],  G* the effective shear modulus (contact_pair.h),
//   ξ ← ξ + v_t Δt (the tangential spring, m, kept in the current tangent plane),
//   F_t = -k_t ξ, and where |F_t| > μ F_n the contact slides: F_t = -μ F_n ξ/|ξ| and ξ is
//   shortened to |ξ| = μ F_n / k_t.
// Without tangential damping (Chung & Ooi's benchmark values need none; MindlinCoulombDamped
// below adds the Hertz–Mindlin damping). The linear spring of the linear normal law, k_t a
// constant ratio of k_n, is linear_tangential.h, the same step. The spring ξ is contact
// history: it lives in per-particle slots (dem_solver.h) so that it migrates with
// the particle.
#include "dem/contact/contact_pair.h"
#include "dem/contact/damping.h" // detail::checkRestitution
#include "dem/contact/model_options.h"

#include <cmath>
#include <optional>
#include <string>

namespace tsunagi::dem {

// What the tangential models read (registry.h builds them by name); each reads its own.
struct TangentialParameters {
  double friction = 0.3;              // Coulomb coefficient μ
  double restitution = 1.0;           // e_t of the tangential dashpot in (0, 1] (1: none)
  double stiffness_ratio = 2.0 / 7.0; // k_t/k_n of "linear"
  double normal_stiffness = 0;        // k_n of the linear normal law, N/m (set by the registry)
  int slots = 8;                      // springs of mindlin_deresiewicz
};

// The options the tangential models share (each model lists those it reads).
inline ModelOptions<TangentialParameters> frictionOptions() {
  return {{"-dem_friction", &TangentialParameters::friction, "",
           "Coulomb friction coefficient of sliding contacts (real materials 0-2; up to 1e4 for a no-slip limit, "
           "e.g. 1000)",
           Bound::closed(0, 1e4)}};
}
inline ModelOptions<TangentialParameters> dashpotOptions() {
  return {{"-dem_tangential_restitution", &TangentialParameters::restitution, "",
           "restitution of the tangential dashpot (1: none). mindlin and mindlin_total: the Hertz-Mindlin dashpot "
           "(EDEM and LIGGGHTS switch it on with the normal e); linear: gamma_t = 2 zeta sqrt(m* k_t), zeta from e_t "
           "as the linear dashpot's; mindlin_deresiewicz has none (its micro-slip dissipates)",
           Bound::leftOpen(0, 1)}};
}

namespace detail {
// One step of a tangential spring k_t (N/m) with Coulomb limit and, if `damped`, a dashpot
// γ_t (N s/m): advances the spring `xi` by the relative tangential velocity `v_t` (velocity
// of the other body's contact point relative to this one's, in the tangent plane) over
// `dt`, and returns in `f` the tangential force on the OTHER body, and whether the contact
// slides (the Coulomb limit caps the force). The Mindlin and linear springs are this step.
[[gnu::always_inline]] inline bool coulombSpringStep(double mu, double k_t, bool damped, double gamma,
                                                     double normal_force, const double normal[3],
                                                     const double v_t[3], double dt, double xi[3], double f[3]) {
  // Keep the spring in the tangent plane of this step (the contact may have rolled).
  const double along = xi[0] * normal[0] + xi[1] * normal[1] + xi[2] * normal[2];
  for (int c = 0; c < 3; ++c) xi[c] += v_t[c] * dt - along * normal[c];
  double magnitude2 = 0;
  for (int c = 0; c < 3; ++c) {
    f[c] = -k_t * xi[c];
    if (damped) f[c] -= gamma * v_t[c];
    magnitude2 += f[c] * f[c];
  }
  const double limit = mu * detail::positivePart(normal_force);
  const bool slides = magnitude2 > limit * limit;
  if (slides) {
    const double scale = limit / std::sqrt(magnitude2);
    for (int c = 0; c < 3; ++c) {
      f[c] *= scale;
      // The spring slips back to the Coulomb limit: it carries the whole sliding force,
      // k_t |ξ| = μ F_n (undamped that is ξ·scale). k_t = 0 only at δ <= 0 (Mindlin), where
      // γ_t = 0 too and f = 0 cannot exceed the limit; guarded anyway.
      xi[c] = damped ? (k_t > 0 ? -f[c] / k_t : 0.0) : xi[c] * scale;
    }
  }
  return slides;
}

// One step of the Mindlin spring with Coulomb limit and an optional dashpot γ_t =
// -2 sqrt(5/6) β sqrt(k_t m*) (β = 0: none); MindlinCoulomb and MindlinCoulombDamped (below)
// both are this step (arguments as coulombSpringStep's).
[[gnu::always_inline]] inline bool mindlinCoulombStep(double mu, double beta, const ContactPair &pair, double overlap,
                                                      double normal_force, const double normal[3], const double v_t[3],
                                                      double dt, double xi[3], double f[3]) {
  constexpr double sqrt_five_sixths = 0.91287092917527685576; // sqrt(5/6)
  // sqrt(R* δ) as sqrt(R*) sqrt(δ): the roots the Hertz force has just taken.
  const double k_t = overlap > 0.0 ? 8.0 * pair.shear * std::sqrt(pair.radius) * std::sqrt(overlap) : 0.0;
  const bool damped = beta < 0;
  const double gamma = damped ? -2.0 * sqrt_five_sixths * beta * std::sqrt(k_t * pair.mass) : 0.0;
  return coulombSpringStep(mu, k_t, damped, gamma, normal_force, normal, v_t, dt, xi, f);
}
} // namespace detail

struct MindlinCoulomb {
  static std::optional<MindlinCoulomb> create(double friction, std::string *message) {
    if (!(friction >= 0) || !std::isfinite(friction)) {
      if (message) *message = "friction coefficient mu = " + detail::showValue(friction) + " must be >= 0";
      return std::nullopt;
    }
    return MindlinCoulomb(friction);
  }
  double friction() const { return mu_; }

  // Advances the spring `xi` by the relative tangential velocity `v_t` (velocity of the
  // other body's contact point relative to this one's, in the tangent plane) over `dt`,
  // and returns in `f` the tangential force on the OTHER body (the first gets -f), and
  // whether the contact slides.
  bool force(const ContactPair &pair, double overlap, double normal_force, const double normal[3],
             const double v_t[3], double dt, double xi[3], double f[3]) const {
    return detail::mindlinCoulombStep(mu_, 0.0, pair, overlap, normal_force, normal, v_t, dt, xi, f);
  }


private:
  explicit MindlinCoulomb(double mu) : mu_(mu) {}
  double mu_;
};

// MindlinCoulomb with the viscous tangential damping of the Hertz–Mindlin ("no slip") model
// as EDEM and LIGGGHTS (model hertz, tangential_damping on) use it, after Tsuji, Tanaka &
// Ishida (1992, Powder Technol. 71:239) and Mindlin & Deresiewicz (1953, J. Appl. Mech.
// 20:327):
//   F_t = -k_t ξ - γ_t v_t,   k_t = S_t = 8 G* sqrt(R* δ)                [N/m]
//   γ_t = -2 sqrt(5/6) β sqrt(S_t m*),   β = ln e / sqrt(ln² e + π²) <= 0  [N s/m]
// with e in (0, 1] a coefficient of restitution (EDEM and LIGGGHTS use the NORMAL one here,
// one β for both directions; pass the same e to reproduce them), m* the reduced mass and
// v_t the relative tangential velocity. For a contact that sticks, a body of mass m* on
// the tangential spring is a linear oscillator with damping ratio
//   ζ_t = γ_t / (2 sqrt(k_t m*)) = -sqrt(5/6) β,
// independent of the overlap, so each period the amplitude falls by exp(-2π ζ_t/sqrt(1-ζ_t²)).
// (With rotation a free sphere's tangential mass is (2/7) m* for a wall, and the realised
// damping of real impacts differs; the formula is the models', not a calibration.)
//
// Coulomb limit, our choice: the TOTAL force (spring + damping) is capped, |F_t| <= μ F_n.
// Where the trial force -k_t ξ - γ_t v_t exceeds μ F_n the contact slides: F_t is scaled to
// μ F_n along the trial force, and the spring is reset to carry all of it, ξ = -F_t / k_t,
// so k_t |ξ| = μ F_n. LIGGGHTS (tangential_model_history.h) differs: it tests only the
// spring, k_t |ξ| > μ F_n, drops the damping while sliding and adds it while sticking, so
// its total can exceed μ F_n by γ_t |v_t|; here it cannot.
// e = 1 (β = 0) is no damping: force() then does MindlinCoulomb::force's arithmetic, bit
// for bit (tests/unit/test_contact.cpp checks it). History: the same spring ξ, 3 reals.
struct MindlinCoulombDamped {
  // Mindlin's k_t is the Hertz contact's: it needs the Hertz normal law (registry.h checks).
  static constexpr double normal_exponent = 1.5;
  static constexpr int fixed_state = 3; // the spring ξ
  int stateSize() const { return fixed_state; }
  static ModelOptions<TangentialParameters> options() { return frictionOptions() + dashpotOptions(); }
  // The step is not cut for Mindlin's spring: sqrt(14 G*/E*) = 1.6-1.8 times the Hertz
  // spring's frequency at the same overlap, inside the contact-time fraction's margin.
  double stepSpeedup() const { return 1.0; }
  static std::optional<MindlinCoulombDamped> create(const TangentialParameters &parameters,
                                                    std::string *message) {
    return create(parameters.friction, parameters.restitution, message);
  }
  static std::optional<MindlinCoulombDamped> create(double friction, double restitution,
                                                    std::string *message) {
    if (!MindlinCoulomb::create(friction, message))
      return std::nullopt;
    if (!detail::checkRestitution(restitution, "tangential damping", message))
      return std::nullopt;
    const double pi = 3.14159265358979323846;
    const double log_e = std::log(restitution); // exactly 0 for e = 1
    return MindlinCoulombDamped(friction, restitution, log_e / std::sqrt(log_e * log_e + pi * pi));
  }
  double friction() const { return mu_; }
  double restitution() const { return e_; }
  double beta() const { return beta_; } // β <= 0
  // ζ_t = -sqrt(5/6) β, the damping ratio of the stuck contact with mass m*.
  double dampingRatio() const { return -sqrt_five_sixths * beta_; }
  // γ_t (N s/m) at overlap δ (m).
  double coefficient(const ContactPair &pair, double overlap) const {
    const double s_t = 8.0 * pair.shear * std::sqrt(pair.radius * detail::positivePart(overlap));
    return -2.0 * sqrt_five_sixths * beta_ * std::sqrt(s_t * pair.mass);
  }

  // As MindlinCoulomb::force: advances the spring `xi` (3 reals, in/out) by `v_t` (velocity
  // of the other body's contact point relative to this one's, in the tangent plane) over
  // `dt`, and returns in `f` the tangential force on the OTHER body (the first gets -f), and
  // whether the contact slides.
  [[gnu::always_inline]] bool force(const ContactPair &pair, double overlap, double normal_force,
                                    const double normal[3], const double v_t[3], double dt, double xi[3],
                                    double f[3]) const {
    return detail::mindlinCoulombStep(mu_, beta_, pair, overlap, normal_force, normal, v_t, dt, xi, f);
  }


private:
  static constexpr double sqrt_five_sixths = 0.91287092917527685576; // sqrt(5/6)
  MindlinCoulombDamped(double mu, double e, double beta) : mu_(mu), e_(e), beta_(beta) {}
  double mu_;
  double e_;
  double beta_;
};

} // namespace tsunagi::dem
