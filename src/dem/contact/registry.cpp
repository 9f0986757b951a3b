#include "dem/contact/registry.h"

namespace tsunagi::dem {

namespace {
struct NormalEntry {
  const char *name;
  double exponent; // F_n ∝ δ^exponent
  std::optional<NormalModel> (*create)(const NormalParameters &, std::string *);
  ModelOptions<NormalParameters> (*options)();
  bool material_stiffness;
  bool adhesive;
  const char *default_tangential;
};
struct DampingEntry {
  const char *name;
  double normal_exponent; // calibrated for F_n ∝ δ^normal_exponent
  std::optional<DampingModel> (*create)(double restitution, std::string *);
};

struct TangentialEntry {
  const char *name;
  double normal_exponent; // for F_n ∝ δ^normal_exponent
  std::optional<TangentialModel> (*create)(const TangentialParameters &, std::string *);
  ModelOptions<TangentialParameters> (*options)(); // what the model reads
};

template <class M> NormalEntry normalEntry(const char *name) {
  return {name, M::exponent,
          [](const NormalParameters &p, std::string *message) -> std::optional<NormalModel> {
            if (auto model = M::create(p, message))
              return NormalModel(*model);
            return std::nullopt;
          },
          &M::options, M::material_stiffness, M::adhesive, M::default_tangential};
}
template <class M> DampingEntry dampingEntry(const char *name) {
  return {name, M::normal_exponent,
          [](double e, std::string *message) -> std::optional<DampingModel> {
            if (auto model = M::create(e, message))
              return DampingModel(*model);
            return std::nullopt;
          }};
}

template <class M> TangentialEntry tangentialEntry(const char *name) {
  return {name, M::normal_exponent,
          [](const TangentialParameters &p, std::string *message) -> std::optional<TangentialModel> {
            if (auto model = M::create(p, message))
              return TangentialModel(*model);
            return std::nullopt;
          },
          &M::options};
}

// One line per model: the name users choose it by, and its type.
const std::vector<NormalEntry> &normalEntries() {
  static const std::vector<NormalEntry> entries = {
      normalEntry<LinearNormal>("linear"),
      normalEntry<HertzNormal>("hertz"),
      normalEntry<JkrNormal>("jkr"),
      normalEntry<DmtNormal>("dmt"),
  };
  return entries;
}
const std::vector<DampingEntry> &dampingEntries() {
  static const std::vector<DampingEntry> entries = {
      dampingEntry<LinearDashpot>("linear_dashpot"),
      dampingEntry<TsujiDamping>("tsuji"),
  };
  return entries;
}

const std::vector<TangentialEntry> &tangentialEntries() {
  static const std::vector<TangentialEntry> entries = {
      tangentialEntry<MindlinIncremental>("mindlin"),
      tangentialEntry<MindlinCoulombDamped>("mindlin_total"),
      tangentialEntry<MindlinDeresiewicz>("mindlin_deresiewicz"),
      tangentialEntry<LinearSpringCoulomb>("linear"),
  };
  return entries;
}

template <class Entry> std::vector<std::string> namesOf(const std::vector<Entry> &entries) {
  std::vector<std::string> names;
  for (const Entry &e : entries)
    names.push_back(e.name);
  return names;
}

std::string joined(const std::vector<std::string> &names) {
  std::string s;
  for (const std::string &n : names)
    s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "none" : s;
}

template <class Entry>
const Entry *find(const std::vector<Entry> &entries, const std::string &name) {
  for (const Entry &e : entries)
    if (name == e.name)
      return &e;
  return nullptr;
}
} // namespace

const std::vector<std::string> &normalModelNames() {
  static const std::vector<std::string> names = namesOf(normalEntries());
  return names;
}
const std::vector<std::string> &dampingModelNames() {
  static const std::vector<std::string> names = namesOf(dampingEntries());
  return names;
}

const std::vector<std::string> &tangentialModelNames() {
  static const std::vector<std::string> names = namesOf(tangentialEntries());
  return names;
}

std::optional<NormalModelTraits> normalModelTraits(const std::string &name) {
  const NormalEntry *entry = find(normalEntries(), name);
  if (!entry) return std::nullopt;
  NormalModelTraits traits{entry->exponent, entry->options(), entry->material_stiffness, entry->adhesive,
                           entry->default_tangential,
                           "", ""};
  for (const DampingEntry &d : dampingEntries())
    if (d.normal_exponent == entry->exponent) {
      traits.default_damping = d.name;
      break;
    }
  for (const TangentialEntry &t : tangentialEntries())
    if (t.normal_exponent == entry->exponent) {
      traits.first_tangential = t.name;
      break;
    }
  return traits;
}

ModelOptions<TangentialParameters> tangentialModelOptions(const std::string &name) {
  const TangentialEntry *entry = find(tangentialEntries(), name);
  return entry ? entry->options() : ModelOptions<TangentialParameters>{};
}

std::optional<NormalContact> createNormalContact(const NormalContactInput &input,
                                                 std::string *message) {
  auto fail = [&](const std::string &text) -> std::optional<NormalContact> {
    if (message)
      *message = text;
    return std::nullopt;
  };
  const NormalEntry *normal = find(normalEntries(), input.normal);
  if (!normal)
    return fail("unknown normal contact model '" + input.normal +
                "'; choose one of: " + joined(normalModelNames()));
  const DampingEntry *damping = find(dampingEntries(), input.damping);
  if (!damping)
    return fail("unknown contact damping model '" + input.damping +
                "'; choose one of: " + joined(dampingModelNames()));
  if (damping->normal_exponent != normal->exponent) {
    std::vector<std::string> fitting_normals, fitting_dampings;
    for (const NormalEntry &n : normalEntries())
      if (n.exponent == damping->normal_exponent)
        fitting_normals.push_back(n.name);
    for (const DampingEntry &d : dampingEntries())
      if (d.normal_exponent == normal->exponent)
        fitting_dampings.push_back(d.name);
    return fail("contact damping '" + input.damping +
                "' is calibrated for a normal force proportional to overlap^" +
                detail::showValue(damping->normal_exponent) +
                " (normal models: " + joined(fitting_normals) + "), but normal model '" +
                input.normal + "' gives overlap^" + detail::showValue(normal->exponent) +
                "; the restitution would not be the e asked for. With '" + input.normal +
                "' use damping: " + joined(fitting_dampings));
  }
  std::optional<NormalModel> normal_model = normal->create(input.normal_params, message);
  if (!normal_model)
    return std::nullopt;
  std::optional<DampingModel> damping_model = damping->create(input.restitution, message);
  if (!damping_model)
    return std::nullopt;
  return NormalContact{*normal_model, *damping_model};
}

std::optional<TangentialModel> createTangentialContact(const std::string &name, TangentialParameters parameters,
                                                       const NormalContact &normal, const std::string &normal_name,
                                                       std::string *message) {
  auto fail = [&](const std::string &text) -> std::optional<TangentialModel> {
    if (message)
      *message = text;
    return std::nullopt;
  };
  const TangentialEntry *tangential = find(tangentialEntries(), name);
  if (!tangential)
    return fail("unknown tangential contact model '" + name + "'; choose one of: " + joined(tangentialModelNames()));
  const double exponent = std::visit([](const auto &n) { return std::decay_t<decltype(n)>::exponent; }, normal.normal);
  if (tangential->normal_exponent != exponent) {
    std::vector<std::string> fitting_normals, fitting_tangentials;
    for (const NormalEntry &n : normalEntries())
      if (n.exponent == tangential->normal_exponent)
        fitting_normals.push_back(n.name);
    for (const TangentialEntry &t : tangentialEntries())
      if (t.normal_exponent == exponent)
        fitting_tangentials.push_back(t.name);
    return fail("tangential contact model '" + name + "' needs a normal force proportional to overlap^" +
                detail::showValue(tangential->normal_exponent) + " (normal models: " + joined(fitting_normals) +
                "), but normal model '" + normal_name + "' gives overlap^" + detail::showValue(exponent) +
                "; with '" + normal_name + "' use tangential: " + joined(fitting_tangentials));
  }
  if (exponent == 1.0) // the linear law's constant k_n (κ does not depend on the pair)
    parameters.normal_stiffness = normal.visit([](const auto &law) { return law.normal.kappa(ContactPair{}); });
  return tangential->create(parameters, message);
}

} // namespace tsunagi::dem
