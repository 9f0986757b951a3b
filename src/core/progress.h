#pragma once
#include <petscsys.h>

#include <string>

namespace tsunagi {

// A progress line on rank 0: step, time, dt, percent done and estimated time left.
// On a terminal it rewrites one line at most four times a second; into a file or pipe it
// prints a new line every few seconds, so logs stay short.
class ProgressLine {
public:
  ProgressLine(MPI_Comm comm, bool quiet, double start_time, double end_time);
  // `limit`: what set this step (step_limits.h); `note`: what the scene adds (e.g. its
  // particle count); must be cheap and local.
  void update(PetscInt step, double time, double dt, const std::string &limit, const std::string &note = "");
  void finish(PetscInt step, double time);

private:
  void print(PetscInt step, double time, double dt, bool final_line, const std::string &limit = "",
             const std::string &note = "");
  bool active_ = false;
  bool terminal_ = false;
  double start_time_, end_time_;
  double wall_start_ = 0, wall_last_ = -1e300;
};

} // namespace tsunagi
