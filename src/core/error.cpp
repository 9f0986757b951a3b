#include "core/error.h"

#include <H5Epublic.h>
#include <petscksp.h>

#include <cstdio>
#include <cstring>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace tsunagi {
namespace {

bool isUserError(PetscErrorCode code) {
  switch (code) {
  case PETSC_ERR_USER_INPUT:
  case PETSC_ERR_ARG_OUTOFRANGE:
  case PETSC_ERR_ARG_WRONG:
  case PETSC_ERR_ARG_INCOMP:
  case PETSC_ERR_ARG_UNKNOWN_TYPE: // a misspelt -..._ksp_type, -..._pc_type
  case PETSC_ERR_MISSING_FACTOR:   // a -..._pc_type lu/cholesky PETSc has no solver for here
  case PETSC_ERR_FILE_OPEN:
  case PETSC_ERR_FILE_READ:
  case PETSC_ERR_FILE_WRITE:
  case PETSC_ERR_NOT_CONVERGED:
  case PETSC_ERR_SUP: // an unsupported combination of options
    return true;
  default:
    return false;
  }
}

std::string joined(const std::vector<std::string> &words, const char *separator) {
  std::string text;
  for (const std::string &w : words) text += (text.empty() ? "" : separator) + w;
  return text;
}

// The options given with this value, from PETSc's database ("-name value -name value ...").
std::vector<std::string> optionsWithValue(const std::string &value) {
  std::vector<std::string> names;
  char *all = nullptr;
  if (PetscOptionsGetAll(nullptr, &all) || !all) return names;
  std::istringstream words(all);
  std::string previous, word;
  while (words >> word) {
    if (word == value && previous.size() > 1 && previous[0] == '-') names.push_back(previous);
    previous = word;
  }
  PetscFree(all);
  return names;
}

// The names registered for a PETSc class that options choose by name ("KSP", "PC"); empty
// for another class.
std::vector<std::string> registeredTypes(const std::string &object_class) {
  PetscFunctionList list = object_class == "KSP" ? KSPList : object_class == "PC" ? PCList : nullptr;
  std::vector<std::string> types;
  const char **names = nullptr;
  int n = 0;
  if (!list || PetscFunctionListGet(list, &names, &n)) return types;
  for (int i = 0; i < n; ++i)
    if (names[i]) types.push_back(names[i]);
  PetscFree(names);
  return types;
}

// An unknown type name (PETSC_ERR_ARG_UNKNOWN_TYPE): "Unable to find requested KSP type foo",
// "Unknown or unregistered type: foo". Names the option that gave it, and the choices.
bool unknownTypeMessage(const std::string &message, std::string *text) {
  static const std::regex requested("Unable to find requested (\\S+) type (\\S+)"),
      unregistered("Unknown or unregistered type: (\\S+)");
  std::smatch m;
  std::string object_class, value;
  if (std::regex_search(message, m, requested)) object_class = m[1], value = m[2];
  else if (std::regex_search(message, m, unregistered)) value = m[1];
  else return false;
  std::string option, lower = object_class;
  for (char &c : lower) c = (char)std::tolower((unsigned char)c);
  for (const std::string &name : optionsWithValue(value))
    if (name.size() >= 5 && name.compare(name.size() - 5, 5, "_type") == 0) {
      option = name;
      if (!lower.empty() && name.find(lower + "_type") != std::string::npos) break; // the class's own option
    }
  if (option.empty()) option = object_class.empty() ? "type" : "-" + lower + "_type";
  const std::vector<std::string> types = registeredTypes(object_class);
  *text = "unknown " + option + " '" + value + "'; " +
          (types.empty() ? std::string("see -help for the choices") : "the choices are " + joined(types, ", "));
  return true;
}

// "Unknown option foo for -x_ksp_norm_type. Available options: a b c" (an enumerated PETSc option).
bool unknownChoiceMessage(const std::string &message, std::string *text) {
  static const std::regex pattern("Unknown option (\\S+) for (-\\S+)\\. Available options: (.*)");
  std::smatch m;
  if (!std::regex_search(message, m, pattern)) return false;
  std::istringstream words(m[3].str());
  std::vector<std::string> choices;
  for (std::string w; words >> w;) choices.push_back(w);
  *text = "unknown " + m[2].str() + " '" + m[1].str() + "'; the choices are " + joined(choices, ", ");
  return true;
}

// HDF5's error stack after a failed call: the outermost and innermost descriptions, and
// whether the failure is the file's (it cannot be opened, created, read or written: a
// missing, unwritable or foreign file, a full disk) rather than a wrong call.
struct Hdf5Failure {
  std::string outer, inner, file; // inner: the innermost error's class; file: the name when HDF5 gives one
  bool file_problem = false;
};
herr_t collectHdf5(unsigned n, const H5E_error2_t *e, void *data) {
  auto *f = static_cast<Hdf5Failure *>(data);
  const std::string desc = e->desc ? e->desc : "";
  if (n == 0) f->outer = desc;
  char minor[128] = "";
  H5Eget_msg(e->min_num, nullptr, minor, sizeof minor);
  f->inner = minor;
  for (char &c : f->inner) c = (char)std::tolower((unsigned char)c);
  static const std::regex name("name = '([^']*)'");
  std::smatch m;
  if (f->file.empty() && std::regex_search(desc, m, name)) f->file = m[1];
  f->file_problem = f->file_problem || e->maj_num == H5E_FILE || e->maj_num == H5E_IO || e->maj_num == H5E_VFL;
  return 0;
}

bool hdf5Message(const std::string &message, std::string *text) {
  if (message.find("HDF5") == std::string::npos) return false;
  Hdf5Failure f;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collectHdf5, &f);
  if (!f.file_problem) return false;
  *text = "HDF5 failed on " + (f.file.empty() ? std::string("a file") : "the file '" + f.file + "'") + ": " +
          f.outer + (f.inner != f.outer ? " (" + f.inner + ")" : "") +
          "; check the path, that the folder is writable and that the disk has room";
  return true;
}

