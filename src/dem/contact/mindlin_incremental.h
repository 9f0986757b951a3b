#pragma once
// Mindlin's tangential spring in incremental form with the unloading rescale of Thornton,
// Cummins & Cleary (2013, Powder Technol. 233:30, eq. 18), the default tangential law of
// Hertz contacts:
//   F ← P F                       (the stored force kept in the current tangent plane)
//   F ← F sqrt(δ/δ_old)           only while the overlap shrinks, δ < δ_old: k_t/k_t,old
//   F ← F - k_t v_t Δt,           k_t = 8 G* sqrt(R* δ)   [N/m]
//   F_t = F - γ_t v_t,            |F_t| <= μ F_n; where the trial force exceeds it the
//                                 contact slides, F_t is scaled to μ F_n and F = F_t
// (F_t the force on the other body, v_t the relative tangential velocity; γ_t the
// Hertz–Mindlin dashpot of MindlinCoulombDamped, tangential.h, none by default).
//
// Why this form (tests/regression/dem_chung_ooi.py measures it): Mindlin & Deresiewicz
// (1953, J. Appl. Mech. 20:327) give the tangential stiffness of a contact whose tractions
// stick as the INCREMENT dF = k_t dξ, so the first force ratio of an oblique impact is
// F_t/F_n = (4 G*/E*) v_t/v_n, as theirs; the total spring F = -k_t(δ) ξ of
// MindlinCoulombDamped gives 3/2 of it. While the contact shrinks, the rescale sheds the load
// of the ring that leaves as a uniform traction would (the exact no-slip rule sheds the
// ring's own displacement, mindlin_deresiewicz.h). Every step then takes energy out or keeps
// it: the total and the plain incremental springs both return more tangential energy than
// they took for 1.5 < 7 G*/E* < 1.8 (e_c = v_c'/v_c up to 1.04 without slip, alumina 1.014).
// LAMMPS (tangential mindlin_rescale/force), LIGGGHTS-PFM (incremental_history) and Kratos
// (DEM_D_Hertz_viscous_Coulomb) use this step. History: F (3 reals) and δ_old (1).
#include "dem/contact/tangential.h"

namespace tsunagi::dem {

struct MindlinIncremental {
  static constexpr double normal_exponent = 1.5; // Mindlin's k_t is the Hertz contact's
  static constexpr int fixed_state = 4;          // F, δ_old
  int stateSize() const { return fixed_state; }
  static ModelOptions<TangentialParameters> options() { return MindlinCoulombDamped::options(); }
  double stepSpeedup() const { return 1.0; } // as MindlinCoulombDamped

  static std::optional<MindlinIncremental> create(const TangentialParameters &parameters, std::string *message) {
    const std::optional<MindlinCoulombDamped> damped = MindlinCoulombDamped::create(parameters, message);
    if (!damped) return std::nullopt;
    return MindlinIncremental(*damped);
  }
  double friction() const { return damped_.friction(); }
  double restitution() const { return damped_.restitution(); }
  double beta() const { return damped_.beta(); }

  // Advances the contact's `state` (F, δ_old; zero at first touch) by `v_t` (velocity of the
  // other body's contact point relative to this one's, in the tangent plane) over `dt`, and
  // returns in `f` the tangential force on the OTHER body (the first gets -f), and whether
  // the contact slides.
  [[gnu::always_inline]] bool force(const ContactPair &pair, double overlap, double normal_force,
                                    const double normal[3], const double v_t[3], double dt, double state[],
                                    double f[3]) const {
    constexpr double sqrt_five_sixths = 0.91287092917527685576; // sqrt(5/6)
    const double root = std::sqrt(detail::positivePart(overlap));
    const double k_t = 8.0 * pair.shear * std::sqrt(pair.radius) * root;
    const double previous = state[3];
    // sqrt(δ/δ_old) while the contact shrinks (previous > 0 then); 1 while it grows.
    const double shrink = overlap < previous ? root / std::sqrt(previous > 0 ? previous : 1.0) : 1.0;
    const double along = state[0] * normal[0] + state[1] * normal[1] + state[2] * normal[2];
    const double beta = damped_.beta();
    const double gamma = -2.0 * sqrt_five_sixths * beta * std::sqrt(k_t * pair.mass);
    double magnitude2 = 0;
    for (int c = 0; c < 3; ++c) {
      state[c] = (state[c] - along * normal[c]) * shrink - k_t * v_t[c] * dt;
      f[c] = state[c] - gamma * v_t[c];
      magnitude2 += f[c] * f[c];
    }
    state[3] = overlap;
    const double limit = friction() * detail::positivePart(normal_force);
    const bool slides = magnitude2 > limit * limit;
    if (slides) {
      const double scale = limit / std::sqrt(magnitude2);
      for (int c = 0; c < 3; ++c) state[c] = f[c] *= scale; // the spring carries the sliding force
    }
    return slides;
  }

private:
  explicit MindlinIncremental(const MindlinCoulombDamped &damped) : damped_(damped) {}
  MindlinCoulombDamped damped_; // μ and the dashpot's β
};

} // namespace tsunagi::dem
