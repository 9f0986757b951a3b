#pragma once
// What the rolling-resistance and cohesion registries (rolling_registry.h, cohesion_registry.h)
// share: a registered model is its name, the one-line summary the option's help shows, the
// options it reads and its create(), which refuses invalid parameters with a message.
#include "dem/contact/model_options.h"

#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace tsunagi::dem {

template <class Variant, class Parameters> struct ModelEntry {
  const char *name;
  const char *summary;
  ModelOptions<Parameters> (*options)();
  std::optional<Variant> (*create)(const Parameters &, std::string *);
};

// The entry of model M (M::summary, M::options(), M::create(parameters, message)).
template <class M, class Variant, class Parameters> ModelEntry<Variant, Parameters> modelEntry(const char *name) {
  return {name, M::summary, &M::options, [](const Parameters &p, std::string *message) -> std::optional<Variant> {
            if (auto model = M::create(p, message)) return Variant(*model);
            return std::nullopt;
          }};
}

template <class Entry> std::vector<std::string> entryNames(const std::vector<Entry> &entries) {
  std::vector<std::string> names;
  for (const Entry &e : entries) names.push_back(e.name);
  return names;
}

// "name: summary; name: summary", in registration order.
template <class Entry> std::string entrySummaries(const std::vector<Entry> &entries) {
  std::string text;
  for (const Entry &e : entries) text += (text.empty() ? "" : "; ") + std::string(e.name) + ": " + e.summary;
  return text;
}

template <class Entry> const Entry *findEntry(const std::vector<Entry> &entries, const std::string &name) {
  for (const Entry &e : entries)
    if (name == e.name) return &e;
  return nullptr;
}

// The model `name` of `entries` from `parameters`; none and a message if the name is not
// registered (`kind` names the models in it) or create() refuses the parameters.
template <class Entry, class Parameters>
auto createFromEntries(const std::vector<Entry> &entries, const char *kind, const std::string &name,
                       const Parameters &parameters, std::string *message)
    -> decltype(entries.front().create(parameters, message)) {
  const Entry *entry = findEntry(entries, name);
  if (entry) return entry->create(parameters, message);
  if (message) {
    *message = "unknown " + std::string(kind) + " '" + name + "'; choose one of: ";
    for (const Entry &e : entries) *message += std::string(&e == &entries.front() ? "" : ", ") + e.name;
  }
  return std::nullopt;
}

// Calls f(model) with the model `v` holds, by an if-chain on its index: inlined into a contact
// loop, where std::visit's dispatch stays an out-of-line call per contact (as visitTangential).
template <class Variant, size_t I = 0, class F>
[[gnu::always_inline]] inline decltype(auto) visitInline(const Variant &v, F &&f) {
  if constexpr (I + 1 < std::variant_size_v<Variant>)
    if (v.index() != I) return visitInline<Variant, I + 1>(v, std::forward<F>(f));
  return f(*std::get_if<I>(&v));
}

} // namespace tsunagi::dem
