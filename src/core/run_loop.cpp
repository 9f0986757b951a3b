#include "core/run_loop.h"

#include "core/checkpoint_case.h"
#include "core/log_stage.h"
#include "core/progress.h"
#include "core/step_limits.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <sys/resource.h>
#include <sys/stat.h>

namespace tsunagi {

PetscErrorCode readEndTime(OptionRegistry &options, PetscReal *end_time) {
  PetscFunctionBeginUser;
  *end_time = RunSettings{}.end_time;
  PetscCall(options.getReal("-end_time", *end_time, "s", "simulated time at which the run ends", end_time,
                            Bound::leftOpen(0, 1e8)));
  PetscFunctionReturn(0);
}

PetscErrorCode readRunSettings(OptionRegistry &options, RunSettings *s) {
  PetscFunctionBeginUser;
  PetscCall(readEndTime(options, &s->end_time));
  PetscCall(options.getReal("-dt_max", s->dt_max, "s",
                            "largest time step the adaptive step may take (0: no cap)", &s->dt_max,
                            Bound::nonNegative()));
  PetscCall(options.getReal("-dt", s->dt_fixed, "s",
                            "fixed time step (0: adaptive from the stability limits); a fixed step "
                            "above a stability limit is refused",
                            &s->dt_fixed, Bound::time()));
  PetscCall(options.getReal("-output_every", s->output_every, "s",
                            "simulated time between field outputs (0: at start and end only)",
                            &s->output_every, Bound::nonNegative()));
  PetscCall(options.getReal("-monitor_every", s->monitor_every, "s",
                            "simulated time between rows of monitor.csv (0: at the outputs only); the "
                            "row is written at the first step that reaches the time, which is not "
                            "landed on exactly",
                            &s->monitor_every, Bound::nonNegative()));
  PetscCall(options.getInt("-max_steps", s->max_steps,
                           "stop after this many steps even before -end_time (0: no limit)",
                           &s->max_steps, Bound::nonNegative()));
  PetscCall(options.getBool("-quiet", s->quiet, "no progress line", &s->quiet));
  PetscCall(options.getBool("-dt_guard", s->dt_guard,
                            "refuse a fixed -dt above a stability limit (false: for stability studies only; the "
                            "step is taken anyway, with one warning, and the run may diverge)",
                            &s->dt_guard));
  PetscCall(options.getString("-output_dir", s->output_dir, "folder for every output of the run",
                              &s->output_dir));
  PetscCheck(!s->output_dir.empty(), PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "-output_dir must not be empty");
  PetscCall(options.getReal("-checkpoint_every", s->checkpoint_every, "s",
                            "simulated time between checkpoints (0: none); each is written at the first step "
                            "after its time at which the state restarts bit-for-bit (coupled scenes: when the "
                            "pressure preconditioner is next rebuilt, see -fluid_pressure_pc_rebuild_every)",
                            &s->checkpoint_every, Bound::nonNegative()));
  PetscCall(options.getInt("-checkpoint_every_steps", s->checkpoint_every_steps,
                           "steps between checkpoints (0: none), on the same terms as -checkpoint_every",
                           &s->checkpoint_every_steps, Bound::nonNegative()));
  PetscCall(options.getInt("-checkpoint_keep", s->checkpoints_kept,
                           "how many of the run's newest checkpoints are kept (older ones are deleted)",
                           &s->checkpoints_kept, Bound::positive()));
  PetscCall(options.getString("-restart", s->restart,
                              "continue from this checkpoint file, or from the newest checkpoint in this folder; "
                              "give the options of the run that wrote it: only -end_time, -max_steps, the step, "
                              "output, monitor, probe and checkpoint options, the decomposition, -average_from and "
                              "solver options may change; the checkpoint is verified (checksums, case) first",
                              &s->restart));
  PetscCall(checkTimeIntervals(*s));
  PetscFunctionReturn(0);
}

PetscErrorCode checkTimeIntervals(const RunSettings &s) {
  PetscFunctionBeginUser;
  // An interval below the floating-point resolution of the run's times would never move the
  // next output time: the run would not end. (Infinite values are refused as options.)
  const struct {
    const char *name;
    double value, fewest; // the interval, and the smallest allowed share of -end_time
    const char *zero;     // what 0 means
  } intervals[] = {{"-output_every", s.output_every, 1e-9, "at start and end only"},
                   {"-monitor_every", s.monitor_every, 1e-9, "at the outputs only"},
                   {"-checkpoint_every", s.checkpoint_every, 1e-9, "none"},
                   {"-dt", s.dt_fixed, 1e-12, "adaptive"},
                   {"-dt_max", s.dt_max, 1e-12, "no cap"}};
  for (const auto &interval : intervals) {
    char least[32];
    std::snprintf(least, sizeof least, "%.3g", interval.fewest * s.end_time * (1 + 1e-3));
    PetscCheck(interval.value == 0 || interval.value >= interval.fewest * s.end_time, PETSC_COMM_WORLD,
               PETSC_ERR_USER_INPUT,
               "%s = %s s would take more than %.0e of them to reach -end_time %s s: give at least %s s, or 0 "
               "(%s)",
               interval.name, formatReal(interval.value).c_str(), 1.0 / interval.fewest,
               formatReal(s.end_time).c_str(), least, interval.zero);
  }
  PetscFunctionReturn(0);
}

namespace {

// A value to suggest to the user: three significant digits, rounded down so it is safe.
std::string safeValue(double x) {
  if (!(x > 0) || !std::isfinite(x)) return formatReal(x);
  const double scale = std::pow(10.0, std::floor(std::log10(x)) - 2);
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", std::floor(x / scale) * scale);
  return text;
}

PetscErrorCode writeMonitorRow(CsvWriter &monitor, Simulation &simulation, MemoryMeter &meter, double time,
                               PetscInt step, double dt) {
  std::vector<double> values;
  PetscFunctionBeginUser;
  meter.sample(simulation.memoryUse());
  PetscCall(simulation.monitorValues(&values));
  values.insert(values.begin(), {time, (double)step, dt});
  PetscCall(monitor.writeRow(values));
  PetscFunctionReturn(0);
}

} // namespace

PetscErrorCode checkInitialTimeStep(MPI_Comm comm, const RunSettings &settings, Simulation &simulation) {
  PetscReal stable_dt;
  std::string limit;
  PetscFunctionBeginUser;
  if (settings.dt_fixed <= 0 || !settings.dt_guard) PetscFunctionReturn(0); // the loop warns instead
  PetscCall(simulation.stableTimeStep(&stable_dt, &limit));
  PetscCheck(settings.dt_fixed <= stable_dt, comm, PETSC_ERR_USER_INPUT,
             "-dt %s s is above the %s of %s s for the initial state; nothing was run. Use -dt %s "
             "or less, or leave -dt out for an adaptive step.",
             formatReal(settings.dt_fixed).c_str(), limit.c_str(), safeValue(stable_dt).c_str(),
             safeValue(stable_dt).c_str());
  PetscFunctionReturn(0);
}

namespace {

// CPU seconds (user and system) this process has used since it started: set-up included.
double processCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return (double)usage.ru_utime.tv_sec + 1e-6 * (double)usage.ru_utime.tv_usec + (double)usage.ru_stime.tv_sec +
         1e-6 * (double)usage.ru_stime.tv_usec;
}

// What a run has cost, over all its ranks, carried across restarts: each checkpoint holds
// the CPU and wall seconds spent to reach it (the runs before the restart up to the
// checkpoint they were restarted from, and this run's since it started), so that a long
// run continued in several parts reports what it cost in all (summary.json:
// cumulative_cpu_time_s). Work done after a run's last checkpoint and lost when it was
// stopped is not counted: it is redone by the restart, and counted there.
struct RunCost {
  double cpu_before = 0, wall_before = 0; // s, the parts before the restart
  PetscLogDouble wall_start = 0;
  PetscErrorCode now(MPI_Comm comm, double *cpu, double *wall) const {
    PetscFunctionBeginUser;
    double mine = processCpuSeconds();
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &mine, 1, MPI_DOUBLE, MPI_SUM, comm));
    PetscLogDouble t;
    PetscCall(PetscTime(&t));
    *cpu = mine;
    *wall = (double)(t - wall_start);
    PetscFunctionReturn(0);
  }
};

