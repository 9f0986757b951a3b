#include "core/run_loop.h"

#include "core/progress.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tsunagi {

PetscErrorCode readRunSettings(OptionRegistry &options, RunSettings *s) {
  PetscFunctionBeginUser;
  PetscCall(options.getReal("-end_time", s->end_time, "s", "simulated time at which the run ends",
                            &s->end_time, Bound::positive()));
  PetscCall(options.getReal("-dt_max", s->dt_max, "s",
                            "largest time step the adaptive step may take (0: no cap)", &s->dt_max,
                            Bound::nonNegative()));
  PetscCall(options.getReal("-dt", s->dt_fixed, "s",
                            "fixed time step (0: adaptive from the stability limits); a fixed step "
                            "above a stability limit is refused",
                            &s->dt_fixed, Bound::nonNegative()));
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
  PetscCall(options.getString("-output_dir", s->output_dir, "folder for every output of the run",
                              &s->output_dir));
  PetscCheck(!s->output_dir.empty(), PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "-output_dir must not be empty");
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

PetscErrorCode writeMonitorRow(CsvWriter &monitor, Simulation &simulation, double time,
                               PetscInt step, double dt) {
  std::vector<double> values;
  PetscFunctionBeginUser;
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
  if (settings.dt_fixed <= 0) PetscFunctionReturn(0);
  PetscCall(simulation.stableTimeStep(&stable_dt, &limit));
  PetscCheck(settings.dt_fixed <= stable_dt, comm, PETSC_ERR_USER_INPUT,
             "-dt %s s is above the %s of %s s for the initial state; nothing was run. Use -dt %s "
             "or less, or leave -dt out for an adaptive step.",
             formatReal(settings.dt_fixed).c_str(), limit.c_str(), safeValue(stable_dt).c_str(),
             safeValue(stable_dt).c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode runLoop(MPI_Comm comm, const RunSettings &settings, Simulation &simulation,
                       JsonObject *summary) {
  PetscLogDouble wall_start, wall_end;
  PetscFunctionBeginUser;
  PetscCall(PetscTime(&wall_start));
  const std::string dir = settings.output_dir;

  std::vector<std::string> columns = {"time", "step", "dt"};
  for (const std::string &c : simulation.monitorColumns()) columns.push_back(c);
  CsvWriter monitor;
  PetscCall(monitor.open(comm, dir + "/monitor.csv", columns));

  double time = 0.0, dt = 0.0;
  PetscInt step = 0, output_index = 0;
  PetscCall(simulation.writeFields(output_index++, time));
  PetscCall(writeMonitorRow(monitor, simulation, time, step, dt));
  const double output_every = settings.output_every > 0 ? settings.output_every : settings.end_time;
  double next_output = std::min(output_every, (double)settings.end_time);
  double last_output_time = 0.0;
  const bool monitors_between = settings.monitor_every > 0;
  double next_monitor = settings.monitor_every;
  // Times closer than this to a target count as having reached it.
  const double time_tolerance = 1e-12 * settings.end_time;

  ProgressLine progress(comm, settings.quiet, 0.0, settings.end_time);
  while (time < settings.end_time - time_tolerance) {
    if (settings.max_steps > 0 && step >= settings.max_steps) break;
    std::string limit;
    PetscReal stable_dt;
    PetscCall(simulation.stableTimeStep(&stable_dt, &limit));
    PetscCheck(std::isfinite(stable_dt) && stable_dt > 0, comm, PETSC_ERR_NOT_CONVERGED,
               "The solution diverged at step %d, t = %g s (no finite stable time step). The last "
               "output in %s is intact. Reduce the time step (%s).",
               (int)step, time, dir.c_str(), limit.c_str());
    if (settings.dt_fixed > 0) {
      PetscCheck(settings.dt_fixed <= stable_dt, comm, PETSC_ERR_USER_INPUT,
                 "-dt %s s is above the %s of %s s at step %d (t = %s s). Use -dt %s or less, or "
                 "leave -dt out for an adaptive step.",
                 formatReal(settings.dt_fixed).c_str(), limit.c_str(), safeValue(stable_dt).c_str(),
                 (int)step, formatReal(time).c_str(), safeValue(stable_dt).c_str());
      dt = settings.dt_fixed;
    } else {
      dt = stable_dt;
      if (settings.dt_max > 0) dt = std::min(dt, (double)settings.dt_max);
    }
    // Land exactly on output times; split the last stretch in two rather than leave a sliver.
    const double remaining = next_output - time;
    if (dt >= remaining - time_tolerance) dt = remaining;
    else if (dt > 0.5 * remaining && settings.dt_fixed == 0) dt = 0.5 * remaining;

    PetscCall(simulation.advance(time, dt));
    ++step;
    time = (std::fabs(time + dt - next_output) <= time_tolerance) ? next_output : time + dt;
    progress.update(step, time, dt);

    if (time >= next_output - time_tolerance) {
      PetscCall(simulation.writeFields(output_index++, time));
      PetscCall(writeMonitorRow(monitor, simulation, time, step, dt));
      last_output_time = time;
      next_output = std::min(next_output + output_every, (double)settings.end_time);
    } else if (monitors_between && time >= next_monitor - time_tolerance) {
      PetscCall(writeMonitorRow(monitor, simulation, time, step, dt));
    }
    if (monitors_between)
      while (next_monitor <= time + time_tolerance) next_monitor += settings.monitor_every;
  }
  if (time > last_output_time) {
    // Stopped by -max_steps between two output times: the final state is output too.
    PetscCall(simulation.writeFields(output_index++, time));
    PetscCall(writeMonitorRow(monitor, simulation, time, step, dt));
  }
  progress.finish(step, time);
  PetscCall(monitor.close());

  PetscCall(PetscTime(&wall_end));
  summary->set("status", "completed");
  summary->set("steps", step);
  summary->set("end_time", time);
  summary->set("outputs", output_index);
  summary->set("wall_time_s", (double)(wall_end - wall_start));
  PetscCall(simulation.finish(summary));
  PetscFunctionReturn(0);
}

} // namespace tsunagi
