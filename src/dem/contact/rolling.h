#pragma once
// Rolling resistance, constant directional torque (model A of Ai, Chen, Rotter & Ooi 2011,
// Powder Technol. 206:269; Zhou et al. 1999):
//   M_r = -μ_r R* F_n ω_rel / |ω_rel|   [N m],  ω_rel = ω_1 - ω_2 the relative rolling rate,
// μ_r the (dimensionless) rolling friction coefficient, R* the effective radius, F_n >= 0
// the normal force. A constant torque reverses a slow rotation within one step and makes it
// chatter at rest; the torque is therefore limited to the one that would just stop ω_rel in
// this step, |M_r| <= I* |ω_rel| / Δt, I* the effective moment of inertia of the pair
// (Ai et al. 2011 discuss the same remedy). ElasticPlasticRolling below is their model C.
//
// Each model states what rolling_registry.h needs to build it by name: its one-line summary,
// the options it reads (into RollingParameters), create() from them, the reals of history
// it keeps per contact (stateSize()), how much it cuts the DEM step (stepSpeedup()), and
// contactTorque(), the one call the contact loop makes, with the same arguments for every
// model (each takes from them what it uses).
#include "dem/contact/contact_pair.h"
#include "dem/contact/model_options.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

namespace tsunagi::dem {

// What the rolling models read; each reads its own.
struct RollingParameters {
  double friction = 0.05;     // μ_r
  double damping_ratio = 0.3; // η_r of epsd
};

inline ModelOptions<RollingParameters> rollingFrictionOptions() {
  return {{"-dem_rolling_friction", &RollingParameters::friction, "", "rolling friction coefficient mu_r",
           Bound::closed(0, 10)}};
}

// The two bodies of a contact as the rolling models see them: body 1 the particle, body 2
// its partner or a wall (`wall`; then mass_2 and radius_2 are 0 and unused).
struct RollingBodies {
  double mass_1, radius_1, mass_2, radius_2;
  bool wall;
};

struct ConstantRollingResistance {
  static constexpr const char *summary = "directional torque mu_r R* F_n";
  static ModelOptions<RollingParameters> options() { return rollingFrictionOptions(); }
  static std::optional<ConstantRollingResistance> create(const RollingParameters &parameters,
                                                         std::string *message) {
    return create(parameters.friction, message);
  }
  int stateSize() const { return 0; }
  double stepSpeedup() const { return 1.0; }
  static std::optional<ConstantRollingResistance> create(double mu_r, std::string *message) {
    if (!(mu_r >= 0) || !std::isfinite(mu_r)) {
      if (message)
        *message = "rolling friction coefficient mu_r = " + detail::showValue(mu_r) + " must be >= 0 and finite";
      return std::nullopt;
    }
    return ConstantRollingResistance(mu_r);
  }
  // Torque on body 1 (body 2 gets the opposite) for relative rolling rate `omega_rel`.
  void torque(const ContactPair &pair, double normal_force, double inertia, const double omega_rel[3],
              double dt, double m[3]) const {
    const double rate = std::sqrt(omega_rel[0] * omega_rel[0] + omega_rel[1] * omega_rel[1] +
                                  omega_rel[2] * omega_rel[2]);
    if (rate == 0.0) {
      m[0] = m[1] = m[2] = 0.0;
      return;
    }
    double magnitude = mu_r_ * pair.radius * detail::positivePart(normal_force);
    // The smaller of the two (not std::fmin: GCC calls libm for it, in the contact loop);
    // both are finite and >= 0 here.
    if (dt > 0) {
      const double stopping = inertia * rate / dt;
      if (stopping < magnitude) magnitude = stopping;
    }
    for (int c = 0; c < 3; ++c) m[c] = -magnitude * omega_rel[c] / rate;
  }
  // torque() for the contact of `bodies` with normal force `normal_force` (N), the effective
  // moment of inertia about the centres I* = I_1 I_2 / (I_1 + I_2) (I_1 against a wall),
  // I = (2/5) m r². The normal law, overlap, normal and history are not used.
  template <class NormalLaw>
  void contactTorque(const NormalLaw &, const ContactPair &pair, double, double normal_force,
                     const RollingBodies &bodies, const double *, const double omega_rel[3], double dt, double *,
                     double m[3]) const {
    const double i_1 = 0.4 * bodies.mass_1 * bodies.radius_1 * bodies.radius_1;
    const double i_2 = bodies.wall ? 0.0 : 0.4 * bodies.mass_2 * bodies.radius_2 * bodies.radius_2;
    torque(pair, normal_force, bodies.wall ? i_1 : i_1 * i_2 / (i_1 + i_2), omega_rel, dt, m);
  }

private:
  explicit ConstantRollingResistance(double mu_r) : mu_r_(mu_r) {}
  double mu_r_;
};

// Rolling resistance, elastic-plastic spring-dashpot (EPSD; model C of Ai, Chen, Rotter &
// Ooi 2011, Powder Technol. 206:269; after Iwashita & Oda 1998, J. Eng. Mech. 124:285;
// Wensrich & Katterfeld 2012, Powder Technol. 217:409, for its behaviour in bulk). Where
// the constant torque (model A above) chatters at rest, the spring holds a static contact:
//   k_r = 2.25 k_n μ_r² R*²                        [N m/rad]  (Ai et al.)
//   M_k ← M_k - k_r Δθ_r,  Δθ_r = ω_r Δt,  |M_k| <= M_m = μ_r R* F_n  (spring, plastic cap)
//   M_d = -C_r ω_r,  C_r = η_r · 2 sqrt(I_r k_r)   while |M_k| < M_m,   M_d = 0 once |M_k| = M_m
//   M_r = M_k + M_d
// on body 1 (body 2 gets -M_r). ω_r is the rolling part of ω_rel = ω_1 - ω_2, its
// component in the tangent plane (the part about the normal is twisting, not rolling, and
// gets no torque here, as in LIGGGHTS' epsd model). k_n [N/m] is the normal stiffness:
// the spring constant of a linear law, for Hertz the tangent stiffness dF_n/dδ at the
// current overlap (NormalContact::stiffness; LIGGGHTS passes the secant F_n/δ, 2/3 of it).
// η_r [-] is the damping ratio of the rolling spring with the pair's rolling inertia
//   I_r = [1/(I_1 + m_1 r_1²) + 1/(I_2 + m_2 r_2²)]^{-1}   [kg m²]
// (each body's moment of inertia about the contact point; (7/5) m r² for a solid sphere,
// (7/5) m R² against a wall: rollingInertia() below). The dashpot acts only while the
// spring is elastic: at full mobilisation Ai et al. switch it off (their f = 0), since the
// plastic torque already dissipates and a dashpot on top would let |M_r| exceed μ_r R* F_n.
//
// M_k is contact history, 3 reals per contact, passed in/out as `spring` like ξ in
// MindlinCoulomb::force; start a contact with 0. It is kept in the current tangent plane:
// its normal component is removed before each update (the contact may have rolled).
// Incremental: when k_r changes with the overlap, only the increments see the new k_r.
// Time step: the rolling spring rocks the pair at sqrt(k_r/I_r) about the contact point,
// but a sphere whose centre is held spins about it (I = (2/5) m R²) at up to
// sqrt(k_r / (0.4 m R²)) = 2.37 μ_r sqrt(k_n/m): above the normal frequency for μ_r > 0.42.
struct ElasticPlasticRolling {
  static constexpr const char *summary = "elastic-plastic spring-dashpot";
  static ModelOptions<RollingParameters> options() {
    return rollingFrictionOptions() +
           ModelOptions<RollingParameters>{{"-dem_rolling_damping", &RollingParameters::damping_ratio, "",
                                            "damping ratio of the epsd rolling dashpot (0: none, 1: critical)",
                                            Bound::closed(0, 10)}};
  }
  static std::optional<ElasticPlasticRolling> create(const RollingParameters &parameters, std::string *message) {
    return create(parameters.friction, parameters.damping_ratio, message);
  }
  int stateSize() const { return 3; } // the spring torque M_k
  // The spring spins a sphere on a wall at 2.37 mu_r sqrt(k_n/m) (above): faster than the
  // normal contact oscillates when mu_r > 0.42, and the step is cut by as much.
  double stepSpeedup() const { return std::max(1.0, 2.37 * mu_r_); }
  static std::optional<ElasticPlasticRolling> create(double mu_r, double damping_ratio,
                                                     std::string *message) {
    if (!ConstantRollingResistance::create(mu_r, message)) // the same check of mu_r
      return std::nullopt;
    if (!(damping_ratio >= 0) || !std::isfinite(damping_ratio)) {
      if (message)
        *message = "rolling damping ratio eta_r = " + detail::showValue(damping_ratio) +
                   " must be >= 0 and finite (0: no damping, 1: critical)";
      return std::nullopt;
    }
    return ElasticPlasticRolling(mu_r, damping_ratio);
  }
  double rollingFriction() const { return mu_r_; }
  double dampingRatio() const { return eta_r_; }

