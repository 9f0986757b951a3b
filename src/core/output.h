#pragma once
// Small writers for the output folder: CSV tables, a JSON summary, the XDMF index that lets
// ParaView open a series of HDF5 files as one time series. Rank 0 writes text files.
#include <petscsys.h>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace tsunagi {

// Creates the folder (and parents) on rank 0; fails with a clear message if it cannot.
PetscErrorCode makeOutputDirectory(MPI_Comm comm, const std::string &path);

// A CSV table written row by row and flushed after each row, so a run that stops keeps
// every row it completed.
class CsvWriter {
public:
  CsvWriter() = default;
  CsvWriter(const CsvWriter &) = delete;
  CsvWriter &operator=(const CsvWriter &) = delete;
  ~CsvWriter();
  PetscErrorCode open(MPI_Comm comm, const std::string &path,
                      const std::vector<std::string> &columns);
  // A restarted run's table: keeps the first `rows` rows of an existing file with the same
  // columns (those written before the checkpoint), then appends; a new file otherwise.
  PetscErrorCode resume(MPI_Comm comm, const std::string &path, const std::vector<std::string> &columns,
                        PetscInt rows);
  PetscInt rows() const { return rows_; } // data rows in the file so far
  PetscErrorCode writeRow(const std::vector<double> &values);
  PetscErrorCode close();

private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  FILE *file_ = nullptr;
  size_t columns_ = 0;
  PetscInt rows_ = 0;
};

// An ordered JSON object built by value; str() gives the text.
class JsonObject {
public:
  JsonObject &set(const std::string &key, double value);
  JsonObject &set(const std::string &key, PetscInt value);
  JsonObject &set(const std::string &key, const std::string &value);
  JsonObject &set(const std::string &key, const char *value) { return set(key, std::string(value)); }
  JsonObject &set(const std::string &key, const JsonObject &value);
  std::string str(int indent = 0) const;

private:
  std::vector<std::pair<std::string, std::string>> entries_; // key, JSON text
};

PetscErrorCode writeTextFile(MPI_Comm comm, const std::string &path, const std::string &text);

// Describes a uniform (co-rectilinear) grid of cells and the datasets stored per output time.
struct XdmfGrid {
  int dim = 3;
  int cells[3] = {1, 1, 1};  // x, y, z
  double origin[3] = {0, 0, 0};
  double spacing[3] = {1, 1, 1};
};
struct XdmfAttribute {
  std::string name;     // shown in ParaView
  std::string dataset;  // path inside the HDF5 file, e.g. "/pressure"
  int components = 1;   // 1 = scalar, 3 = vector
};

// Keeps the list of output times and rewrites <dir>/<name>.xmf after each one, so the index
// is valid whenever the run stops.
class XdmfTimeSeries {
public:
  XdmfTimeSeries(const XdmfGrid &grid, std::vector<XdmfAttribute> attributes)
      : grid_(grid), attributes_(std::move(attributes)) {}
  PetscErrorCode addStep(MPI_Comm comm, const std::string &index_path, double time,
                         const std::string &hdf5_file_name);

private:
  XdmfGrid grid_;
  std::vector<XdmfAttribute> attributes_;
  std::vector<std::pair<double, std::string>> steps_;
};

} // namespace tsunagi
