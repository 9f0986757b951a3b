#pragma once
// Checkpoint files: one HDF5 file (PETSc's HDF5 viewer, written collectively) holding
// everything a run needs to continue. Three kinds of data, each a dataset:
//   - parallel vectors (grid fields): VecView of a DMDA vector writes it in natural order, so
//     it loads back on any rank count and layout (writeVec/readVec);
//   - values that are the same on every rank (time, counters): written by rank 0
//     (writeValues/readValues);
//   - each rank's own values (its particles, its part of a sum), stored rank after rank with
//     their counts (writeRankValues/readRankValues): read back rank by rank when the file
//     was written by the same number of ranks, otherwise all on rank 0, from where the
//     caller redistributes them.
// A checkpoint is written to <path>.tmp, closed, flushed to disk (fsync) and only then
// renamed to <path>: a file with the final name is always complete, and a run killed while
// writing leaves the previous checkpoints as they were. Every dataset carries a checksum,
// and a file is checked whole before a restart reads it (checkpoint_verify.h).
#include "core/output.h"

#include <petscvec.h>
#include <petscviewer.h>

#include <functional>
#include <string>
#include <vector>

namespace tsunagi {

class CheckpointWriter {
public:
  CheckpointWriter() = default;
  CheckpointWriter(const CheckpointWriter &) = delete;
  CheckpointWriter &operator=(const CheckpointWriter &) = delete;
  ~CheckpointWriter();
  // case_text: the options a restart must give the same (checkpoint_case.h).
  PetscErrorCode open(MPI_Comm comm, const std::string &path, const std::string &case_text);
  // Instead of open: writes nothing, counts the bytes the datasets would take.
  PetscErrorCode openCounting(MPI_Comm comm);
  double bytesCounted() const { return bytes_; }
  // Datasets that follow go into this group (e.g. "/fluid") until popGroup.
  PetscErrorCode pushGroup(const std::string &group);
  PetscErrorCode popGroup();
  PetscErrorCode writeVec(const std::string &name, Vec v);
  PetscErrorCode writeValues(const std::string &name, const std::vector<double> &values);
  PetscErrorCode writeRankValues(const std::string &name, const std::vector<double> &local);
  // An output series (output.h): per entry its time, the numbers of its files, its
  // particle count; and, if it lists contacts files, <name>_contacts: per entry the number
  // of its contacts file (-1: none) and its contact count.
  PetscErrorCode writeSeries(const std::string &name, const OutputSeries &series);
  // Closes the file, flushes it to disk and gives it its final name (collective).
  PetscErrorCode commit();
  // After a failure: closes the file, whatever the errors (collective).
  void abandon();

private:
  // A dataset of v's values with its checksum; kind: "field", "values" or "rank_values".
  PetscErrorCode writeData(const std::string &name, Vec v, const char *kind);

  // HDF5's bytes for one dataset besides its values (measured: about 2 kB on 2026-12-24).
  static constexpr double kDatasetOverhead = 1024;

  MPI_Comm comm_ = MPI_COMM_NULL;
  PetscViewer viewer_ = nullptr;
  std::string path_;
  bool counting_ = false;
  double bytes_ = 0;
};

// Writes the checkpoint `path` of the case `case_text` through `fill` (open and commit
// around it). If anything fails
// (a full disk, a file-size limit), the partial <path>.tmp is removed and the run stops
// with one line: "cannot write <path>: <reason>; the last complete checkpoint is
// <last_complete>" ("none written yet" if empty). Collective.
PetscErrorCode writeCheckpointFile(MPI_Comm comm, const std::string &path, const std::string &case_text,
                                   const std::string &last_complete, const std::function<PetscErrorCode(CheckpointWriter &)> &fill);

// Runs `write`, the writing of a run's outputs (`what`, e.g. "the outputs of t = 0.5 s"),
// into `folder`; if it fails, the run stops with one line on the same terms as
// writeCheckpointFile.
PetscErrorCode writeOutputFiles(MPI_Comm comm, const std::string &what, const std::string &folder,
                                const std::string &last_complete, const std::function<PetscErrorCode()> &write);

class CheckpointReader {
public:
  CheckpointReader() = default;
  CheckpointReader(const CheckpointReader &) = delete;
  CheckpointReader &operator=(const CheckpointReader &) = delete;
  ~CheckpointReader();
  // Fails with a clear message if the file is missing or is not a Tsunagi checkpoint.
  PetscErrorCode open(MPI_Comm comm, const std::string &path);
  PetscErrorCode pushGroup(const std::string &group);
  PetscErrorCode popGroup();
  PetscErrorCode has(const std::string &name, bool *present);
  // Into v, which must have the layout of the vector written (same global size).
  PetscErrorCode readVec(const std::string &name, Vec v);
  // `expected` values (any count if < 0), the same on every rank.
  PetscErrorCode readValues(const std::string &name, std::vector<double> *values, PetscInt expected = -1);
  PetscErrorCode readValue(const std::string &name, double *value);
  // This rank's values if sameRanks(), else every rank's values on rank 0 (none elsewhere).
  PetscErrorCode readRankValues(const std::string &name, std::vector<double> *local);
  PetscErrorCode readSeries(const std::string &name, OutputSeries *series);
  PetscMPIInt writtenRanks() const { return written_ranks_; }
  const std::string &caseText() const { return case_; } // the writer's case_text

  bool sameRanks() const { return same_ranks_; }
  const std::string &path() const { return path_; }

private:
  PetscErrorCode require(const std::string &name); // fails, naming it, if the dataset is missing

  MPI_Comm comm_ = MPI_COMM_NULL;
  PetscViewer viewer_ = nullptr;
  std::string path_, case_;
  PetscMPIInt written_ranks_ = 0;
  bool same_ranks_ = false;
};

// The dataset of component d of a per-axis field: <name>_x, _y, _z.
inline std::string componentName(const std::string &name, int d) { return name + "_" + "xyz"[d]; }

// The newest complete checkpoint_*.h5 in a folder ("" if there is none); rank 0 looks,
// every rank gets the answer.
PetscErrorCode findLatestCheckpoint(MPI_Comm comm, const std::string &dir, std::string *path);

} // namespace tsunagi
