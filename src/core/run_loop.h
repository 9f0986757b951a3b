#pragma once
// The time loop shared by every scene: adaptive or fixed step, output at fixed simulated-time
// intervals, the monitor table, the progress line, the end-of-run summary.
#include "core/checkpoint.h"
#include "core/finite_check.h"
#include "core/memory.h"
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
  // -dt_guard false: a fixed -dt above a stability limit is run anyway (with one warning),
  // for stability studies (benchmarks/stability); a NaN still stops the run as diverged.
  PetscBool dt_guard = PETSC_TRUE;
  std::string output_dir = "output";
  // Checkpoints (checkpoint.h) every so much simulated time and/or every so many steps
  // (0: never), written at the first step after each that Simulation::checkpointReady()
  // allows; the last `checkpoints_kept` of the run are kept.
  PetscReal checkpoint_every = 0.0; // s
  PetscInt checkpoint_every_steps = 0;
  PetscInt checkpoints_kept = 2;
  // -restart: a checkpoint file, or a folder whose newest checkpoint is taken ("" = none).
  std::string restart;
};

PetscErrorCode readRunSettings(OptionRegistry &options, RunSettings *settings);
// -end_time alone, for set-up that checks what happens over the run (boundary profiles).
PetscErrorCode readEndTime(OptionRegistry &options, PetscReal *end_time);
// Refuses time intervals too small to move the run's times forward.
PetscErrorCode checkTimeIntervals(const RunSettings &s);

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
  // The first value of the state that is not finite (NaN or ±inf), in an order that does not
  // depend on the rank count (finite_check.h); found = false when there is none. The loop
  // asks after every step, so it must cost about one pass over the state. Collective.
  virtual PetscErrorCode findNonFinite(NonFinite *found) = 0;
  // Checkpoint/restart: the scene's whole state, so that a restarted run continues
  // bit-for-bit on the same ranks. readCheckpoint is called after the scene was set up from
  // the same options; `continue_series` says that the run goes on in the folder of the
  // checkpoint, so the output time series (XDMF indices) continue the saved ones, else they
  // start anew.
  virtual PetscErrorCode writeCheckpoint(CheckpointWriter &file) = 0;
  virtual PetscErrorCode readCheckpoint(CheckpointReader &file, bool continue_series) = 0;
  // Whether a checkpoint of the current state restarts bit-for-bit (a solver may hold state
  // that a restart cannot rebuild exactly at every step: the run loop then waits a step).
  virtual bool checkpointReady() const { return true; }
  // A few words for the progress line (e.g. "2400 particles"); cheap and local, no MPI.
  virtual std::string progressNote() const { return ""; }
  // What the scene's data hold on this rank now (memory.h); cheap and local, no MPI.
  virtual MemoryUse memoryUse() const { return {}; }
  // End of run: final outputs (probes) and the scene's part of summary.json.
  virtual PetscErrorCode finish(JsonObject *summary) = 0;
};

// Refuses a fixed -dt above the stability limit of the initial state, before any output
// (unless -dt_guard false: the loop then warns once instead). Not called on a restart: the
// state is the checkpoint's, and the loop checks every step.
PetscErrorCode checkInitialTimeStep(MPI_Comm comm, const RunSettings &settings, Simulation &simulation);

// Runs the scene to -end_time; with settings.restart, from the checkpoint (read into the
// scene here), continuing monitor.csv and the outputs when the run stays in its folder.
// The meter samples the scene's memory at every monitor row and at the end.
PetscErrorCode runLoop(MPI_Comm comm, const RunSettings &settings, Simulation &simulation, MemoryMeter &meter,
                       JsonObject *summary);

} // namespace tsunagi
