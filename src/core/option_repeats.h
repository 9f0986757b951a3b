#pragma once
// Options given more than once. PETSc keeps the last value of an option (that is how a
// command line overrides an options file) and says nothing; Tsunagi says which value is
// used. An option whose one value lists separate items (probes, walls) given twice in one
// layer (two files, or twice on the command line) with other items is refused: the user
// meant to add items, and the second would drop the first's in silence. A later layer
// replacing a list (the command line over a file) is the usual override: a note.
#include "core/options_files.h"

#include <string>
#include <vector>

namespace tsunagi {

struct RepeatReport {
  std::vector<std::string> notes; // one line each, without the "tsunagi: note: " prefix
  std::string error;              // the first list option given twice, "" if none
};

RepeatReport reportRepeats(const std::vector<OptionGiven> &given);

// Is `name` an option whose value is a list of separate items (all in one option)?
bool isItemListOption(const std::string &name);

} // namespace tsunagi
