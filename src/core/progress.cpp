#include "core/progress.h"

#include <cstdio>
#include <unistd.h>

namespace tsunagi {

ProgressLine::ProgressLine(MPI_Comm comm, bool quiet, double start_time, double end_time)
    : start_time_(start_time), end_time_(end_time) {
  PetscMPIInt rank = 0;
  MPI_Comm_rank(comm, &rank);
  active_ = !quiet && rank == 0;
  terminal_ = isatty(fileno(stdout));
  PetscTime(&wall_start_);
}

void ProgressLine::update(PetscInt step, double time, double dt, const std::string &limit, const std::string &note) {
  if (!active_) return;
  PetscLogDouble now;
  PetscTime(&now);
  const double interval = terminal_ ? 0.25 : 5.0;
  if (now - wall_last_ < interval) return;
  wall_last_ = now;
  print(step, time, dt, false, limit, note);
}

void ProgressLine::finish(PetscInt step, double time) {
  if (!active_) return;
  print(step, time, 0, true);
}

void ProgressLine::print(PetscInt step, double time, double dt, bool final_line, const std::string &limit,
                         const std::string &note) {
  PetscLogDouble now;
  PetscTime(&now);
  const double elapsed = now - wall_start_;
  const double span = end_time_ - start_time_;
  const double fraction = span > 0 ? (time - start_time_) / span : 1.0;
  char eta[32] = "--:--:--";
  if (fraction > 1e-6) {
    const long left = (long)(elapsed * (1.0 - fraction) / fraction + 0.5);
    std::snprintf(eta, sizeof eta, "%02ld:%02ld:%02ld", left / 3600, (left / 60) % 60, left % 60);
  }
  if (final_line)
    std::printf("%sstep %8d  t = %.6e s  done in %.1f s wall\n", terminal_ ? "\r" : "", (int)step,
                time, elapsed);
  else
    std::printf("%sstep %8d  t = %.6e s  dt = %.3e s%s%s%s  %5.1f %%  ETA %s%s%s", terminal_ ? "\r" : "",
                (int)step, time, dt, limit.empty() ? "" : " (", limit.c_str(), limit.empty() ? "" : ")",
                100.0 * fraction, eta, note.empty() ? "" : "  ", note.c_str());
  if (!terminal_ && !final_line) std::printf("\n");
  std::fflush(stdout);
}

} // namespace tsunagi