// Where the loop stands between two steps: everything it needs to continue from a checkpoint.
struct LoopState {
  double time = 0, dt = 0;
  PetscInt step = 0, output_index = 0;
  double next_output = 0, last_output_time = 0, next_monitor = 0, next_checkpoint = 0;
  PetscInt next_checkpoint_step = 0;
  // The settings the schedule above was made with: a restart that changes one recomputes it.
  double output_every = 0, monitor_every = 0, checkpoint_every = 0;
  PetscInt checkpoint_every_steps = 0;
  double end_time = 0;
  PetscInt monitor_rows = 0; // rows of monitor.csv written so far

  std::vector<double> values() const {
    return {time, dt, (double)step, (double)output_index, next_output, last_output_time, next_monitor,
            next_checkpoint, (double)next_checkpoint_step, output_every, monitor_every, checkpoint_every,
            (double)checkpoint_every_steps, end_time, (double)monitor_rows};
  }
  static constexpr PetscInt kValues = 15;
  void setValues(const std::vector<double> &v) {
    time = v[0], dt = v[1], step = (PetscInt)v[2], output_index = (PetscInt)v[3], next_output = v[4];
    last_output_time = v[5], next_monitor = v[6], next_checkpoint = v[7], next_checkpoint_step = (PetscInt)v[8];
    output_every = v[9], monitor_every = v[10], checkpoint_every = v[11], checkpoint_every_steps = (PetscInt)v[12];
    end_time = v[13], monitor_rows = (PetscInt)v[14];
  }
};

