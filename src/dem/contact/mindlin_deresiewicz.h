#pragma once
// The Mindlin–Deresiewicz tangential contact with micro-slip, by the method of
// dimensionality reduction (MDR; Popov & Heß 2015, Method of Dimensionality Reduction in
// Contact Mechanics and Friction, Springer, ch. 3 and 5; Jäger 1994, Appl. Mech. Rev.
// 47:35). The Hertz contact of radius a = sqrt(R* δ) maps exactly onto a row of independent
// springs on |r| < a, with per unit length the normal load and the tangential stiffness
//   p(r) = E* (δ - r²/R*)   [N/m],   q(r) = 4 G* u(r)   [N/m],
// u(r) the tangential displacement of the spring at r. Each spring enters at u = 0, moves
// with the contact, u ← u + v_t Δt, slips where it would exceed its own Coulomb limit,
// |q| <= μ p, and drops its load when the contact shrinks past it. The sum
//   F_t = -2 ∫_0^a q(r) dr
// is then Mindlin's k_t = 8 G* a for a contact that sticks, Cattaneo–Mindlin's partial slip
// under a growing force, and Mindlin & Deresiewicz's (1953, J. Appl. Mech. 20:327) loading
// and unloading histories, with the energy that micro-slip dissipates: the assumptions of
// Maw, Barber & Fawcett's (1976, Wear 38:101; 1981) oblique impacts and of the FEM curves
// of Chung & Ooi (2011). It matches them in the sticking regime where the lumped springs
// (mindlin, mindlin_total) do not (tests/regression/dem_chung_ooi.py).
//
// Discretisation: N springs ("slots", -dem_tangential_slots) of width A/N on [0, A], A the
// contact radius at first touch; when a exceeds A the grid doubles (pairs of slots merged,
// the outer half empty). The midpoint of a slot's part inside the contact gives its limit;
// the total is also capped at μ F_n. Damped normal laws (Tsuji) scale p by F_n/F_n,elastic.
// A slot the contact grows into holds the mean displacement of its part inside (the springs
// that enter start at zero). No tangential dashpot: micro-slip is the damping. History: A,
// the last contact radius and the N displacements, 3N + 2 reals.
#include "dem/contact/tangential.h"

namespace tsunagi::dem {

struct MindlinDeresiewicz {
  static constexpr double normal_exponent = 1.5;
  static constexpr int fixed_state = 0; // sized at run time (the scalar contact loop)
  static constexpr int max_slots = 32;
  int stateSize() const { return 3 * slots_ + 2; }
  int slots() const { return slots_; }
  static ModelOptions<TangentialParameters> options() {
    return frictionOptions() +
           ModelOptions<TangentialParameters>{
               {"-dem_tangential_slots", &TangentialParameters::slots, "",
                "springs across the contact radius of -dem_contact_tangential mindlin_deresiewicz (even; the error "
                "falls as 1/slots: with 8 Chung & Ooi's tests 5 and 6 are within 0.03 of the converged rebound, with "
                "16 within 0.015)",
                Bound::closed(2, max_slots)}};
  }
  double stepSpeedup() const { return 1.0; } // as MindlinCoulombDamped

  static std::optional<MindlinDeresiewicz> create(const TangentialParameters &p, std::string *message) {
    auto fail = [&](const std::string &text) -> std::optional<MindlinDeresiewicz> {
      if (message) *message = text;
      return std::nullopt;
    };
    if (!MindlinCoulomb::create(p.friction, message)) return std::nullopt;
    if (p.restitution != 1.0)
      return fail("-dem_tangential_restitution " + detail::showValue(p.restitution) +
                  ": mindlin_deresiewicz has no tangential dashpot (its micro-slip is the tangential damping); "
                  "drop the option, or use -dem_contact_tangential mindlin for a dashpot");
    if (!(p.slots >= 2 && p.slots <= max_slots && p.slots % 2 == 0))
      return fail("the number of slots " + std::to_string(p.slots) + " must be even, in [2, " +
                  std::to_string(max_slots) + "]");
    return MindlinDeresiewicz(p.friction, p.slots);
  }
  double friction() const { return mu_; }

