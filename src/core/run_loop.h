#pragma once
// The time loop shared by every scene: adaptive or fixed step, output at fixed simulated-time
// intervals, the monitor table, the progress line, the end-of-run summary.
#include "core/options.h"
#include "core/output.h"

#include <string>
#include <vector>

namespace tsunagi {

struct RunSettings {
  PetscReal end_time = 1.0;     // s
  PetscReal dt_max = 0.0;       // s; 0 = no cap
  PetscReal dt_fixed = 0.0;     // s; 0 = adaptive
  PetscReal output_every = 0.0; // s; 0 = only at start and end
  PetscReal monitor_every = 0.0; // s; 0 = at the outputs only
  PetscInt max_steps = 0;       // 0 = no limit
  PetscBool quiet = PETSC_FALSE;
  std::string output_dir = "output";
};

PetscErrorCode readRunSettings(OptionRegistry &options, RunSettings *settings);

// What the run loop drives. A scene (fluid only, and later particles, coupled) implements it.
class Simulation {
public:
  virtual ~Simulation() = default;
  // Largest stable time step for the current state, and the name of the limit that sets it
  // together with the option that relaxes it (e.g. "CFL limit (-fluid_cfl 0.5)").
  virtual PetscErrorCode stableTimeStep(PetscReal *dt, std::string *limit) = 0;
  virtual PetscErrorCode advance(PetscReal time, PetscReal dt) = 0;
  virtual std::vector<std::string> monitorColumns() const = 0;
  // Values for the columns after time, step and dt (collective; same on every rank).
  virtual PetscErrorCode monitorValues(std::vector<double> *values) = 0;
  virtual PetscErrorCode writeFields(PetscInt index, PetscReal time) = 0;
  // End of run: final outputs (probes) and the scene's part of summary.json.
  virtual PetscErrorCode finish(JsonObject *summary) = 0;
};

// Refuses a fixed -dt above the stability limit of the initial state, before any output.
PetscErrorCode checkInitialTimeStep(MPI_Comm comm, const RunSettings &settings, Simulation &simulation);

PetscErrorCode runLoop(MPI_Comm comm, const RunSettings &settings, Simulation &simulation,
                       JsonObject *summary);

} // namespace tsunagi
