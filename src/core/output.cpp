#include "core/output.h"

#include "core/options.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <sys/stat.h>

namespace tsunagi {

PetscErrorCode makeOutputDirectory(MPI_Comm comm, const std::string &path) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  int error = 0;
  if (rank == 0) {
    // mkdir -p: create each parent in turn.
    for (size_t pos = 1; pos <= path.size() && !error; ++pos) {
      if (pos != path.size() && path[pos] != '/') continue;
      const std::string prefix = path.substr(0, pos);
      if (::mkdir(prefix.c_str(), 0755) != 0 && errno != EEXIST) error = errno;
    }
    struct stat info;
    if (!error && (::stat(path.c_str(), &info) != 0 || !S_ISDIR(info.st_mode))) error = ENOTDIR;
  }
  PetscCallMPI(MPI_Bcast(&error, 1, MPI_INT, 0, comm));
  PetscCheck(!error, comm, PETSC_ERR_FILE_OPEN,
             "Cannot create the output folder '%s' (%s); choose another with -output_dir",
             path.c_str(), std::strerror(error));
  PetscFunctionReturn(0);
}

CsvWriter::~CsvWriter() {
  if (file_) std::fclose(file_);
}

PetscErrorCode CsvWriter::open(MPI_Comm comm, const std::string &path,
                               const std::vector<std::string> &columns) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  comm_ = comm;
  columns_ = columns.size();
  rows_ = 0;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  int error = 0;
  if (rank == 0) {
    file_ = std::fopen(path.c_str(), "w");
    if (!file_) {
      error = 1;
    } else {
      for (size_t i = 0; i < columns.size(); ++i)
        std::fprintf(file_, "%s%s", i ? "," : "", columns[i].c_str());
      std::fprintf(file_, "\n");
      std::fflush(file_);
    }
  }
  PetscCallMPI(MPI_Bcast(&error, 1, MPI_INT, 0, comm));
  PetscCheck(!error, comm, PETSC_ERR_FILE_OPEN, "Cannot write %s", path.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode CsvWriter::resume(MPI_Comm comm, const std::string &path, const std::vector<std::string> &columns,
                                 PetscInt rows) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  std::vector<std::string> kept;
  if (rank == 0) {
    std::string header;
    for (size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
    if (FILE *old = std::fopen(path.c_str(), "r")) {
      std::string line;
      bool first = true;
      for (int c = std::fgetc(old);; c = std::fgetc(old)) {
        if (c != '\n' && c != EOF) {
          line += (char)c;
          continue;
        }
        if (first && line != header) break; // another table: start anew
        if (!first && !line.empty()) kept.push_back(line);
        first = false;
        line.clear();
        if (c == EOF || (PetscInt)kept.size() >= rows) break;
      }
      std::fclose(old);
    }
  }
  PetscCall(open(comm, path, columns));
  if (file_) {
    for (const std::string &row : kept) std::fprintf(file_, "%s\n", row.c_str());
    std::fflush(file_);
  }
  // Every rank knows how many rows the file holds (the next checkpoint records it).
  PetscInt count = (PetscInt)kept.size();
  PetscCallMPI(MPI_Bcast(&count, 1, MPIU_INT, 0, comm));
  rows_ = count;
  PetscFunctionReturn(0);
}

PetscErrorCode CsvWriter::writeRow(const std::vector<double> &values) {
  PetscFunctionBeginUser;
  PetscCheck(values.size() == columns_, comm_, PETSC_ERR_PLIB, "CSV row has %zu values for %zu columns",
             values.size(), columns_);
  if (file_) {
    for (size_t i = 0; i < values.size(); ++i)
      std::fprintf(file_, "%s%.15g", i ? "," : "", values[i]);
    std::fprintf(file_, "\n");
    std::fflush(file_);
  }
  ++rows_;
  PetscFunctionReturn(0);
}

PetscErrorCode CsvWriter::close() {
  PetscFunctionBeginUser;
  if (file_) std::fclose(file_);
  file_ = nullptr;
  PetscFunctionReturn(0);
}

namespace {
std::string quote(const std::string &s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') { out += "\\n"; continue; }
    out += c;
  }
  return out + "\"";
}
} // namespace

JsonObject &JsonObject::set(const std::string &key, double value) {
  entries_.emplace_back(key, std::isfinite(value) ? formatReal(value) : "null");
  return *this;
}
JsonObject &JsonObject::set(const std::string &key, PetscInt value) {
  entries_.emplace_back(key, std::to_string(value));
  return *this;
}
JsonObject &JsonObject::set(const std::string &key, const std::string &value) {
  entries_.emplace_back(key, quote(value));
  return *this;
}
JsonObject &JsonObject::set(const std::string &key, const JsonObject &value) {
  entries_.emplace_back(key, value.str(-1));
  return *this;
}

