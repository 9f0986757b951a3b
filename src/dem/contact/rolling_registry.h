#pragma once
// Rolling-resistance models chosen by name (-dem_contact_rolling), as the normal and
// tangential models are in registry.h. Adding a model costs its struct (rolling.h lists what
// it states), one registration line in rolling_registry.cpp and a test. The solver holds the
// chosen one as a RollingModel (none: no rolling resistance), and the contact loop resolves it
// per contact with visitRolling().
#include "dem/contact/model_entries.h"
#include "dem/contact/rolling.h"

#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace tsunagi::dem {

using RollingModel = std::variant<ConstantRollingResistance, ElasticPlasticRolling>;

// The names users choose the models by, in registration order: {"constant", "epsd"}.
const std::vector<std::string> &rollingModelNames();
// "constant: <summary>; epsd: <summary>", for the help of -dem_contact_rolling.
std::string rollingModelSummaries();
// The options the model `name` reads (none for an unknown name).
ModelOptions<RollingParameters> rollingModelOptions(const std::string &name);
// The model `name` from `parameters`; none and a message if the name is unknown or a
// parameter is invalid.
std::optional<RollingModel> createRollingModel(const std::string &name, const RollingParameters &parameters,
                                               std::string *message);

// Reals of history per contact (after the tangential law's).
inline int rollingStateSize(const RollingModel &m) {
  return std::visit([](const auto &model) { return model.stateSize(); }, m);
}
// How much the model cuts the DEM step (at least 1).
inline double rollingStepSpeedup(const RollingModel &m) {
  return std::visit([](const auto &model) { return model.stepSpeedup(); }, m);
}
// Calls f(model) with the model `m` holds, inlined into the contact loop.
template <class F> [[gnu::always_inline]] inline void visitRolling(const RollingModel &m, F &&f) {
  visitInline(m, std::forward<F>(f));
}

} // namespace tsunagi::dem
