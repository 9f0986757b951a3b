// The cohesion and rolling-resistance options (-dem_cohesion, -dem_contact_rolling and their
// parameters): the models are in contact/cohesion.h and contact/rolling.h, chosen by name
// through contact/cohesion_registry.h and contact/rolling_registry.h; the liquid bridge, the
// other cohesion, in contact/liquid_bridge.h and dem_bridges.cpp.
#include "dem/dem_solver.h"

#include <algorithm>

namespace tsunagi::dem {

PetscErrorCode DemSolver::readCohesion(OptionRegistry &options, bool uniform_grain, std::string *name) {
  PetscFunctionBeginUser;
  std::vector<std::string> choices = {"none"};
  for (const std::string &model : cohesionModelNames()) choices.push_back(model);
  choices.push_back("liquid_bridge"); // not a pair attraction: bridges form, hold liquid and rupture
  std::string &cohesion = *name;
  PetscCall(options.getChoice("-dem_cohesion", "none", choices,
                              "cohesion (" + cohesionModelSummaries() +
                                  "; liquid_bridge: pendular bridges, capillary and viscous, formed on contact)",
                              &cohesion));
  PetscCheck(cohesion == "none" || uniform_grain, comm_, PETSC_ERR_SUP,
             "-dem_cohesion with species of different -dem_coarse_grain factors: the cohesion's similarity rule "
             "needs one l for all species");
  const bool help = options.helpRequested();
  if (cohesion == "none" && !help) PetscFunctionReturn(0);
  std::string scaling, message;
  PetscCall(options.getChoice("-dem_cohesion_scaling", "none", cohesionScalingNames(),
                              "rescaling of the attraction for -dem_stiffness_scale (dafm: F sqrt(s), linear "
                              "contacts; rps: F sqrt(s) linear, F s^(2/5) Hertz)",
                              &scaling));
  const double exponent =
      std::visit([](const auto &n) { return std::decay_t<decltype(n)>::exponent; }, contact_->normal);
  std::optional<double> factor = attractionScale(scaling, stiffness_scale_, exponent, &message);
  PetscCheck(factor, comm_, PETSC_ERR_USER_INPUT, "%s", message.c_str());
  // Friction and rolling resistance under a rescaled attraction F_R = λ F_O. In a resting
  // adhesive contact the repulsive force f balances the attraction (plus any load W), so a
  // Coulomb limit or rolling torque on f is λ times the original's: a softened cohesive
  // particle would slide and roll λ^-1 times more easily. "original" gives them
  // f + (F_O - F_R) = f + (1/λ - 1) F_R, which at rest is the original's W + F_O (the
  // rolling arrest of dem_cohesion.py: within 2 % of the original at E x 1e-2, where
  // "scaled", f alone, rolls 6 times as far). The RPS paper's own rule for rolling
  // resistance is not confirmed (docs/physics.md §2): the test decides here.
  if (*factor != 1.0 || help) {
    std::string rule;
    PetscCall(options.getChoice("-dem_cohesion_friction", "original", {"original", "scaled"},
                                "what friction and rolling resistance see of a rescaled attraction: the original "
                                "contact's normal force (original) or the repulsive force alone (scaled)",
                                &rule));
    if (rule == "original") friction_restore_ = 1.0 / *factor - 1.0;
  }
  // The chosen model's options (every model's with -help), then its cut-off, whose default
  // follows them; the liquid bridge's reach is its rupture distance instead.
  CohesionParameters parameters;
  parameters.attraction_scale = *factor;
  parameters.coarse_grain = coarse_grain_;
  for (const std::string &model : cohesionModelNames())
    if (model == cohesion || help) PetscCall(readModelOptions(options, cohesionModelOptions(model), &parameters));
  if (cohesion == "liquid_bridge" || help) PetscCall(readLiquidBridge(options, *factor));
  if (cohesion != "liquid_bridge") {
    parameters.range = cohesionDefaultRange(cohesion, parameters);
    PetscCall(readModelOptions(options, cohesionRangeOptions(), &parameters));
  }
  const std::vector<std::string> &models = cohesionModelNames();
  if (std::find(models.begin(), models.end(), cohesion) == models.end()) PetscFunctionReturn(0); // none, bridges
  std::optional<Cohesion> model = createCohesion(cohesion, parameters, &message);
  PetscCheck(model, comm_, PETSC_ERR_USER_INPUT, "-dem_cohesion %s: %s", cohesion.c_str(), message.c_str());
  cohesion_ = *model;
  cohesion_range_ = wall_cohesion_range_ = cohesion_->range();
  PetscFunctionReturn(0);
}

PetscErrorCode DemSolver::readRolling(OptionRegistry &options) {
  PetscFunctionBeginUser;
  std::vector<std::string> choices = {"none"};
  for (const std::string &model : rollingModelNames()) choices.push_back(model);
  std::string name;
  PetscCall(options.getChoice("-dem_contact_rolling", "none", choices,
                              "rolling resistance (" + rollingModelSummaries() + ")", &name));
  // The chosen model's options (every model's with -help).
  RollingParameters parameters;
  for (const std::string &model : rollingModelNames())
    if (model == name || options.helpRequested())
      PetscCall(readModelOptions(options, rollingModelOptions(model), &parameters));
  if (name == "none") PetscFunctionReturn(0);
  std::string message;
  std::optional<RollingModel> model = createRollingModel(name, parameters, &message);
  PetscCheck(model, comm_, PETSC_ERR_USER_INPUT, "-dem_contact_rolling %s: %s", name.c_str(), message.c_str());
  rolling_ = *model;
  PetscFunctionReturn(0);
}

} // namespace tsunagi::dem