  // Advances the contact's `state` (A, the last contact radius, then the slots'
  // displacements; zero at first touch) by `v_t` (velocity of the other body's contact point
  // relative to this one's, in the tangent plane) over `dt`, and returns in `f` the
  // tangential force on the OTHER body (the first gets -f), and whether the whole contact
  // slides.
  bool force(const ContactPair &pair, double overlap, double normal_force, const double normal[3],
             const double v_t[3], double dt, double state[], double f[3]) const {
    f[0] = f[1] = f[2] = 0;
    if (!(overlap > 0)) return false;
    const double a = std::sqrt(pair.radius * overlap);
    double *u = state + 2;
    grow(a, state);
    const double width = state[0] / slots_, a_old = state[1];
    state[1] = a;
    // μ p(r) / (4 G*) is the largest displacement a spring at r keeps: p scaled by F_n/F_el.
    const double elastic = 4.0 / 3.0 * pair.young * std::sqrt(pair.radius) * overlap * std::sqrt(overlap);
    const double limit_scale = mu_ * detail::positivePart(normal_force) / elastic * pair.young / (4.0 * pair.shear);
    bool all_slip = true;
    for (int j = 0; j < slots_; ++j) {
      double *uj = u + 3 * j;
      const double inside = insideWidth(a, j, width);
      if (inside <= 0) {
        uj[0] = uj[1] = uj[2] = 0;
        continue;
      }
      // The springs that entered since the last step start at zero: the slot holds the mean.
      const double before = insideWidth(a_old, j, width);
      const double entered = before < inside ? before / inside : 1.0;
      const double along = uj[0] * normal[0] + uj[1] * normal[1] + uj[2] * normal[2];
      double magnitude2 = 0;
      for (int c = 0; c < 3; ++c) {
        uj[c] = (uj[c] - along * normal[c]) * entered + v_t[c] * dt;
        magnitude2 += uj[c] * uj[c];
      }
      const double middle = j * width + 0.5 * inside;
      const double cap = limit_scale * detail::positivePart(overlap - middle * middle / pair.radius);
      const bool slips = magnitude2 > cap * cap;
      all_slip = all_slip && slips;
      const double scale = slips ? cap / std::sqrt(magnitude2) : 1.0;
      for (int c = 0; c < 3; ++c) {
        uj[c] *= scale;
        f[c] -= 8.0 * pair.shear * inside * uj[c];
      }
    }
    // The midpoint rule over-counts the parabola's load slightly: the total is capped too.
    const double total2 = f[0] * f[0] + f[1] * f[1] + f[2] * f[2];
    const double limit = mu_ * detail::positivePart(normal_force);
    if (total2 > limit * limit) {
      const double scale = limit / std::sqrt(total2);
      for (int k = 0; k < 3 * slots_; ++k) u[k] *= scale;
      for (int c = 0; c < 3; ++c) f[c] *= scale;
      return true;
    }
    return all_slip;
  }

private:
  MindlinDeresiewicz(double mu, int slots) : mu_(mu), slots_(slots) {}
  static double insideWidth(double a, int j, double width) { return std::min(std::max(a - j * width, 0.0), width); }
  // A set at first touch; doubled, slots merged pairwise (weighted by their parts inside the
  // last contact radius), while the contact outgrows it.
  void grow(double a, double state[]) const {
    double *u = state + 2;
    if (state[0] <= 0) state[0] = a;
    while (a > state[0]) {
      const double width = state[0] / slots_, a_old = state[1];
      for (int j = 0; j < slots_ / 2; ++j) {
        const double w0 = insideWidth(a_old, 2 * j, width), w1 = insideWidth(a_old, 2 * j + 1, width);
        const double sum = w0 + w1;
        for (int c = 0; c < 3; ++c)
          u[3 * j + c] = sum > 0 ? (w0 * u[6 * j + c] + w1 * u[6 * j + 3 + c]) / sum : 0.0;
      }
      for (int k = 3 * slots_ / 2; k < 3 * slots_; ++k) u[k] = 0;
      state[0] *= 2;
    }
  }
  double mu_;
  int slots_;
};

} // namespace tsunagi::dem
