#pragma once
// What set each time step: the stability limit that was the smallest (its name, as the
// solvers state it), or what shortened the step below it (-dt, -dt_max, an output time).
// The run counts them for summary.json and names the current one on the progress line, so
// that a user sees which knob would pay (a stiffer or softer contact only helps where the
// contact time sets the step).
#include "core/output.h"

#include <map>
#include <string>

namespace tsunagi {

// The limit's name without its values and advice: a solver's text up to its first " (",
// " = " or "; " ("CFL limit (-fluid_cfl 0.5)" -> "CFL limit").
std::string stepLimitKey(const std::string &text);

class StepLimitCount {
public:
  void add(const std::string &key, PetscInt steps = 1) { counts_[key] += steps; }
  // {"CFL limit": 812, "5 x contact-time limit": 140}: steps per limit.
  JsonObject json() const;

private:
  std::map<std::string, PetscInt> counts_;
};

} // namespace tsunagi
