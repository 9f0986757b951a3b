// The tangential contact law's options (-dem_contact_tangential and its parameters): the
// models are in contact/tangential.h and contact/linear_tangential.h, chosen by name through
// contact/registry.h.
#include "dem/dem_solver.h"

#include <cmath>

namespace tsunagi::dem {

PetscErrorCode DemSolver::readTangential(OptionRegistry &options, const std::string &normal) {
  PetscFunctionBeginUser;
  std::vector<std::string> choices = {"none"};
  for (const std::string &name : tangentialModelNames()) choices.push_back(name);
  // A linear spring stays frictionless unless friction is asked for: the codes its users
  // come from name the tangential law with the normal one (LAMMPS gran/hooke/history,
  // LIGGGHTS model hooke tangential history), and the analytic tests of linear springs
  // (restitution, head-on impacts) are frictionless.
  std::string name;
  PetscCall(options.getChoice("-dem_contact_tangential", normal == "hertz" ? "mindlin" : "none", choices,
                              "tangential contact law (friction): mindlin, Mindlin's spring k_t = 8 G* sqrt(R* delta) "
                              "with a Coulomb limit (Hertz only; default with Hertz); linear, a spring k_t = "
                              "-dem_tangential_stiffness_ratio x k_n with a Coulomb limit (linear springs only; "
                              "give it: with -dem_contact_normal linear the default is none); none, frictionless",
                              &name));
  const bool help = options.helpRequested();
  if (name == "none" && !help) {
    // Friction asked for without a law: say what is missing, not just "unused option".
    for (const char *option :
         {"-dem_friction", "-dem_wall_friction", "-dem_tangential_restitution", "-dem_tangential_stiffness_ratio"}) {
      PetscBool given;
      PetscCall(PetscOptionsHasName(nullptr, nullptr, option, &given));
      PetscCheck(!given, comm_, PETSC_ERR_USER_INPUT,
                 "%s is given, but the contacts have no tangential law (-dem_contact_tangential none%s): add "
                 "-dem_contact_tangential %s",
                 option, normal == "linear" ? ", the default with -dem_contact_normal linear" : "",
                 normal == "linear" ? "linear" : "mindlin");
    }
    PetscFunctionReturn(0);
  }
  TangentialParameters parameters;
  PetscCall(options.getReal("-dem_friction", parameters.friction, "",
                            "Coulomb friction coefficient of sliding contacts (real materials 0-2; up to 1e4 for a "
                            "no-slip limit, e.g. 1000)",
                            &parameters.friction, Bound::closed(0, 1e4)));
  PetscCall(options.getReal("-dem_tangential_restitution", parameters.restitution, "",
                            "restitution of the tangential dashpot (1: none). mindlin: the Hertz-Mindlin dashpot "
                            "(EDEM and LIGGGHTS use the normal e); linear: gamma_t = 2 zeta sqrt(m* k_t), zeta from "
                            "e_t as the linear dashpot's",
                            &parameters.restitution, Bound::leftOpen(0, 1)));
  if (name == "linear" || help)
    PetscCall(options.getReal("-dem_tangential_stiffness_ratio", parameters.stiffness_ratio, "",
                              "k_t/k_n of -dem_contact_tangential linear (default 2/7, MFiX's and LAMMPS' for Kt "
                              "NULL: the stuck contact point then oscillates at the normal frequency; LIGGGHTS' "
                              "hooke uses 1). Above 2/7 the DEM step shrinks by sqrt(3.5 k_t/k_n)",
                              &parameters.stiffness_ratio, Bound::leftOpen(0, 10)));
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
  // The stuck contact point oscillates at sqrt(k_t/m_t), m_t = (2/7) m* for solid spheres:
  // sqrt(3.5 k_t/k_n) times the linear normal spring's frequency.
  if (const LinearSpringCoulomb *linear = std::get_if<LinearSpringCoulomb>(tangential_.get()))
    tangential_speedup_ = std::max(1.0, std::sqrt(3.5 * linear->stiffnessRatio()));
  PetscFunctionReturn(0);
}

} // namespace tsunagi::dem
