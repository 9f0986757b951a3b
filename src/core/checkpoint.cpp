#include "core/checkpoint.h"

#include "core/checkpoint_verify.h"

#include <petscdmda.h>
#include <petsclayouthdf5.h>
#include <petscviewerhdf5.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace tsunagi {

namespace {

#ifndef TSUNAGI_CODE_VERSION
#define TSUNAGI_CODE_VERSION "unknown"
#endif

// Names the vector for the viewer (the dataset takes the object's name) and gives it its
// old name back afterwards: output code names the same vectors for ParaView.
template <class Io> PetscErrorCode withName(Vec v, const std::string &name, Io &&io) {
  const char *old = nullptr;
  PetscFunctionBeginUser;
  PetscCall(PetscObjectGetName((PetscObject)v, &old));
  const std::string previous = old ? old : "";
  PetscCall(PetscObjectSetName((PetscObject)v, name.c_str()));
  PetscCall(io(v));
  PetscCall(PetscObjectSetName((PetscObject)v, previous.c_str()));
  PetscFunctionReturn(0);
}

// The checksum (checkpoint_verify.h) of a vector's values in natural order: a grid field's
// through its natural vector, any other vector's in its own order. Collective.
PetscErrorCode naturalChecksum(Vec v, std::uint64_t *checksum) {
  DM dm = nullptr;
  PetscBool is_grid = PETSC_FALSE;
  PetscFunctionBeginUser;
  PetscCall(VecGetDM(v, &dm));
  if (dm) PetscCall(PetscObjectTypeCompare((PetscObject)dm, DMDA, &is_grid));
  Vec natural = v;
  if (is_grid) {
    PetscCall(DMDACreateNaturalVector(dm, &natural));
    PetscCall(DMDAGlobalToNaturalBegin(dm, v, INSERT_VALUES, natural));
    PetscCall(DMDAGlobalToNaturalEnd(dm, v, INSERT_VALUES, natural));
  }
  PetscInt first, end;
  PetscCall(VecGetOwnershipRange(natural, &first, &end));
  const PetscScalar *a;
  PetscCall(VecGetArrayRead(natural, &a));
  std::uint64_t mine = checksumOfValues((std::uint64_t)first, a, (size_t)(end - first));
  PetscCall(VecRestoreArrayRead(natural, &a));
  if (is_grid) PetscCall(VecDestroy(&natural));
  MPI_Comm comm;
  PetscCall(PetscObjectGetComm((PetscObject)v, &comm));
  PetscCallMPI(MPI_Allreduce(&mine, checksum, 1, MPI_UINT64_T, MPI_SUM, comm));
  PetscFunctionReturn(0);
}

// Flushes a file (or folder) to disk; 0 or errno.
int syncPath(const std::string &path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return errno;
  const int error = ::fsync(fd) == 0 ? 0 : errno;
  ::close(fd);
  return error;
}

} // namespace

CheckpointWriter::~CheckpointWriter() {
  if (viewer_) PetscViewerDestroy(&viewer_);
}

PetscErrorCode CheckpointWriter::open(MPI_Comm comm, const std::string &path, const std::string &case_text) {
  PetscMPIInt ranks;
  PetscFunctionBeginUser;
  comm_ = comm;
  path_ = path;
  PetscCall(PetscViewerHDF5Open(comm, (path + ".tmp").c_str(), FILE_MODE_WRITE, &viewer_));
  PetscCallMPI(MPI_Comm_size(comm, &ranks));
  const PetscInt ranks_written = ranks, version = kCheckpointVersion;
  PetscCall(PetscViewerHDF5WriteAttribute(viewer_, "/", "format", PETSC_STRING, kCheckpointFormat));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer_, "/", "version", PETSC_INT, &version));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer_, "/", "ranks", PETSC_INT, &ranks_written));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer_, "/", "code_version", PETSC_STRING, TSUNAGI_CODE_VERSION));
  PetscCall(PetscViewerHDF5WriteAttribute(viewer_, "/", "case", PETSC_STRING, case_text.c_str()));
  const std::string digest = headerDigest(kCheckpointVersion, ranks, TSUNAGI_CODE_VERSION, case_text);
  PetscCall(PetscViewerHDF5WriteAttribute(viewer_, "/", "header_digest", PETSC_STRING, digest.c_str()));
  PetscFunctionReturn(0);
}

void CheckpointWriter::abandon() {
  if (!viewer_) return;
  hid_t id = -1;
  PetscViewerHDF5GetFileId(viewer_, &id);
  // A write that failed half-way leaves its datasets and groups open, and HDF5 refuses to
  // close a file with open objects.
  closeOpenObjects((std::int64_t)id);
  PetscViewerDestroy(&viewer_);
  if (H5Iis_valid(id) > 0) H5Fclose(id);
  viewer_ = nullptr;
}

