// Liquid bridges between particles (-dem_cohesion liquid_bridge): the models are in
// contact/liquid_bridge.h; this is their life cycle in the contact loop.
//
// A bridge forms when two particles touch and there is liquid for it; it lives in the
// pair's contact history (one real, its volume, after the friction and rolling springs), so
// it migrates with the particle that keeps the pair's history and is checkpointed with it.
// While the pair is apart the history keeps the bridge and forgets the springs. The bridge
// breaks when the gap exceeds its rupture distance (or the pair leaves the lists' reach,
// which is at least the largest rupture distance) and its liquid goes back to the particles.
// Walls are dry: particles have no bridges with them.
//
// Liquid: with -dem_liquid_content every particle carries liquid (the scalar field
// "liquid_volume", m³). A new bridge takes φ (-dem_bridge_liquid_fraction) of both partners'
// liquid, a broken one gives its liquid back in proportion to the partners' solid volumes;
// what each particle gives or gets is added to its record in the force loop and returned
// from ghosts to owners with the forces, so Σ particles + Σ bridges is conserved to
// round-off, across ranks too. With -dem_bridge_volume every bridge holds that volume and
// the particles carry none.
#include "dem/dem_solver.h"

#include <algorithm>
#include <cmath>

namespace tsunagi::dem {

namespace {
void crossProduct(const double a[3], const double b[3], double c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
double norm(const double a[3]) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
} // namespace

PetscErrorCode DemSolver::readLiquidBridge(OptionRegistry &options, double attraction_scale) {
  PetscFunctionBeginUser;
  std::string law, liquid;
  PetscCall(options.getChoice("-dem_capillary", "rabinovich", {"rabinovich", "lambert"},
                              "capillary force of a liquid bridge (rabinovich: Rabinovich et al. 2005; lambert: "
                              "Lambert et al. 2008, the meniscus term only)",
                              &law));
  PetscReal gamma = 0.072, theta = 0;
  PetscCall(options.getReal("-dem_surface_tension", gamma, "N/m", "surface tension of the bridges' liquid (water: "
                            "0.072)", &gamma, Bound::leftOpen(0, 10)));
  PetscCall(options.getReal("-dem_contact_angle", theta, "degrees", "contact angle of the liquid on the particles",
                            &theta, {0.0, 180.0, false, true}));
  std::string message;
  // Coarse grains: the capillary force is of degree 1 in length, so γ l gives l² F_O (and a
  // bridge holds l³ the original's liquid, the rupture distance then l times it).
  const double l = coarse_grain_;
  std::optional<LiquidBridge> bridge = LiquidBridge::create(
      law == "lambert" ? CapillaryLaw::lambert : CapillaryLaw::rabinovich, gamma * l, theta, attraction_scale,
      &message);
  PetscCheck(bridge, comm_, PETSC_ERR_USER_INPUT, "-dem_cohesion liquid_bridge: %s", message.c_str());

  // Exactly one of the two is given; neither has a default (case.opts echoes the other as not set).
  PetscReal volume = 0, content = 0, fraction = 0.05;
  PetscBool volume_given = PETSC_FALSE, content_given = PETSC_FALSE;
  PetscCall(options.getOptionalReal("-dem_bridge_volume", "m^3",
                                    "liquid volume of every bridge (the particles then carry no liquid)", &volume,
                                    &volume_given, Bound::leftOpen(0, 1)));
  PetscCall(options.getOptionalReal("-dem_liquid_content", "",
                                    "initial liquid on every particle, volume per solid volume: the bridges take "
                                    "theirs from it",
                                    &content, &content_given, Bound::leftOpen(0, 100)));
  PetscCheck(volume_given != content_given || options.helpRequested(), comm_, PETSC_ERR_USER_INPUT,
             "-dem_cohesion liquid_bridge needs the bridges' liquid: give either -dem_bridge_volume (m^3 per "
             "bridge) or -dem_liquid_content (liquid volume per particle volume), %s",
             volume_given ? "not both" : "none is given");
  if (content_given || options.helpRequested())
    PetscCall(options.getReal("-dem_bridge_liquid_fraction", fraction, "",
                              "fraction of each partner's liquid a new bridge takes (LIGGGHTS-PFM: 0.05)", &fraction,
                              Bound::leftOpen(0, 0.5)));
  bridge_volume_.fixed_volume = volume_given ? volume * l * l * l : 0.0;
  bridge_volume_.fraction = fraction;
  liquid_content_ = content;

  PetscCall(options.getChoice("-dem_lubrication", "newtonian", {"none", "newtonian", "power_law"},
                              "viscous forces of the liquid in a bridge (Reynolds lubrication; power_law: "
                              "shear stress K |rate|^n)",
                              &liquid));
  if (liquid != "none" || options.helpRequested()) {
    const bool newtonian = liquid == "newtonian";
    PetscReal viscosity = 1e-3, flow_index = 1, ratio = 0.01;
    PetscBool shear = newtonian ? PETSC_TRUE : PETSC_FALSE, k_given = PETSC_FALSE, n_given = PETSC_FALSE;
    if (newtonian || options.helpRequested())
      PetscCall(options.getReal("-dem_liquid_viscosity", viscosity, "Pa s", "viscosity of the bridges' liquid "
                                "(water: 1e-3)", &viscosity, Bound::leftOpen(0, 1e3)));
    if (!newtonian) {
      PetscCall(options.getReal("-dem_liquid_consistency", viscosity, "Pa s^n",
                                "consistency K of a power-law liquid", &viscosity, Bound::leftOpen(0, 1e6), &k_given));
      PetscCall(options.getReal("-dem_liquid_flow_index", flow_index, "", "flow index n of a power-law liquid",
                                &flow_index, Bound::any(), &n_given));
      PetscCheck((k_given && n_given) || options.helpRequested(), comm_, PETSC_ERR_USER_INPUT,
                 "-dem_lubrication power_law needs the liquid's -dem_liquid_consistency K (Pa s^n) and "
                 "-dem_liquid_flow_index n");
    }
    PetscCall(options.getReal("-dem_lubrication_min_gap_ratio", ratio, "",
                              "smallest gap the lubrication forces see, s_min / R* (surface roughness; also their "
                              "value in contact)",
                              &ratio, {0.0, 1.0, true, true}));
    PetscCall(options.getBool("-dem_lubrication_shear", shear,
                              "tangential and rotational lubrication too (default for a Newtonian liquid; for a "
                              "power-law one a hypothesis, liquid_bridge.h, so asked for explicitly)",
                              &shear));
    // Coarse grains: F_N ∝ K R*^((n+3)/2) s^((1-3n)/2) is of degree 2 - n in length: K l^n
    // gives l² F_O. So does F_T ∝ K R* w^n s^(1-n); M_R ∝ K R*^(2+n) ω^n with ω ∝ 1/l gets l³.
    std::optional<Lubrication> lubrication =
        Lubrication::create(newtonian ? LubricationLiquid::newtonian : LubricationLiquid::power_law,
                            viscosity * std::pow(l, newtonian ? 1.0 : flow_index), flow_index, ratio,
                            shear == PETSC_TRUE, &message);
    PetscCheck(lubrication || options.helpRequested(), comm_, PETSC_ERR_USER_INPUT, "-dem_lubrication %s: %s",
               liquid.c_str(), message.c_str());
    if (lubrication && liquid != "none") lubrication_ = std::make_unique<Lubrication>(*lubrication);
  }
  bridge_ = std::make_unique<LiquidBridge>(*bridge);
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::setBridgeLimits(double r_min, double r_max) {
  PetscFunctionBeginUser;
  // The closed forms hold for pendular bridges; beyond V = 0.1 R³ (a half-filling angle of
  // about 29°, R = 2 R*) the bridges on one sphere merge into the funicular state.
  const double limit = LiquidBridge::kPendularVolume;
  if (!bridge_volume_.fromParticles()) {
    const double v = bridge_volume_.fixed_volume, ratio = v / (r_min * r_min * r_min);
    PetscCheck(ratio <= limit, comm_, PETSC_ERR_USER_INPUT,
               "-dem_bridge_volume %g m^3 cannot form a pendular bridge between the smallest particles (radius %g m): "
               "it is %.3g R^3, half-filling angle %.0f degrees; the capillary forms hold up to %g R^3 = %g m^3",
               v, r_min, ratio, LiquidBridge::fillingAngle(0.5 * r_min, v) * 180 / M_PI, limit,
               limit * r_min * r_min * r_min);
    cohesion_range_ = bridge_->ruptureDistance(v);
  } else {
    // The largest bridge of a pair at the initial content: the smallest with the largest
    // particle, against the pair's R = 2 R*.
    const double sphere = 4.0 / 3.0 * M_PI, phi = bridge_volume_.fraction, x = liquid_content_;
    const double v = phi * x * sphere * (r_min * r_min * r_min + r_max * r_max * r_max);
    const double r = 2 * r_min * r_max / (r_min + r_max), ratio = v / (r * r * r);
    PetscCheck(ratio <= limit, comm_, PETSC_ERR_USER_INPUT,
               "-dem_liquid_content %g with -dem_bridge_liquid_fraction %g makes bridges of %.3g R^3 (half-filling "
               "angle %.0f degrees) between particles of radius %g and %g m: beyond %g R^3 they are not pendular "
               "and the capillary forms do not hold; lower the content or the fraction",
               x, phi, ratio, LiquidBridge::fillingAngle(0.5 * r, v) * 180 / M_PI, r_min, r_max, limit);
    // No bridge holds more than the largest pair's share at that content, so that its
    // rupture distance stays within the lists' reach (mixing by rupture could otherwise
    // gather more liquid on one particle).
    bridge_volume_.cap = phi * x * sphere * 2 * r_max * r_max * r_max;
    cohesion_range_ = bridge_->ruptureDistance(bridge_volume_.cap);
  }
  PetscFunctionReturn(0);
}

double DemSolver::bridgeInContact(PetscInt i, PetscInt j, size_t q, const double normal[3], double overlap,
                                  double approach) {
  const PetscInt W = history_width_;
  double *state = pair_history_.touch(q, W);
  double &volume = state[bridge_offset_];
  const double r_i = hot_[kHot * i + kHotR], r_j = hot_[kHot * j + kHotR];
  if (!(volume > 0)) { // a new contact: its bridge forms if there is liquid
    double v = bridge_volume_.fixed_volume;
    if (bridge_volume_.fromParticles()) {
      const double l_i = ghosted_liquid_[(size_t)i], l_j = ghosted_liquid_[(size_t)j];
      v = bridge_volume_.volume(l_i, l_j);
      if (!(v > 0)) return 0.0; // both dry
      const double from_i = v * (l_i / (l_i + l_j));
      acc_[kAcc * i + kAccLiquid] -= from_i;
      acc_[kAcc * j + kAccLiquid] -= v - from_i;
    }
    volume = v;
  }
  const double r_eff = r_i * r_j / (r_i + r_j);
  double f = -bridge_->force(r_eff, 0.0, volume);
  if (lubrication_) {
    // In contact the liquid film is at its floor gap.
    const double s = lubrication_->effectiveGap(r_eff, 0.0);
    f += lubrication_->normalForce(r_eff, s, approach);
    if (lubrication_->shear()) lubricateShear(i, j, normal, overlap, r_eff, s);
  }
  return f;
}

bool DemSolver::bridgeAcrossGap(PetscInt i, PetscInt j, size_t q, const double normal[3], double overlap) {
  const PetscInt W = history_width_;
  if (!pair_history_.touching[q]) return false;
  double *state = &pair_history_.state[q * (size_t)W];
  const double volume = state[bridge_offset_], gap = -overlap;
  if (!(volume > 0)) return false;
  if (gap > bridge_->ruptureDistance(volume)) {
    ruptureBridge(i, j, q);
    return false;
  }
  std::fill_n(state, bridge_offset_, 0.0); // apart: the contact's springs are forgotten, the bridge stays
  const double *hi = &hot_[kHot * i], *hj = &hot_[kHot * j];
  const double r_eff = hi[kHotR] * hj[kHotR] / (hi[kHotR] + hj[kHotR]);
  double f = -bridge_->force(r_eff, gap, volume);
  if (lubrication_) {
    double approach = 0;
    for (int c = 0; c < 3; ++c) approach += (hi[kHotV + c] - hj[kHotV + c]) * normal[c];
    const double s = lubrication_->effectiveGap(r_eff, gap);
    f += lubrication_->normalForce(r_eff, s, approach);
    if (lubrication_->shear()) lubricateShear(i, j, normal, overlap, r_eff, s);
  }
  for (int c = 0; c < 3; ++c) {
    acc_[kAcc * i + kAccF + c] -= f * normal[c];
    acc_[kAcc * j + kAccF + c] += f * normal[c];
  }
  return true;
}

void DemSolver::ruptureBridge(PetscInt i, PetscInt j, size_t q) {
  const PetscInt W = history_width_;
  if (W == 0 || !pair_history_.touching[q]) return;
  double &volume = pair_history_.state[q * (size_t)W + (size_t)bridge_offset_];
  if (!(volume > 0)) return;
  if (liquid_field_ >= 0) { // the liquid back to both, in proportion to their solid volumes
    const double r_i = hot_[kHot * i + kHotR], r_j = hot_[kHot * j + kHotR];
    const double v_i = r_i * r_i * r_i, v_j = r_j * r_j * r_j;
    const double to_i = volume * (v_i / (v_i + v_j));
    acc_[kAcc * i + kAccLiquid] += to_i;
    acc_[kAcc * j + kAccLiquid] += volume - to_i;
  }
  volume = 0;
}

void DemSolver::lubricateShear(PetscInt i, PetscInt j, const double n[3], double overlap, double r_eff, double s) {
  const double *hi = &hot_[kHot * i], *hj = &hot_[kHot * j];
  // Levers from the centres to the middle of the gap (or of the overlap).
  const double l_i = hi[kHotR] - 0.5 * overlap, l_j = hj[kHotR] - 0.5 * overlap;
  double wi_x_n[3], wj_x_n[3], v_rel[3], sliding[3], rolling[3], f_j[3], n_x_f[3], along = 0, spin_along = 0;
  crossProduct(&hi[kHotW], n, wi_x_n);
  crossProduct(&hj[kHotW], n, wj_x_n);
  // Velocity of j's surface point relative to i's, its tangential part resisted.
  for (int c = 0; c < 3; ++c) {
    v_rel[c] = (hj[kHotV + c] - l_j * wj_x_n[c]) - (hi[kHotV + c] + l_i * wi_x_n[c]);
    along += v_rel[c] * n[c];
    spin_along += (hi[kHotW + c] - hj[kHotW + c]) * n[c];
  }
  // The rolling part of ω_i - ω_j is resisted (the twist about the normal is not).
  for (int c = 0; c < 3; ++c) {
    sliding[c] = v_rel[c] - along * n[c];
    rolling[c] = (hi[kHotW + c] - hj[kHotW + c]) - spin_along * n[c];
  }
  // The speeds matter to a power-law liquid's coefficients only.
  const double c_t = lubrication_->tangentialCoefficient(r_eff, s, norm(sliding));
  const double c_r = lubrication_->rotationalCoefficient(r_eff, s, norm(rolling));
  for (int c = 0; c < 3; ++c) f_j[c] = -c_t * sliding[c];
  crossProduct(n, f_j, n_x_f);
  for (int c = 0; c < 3; ++c) {
    // f_j acts on j at -l_j n, -f_j on i at +l_i n.
    acc_[kAcc * i + kAccF + c] -= f_j[c];
    acc_[kAcc * j + kAccF + c] += f_j[c];
    acc_[kAcc * i + kAccT + c] -= l_i * n_x_f[c] + c_r * rolling[c];
    acc_[kAcc * j + kAccT + c] += -l_j * n_x_f[c] + c_r * rolling[c];
  }
}

PetscErrorCode DemSolver::bridgeDiagnostics(DemDiagnostics *d) {
  PetscFunctionBeginUser;
  const PetscInt W = history_width_;
  double local[3] = {0, 0, 0}, total[3];
  // Each bridge once: in the history of the pair's keeper, on its rank.
  for (size_t q = 0; q < pair_history_.touching.size(); ++q) {
    const double v = pair_history_.state[q * (size_t)W + (size_t)bridge_offset_];
    if (pair_history_.touching[q] && v > 0) local[0] += 1, local[1] += v;
  }
  if (liquid_field_ >= 0)
    for (PetscInt p = 0; p < set_.local; ++p) local[2] += set_.scalars[(size_t)liquid_field_][(size_t)p];
  PetscCallMPI(MPI_Allreduce(local, total, 3, MPI_DOUBLE, MPI_SUM, comm_));
  d->bridges = (PetscInt)total[0];
  d->bridge_liquid = total[1];
  d->particle_liquid = total[2];
  PetscFunctionReturn(0);
}

} // namespace tsunagi::dem
