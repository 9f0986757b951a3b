// libFuzzer harness for the options-file checks made before PETSc reads any option
// (src/core/options_files.h): textProblem, yamlProblem, optionsFileWords, isOptionName and
// scanStartupOptions. The input is cut at each "\n~~~~\n" into up to four parts: a.opts,
// b.opts and c.yaml, written to a folder of this process (the current folder while an input
// runs, so the files can include each other by name), and the text of PETSC_OPTIONS. Three
// command lines are scanned: -options_file a.opts (with PETSC_OPTIONS), -options_file c.yaml
// (YAML by its name) and -options_file_yaml b.opts (YAML by the flag). A finding is a crash, a
// sanitizer report, a timeout, an out-of-memory, or a broken promise, checked with abort():
//  - nothing throws;
//  - a refusal is one non-empty line of UTF-8 text with no control bytes (it is printed in
//    one `tsunagi: error:` line);
//  - bytes textProblem accepts have no byte-order mark, NUL or control byte but tab, CR, LF;
//  - isOptionName accepts only '-' or "--" and a letter, never a whole number ("-inf");
//  - optionsFileWords gives words of the line: a quoted word holds no '"', another no blank;
//  - an accepted scan gives at most 500 names, each starting with '-', from a named source
//    in one of the three layers, and every line of an accepted plain a.opts is blank, an
//    alias of two option names, or an option name with at most one value that is no name.
#include "core/options_files.h"

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

using namespace tsunagi;

namespace {

const char *const kFiles[] = {"a.opts", "b.opts", "c.yaml"};
std::string folder;

void removeFolder() {
  for (const char *name : kFiles) unlink((folder + "/" + name).c_str());
  rmdir(folder.c_str());
}

void require(bool ok) {
  if (!ok) std::abort();
}

// One line of UTF-8 text without control bytes.
bool printable(const std::string &message) {
  for (const char c : message)
    if ((unsigned char)c < 0x20 || c == 0x7f) return false;
  return textProblem(message).empty();
}

void checkRefusal(const std::string &message) { require(!message.empty() && printable(message)); }

void checkText(const std::string &bytes) {
  const std::string problem = textProblem(bytes);
  if (!problem.empty()) return checkRefusal(problem);
  require(bytes.compare(0, 3, "\xEF\xBB\xBF") != 0);
  for (const char c : bytes) {
    const unsigned char u = (unsigned char)c;
    require(!((u < 0x20 && c != '\t' && c != '\n' && c != '\r') || u == 0x7f));
  }
}

void checkWords(const std::string &line) {
  const std::vector<std::string> words = optionsFileWords(line);
  require(words.size() <= line.size());
  for (const std::string &w : words) {
    // Only a quoted word may be empty or hold a blank, and it holds no '"'.
    require(line.find(w) != std::string::npos);
    require(!w.empty() || line.find('"') != std::string::npos);
    require(w.find(' ') == std::string::npos || w.find('"') == std::string::npos);
    if (isOptionName(w)) {
      const size_t start = w.size() > 2 && w[1] == '-' ? 2 : 1;
      require(w[0] == '-' && std::isalpha((unsigned char)w[start]));
      char *end = nullptr;
      const char *number = w.c_str() + start - 1; // "--inf" is read as "-inf"
      (void)std::strtod(number, &end);
      require(*end != '\0' || end == number); // a whole number is a value
    }
  }
}

// PETSc's line rules, for a plain options file the scan accepted.
void checkAcceptedLines(const std::string &bytes) {
  std::istringstream lines(bytes);
  std::string line;
  while (std::getline(lines, line)) {
    line = line.substr(0, line.find('#'));
    for (char &c : line)
      if (c == '\t' || c == '\r') c = ' ';
    const std::vector<std::string> w = optionsFileWords(line);
    if (w.empty()) continue;
    std::string first = w[0];
    for (char &c : first) c = (char)std::tolower((unsigned char)c);
    if (first == "alias")
      require(w.size() == 3 && isOptionName(w[1]) && isOptionName(w[2]));
    else
      require(isOptionName(w[0]) && w.size() <= 2 && (w.size() == 1 || !isOptionName(w[1])));
  }
}

OptionsScan checkScan(const std::vector<std::string> &args, const std::string &petsc_options) {
  const OptionsScan scan = scanStartupOptions(args, petsc_options, "", "");
  if (!scan.error.empty()) {
    checkRefusal(scan.error);
    return scan;
  }
  std::set<std::string> names;
  for (const OptionGiven &g : scan.given) {
    require(!g.name.empty() && g.name[0] == '-' && !g.source.empty());
    require(g.layer == "options files" || g.layer == "environment" || g.layer == "command line");
    names.insert(g.name);
  }
  require((int)names.size() <= kMaxOptions);
  return scan;
}

void write(const char *name, const std::string *bytes) {
  if (!bytes) {
    unlink(name);
    return;
  }
  FILE *f = std::fopen(name, "wb");
  require(f != nullptr);
  require(std::fwrite(bytes->data(), 1, bytes->size(), f) == bytes->size());
  require(std::fclose(f) == 0);
}

void run(const std::string &input) {
  std::vector<std::string> parts;
  const std::string marker = "\n~~~~\n";
  for (size_t from = 0;;) {
    const size_t at = input.find(marker, from);
    parts.push_back(input.substr(from, at == std::string::npos ? std::string::npos : at - from));
    if (at == std::string::npos || parts.size() == 4) break;
    from = at + marker.size();
  }
  for (const std::string &part : parts) {
    checkText(part);
    std::vector<YamlItem> items;
    const std::string problem = yamlProblem(part, &items);
    if (!problem.empty()) checkRefusal(problem);
    for (const YamlItem &item : items) require(item.line >= 1);
    std::istringstream lines(part);
    std::string line;
    while (std::getline(lines, line)) checkWords(line);
  }
  for (size_t k = 0; k < 3; ++k) write(kFiles[k], k < parts.size() ? &parts[k] : nullptr);
  const std::string environment = parts.size() > 3 ? parts[3] : "";
  const OptionsScan a = checkScan({"tsunagi", "-options_file", "a.opts"}, environment);
  const bool a_is_yaml = parts[0].compare(0, 6, "%YAML ") == 0 || parts[0].compare(0, 3, "---") == 0;
  if (a.error.empty() && !a_is_yaml) checkAcceptedLines(parts[0]);
  checkScan({"tsunagi", "-options_file", "c.yaml"}, "");
  checkScan({"tsunagi", "-options_file_yaml", "b.opts"}, "");
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int *, char ***) {
  char name[] = "/tmp/fuzz_options_files_XXXXXX";
  require(mkdtemp(name) != nullptr);
  folder = name;
  std::atexit(removeFolder);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  // The folder is the current one only while an input runs: libFuzzer's own paths (corpus,
  // artifacts) stay relative to where it was started.
  const int here = open(".", O_RDONLY | O_DIRECTORY);
  require(here >= 0 && chdir(folder.c_str()) == 0);
  try {
    run(std::string(reinterpret_cast<const char *>(data), size));
  } catch (...) {
    std::abort(); // the checks promise never to throw
  }
  require(fchdir(here) == 0 && close(here) == 0);
  return 0;
}