void printOnFirstRank(MPI_Comm comm, const std::string &text) {
  PetscMPIInt rank = 0;
  if (comm != MPI_COMM_NULL) MPI_Comm_rank(comm, &rank);
  if (rank != 0) return;
  // One line where PETSc breaks a sentence with a newline and a deep indent (a list of
  // Tsunagi's own, indented by two, stays a list).
  const std::string line = std::regex_replace(text, std::regex("\n {4,}"), " ");
  std::fprintf(stderr, "tsunagi: error: %s\n", line.c_str());
  std::fflush(stderr);
}

// Whether the error is the user's; if so, `text` is its one-line message. `function` is
// where it arose: a solver refusing its state at set-up was put in it by the user's
// -..._ksp_* and -..._pc_* options (preonly, which needs a zero initial guess).
bool userMessage(PetscErrorCode code, const std::string &function, const std::string &message, std::string *text) {
  if (unknownTypeMessage(message, text) || unknownChoiceMessage(message, text)) return true;
  if (code == PETSC_ERR_LIB) return hdf5Message(message, text);
  *text = message.empty() ? "(no message)" : message;
  const bool solver = function.rfind("KSP", 0) == 0 || function.rfind("PC", 0) == 0;
  return isUserError(code) || (solver && (code == PETSC_ERR_ARG_WRONGSTATE || code == PETSC_ERR_USER));
}

// What this rank has reported: the first user error ends the run, and errors raised while
// the stack unwinds from it (a destructor closing a file) are its consequences, not news.
struct Reported {
  bool user = false;
  bool internal = false;
  PetscErrorCode code = 0;
  std::string function; // where the internal error arose
} reported;

PetscErrorCode handleError(MPI_Comm comm, int line, const char *function, const char *file,
                           PetscErrorCode code, PetscErrorType kind, const char *message,
                           void *context) {
  if (reported.user) return code;
  // Only the origin of the error carries the message; callers up the stack pass it on.
  if (kind == PETSC_ERROR_INITIAL && !reported.internal) {
    std::string text;
    if (userMessage(code, function ? function : "", message ? message : "", &text)) {
      reported.user = true;
      printOnFirstRank(comm, text);
      return code;
    }
    reported = {false, true, code, function ? function : "?"};
    if (message && std::strstr(message, "HDF5")) H5Eprint2(H5E_DEFAULT, stderr);
  }
  return PetscTraceBackErrorHandler(comm, line, function, file, code, kind, message, context);
}

// A crash (SIGSEGV, SIGFPE, ...): PETSc's handler reports it and aborts the run without
// returning, so the bug-report line comes first.
PetscErrorCode handleSignal(int signal, void *context) {
  reported = {false, true, PETSC_ERR_SIG, "signal " + std::to_string(signal)};
  reportInternalError();
  return PetscSignalHandlerDefault(signal, context);
}

} // namespace

PetscErrorCode installErrorHandler() {
  PetscFunctionBeginUser;
  // HDF5 would print its error stack on every failed call, before PETSc reports the error;
  // the handler prints it for internal errors only.
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  PetscCall(PetscPushErrorHandler(handleError, nullptr));
  PetscCall(PetscPushSignalHandler(handleSignal, nullptr));
  PetscFunctionReturn(0);
}

void reportInternalError() {
  if (!reported.internal) return;
  const bool signal = reported.code == PETSC_ERR_SIG;
  std::fprintf(stderr,
               "tsunagi: internal error (%s %s%s): this is a bug; please report it with the command line, the "
               "messages %s and the case.opts of the run\n",
               signal ? "caught" : "PETSc error", signal ? "" : (std::to_string(reported.code) + " in ").c_str(),
               signal ? reported.function.c_str() : (reported.function + "()").c_str(), signal ? "below" : "above");
  std::fflush(stderr);
  reported.internal = false;
}

} // namespace tsunagi