// The first multiple of `every` after `time` (by more than `tolerance`).
double nextMultiple(double time, double every, double tolerance) {
  double next = every * std::floor(time / every);
  while (next <= time + tolerance) next += every;
  return next;
}

// Whether two paths name the same folder (rank 0 compares, every rank gets the answer).
PetscErrorCode sameFolder(MPI_Comm comm, const std::string &a, const std::string &b, bool *same) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  int result = 0;
  if (rank == 0) {
    char *ra = realpath(a.c_str(), nullptr), *rb = realpath(b.c_str(), nullptr);
    result = ra && rb && std::string(ra) == std::string(rb);
    std::free(ra);
    std::free(rb);
  }
  PetscCallMPI(MPI_Bcast(&result, 1, MPI_INT, 0, comm));
  *same = result != 0;
  PetscFunctionReturn(0);
}

// Stops the run at the first step whose state holds a NaN or an infinity, before anything of
// that step is written, so that the outputs and checkpoints so far stay as they were.
PetscErrorCode stopIfNotFinite(MPI_Comm comm, Simulation &simulation, double time, PetscInt step,
                               double last_output_time, const std::string &last_checkpoint) {
  NonFinite bad;
  PetscFunctionBeginUser;
  PetscCall(simulation.findNonFinite(&bad));
  if (!bad.found) PetscFunctionReturn(0);
  const std::string checkpoint = last_checkpoint.empty()
                                     ? "no checkpoint was written (-checkpoint_every, -checkpoint_every_steps)"
                                     : "the last complete checkpoint is " + last_checkpoint;
  SETERRQ(comm, PETSC_ERR_NOT_CONVERGED,
          "%s became %s %s at t=%.6g s, step %d; %s, and the outputs up to t=%.6g s are intact. A state that "
          "blows up most often had too large a time step: use a smaller -dt, or leave -dt out for the adaptive "
          "step",
          bad.quantity.c_str(), nonFiniteName(bad.value).c_str(), bad.where.c_str(), time, (int)step,
          checkpoint.c_str(), last_output_time);
}

bool isFolder(const std::string &path) {
  struct stat info;
  return ::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode);
}

} // namespace