PetscErrorCode CheckpointWriter::openCounting(MPI_Comm comm) {
  comm_ = comm;
  counting_ = true;
  return 0;
}

PetscErrorCode CheckpointWriter::pushGroup(const std::string &group) {
  return counting_ ? 0 : PetscViewerHDF5PushGroup(viewer_, group.c_str());
}
PetscErrorCode CheckpointWriter::popGroup() { return counting_ ? 0 : PetscViewerHDF5PopGroup(viewer_); }

PetscErrorCode CheckpointWriter::writeVec(const std::string &name, Vec v) { return writeData(name, v, "field"); }

PetscErrorCode CheckpointWriter::writeData(const std::string &name, Vec v, const char *kind) {
  std::uint64_t checksum;
  PetscFunctionBeginUser;
  if (counting_) {
    PetscInt size;
    PetscCall(VecGetSize(v, &size));
    bytes_ += 8.0 * (double)size + kDatasetOverhead;
    PetscFunctionReturn(0);
  }
  PetscCall(naturalChecksum(v, &checksum));
  const std::string text = checksumText(kind, checksum);
  PetscCall(withName(v, name, [&](Vec w) {
    PetscFunctionBeginUser;
    PetscCall(VecView(w, viewer_));
    PetscCall(PetscViewerHDF5WriteObjectAttribute(viewer_, (PetscObject)w, kChecksumAttribute, PETSC_STRING,
                                                  text.c_str()));
    PetscFunctionReturn(0);
  }));
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointWriter::writeValues(const std::string &name, const std::vector<double> &values) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  // The count first: the dataset is never empty (HDF5 through PETSc has no empty datasets)
  // and the reader can check it.
  std::vector<PetscScalar> data;
  if (rank == 0) {
    data.push_back((PetscScalar)values.size());
    data.insert(data.end(), values.begin(), values.end());
  }
  Vec v;
  PetscCall(VecCreateMPIWithArray(comm_, 1, (PetscInt)data.size(), PETSC_DECIDE, data.data(), &v));
  PetscCall(writeData(name, v, "values"));
  PetscCall(VecDestroy(&v));
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointWriter::writeRankValues(const std::string &name, const std::vector<double> &local) {
  PetscMPIInt ranks;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm_, &ranks));
  double mine = (double)local.size(), total = 0;
  std::vector<double> counts((size_t)ranks);
  PetscCallMPI(MPI_Allgather(&mine, 1, MPI_DOUBLE, counts.data(), 1, MPI_DOUBLE, comm_));
  for (double c : counts) total += c;
  PetscCall(writeValues(name + "_counts", counts));
  if (total == 0) PetscFunctionReturn(0);
  Vec v;
  PetscCall(VecCreateMPIWithArray(comm_, 1, (PetscInt)local.size(), PETSC_DECIDE, local.data(), &v));
  PetscCall(writeData(name, v, "rank_values"));
  PetscCall(VecDestroy(&v));
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointWriter::writeSeries(const std::string &name, const OutputSeries &series) {
  std::vector<double> values;
  PetscFunctionBeginUser;
  bool contacts = false;
  for (const OutputEntry &e : series.entries()) {
    values.insert(values.end(), {e.time, (double)outputFileIndex("fields", e.fields_file),
                                 (double)outputFileIndex("particles", e.particles_file), (double)e.particles});
    contacts = contacts || !e.contacts_file.empty();
  }
  PetscCall(writeValues(name, values));
  if (contacts) { // <name>_contacts: each entry's contacts file number (-1: none) and its count
    values.clear();
    for (const OutputEntry &e : series.entries())
      values.insert(values.end(), {(double)outputFileIndex("contacts", e.contacts_file), (double)e.contacts});
    PetscCall(writeValues(name + "_contacts", values));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointWriter::commit() {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCall(PetscViewerDestroy(&viewer_));
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  int error = 0;
  if (rank == 0) {
    const std::string temporary = path_ + ".tmp";
    error = syncPath(temporary);
    if (!error && std::rename(temporary.c_str(), path_.c_str()) != 0) error = errno;
    if (!error) error = syncPath(folderOf(path_)); // the rename itself
  }
  PetscCallMPI(MPI_Bcast(&error, 1, MPI_INT, 0, comm_));
  if (error) errno = error; // for writeCheckpointFile's message
  PetscCheck(!error, comm_, PETSC_ERR_FILE_WRITE, "Cannot complete the checkpoint %s (%s)", path_.c_str(),
             std::strerror(error));
  PetscFunctionReturn(0);
}

CheckpointReader::~CheckpointReader() {
  if (viewer_) PetscViewerDestroy(&viewer_);
}

PetscErrorCode CheckpointReader::open(MPI_Comm comm, const std::string &path) {
  PetscMPIInt ranks;
  PetscFunctionBeginUser;
  comm_ = comm;
  path_ = path;
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  int readable = 0;
  if (rank == 0) {
    if (FILE *f = std::fopen(path.c_str(), "rb")) {
      readable = 1;
      std::fclose(f);
    }
  }
  PetscCallMPI(MPI_Bcast(&readable, 1, MPI_INT, 0, comm));
  PetscCheck(readable, comm, PETSC_ERR_FILE_OPEN,
             "Cannot read the checkpoint '%s' given to -restart; give a checkpoint_*.h5 file, or the output folder "
             "that holds them",
             path.c_str());
  // The whole file is checked before PETSc's viewer reads any of it: what the reads below
  // find is complete, undamaged and of this format.
  PetscCall(verifyCheckpointFile(comm, path));
  PetscCall(PetscViewerHDF5Open(comm, path.c_str(), FILE_MODE_READ, &viewer_));
  PetscInt written = 0;
  PetscCall(PetscViewerHDF5ReadAttribute(viewer_, "/", "ranks", PETSC_INT, nullptr, &written));
  PetscBool has_case;
  PetscCall(PetscViewerHDF5HasAttribute(viewer_, "/", "case", &has_case));
  if (has_case) {
    char *text = nullptr;
    PetscCall(PetscViewerHDF5ReadAttribute(viewer_, "/", "case", PETSC_STRING, nullptr, &text));
    case_ = text;
    PetscCall(PetscFree(text));
  }
  PetscCallMPI(MPI_Comm_size(comm, &ranks));
  written_ranks_ = (PetscMPIInt)written;
  same_ranks_ = written_ranks_ == ranks;
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointReader::pushGroup(const std::string &group) {
  return PetscViewerHDF5PushGroup(viewer_, group.c_str());
}
PetscErrorCode CheckpointReader::popGroup() { return PetscViewerHDF5PopGroup(viewer_); }

PetscErrorCode CheckpointReader::has(const std::string &name, bool *present) {
  PetscBool found;
  PetscFunctionBeginUser;
  PetscCall(PetscViewerHDF5HasDataset(viewer_, name.c_str(), &found));
  *present = found == PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointReader::require(const std::string &name) {
  bool present;
  PetscFunctionBeginUser;
  PetscCall(has(name, &present));
  PetscCheck(present, comm_, PETSC_ERR_USER_INPUT,
             "The checkpoint %s has no dataset '%s' that this case reads: it was edited, or written by another "
             "version of Tsunagi with the same options",
             path_.c_str(), name.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointReader::readVec(const std::string &name, Vec v) {
  PetscFunctionBeginUser;
  PetscCall(require(name));
  PetscCall(withName(v, name, [&](Vec w) { return VecLoad(w, viewer_); }));
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointReader::readValues(const std::string &name, std::vector<double> *values,
                                            PetscInt expected) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  Vec v;
  PetscCall(VecCreate(comm_, &v));
  PetscCall(VecSetType(v, VECMPI));
  PetscCall(require(name));
  PetscCall(PetscObjectSetName((PetscObject)v, name.c_str()));
  PetscCall(VecLoad(v, viewer_)); // PETSc's own layout first, to learn the size
  PetscInt size;
  PetscCall(VecGetSize(v, &size));
  std::vector<double> all((size_t)size);
  {
    // Gather to every rank (small: counters and times).
    Vec whole;
    VecScatter to_all;
    PetscCall(VecScatterCreateToAll(v, &to_all, &whole));
    PetscCall(VecScatterBegin(to_all, v, whole, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecScatterEnd(to_all, v, whole, INSERT_VALUES, SCATTER_FORWARD));
    const PetscScalar *a;
    PetscCall(VecGetArrayRead(whole, &a));
    std::copy(a, a + size, all.begin());
    PetscCall(VecRestoreArrayRead(whole, &a));
    PetscCall(VecScatterDestroy(&to_all));
    PetscCall(VecDestroy(&whole));
  }
  PetscCall(VecDestroy(&v));
  PetscCheck(size >= 1 && all[0] == (double)(size - 1), comm_, PETSC_ERR_FILE_READ,
             "The checkpoint %s is damaged: dataset '%s' has %d values for a stated count of %g", path_.c_str(),
             name.c_str(), (int)size - 1, size >= 1 ? all[0] : -1.0);
  PetscCheck(expected < 0 || expected == size - 1, comm_, PETSC_ERR_USER_INPUT,
             "The checkpoint %s holds %d values of '%s' where this scene has %d: it was written by a scene with other "
             "settings; restart with the options of the run that wrote it",
             path_.c_str(), (int)size - 1, name.c_str(), (int)expected);
  values->assign(all.begin() + 1, all.end());
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointReader::readValue(const std::string &name, double *value) {
  std::vector<double> values;
  PetscFunctionBeginUser;
  PetscCall(readValues(name, &values, 1));
  *value = values[0];
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointReader::readRankValues(const std::string &name, std::vector<double> *local) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  std::vector<double> counts;
  PetscCall(readValues(name + "_counts", &counts, written_ranks_));
  // The counts are checked before anything is allocated by them (the file's check did it
  // too; this one keeps the reader safe on its own).
  PetscInt stored = 0, block = 1;
  bool present = false;
  PetscCall(has(name, &present));
  if (present) PetscCall(PetscViewerHDF5ReadSizes(viewer_, name.c_str(), &block, &stored));
  std::vector<double> with_count = {(double)counts.size()};
  with_count.insert(with_count.end(), counts.begin(), counts.end());
  const std::string problem = checkRankCounts(name, with_count, written_ranks_, (double)stored);
  PetscCheck(problem.empty(), comm_, PETSC_ERR_FILE_READ, "the checkpoint %s %s", path_.c_str(), problem.c_str());
  double total = 0;
  for (double c : counts) total += c;
  PetscInt mine = 0;
  if (same_ranks_) mine = (PetscInt)counts[(size_t)rank];
  else if (rank == 0) mine = (PetscInt)total;
  local->assign((size_t)mine, 0.0);
  if (total == 0) PetscFunctionReturn(0);
  // VecLoad replaces a vector's array by its own (VecReplaceArray), so the values are copied
  // out afterwards rather than loaded into a vector wrapping `local`.
  Vec v;
  PetscCall(VecCreateMPI(comm_, mine, (PetscInt)total, &v));
  PetscCall(readVec(name, v));
  const PetscScalar *a;
  PetscCall(VecGetArrayRead(v, &a));
  std::copy(a, a + mine, local->begin());
  PetscCall(VecRestoreArrayRead(v, &a));
  PetscCall(VecDestroy(&v));
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointReader::readSeries(const std::string &name, OutputSeries *series) {
  std::vector<double> values;
  PetscFunctionBeginUser;
  PetscCall(readValues(name, &values));
  PetscCheck(values.size() % 4 == 0, comm_, PETSC_ERR_FILE_READ, "The checkpoint %s is damaged: '%s' has %d values",
             path_.c_str(), name.c_str(), (int)values.size());
  std::vector<OutputEntry> entries(values.size() / 4);
  for (size_t e = 0; e < entries.size(); ++e) {
    const double *v = &values[4 * e];
    entries[e].time = v[0];
    if (v[1] >= 0) entries[e].fields_file = outputFileName("fields", (PetscInt)v[1]);
    if (v[2] >= 0) entries[e].particles_file = outputFileName("particles", (PetscInt)v[2]);
    entries[e].particles = (PetscInt)v[3];
  }
  bool contacts = false;
  PetscCall(has(name + "_contacts", &contacts));
  if (contacts) {
    PetscCall(readValues(name + "_contacts", &values, (PetscInt)(2 * entries.size())));
    for (size_t e = 0; e < entries.size(); ++e) {
      if (values[2 * e] >= 0) entries[e].contacts_file = outputFileName("contacts", (PetscInt)values[2 * e]);
      entries[e].contacts = (PetscInt)values[2 * e + 1];
    }
  }
  series->restore(std::move(entries));
  PetscFunctionReturn(0);
}

PetscErrorCode findLatestCheckpoint(MPI_Comm comm, const std::string &dir, std::string *path) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  std::string best;
  if (rank == 0) {
    if (DIR *folder = opendir(dir.c_str())) {
      while (const dirent *entry = readdir(folder)) {
        const std::string name = entry->d_name;
        // checkpoint_<step>.h5; a .tmp is one whose writing did not finish.
        const bool match = name.rfind("checkpoint_", 0) == 0 && name.size() > 14 &&
                           name.compare(name.size() - 3, 3, ".h5") == 0;
        if (match && name > best) best = name; // the step has a fixed width: newest sorts last
      }
      closedir(folder);
    }
  }
  int length = (int)best.size();
  PetscCallMPI(MPI_Bcast(&length, 1, MPI_INT, 0, comm));
  best.resize((size_t)length);
  PetscCallMPI(MPI_Bcast(best.data(), length, MPI_CHAR, 0, comm));
  *path = best.empty() ? "" : dir + "/" + best;
  PetscFunctionReturn(0);
}

} // namespace tsunagi
