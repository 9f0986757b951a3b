// DemSolver::stableTimeStep: the particles' explicit step from the shortest contact time
// (with the rolling and tangential springs' speed-ups), the liquid bridges' lubrication and
// the contact conduction, and the refusal of overlaps that show a run has diverged.
#include "dem/dem_solver.h"

#include "dem/contact/time_step.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <variant>
#include <vector>

namespace tsunagi::dem {

PetscErrorCode DemSolver::stableTimeStep(PetscReal *dt, std::string *limit) {
  PetscFunctionBeginUser;
  if (frozen_) {
    PetscCall(frozenTimeStep(dt, limit));
    PetscFunctionReturn(0);
  }
  StepExtremes extremes;
  PetscCall(reduceStepExtremes(&extremes));
  if (overlapDiverged(extremes.deepest_overlap, dt, limit)) PetscFunctionReturn(0);
  // Closing speeds, at least -dem_impact_speed: a pair at twice the fastest particle's, a
  // particle and a wall at the fastest (plus the fastest point of a moving mesh).
  const double speed = std::max(impact_speed_, 2.0 * extremes.fastest);
  const double wall_speed = std::max(impact_speed_, extremes.fastest + meshes_.fastestPoint());
  const double contact_time = shortestContactTime(extremes, speed, wall_speed);
  if (!std::isfinite(contact_time) || hold_) {
    *dt = 1e300;
    *limit = hold_ ? "particles held (-dem_hold_particles)" : "no particles";
    limitByConduction(extremes.conduction_rate, dt, limit);
    PetscFunctionReturn(0);
  }
  limitByContactTime(contact_time, speed, dt, limit);
  if (lubrication_) limitByLubrication(extremes, speed, dt, limit);
  limitByConduction(extremes.conduction_rate, dt, limit);
  if (extremes.nan_seen) *dt = NAN;
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::reduceStepExtremes(StepExtremes *extremes) const {
  PetscFunctionBeginUser;
  // Per species the smallest radius and mass, and the fastest particle, a NaN velocity, the
  // fastest contact conduction and the deepest overlap: all as minima (of r, m, -|v|, -[NaN
  // seen], -Σ H / C, -overlap), so that one reduction serves them. It runs at every step, and
  // on several ranks each reduction is a synchronisation.
  const PetscInt S = moduli_.species;
  const size_t fastest = (size_t)(2 * S), nan_seen = fastest + 1, conduction = fastest + 2, deepest = fastest + 3;
  std::vector<double> local(deepest + 1, INFINITY), global(local.size());
  local[fastest] = 0;
  local[nan_seen] = 0;
  local[conduction] = -conduction_rate_;
  local[deepest] = -max_overlap_; // of the last force evaluation, / the smaller radius
  double fastest2 = 0; // the largest |v|², its root taken once
  for (PetscInt p = 0; p < set_.local; ++p) {
    const size_t s = (size_t)set_.species[p];
    local[2 * s] = std::min(local[2 * s], (double)set_.radius[p]);
    local[2 * s + 1] = std::min(local[2 * s + 1], (double)set_.mass[p]);
    double v2 = 0;
    for (int c = 0; c < 3; ++c) v2 += set_.velocity[3 * p + c] * set_.velocity[3 * p + c];
    if (std::isnan(v2)) local[nan_seen] = -1;
    else fastest2 = std::max(fastest2, v2);
  }
  local[fastest] = -std::sqrt(fastest2);
  PetscCallMPI(MPI_Allreduce(local.data(), global.data(), (int)local.size(), MPI_DOUBLE, MPI_MIN, comm_));
  extremes->radius.resize((size_t)S);
  extremes->mass.resize((size_t)S);
  for (size_t s = 0; s < (size_t)S; ++s) {
    extremes->radius[s] = global[2 * s];
    extremes->mass[s] = global[2 * s + 1];
  }
  extremes->fastest = -global[fastest];
  extremes->nan_seen = global[nan_seen] < 0;
  extremes->conduction_rate = -global[conduction];
  extremes->deepest_overlap = -global[deepest];
  PetscFunctionReturn(0);
}

bool DemSolver::overlapDiverged(double overlap_max, PetscReal *dt, std::string *limit) const {
  // An overlap of twice the smaller radius puts that sphere wholly inside the other (or
  // beyond a wall): soft spheres are passing through each other and the run has diverged,
  // whatever the step. (Overlaps of about one radius do occur in tests of extreme softness,
  // Hertz with RPS at 1e-4 of the modulus, dem_cohesion.py; the stability map counts half a
  // radius as blown up.)
  if (overlap_max > 2.0) {
    *dt = NAN;
    char text[320];
    std::snprintf(text, sizeof text,
                  "or stiffen the contacts: particles overlap by %.3g of the smaller radius, a sphere wholly inside "
                  "another or beyond a wall; raise -dem_young (-dem_stiffness for linear springs) or "
                  "-dem_stiffness_scale, or slow the impacts",
                  overlap_max);
    *limit = text;
    return true;
  }
  return false;
}

double DemSolver::shortestContactTime(const StepExtremes &extremes, double speed, double wall_speed) const {
  // The shortest contact: for each pair of species present, their smallest, lightest
  // particles against each other (closing at `speed`), and for each species its smallest,
  // lightest particle against a wall (closing at `wall_speed`). A rigid wall's contact is the
  // shorter one at equal speeds: m*²/(R* E*²) is half that of a pair. Infinite without
  // particles.
  const PetscInt S = moduli_.species;
  const bool has_walls = !planes_.empty() || !boxes_.empty() || !cylinders_.empty() || !spheres_.empty() ||
                         !meshes_.empty();
  auto duration = [&](const ContactPair &pair, double v) { return contact_->contactTime(pair, v); };
  double contact_time = INFINITY;
  for (PetscInt a = 0; a < S; ++a) {
    const double r_a = extremes.radius[(size_t)a], m_a = extremes.mass[(size_t)a];
    if (!std::isfinite(r_a)) continue; // no particle of this species
    for (PetscInt b = a; b < S; ++b) {
      const double r_b = extremes.radius[(size_t)b], m_b = extremes.mass[(size_t)b];
      if (!std::isfinite(r_b)) continue;
      ContactPair pair;
      pair.radius = r_a * r_b / (r_a + r_b);
      pair.mass = m_a * m_b / (m_a + m_b);
      pair.young = moduli_.young_pp[(size_t)(a * S + b)];
      pair.shear = moduli_.shear_pp[(size_t)(a * S + b)];
      contact_time = std::min(contact_time, duration(pair, speed));
    }
    if (has_walls) {
      ContactPair wall;
      wall.radius = r_a;
      wall.mass = m_a;
      wall.young = moduli_.young_pw[(size_t)a];
      wall.shear = moduli_.shear_pw[(size_t)a];
      contact_time = std::min(contact_time, duration(wall, wall_speed));
    }
  }
  return contact_time;
}

void DemSolver::limitByContactTime(double contact_time, double speed, PetscReal *dt, std::string *limit) const {
  // A rolling spring may spin a sphere faster than the normal contact oscillates (rolling.h).
  if (rolling_) contact_time /= rollingStepSpeedup(*rolling_);
  // A linear tangential spring stiffer than 2/7 k_n oscillates faster than the normal one:
  // its half period π sqrt(m_t/k_t) takes the contact time's place.
  contact_time /= tangential_speedup_;
  *dt = tsunagi::dem::stableTimeStep(contact_time, dt_fraction_);
  char text[320];
  std::snprintf(
      text, sizeof text,
      "contact-time limit (%g of the shortest contact time %.4g s, of the smallest, lightest particles at %g m/s%s; "
      "-dem_dt_fraction)",
      dt_fraction_, contact_time, speed, tangential_speedup_ > 1 ? ", the tangential spring's half period" : "");
  *limit = text;
}

void DemSolver::limitByLubrication(const StepExtremes &extremes, double speed, PetscReal *dt,
                                   std::string *limit) const {
  // The bridge's viscous force F_N = C_N v_n relaxes the approach speed in m*/C_N, shortest
  // at the floor gap s_min of the smallest pair; the explicit step resolves it as it
  // resolves a contact (π/ω there, π m*/C_N here, times -dem_dt_fraction).
  const PetscInt S = moduli_.species;
  double relaxation = INFINITY;
  for (PetscInt a = 0; a < S; ++a)
    for (PetscInt b = a; b < S; ++b) {
      const double r_a = extremes.radius[(size_t)a], m_a = extremes.mass[(size_t)a];
      const double r_b = extremes.radius[(size_t)b], m_b = extremes.mass[(size_t)b];
      if (!std::isfinite(r_a) || !std::isfinite(r_b)) continue;
      const double r_eff = r_a * r_b / (r_a + r_b), m_eff = m_a * m_b / (m_a + m_b);
      const double c_n = lubrication_->normalCoefficient(r_eff, lubrication_->effectiveGap(r_eff, 0.0), speed);
      relaxation = std::min(relaxation, m_eff / c_n);
    }
  const double lubrication_limit = dt_fraction_ * M_PI * relaxation;
  if (lubrication_limit < *dt) {
    *dt = lubrication_limit;
    char text[320];
    std::snprintf(text, sizeof text,
                  "lubrication limit (%g x pi m*/C_N = %.4g s: the viscous force of a liquid bridge at the minimum "
                  "gap %g R* of the smallest particles; -dem_dt_fraction, -dem_lubrication_min_gap_ratio)",
                  dt_fraction_, lubrication_limit, lubrication_->minGapRatio());
    *limit = text;
  }
}

void DemSolver::limitByConduction(double conduction_rate, PetscReal *dt, std::string *limit) const {
  // Explicit conduction: a particle's temperature relaxes towards its partners' at the rate
  // Σ H / C (W/K over J/K) of its contacts at the last step; forward Euler needs
  // Δt Σ H / C < 1 to keep it between them, kept with a factor 2.
  double conduction_limit = INFINITY;
  if (conduction_rate > 0) conduction_limit = 0.5 / conduction_rate;
  if (conduction_limit < *dt) {
    *dt = conduction_limit;
    char text[200];
    std::snprintf(text, sizeof text,
                  "contact-conduction limit 0.5 C/sum(H) = %.4g s of the most conductive particle (explicit in the "
                  "DEM step)",
                  conduction_limit);
    *limit = text;
  }
}
} // namespace tsunagi::dem
