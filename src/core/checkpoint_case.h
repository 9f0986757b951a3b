#pragma once
// The case a checkpoint belongs to. A checkpoint records the resolved options of the run
// that wrote it (from its case.opts), less those a restart may change; a restart whose own
// options differ in any other is refused, naming the option.
//
// A restart may change: how long and how it steps (-end_time, -max_steps, -dt, -dt_max,
// -dt_guard), what it writes and where (-output_dir, -output_every, -monitor_every,
// -checkpoint_every, -checkpoint_every_steps, -checkpoint_keep, -dem_contact_output,
// -probe_line, -quiet, -help_format), how it is split over ranks (-fluid_processors, -dem_processors),
// -average_from (checked by the averages themselves), -restart, and the PETSc solver and
// logging options. Everything else (the scene, grid, models, materials, boundary
// conditions, seeds) must be the same.
#include <petscsys.h>

#include <string>

namespace tsunagi {

// The options of a resolved case file (OptionRegistry::writeResolved) that a restart must
// keep, one "name value" line each in the file's order ("name (not set)" for an option
// without a value). Rank 0 reads; every rank gets the text.
PetscErrorCode readCheckpointCase(MPI_Comm comm, const std::string &case_file, std::string *text);
// The same from the text of such a file.
std::string checkpointCaseOf(const std::string &resolved_case);
// "" if a restart with the case `now` may continue a checkpoint of the case `written`,
// otherwise which option differs and how, e.g. "-fluid_grid is 16,90 here and 8,8 in the
// checkpoint".
std::string checkpointCaseDifference(const std::string &written, const std::string &now);
// A 64-bit digest (16 hex digits) of a text: FNV-1a.
std::string digestOf(const std::string &text);

} // namespace tsunagi
