// The tangential contact law's options (-dem_contact_tangential and its parameters): the
// models are in contact/tangential.h and contact/linear_tangential.h, chosen by name through
// contact/registry.h.
#include "dem/dem_solver.h"

#include <cmath>

namespace tsunagi::dem {

PetscErrorCode DemSolver::readTangential(OptionRegistry &options, const std::string &normal,
                                         const NormalModelTraits &traits) {
  PetscFunctionBeginUser;
  std::vector<std::string> choices = {"none"};
  for (const std::string &name : tangentialModelNames()) choices.push_back(name);
  // The normal model's default (normal.h: a linear spring stays frictionless unless asked).
  std::string name;
  PetscCall(options.getChoice("-dem_contact_tangential", traits.default_tangential, choices,
                              "tangential contact law (friction): mindlin, Mindlin's stiffness k_t = 8 G* sqrt(R* "
                              "delta) in incremental form, dF = -k_t v_t dt, F scaled by k_t/k_t,old while the "
                              "overlap shrinks (Thornton et al. 2013), Coulomb limit (Hertz only; default with "
                              "Hertz); mindlin_total, the total spring F = -k_t xi (LIGGGHTS tangential history, "
                              "EDEM Hertz-Mindlin, LAMMPS mindlin; can return more energy than it took); "
                              "mindlin_deresiewicz, Mindlin-Deresiewicz micro-slip by dimensionality reduction "
                              "(-dem_tangential_slots springs per contact; matches elastic theory and FEM where "
                              "contacts stick; scalar contact loop, 3 x slots + 2 reals per contact); linear, a "
                              "spring k_t = -dem_tangential_stiffness_ratio x k_n with a Coulomb limit (linear "
                              "springs only; give it: with -dem_contact_normal linear the default is none); none, "
                              "frictionless",
                              &name));
  const bool help = options.helpRequested();
  if (name == "none" && !help) {
    // Friction asked for without a law: say what is missing, not just "unused option".
    std::vector<std::string> friction_options = {"-dem_wall_friction"};
    for (const std::string &model : tangentialModelNames())
      for (const ModelOption<TangentialParameters> &option : tangentialModelOptions(model))
        friction_options.push_back(option.name);
    for (const std::string &option : friction_options) {
      PetscBool given;
      PetscCall(PetscOptionsHasName(nullptr, nullptr, option.c_str(), &given));
      PetscCheck(!given, comm_, PETSC_ERR_USER_INPUT,
                 "%s is given, but the contacts have no tangential law (-dem_contact_tangential none%s): add "
                 "-dem_contact_tangential %s",
                 option.c_str(),
                 traits.default_tangential == "none" ? (", the default with -dem_contact_normal " + normal).c_str() : "",
                 traits.first_tangential.c_str());
    }
    PetscFunctionReturn(0);
  }
  // The chosen model's options (every model's with -help).
  TangentialParameters parameters;
  for (const std::string &model : tangentialModelNames())
    if (model == name || help) PetscCall(readModelOptions(options, tangentialModelOptions(model), &parameters));
  // Walls are often of another material than the particles (a glass or perspex front of a
  // pseudo-2D bed, a steel drum): their own Coulomb coefficient, the rest of the law the same.
  double wall_friction = parameters.friction;
  PetscCall(options.getReal("-dem_wall_friction", parameters.friction, "",
                            "Coulomb friction coefficient of particle-wall contacts (every wall: box faces, planes, "
                            "boxes, cylinders; default: -dem_friction)",
                            &wall_friction, Bound::closed(0, 1e4)));
  if (name == "none") PetscFunctionReturn(0); // -help only
  std::string message;
  std::optional<TangentialModel> model = createTangentialContact(name, parameters, *contact_, normal, &message);
  PetscCheck(model, comm_, PETSC_ERR_USER_INPUT, "-dem_contact_tangential %s: %s", name.c_str(), message.c_str());
  tangential_ = std::make_unique<TangentialModel>(*model);
  parameters.friction = wall_friction;
  model = createTangentialContact(name, parameters, *contact_, normal, &message);
  PetscCheck(model, comm_, PETSC_ERR_USER_INPUT, "-dem_wall_friction: %s", message.c_str());
  wall_tangential_ = std::make_unique<TangentialModel>(*model);
  tangential_speedup_ = tangentialStepSpeedup(*tangential_);
  PetscFunctionReturn(0);
}

} // namespace tsunagi::dem