std::string JsonObject::str(int indent) const {
  // indent < 0 marks a nested object whose indentation is fixed up by the parent.
  const int level = indent < 0 ? 0 : indent;
  std::string pad(2 * (level + 1), ' ');
  std::string out = "{\n";
  for (size_t i = 0; i < entries_.size(); ++i) {
    std::string value = entries_[i].second;
    // Indent nested objects one more level.
    std::string shifted;
    for (char c : value) {
      shifted += c;
      if (c == '\n') shifted += pad;
    }
    out += pad + quote(entries_[i].first) + ": " + shifted + (i + 1 < entries_.size() ? ",\n" : "\n");
  }
  out += std::string(2 * level, ' ') + "}";
  return out;
}

PetscErrorCode writeTextFile(MPI_Comm comm, const std::string &path, const std::string &text) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  int error = 0;
  if (rank == 0) {
    // Write to a temporary name and rename, so the file is never seen half-written.
    const std::string temporary = path + ".tmp";
    FILE *file = std::fopen(temporary.c_str(), "w");
    if (!file) error = 1;
    else {
      if (std::fputs(text.c_str(), file) < 0) error = 1;
      if (std::fclose(file) != 0) error = 1;
      if (!error && std::rename(temporary.c_str(), path.c_str()) != 0) error = 1;
    }
  }
  PetscCallMPI(MPI_Bcast(&error, 1, MPI_INT, 0, comm));
  PetscCheck(!error, comm, PETSC_ERR_FILE_WRITE, "Cannot write %s", path.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode XdmfTimeSeries::addStep(MPI_Comm comm, const std::string &index_path, double time,
                                       const std::string &hdf5_file_name) {
  PetscFunctionBeginUser;
  steps_.emplace_back(time, hdf5_file_name);
  const bool is3d = grid_.dim == 3;
  const int nx = grid_.cells[0], ny = grid_.cells[1], nz = grid_.cells[2];
  std::ostringstream cell_dims, node_dims, origin, spacing;
  if (is3d) {
    cell_dims << nz << " " << ny << " " << nx;
    node_dims << nz + 1 << " " << ny + 1 << " " << nx + 1;
    origin << formatReal(grid_.origin[2]) << " " << formatReal(grid_.origin[1]) << " "
           << formatReal(grid_.origin[0]);
    spacing << formatReal(grid_.spacing[2]) << " " << formatReal(grid_.spacing[1]) << " "
            << formatReal(grid_.spacing[0]);
  } else {
    cell_dims << ny << " " << nx;
    node_dims << ny + 1 << " " << nx + 1;
    origin << formatReal(grid_.origin[1]) << " " << formatReal(grid_.origin[0]);
    spacing << formatReal(grid_.spacing[1]) << " " << formatReal(grid_.spacing[0]);
  }
  std::ostringstream x;
  x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"2.0\">\n"
    << " <Domain>\n  <Grid Name=\"fluid\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto &step : steps_) {
    x << "   <Grid Name=\"fluid\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << formatReal(step.first) << "\"/>\n"
      << "    <Topology TopologyType=\"" << (is3d ? "3DCoRectMesh" : "2DCoRectMesh")
      << "\" Dimensions=\"" << node_dims.str() << "\"/>\n"
      << "    <Geometry GeometryType=\"" << (is3d ? "ORIGIN_DXDYDZ" : "ORIGIN_DXDY") << "\">\n"
      << "     <DataItem Dimensions=\"" << grid_.dim << "\" NumberType=\"Float\" Format=\"XML\">"
      << origin.str() << "</DataItem>\n"
      << "     <DataItem Dimensions=\"" << grid_.dim << "\" NumberType=\"Float\" Format=\"XML\">"
      << spacing.str() << "</DataItem>\n"
      << "    </Geometry>\n";
    for (const XdmfAttribute &a : attributes_) {
      x << "    <Attribute Name=\"" << a.name << "\" AttributeType=\""
        << (a.components == 1 ? "Scalar" : "Vector") << "\" Center=\"Cell\">\n"
        << "     <DataItem Dimensions=\"" << cell_dims.str();
      if (a.components > 1) x << " " << a.components;
      x << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << step.second << ":"
        << a.dataset << "</DataItem>\n    </Attribute>\n";
    }
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  PetscCall(writeTextFile(comm, index_path, x.str()));
  PetscFunctionReturn(0);
}

} // namespace tsunagi