PetscErrorCode runLoop(MPI_Comm comm, const RunSettings &settings, Simulation &simulation, MemoryMeter &meter,
                       JsonObject *summary) {
  PetscLogDouble wall_start, wall_end;
  PetscLogStage output_stage, checkpoint_stage;
  PetscFunctionBeginUser;
  PetscCall(PetscTime(&wall_start));
  RunCost cost;
  cost.wall_start = wall_start;
  PetscCall(logStage("Output", &output_stage));
  PetscCall(logStage("Checkpoint", &checkpoint_stage));
  const std::string dir = settings.output_dir;
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  // Times closer than this to a target count as having reached it.
  const double time_tolerance = 1e-12 * settings.end_time;
  const double output_every = settings.output_every > 0 ? settings.output_every : settings.end_time;

  LoopState s;
  s.next_output = std::min(output_every, (double)settings.end_time);
  s.next_monitor = settings.monitor_every;
  s.next_checkpoint = settings.checkpoint_every;
  s.next_checkpoint_step = settings.checkpoint_every_steps;
  std::deque<std::string> checkpoints; // this run's, oldest first
  std::string restart_path;
  bool continue_series = false;
  // The options a checkpoint records and a restart must match (main writes case.opts first).
  std::string case_text;
  PetscCall(readCheckpointCase(comm, dir + "/case.opts", &case_text));
  if (!settings.restart.empty()) {
    // Rank 0 decides whether it is a folder; every rank follows.
    int folder = rank == 0 ? (int)isFolder(settings.restart) : 0;
    PetscCallMPI(MPI_Bcast(&folder, 1, MPI_INT, 0, comm));
    restart_path = settings.restart;
    if (folder) {
      PetscCall(findLatestCheckpoint(comm, settings.restart, &restart_path));
      PetscCheck(!restart_path.empty(), comm, PETSC_ERR_FILE_OPEN,
                 "-restart %s: the folder holds no complete checkpoint (checkpoint_*.h5); a run writes them "
                 "with -checkpoint_every or -checkpoint_every_steps",
                 settings.restart.c_str());
    }
    PetscCall(sameFolder(comm, folderOf(restart_path), dir, &continue_series));
    CheckpointReader file;
    PetscCall(file.open(comm, restart_path));
    const std::string difference = checkpointCaseDifference(file.caseText(), case_text);
    PetscCheck(difference.empty(), comm, PETSC_ERR_USER_INPUT,
               "the checkpoint %s was written by another case: %s; restart with the options of the run that wrote "
               "it (a restart may change only -end_time, the step and output options and the decomposition)",
               restart_path.c_str(), difference.c_str());
    std::vector<double> values;
    PetscCall(file.pushGroup("/run"));
    PetscCall(file.readValues("loop", &values, LoopState::kValues));
    double exact;
    PetscCall(file.readValue("exact", &exact));
    bool has_cost;
    PetscCall(file.has("cost", &has_cost)); // checkpoints before 2026-12-22 hold none
    if (has_cost) {
      std::vector<double> spent;
      PetscCall(file.readValues("cost", &spent, 2));
      cost.cpu_before = spent[0];
      cost.wall_before = spent[1];
    }
    PetscCall(file.popGroup());
    const LoopState saved = s;
    s.setValues(values);
    PetscCall(simulation.readCheckpoint(file, continue_series));
    // A schedule whose setting changed starts from the restart time; an unchanged one goes
    // on exactly (its accumulated times, so that the steps land where they did).
    if (s.output_every != output_every || s.end_time != settings.end_time || s.next_output <= s.time + time_tolerance)
      s.next_output = std::min(nextMultiple(s.time, output_every, time_tolerance), (double)settings.end_time);
    if (s.monitor_every != settings.monitor_every)
      s.next_monitor = settings.monitor_every > 0 ? nextMultiple(s.time, settings.monitor_every, time_tolerance) : 0;
    if (s.checkpoint_every != settings.checkpoint_every)
      s.next_checkpoint =
          settings.checkpoint_every > 0 ? nextMultiple(s.time, settings.checkpoint_every, time_tolerance) : 0;
    if (s.checkpoint_every_steps != settings.checkpoint_every_steps)
      s.next_checkpoint_step = settings.checkpoint_every_steps > 0
                                   ? (s.step / settings.checkpoint_every_steps + 1) * settings.checkpoint_every_steps
                                   : 0;
    if (!continue_series) s.output_index = saved.output_index;
    else checkpoints.push_back(restart_path);
    PetscCall(PetscPrintf(comm, "Restarting from %s at step %d, t = %s s%s%s\n", restart_path.c_str(), (int)s.step,
                          formatReal(s.time).c_str(),
                          continue_series ? " (continuing its outputs)" : " (new output series in -output_dir)",
                          exact != 0 ? ""
                                     : "; written at the end of a run between two pressure-preconditioner rebuilds, "
                                       "it continues to the solver tolerance, not bit-for-bit"));
  }
  s.output_every = output_every;
  s.monitor_every = settings.monitor_every;
  s.checkpoint_every = settings.checkpoint_every;
  s.checkpoint_every_steps = settings.checkpoint_every_steps;
  s.end_time = settings.end_time;
  const double start_time = s.time;

  std::vector<std::string> columns = {"time", "step", "dt"};
  for (const std::string &c : simulation.monitorColumns()) columns.push_back(c);
  CsvWriter monitor;
  auto output = [&]() {
    PetscFunctionBeginUser;
    PetscCall(PetscLogStagePush(output_stage));
    const std::string what = "the outputs of t = " + formatReal(s.time) + " s";
    const std::string last_complete = checkpoints.empty() ? restart_path : checkpoints.back();
    PetscCall(writeOutputFiles(comm, what, dir, last_complete,
                               [&]() { return simulation.writeFields(s.output_index, s.time); }));
    ++s.output_index;
    PetscCall(PetscLogStagePop());
    PetscCall(writeMonitorRow(monitor, simulation, meter, s.time, s.step, s.dt));
    s.last_output_time = s.time;
    PetscFunctionReturn(0);
  };
  if (continue_series) {
    PetscCall(monitor.resume(comm, dir + "/monitor.csv", columns, s.monitor_rows));
  } else {
    PetscCall(monitor.open(comm, dir + "/monitor.csv", columns));
    PetscCall(output());
  }
  const bool monitors_between = settings.monitor_every > 0;
  PetscInt checkpoints_written = 0, last_checkpoint_step = s.step;
  auto checkpoint = [&]() {
    PetscFunctionBeginUser;
    PetscCall(PetscLogStagePush(checkpoint_stage));
    char name[64];
    std::snprintf(name, sizeof name, "checkpoint_%09d.h5", (int)s.step);
    const std::string path = dir + "/" + name;
    const std::string last_complete = checkpoints.empty() ? restart_path : checkpoints.back();
    PetscCall(writeCheckpointFile(comm, path, case_text, last_complete, [&](CheckpointWriter &file) {
      PetscFunctionBeginUser;
      s.monitor_rows = monitor.rows();
      PetscCall(file.pushGroup("/run"));
      PetscCall(file.writeValues("loop", s.values()));
      PetscCall(file.writeValues("exact", {simulation.checkpointReady() ? 1.0 : 0.0}));
      double cpu = 0, wall = 0;
      PetscCall(cost.now(comm, &cpu, &wall));
      PetscCall(file.writeValues("cost", {cost.cpu_before + cpu, cost.wall_before + wall}));
      PetscCall(file.popGroup());
      PetscCall(simulation.writeCheckpoint(file));
      PetscFunctionReturn(0);
    }));
    ++checkpoints_written;
    last_checkpoint_step = s.step;
    checkpoints.push_back(path);
    while ((PetscInt)checkpoints.size() > settings.checkpoints_kept) {
      if (rank == 0) std::remove(checkpoints.front().c_str());
      checkpoints.pop_front();
    }
    PetscCall(PetscLogStagePop());
    PetscFunctionReturn(0);
  };

  ProgressLine progress(comm, settings.quiet, start_time, settings.end_time);
  bool warned = false; // -dt_guard false: one warning, at the first step above a limit
  StepLimitCount limits;
  while (s.time < settings.end_time - time_tolerance) {
    if (settings.max_steps > 0 && s.step >= settings.max_steps) break;
    std::string limit;
    PetscReal stable_dt;
    PetscCall(simulation.stableTimeStep(&stable_dt, &limit));
    PetscCheck(std::isfinite(stable_dt) && stable_dt > 0, comm, PETSC_ERR_NOT_CONVERGED,
               "The solution diverged at step %d, t = %g s (no finite stable time step). The last "
               "output and checkpoint in %s are intact. Reduce the time step (%s).",
               (int)s.step, s.time, dir.c_str(), limit.c_str());
    if (settings.dt_fixed > 0) {
      if (!settings.dt_guard && settings.dt_fixed > stable_dt && !warned) {
        PetscCall(PetscPrintf(comm,
                              "tsunagi: warning: -dt_guard false: -dt %s s is above the %s of %s s at step %d "
                              "(t = %s s); it is not refused, and the run may diverge\n",
                              formatReal(settings.dt_fixed).c_str(), limit.c_str(), safeValue(stable_dt).c_str(),
                              (int)s.step, formatReal(s.time).c_str()));
        warned = true;
      }
      PetscCheck(!settings.dt_guard || settings.dt_fixed <= stable_dt, comm, PETSC_ERR_USER_INPUT,
                 "-dt %s s is above the %s of %s s at step %d (t = %s s). Use -dt %s or less, or "
                 "leave -dt out for an adaptive step.",
                 formatReal(settings.dt_fixed).c_str(), limit.c_str(), safeValue(stable_dt).c_str(),
                 (int)s.step, formatReal(s.time).c_str(), safeValue(stable_dt).c_str());
      s.dt = settings.dt_fixed;
      limit = "-dt";
    } else {
      s.dt = stable_dt;
      limit = stepLimitKey(limit);
      if (settings.dt_max > 0 && settings.dt_max < s.dt) s.dt = settings.dt_max, limit = "-dt_max";
    }
    // Land exactly on output times; split the last stretch in two rather than leave a sliver.
    const double remaining = s.next_output - s.time;
    const double before_landing = s.dt;
    if (s.dt >= remaining - time_tolerance) s.dt = remaining;
    else if (s.dt > 0.5 * remaining && settings.dt_fixed == 0) s.dt = 0.5 * remaining;
    if (s.dt < before_landing) limit = "landing on an output time";
    limits.add(limit);

    PetscCall(simulation.advance(s.time, s.dt));
    ++s.step;
    s.time = (std::fabs(s.time + s.dt - s.next_output) <= time_tolerance) ? s.next_output : s.time + s.dt;
    PetscCall(stopIfNotFinite(comm, simulation, s.time, s.step, s.last_output_time,
                              checkpoints.empty() ? restart_path : checkpoints.back()));
    progress.update(s.step, s.time, s.dt, limit, simulation.progressNote());

    if (s.time >= s.next_output - time_tolerance) {
      PetscCall(output());
      s.next_output = std::min(s.next_output + output_every, (double)settings.end_time);
    } else if (monitors_between && s.time >= s.next_monitor - time_tolerance) {
      PetscCall(writeMonitorRow(monitor, simulation, meter, s.time, s.step, s.dt));
    }
    if (monitors_between)
      while (s.next_monitor <= s.time + time_tolerance) s.next_monitor += settings.monitor_every;
    // A checkpoint is due by time or by steps; it waits for a step the scene can restart from.
    const bool due = (settings.checkpoint_every > 0 && s.time >= s.next_checkpoint - time_tolerance) ||
                     (settings.checkpoint_every_steps > 0 && s.step >= s.next_checkpoint_step);
    if (due && simulation.checkpointReady()) {
      if (settings.checkpoint_every > 0)
        while (s.next_checkpoint <= s.time + time_tolerance) s.next_checkpoint += settings.checkpoint_every;
      if (settings.checkpoint_every_steps > 0)
        while (s.next_checkpoint_step <= s.step) s.next_checkpoint_step += settings.checkpoint_every_steps;
      PetscCall(checkpoint());
    }
  }
  if (s.time > s.last_output_time) {
    // Stopped by -max_steps between two output times: the final state is output too.
    PetscCall(output());
  }
  // With checkpoints on, the end state too, so that the run can be continued to a later
  // -end_time. If the scene is not at a step it restarts from exactly, the restart says so.
  if ((settings.checkpoint_every > 0 || settings.checkpoint_every_steps > 0) && last_checkpoint_step != s.step)
    PetscCall(checkpoint());
  progress.finish(s.step, s.time);
  PetscCall(monitor.close());

  PetscCall(PetscTime(&wall_end));
  summary->set("status", "completed");
  summary->set("steps", s.step);
  summary->set("time_step_limits", limits.json()); // this run's steps per limit that set them
  summary->set("end_time", s.time);
  summary->set("outputs", s.output_index);
  summary->set("checkpoints_written", checkpoints_written);
  if (!restart_path.empty()) summary->set("restarted_from", restart_path);
  summary->set("wall_time_s", (double)(wall_end - wall_start));
  double cpu = 0, wall = 0;
  PetscCall(cost.now(comm, &cpu, &wall));
  summary->set("cpu_time_s", cpu); // this run's, all ranks, set-up included
  summary->set("cumulative_cpu_time_s", cost.cpu_before + cpu);   // with the parts before a restart
  summary->set("cumulative_wall_time_s", cost.wall_before + wall); // the run loops' wall time, likewise
  meter.sample(simulation.memoryUse());
  PetscCall(meter.report(comm, summary));
  PetscCall(simulation.finish(summary));
  PetscFunctionReturn(0);
}

} // namespace tsunagi
