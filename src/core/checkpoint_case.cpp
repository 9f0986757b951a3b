#include "core/checkpoint_case.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

namespace tsunagi {

namespace {

const std::set<std::string> &mayChange() {
  static const std::set<std::string> names = {
      "-end_time", "-max_steps", "-dt", "-dt_max", "-dt_guard", "-quiet", "-output_dir", "-output_every",
      "-monitor_every", "-checkpoint_every", "-checkpoint_every_steps", "-checkpoint_keep", "-dem_contact_output",
      "-probe_line", "-fluid_processors", "-dem_processors", "-average_from", "-restart", "-help_format"};
  return names;
}

// The lines of a checkpoint case as (name, value), in order.
std::vector<std::pair<std::string, std::string>> entries(const std::string &text) {
  std::vector<std::pair<std::string, std::string>> result;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const size_t space = line.find(' ');
    if (space == std::string::npos) result.emplace_back(line, "");
    else result.emplace_back(line.substr(0, space), line.substr(space + 1));
  }
  return result;
}

} // namespace

std::string checkpointCaseOf(const std::string &resolved_case) {
  std::istringstream lines(resolved_case);
  std::string line, text;
  const std::string not_set = " (not set)";
  while (std::getline(lines, line)) {
    // The solver and logging options the registry does not declare follow this line.
    if (line.rfind("# PETSc options given", 0) == 0) break;
    if (line.rfind("# -", 0) == 0 && line.size() > not_set.size() &&
        line.compare(line.size() - not_set.size(), not_set.size(), not_set) == 0)
      line = line.substr(2); // "# -name (not set)"
    else if (line.empty() || line[0] == '#')
      continue;
    const std::string name = line.substr(0, line.find(' '));
    if (!mayChange().count(name)) text += line + "\n";
  }
  return text;
}

PetscErrorCode readCheckpointCase(MPI_Comm comm, const std::string &case_file, std::string *text) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  int length = 0;
  if (rank == 0) {
    std::ifstream file(case_file);
    std::stringstream whole;
    whole << file.rdbuf();
    *text = checkpointCaseOf(whole.str());
    length = (int)text->size();
  }
  PetscCallMPI(MPI_Bcast(&length, 1, MPI_INT, 0, comm));
  text->resize((size_t)length);
  PetscCallMPI(MPI_Bcast(text->data(), length, MPI_CHAR, 0, comm));
  PetscFunctionReturn(0);
}

std::string checkpointCaseDifference(const std::string &written, const std::string &now) {
  std::map<std::string, std::string> before;
  for (const auto &[name, value] : entries(written)) before[name] = value;
  std::set<std::string> seen;
  auto shown = [](const std::string &value) { return value.empty() ? std::string("(no value)") : value; };
  for (const auto &[name, value] : entries(now)) {
    seen.insert(name);
    const auto found = before.find(name);
    if (found == before.end()) return name + " is " + shown(value) + " here and not an option of the checkpoint's run";
    if (found->second != value)
      return name + " is " + shown(value) + " here and " + shown(found->second) + " in the checkpoint";
  }
  for (const auto &[name, value] : before)
    if (!seen.count(name)) return name + " is " + shown(value) + " in the checkpoint and not an option of this run";
  return "";
}

std::string digestOf(const std::string &text) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) hash = (hash ^ c) * 0x100000001b3ULL;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", (unsigned long long)hash);
  return hex;
}

} // namespace tsunagi
