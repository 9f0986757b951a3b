#pragma once
// A check of everything PetscInitialize will read as options, made before it runs.
//
// PETSc reads options files with no guard: a file that includes itself recurses until the
// stack overflows, and a folder, a byte-order mark, UTF-16 or binary bytes, a YAML file
// nested too deep or multiplied by its aliases end in a traceback from inside
// PetscInitialize. The scan walks what PETSc will walk, in its order (~/.petscrc, .petscrc,
// petscrc, PETSC_OPTIONS, PETSC_OPTIONS_YAML, the command line, following -options_file,
// -options_file_yaml and YAML's `$$name: !include file` into the files), with PETSc's rules
// (relative paths from the current folder), and stops at the first problem with a message
// that names the file and the place. It needs no PETSc, so it is tested on its own.
#include <string>
#include <vector>

namespace tsunagi {

// One option as given: its name in lower case with one leading '-' (PETSc's names ignore
// case), its value ("" for a bare flag), where ("command line", "cavity.opts line 3") and
// in which of PETSc's layers, each overriding the one before: "options files" (~/.petscrc
// and every file), "environment" (PETSC_OPTIONS), "command line".
struct OptionGiven {
  std::string name, value, source, layer;
};

struct OptionsScan {
  std::string error;              // empty: PETSc can read every file
  std::vector<OptionGiven> given; // in PETSc's order, so the last of a name is the one in force
};

// Limits of what the scan accepts.
constexpr int kMaxOptionsFileDepth = 16;         // files including files
constexpr int kMaxOptionsFiles = 64;             // files read in all
constexpr long kMaxOptionsFileBytes = 16L << 20; // a plain options file
constexpr long kMaxYamlFileBytes = 1L << 20;     // a YAML options file
constexpr int kMaxOptions = 500;                 // PETSc 3.18 holds 512, a few its own
constexpr int kMaxYamlNesting = 16;              // PETSc's prefix stack holds 25
constexpr double kMaxYamlEntries = 4096;         // names, values and mappings, aliases expanded

// args: the command line, args[0] the program. petsc_options, petsc_options_yaml: the
// environment variables ("" if unset); home: the folder of ~/.petscrc ("" for none).
OptionsScan scanStartupOptions(const std::vector<std::string> &args, const std::string &petsc_options,
                               const std::string &petsc_options_yaml, const std::string &home);

// Why these bytes cannot be read as an options file, "" if they can: a byte-order mark,
// UTF-16, a NUL or other control byte, or bytes that are not UTF-8 (with the place).
std::string textProblem(const std::string &bytes);
// What a YAML options file holds, in PETSc's order: an option (name without its '-', value)
// or, with an empty name, an include (`$$name: !include file`, the file in `value`). Options
// reached through a list or an alias are left out (the repeat report misses them).
struct YamlItem {
  std::string name, value;
  int line;
};
// Why PETSc cannot read this YAML (syntax, nesting, alias expansion, shape), "" if it can.
std::string yamlProblem(const std::string &text, std::vector<YamlItem> *items);
// PETSc's rule for an option name (PetscOptionsValidKey): '-' or "--", then a letter, and
// not a number ("-inf" is one).
bool isOptionName(const std::string &word);
// The words of one line of an options file as PETSc splits it: at blanks, a word that
// starts with '"' running to the next '"' (without the quotes). Comments already removed.
std::vector<std::string> optionsFileWords(const std::string &line);
// `text` as one line of a message: control bytes (a newline too) and bytes that are not UTF-8
// written as \xNN. Every refusal above passes through it: a message quotes what a file, a
// YAML escape or the command line gave.
std::string messageText(const std::string &text);
// The first 40 characters of `text` for a message (a multi-byte character is never cut),
// "..." after it if there was more.
std::string excerpt(const std::string &text);

} // namespace tsunagi
