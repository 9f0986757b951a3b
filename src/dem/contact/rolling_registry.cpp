#include "dem/contact/rolling_registry.h"

namespace tsunagi::dem {

namespace {
using RollingEntry = ModelEntry<RollingModel, RollingParameters>;
template <class M> RollingEntry rollingEntry(const char *name) {
  return modelEntry<M, RollingModel, RollingParameters>(name);
}

// One line per model: the name users choose it by, and its type.
const std::vector<RollingEntry> &rollingEntries() {
  static const std::vector<RollingEntry> entries = {
      rollingEntry<ConstantRollingResistance>("constant"),
      rollingEntry<ElasticPlasticRolling>("epsd"),
  };
  return entries;
}
} // namespace

const std::vector<std::string> &rollingModelNames() {
  static const std::vector<std::string> names = entryNames(rollingEntries());
  return names;
}

std::string rollingModelSummaries() { return entrySummaries(rollingEntries()); }

ModelOptions<RollingParameters> rollingModelOptions(const std::string &name) {
  const RollingEntry *entry = findEntry(rollingEntries(), name);
  return entry ? entry->options() : ModelOptions<RollingParameters>{};
}

std::optional<RollingModel> createRollingModel(const std::string &name, const RollingParameters &parameters,
                                               std::string *message) {
  return createFromEntries(rollingEntries(), "rolling resistance model", name, parameters, message);
}

} // namespace tsunagi::dem