  // k_r = 2.25 k_n μ_r² R*², N m/rad, for normal stiffness k_n (N/m).
  double stiffness(const ContactPair &pair, double normal_stiffness) const {
    return 2.25 * normal_stiffness * mu_r_ * mu_r_ * pair.radius * pair.radius;
  }
  // C_r = η_r 2 sqrt(I_r k_r), N m s/rad.
  double dampingCoefficient(const ContactPair &pair, double normal_stiffness,
                            double inertia) const {
    return eta_r_ * 2.0 * std::sqrt(inertia * stiffness(pair, normal_stiffness));
  }
  // I_r of two solid spheres (masses kg, radii m) and of a solid sphere on a wall, kg m².
  static double rollingInertia(double mass_1, double radius_1, double mass_2, double radius_2) {
    const double i_1 = 1.4 * mass_1 * radius_1 * radius_1, i_2 = 1.4 * mass_2 * radius_2 * radius_2;
    return i_1 * i_2 / (i_1 + i_2);
  }
  static double rollingInertia(double mass, double radius) { return 1.4 * mass * radius * radius; }

  // Updates the spring torque `spring` (M_k, 3 reals, in/out) by the relative rotation rate
  // `omega_rel` = ω_1 - ω_2 (rad/s) over `dt` and returns in `m` the torque on body 1 (N m).
  // `normal_stiffness` k_n (N/m), `normal_force` F_n (N; <= 0 gives no torque and clears
  // the spring), `inertia` I_r (kg m²), `normal` the unit contact normal.
  void torque(const ContactPair &pair, double normal_stiffness, double normal_force,
              double inertia, const double normal[3], const double omega_rel[3], double dt,
              double spring[3], double m[3]) const {
    const double twist = omega_rel[0] * normal[0] + omega_rel[1] * normal[1] + omega_rel[2] * normal[2];
    const double along = spring[0] * normal[0] + spring[1] * normal[1] + spring[2] * normal[2];
    const double k_r = stiffness(pair, normal_stiffness);
    double omega_r[3], magnitude2 = 0;
    for (int c = 0; c < 3; ++c) {
      omega_r[c] = omega_rel[c] - twist * normal[c];
      spring[c] -= along * normal[c] + k_r * omega_r[c] * dt;
      magnitude2 += spring[c] * spring[c];
    }
    const double limit = mu_r_ * pair.radius * detail::positivePart(normal_force);
    if (magnitude2 >= limit * limit) { // fully mobilised: plastic, no dashpot
      const double scale = magnitude2 > 0 ? limit / std::sqrt(magnitude2) : 0.0;
      for (int c = 0; c < 3; ++c) m[c] = spring[c] *= scale;
      return;
    }
    const double c_r = eta_r_ * 2.0 * std::sqrt(inertia * k_r);
    for (int c = 0; c < 3; ++c) m[c] = spring[c] - c_r * omega_r[c];
  }
  // torque() for the contact of `bodies` (its I_r by rollingInertia()) at overlap δ (m), with
  // k_n the normal law's stiffness dF_n/dδ there; `state` the spring M_k (stateSize() reals).
  template <class NormalLaw>
  void contactTorque(const NormalLaw &law, const ContactPair &pair, double overlap, double normal_force,
                     const RollingBodies &bodies, const double normal[3], const double omega_rel[3], double dt,
                     double *state, double m[3]) const {
    const double inertia = bodies.wall ? rollingInertia(bodies.mass_1, bodies.radius_1)
                                       : rollingInertia(bodies.mass_1, bodies.radius_1, bodies.mass_2, bodies.radius_2);
    torque(pair, law.stiffness(pair, overlap), normal_force, inertia, normal, omega_rel, dt, state, m);
  }

private:
  ElasticPlasticRolling(double mu_r, double eta_r) : mu_r_(mu_r), eta_r_(eta_r) {}
  double mu_r_;
  double eta_r_;
};

} // namespace tsunagi::dem
