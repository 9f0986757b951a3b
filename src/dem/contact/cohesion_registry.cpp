#include "dem/contact/cohesion_registry.h"

namespace tsunagi::dem {

namespace {
struct CohesionEntry : ModelEntry<CohesionModel, CohesionParameters> {
  double (*default_range)(const CohesionParameters &);
};
template <class M> CohesionEntry cohesionEntry(const char *name) {
  return {modelEntry<M, CohesionModel, CohesionParameters>(name), &M::defaultRange};
}

// One line per model: the name users choose it by, and its type.
const std::vector<CohesionEntry> &cohesionEntries() {
  static const std::vector<CohesionEntry> entries = {
      cohesionEntry<ConstantAdhesion>("constant"),
      cohesionEntry<VanDerWaals>("vdw"),
  };
  return entries;
}
} // namespace

const std::vector<std::string> &cohesionModelNames() {
  static const std::vector<std::string> names = entryNames(cohesionEntries());
  return names;
}

std::string cohesionModelSummaries() { return entrySummaries(cohesionEntries()); }

ModelOptions<CohesionParameters> cohesionModelOptions(const std::string &name) {
  const CohesionEntry *entry = findEntry(cohesionEntries(), name);
  return entry ? entry->options() : ModelOptions<CohesionParameters>{};
}

double cohesionDefaultRange(const std::string &name, const CohesionParameters &parameters) {
  const CohesionEntry *entry = findEntry(cohesionEntries(), name);
  return entry ? entry->default_range(parameters) : parameters.range;
}

std::optional<Cohesion> createCohesion(const std::string &name, const CohesionParameters &parameters,
                                       std::string *message) {
  std::optional<CohesionModel> model =
      createFromEntries(cohesionEntries(), "cohesion model", name, parameters, message);
  if (!model) return std::nullopt;
  return Cohesion{*model};
}

} // namespace tsunagi::dem
