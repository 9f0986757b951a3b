#pragma once
// Cohesion models chosen by name (-dem_cohesion), as the normal and tangential models are in
// registry.h: the pair attractions of cohesion.h. Adding one costs its struct (cohesion.h lists
// what it states), one registration line in cohesion_registry.cpp and a test. The liquid
// bridge, the other choice of -dem_cohesion, is not one of them: its bridges form, hold
// liquid and rupture (liquid_bridge.h, dem_bridges.cpp). The solver holds the chosen model as
// a Cohesion (none: no pair attraction).
#include "dem/contact/cohesion.h"
#include "dem/contact/model_entries.h"

#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace tsunagi::dem {

using CohesionModel = std::variant<ConstantAdhesion, VanDerWaals>;

// One cohesion model: its attraction and reach, resolved per pair.
struct Cohesion {
  CohesionModel model;
  // The attraction (N, >= 0) of the pair at overlap δ (m; a gap is δ < 0).
  double force(const ContactPair &pair, double overlap) const {
    return std::visit([&](const auto &m) { return m.force(pair, overlap); }, model);
  }
  // The largest gap it acts across, m.
  double range() const {
    return std::visit([](const auto &m) { return m.range(); }, model);
  }
};

// The names users choose the models by, in registration order: {"constant", "vdw"}.
const std::vector<std::string> &cohesionModelNames();
// "constant: <summary>; vdw: <summary>", for the help of -dem_cohesion.
std::string cohesionModelSummaries();
// The options the model `name` reads (none for an unknown name), cohesionRangeOptions() apart.
ModelOptions<CohesionParameters> cohesionModelOptions(const std::string &name);
// The cut-off s_c (m) the model `name` takes from `parameters` unless -dem_adhesion_range is
// given (parameters.range for a name that is not a model's).
double cohesionDefaultRange(const std::string &name, const CohesionParameters &parameters);
// The model `name` from `parameters`; none and a message if the name is unknown or a
// parameter is invalid.
std::optional<Cohesion> createCohesion(const std::string &name, const CohesionParameters &parameters,
                                       std::string *message);

} // namespace tsunagi::dem
