#pragma once
// The options a contact model reads, declared by the model: each is a name, the field of the
// model's parameter struct it sets (whose initial value is the default), a unit, a help text
// and the values allowed. The solver reads the list of the model a scene chooses (and every
// model's under -help) with one loop; a model that is not chosen reads nothing, so its
// options given on the command line are refused as unused.
#include "core/options.h" // Bound

#include <variant>
#include <vector>

namespace tsunagi::dem {

template <class Parameters> struct ModelOption {
  const char *name;
  std::variant<double Parameters::*, int Parameters::*> field;
  const char *unit;
  const char *help;
  Bound bound;
};

template <class Parameters> using ModelOptions = std::vector<ModelOption<Parameters>>;

// `a` followed by `b`.
template <class Parameters>
ModelOptions<Parameters> operator+(ModelOptions<Parameters> a, const ModelOptions<Parameters> &b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Reads the options `list` into `parameters` (each field's value on entry is its default).
template <class Parameters>
PetscErrorCode readModelOptions(OptionRegistry &options, const ModelOptions<Parameters> &list, Parameters *parameters) {
  PetscFunctionBeginUser;
  for (const ModelOption<Parameters> &option : list) {
    if (const auto *real = std::get_if<double Parameters::*>(&option.field)) {
      double &value = parameters->*(*real);
      PetscCall(options.getReal(option.name, value, option.unit, option.help, &value, option.bound));
    } else {
      int &value = parameters->*std::get<int Parameters::*>(option.field);
      PetscInt read = value;
      PetscCall(options.getInt(option.name, read, option.help, &read, option.bound));
      value = (int)read;
    }
  }
  PetscFunctionReturn(0);
}

} // namespace tsunagi::dem
