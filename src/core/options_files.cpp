#include "core/options_files.h"

#include <algorithm>
#include <cctype>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

namespace tsunagi {
namespace {

std::string lower(std::string s) {
  for (char &c : s) c = (char)std::tolower((unsigned char)c);
  return s;
}

bool endsWith(const std::string &s, const std::string &tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// "line 3, byte offset 57": where byte `offset` of `bytes` is, for a message.
std::string placeOf(const std::string &bytes, size_t offset) {
  const long line = 1 + std::count(bytes.begin(), bytes.begin() + (long)offset, '\n');
  return "line " + std::to_string(line) + ", byte offset " + std::to_string(offset);
}

// Length of the UTF-8 sequence starting at s[i] (1..4), 0 if it is not valid UTF-8.
size_t utf8Length(const std::string &s, size_t i) {
  const unsigned char c = (unsigned char)s[i];
  if (c < 0x80) return 1;
  size_t n = 0;
  unsigned min = 0;
  unsigned code = 0;
  if ((c & 0xE0) == 0xC0)
    n = 2, min = 0x80, code = c & 0x1F;
  else if ((c & 0xF0) == 0xE0)
    n = 3, min = 0x800, code = c & 0x0F;
  else if ((c & 0xF8) == 0xF0)
    n = 4, min = 0x10000, code = c & 0x07;
  else
    return 0;
  if (i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k) {
    const unsigned char d = (unsigned char)s[i + k];
    if ((d & 0xC0) != 0x80) return 0;
    code = (code << 6) | (d & 0x3F);
  }
  // Overlong forms, UTF-16 surrogates and code points past Unicode are not UTF-8.
  if (code < min || (code >= 0xD800 && code <= 0xDFFF) || code > 0x10FFFF) return 0;
  return n;
}

} // namespace

std::string textProblem(const std::string &bytes) {
  if (bytes.compare(0, 3, "\xEF\xBB\xBF") == 0)
    return "starts with a byte-order mark (EF BB BF): remove the byte-order mark (save the file as UTF-8 "
           "without BOM, or as plain ASCII)";
  if (bytes.compare(0, 2, "\xFF\xFE") == 0 || bytes.compare(0, 2, "\xFE\xFF") == 0)
    return "is UTF-16 text (it starts with a UTF-16 byte-order mark): save it as UTF-8 or plain ASCII";
  char hex[8];
  for (size_t i = 0; i < bytes.size();) {
    const unsigned char c = (unsigned char)bytes[i];
    if (c == 0)
      return "is not plain text: it has a NUL byte at " + placeOf(bytes, i) +
             " (UTF-16, or a binary file): save "
             "it as UTF-8 or plain ASCII";
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F) {
      std::snprintf(hex, sizeof hex, "0x%02X", c);
      return "is not plain text: it has the control byte " + std::string(hex) + " at " + placeOf(bytes, i) +
             " (a binary file?)";
    }
    const size_t n = utf8Length(bytes, i);
    if (n == 0) {
      std::snprintf(hex, sizeof hex, "0x%02X", c);
      return "is not UTF-8 text: the byte " + std::string(hex) + " at " + placeOf(bytes, i) +
             " is not UTF-8 (a binary file, or text in another encoding: save it as UTF-8)";
    }
    i += n;
  }
  return "";
}

std::string messageText(const std::string &text) {
  std::string out;
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = (unsigned char)text[i];
    const size_t n = c < 0x20 || c == 0x7F ? 0 : utf8Length(text, i);
    if (n > 0) {
      out.append(text, i, n);
      i += n;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", c);
      out += hex;
      ++i;
    }
  }
  return out;
}

std::string excerpt(const std::string &text) {
  size_t end = 0;
  for (int characters = 0; end < text.size() && characters < 40; ++characters)
    end += std::max<size_t>(1, utf8Length(text, end));
  return text.substr(0, end) + (end < text.size() ? "..." : "");
}

bool isOptionName(const std::string &word) {
  if (word.size() < 2 || word[0] != '-') return false;
  const size_t start = word[1] == '-' ? 1 : 0;
  if (start + 1 >= word.size() || !std::isalpha((unsigned char)word[start + 1])) return false;
  // As PetscOptionsValidKey: a word strtod reads as a number ("-inf", "-nan") is a value.
  const char *text = word.c_str() + start;
  char *end = nullptr;
  (void)std::strtod(text, &end);
  return end == text || *end == '_' || std::isalnum((unsigned char)*end);
}

std::vector<std::string> optionsFileWords(const std::string &line) {
  std::vector<std::string> words;
  size_t i = 0;
  while (true) {
    while (i < line.size() && line[i] == ' ') ++i;
    if (i >= line.size()) break;
    const char end = line[i] == '"' ? '"' : ' ';
    if (end == '"') ++i;
    const size_t stop = std::min(line.find(end, i), line.size());
    words.push_back(line.substr(i, stop - i));
    i = stop + 1;
  }
  return words;
}

namespace {

// Walks the options PETSc will read; the first problem found is kept in result.error.
class Scanner {
public:
  OptionsScan result;
  std::string layer = "options files"; // of the words and YAML outside any file

  void words(const std::vector<std::string> &w, const std::string &source);
  // flag: what named the file (-options_file, a YAML !include); from: where that was
  // ("" on the command line); required: PETSc refuses a missing file (not so ~/.petscrc).
  void file(std::string path, const std::string &flag, bool yaml, bool required, const std::string &from);
  void yamlText(const std::string &text, const std::string &what);

private:
  bool failed() const { return !result.error.empty(); }
  void fail(const std::string &message) {
    if (!failed()) result.error = messageText(message);
  }
  void textFile(const std::string &path, const std::string &bytes);
  std::string chainTo(const std::string &path) const;
  std::string currentLayer() const { return chain_.empty() ? layer : "options files"; }

  std::vector<std::string> chain_, ids_; // the files being read, as given and as resolved
  std::vector<std::string> prefixes_;    // -prefix_push
  int files_read_ = 0;
};

std::string Scanner::chainTo(const std::string &path) const {
  std::string chain;
  for (const std::string &name : chain_) chain += name + " \u2192 ";
  return chain + path;
}

void Scanner::words(const std::vector<std::string> &w, const std::string &source) {
  for (size_t i = 0; i < w.size() && !failed();) {
    const std::string key = lower(w[i]);
    const bool has_value = i + 1 < w.size() && !isOptionName(w[i + 1]);
    const std::string value = has_value ? w[i + 1] : "";
    if (!isOptionName(w[i])) {
      ++i;
      continue;
    }
    i += has_value ? 2 : 1;
    const bool takes_text =
        key == "-options_file" || key == "-options_file_yaml" || key == "-options_string_yaml" || key == "-prefix_push";
    if (takes_text && (!has_value || value.empty() || value[0] == '-')) {
      fail(w[i - 1] + " (" + source + ") needs a " + (key == "-prefix_push" ? "prefix" : "file name") + " after it");
    } else if (key == "-options_file") {
      file(value, "-options_file", false, true, source == "command line" ? "" : source);
    } else if (key == "-options_file_yaml") {
      file(value, "-options_file_yaml", true, true, source == "command line" ? "" : source);
    } else if (key == "-options_string_yaml") {
      yamlText(value, "-options_string_yaml (" + source + ")");
    } else if (key == "-prefix_push") {
      prefixes_.push_back(lower(value));
    } else if (key == "-prefix_pop") {
      if (prefixes_.empty())
        fail("-prefix_pop (" + source + ") without a -prefix_push before it");
      else
        prefixes_.pop_back();
    } else {
      std::string prefix;
      for (const std::string &p : prefixes_) prefix += p;
      // PETSc stores the name without its first '-' ("--a" is not "-a"), and -h as -help.
      result.given.push_back({key == "-h" ? "-help" : "-" + prefix + key.substr(1), value, source, currentLayer()});
    }
  }
}

void Scanner::file(std::string path, const std::string &flag, bool yaml, bool required, const std::string &from) {
  if (failed()) return;
  // PETSc fills in ${PETSC_DIR} and the like itself; such a path is left to it.
  if (path.find("${") != std::string::npos) return;
  // As PetscOptionsInsertFile: a name ending in :yaml, .yaml, .yml or .json is YAML.
  const bool by_name = !yaml;
  if (by_name && endsWith(path, ":yaml")) path.resize(path.size() - 5), yaml = true;
  if (by_name) yaml = yaml || endsWith(path, ".yaml") || endsWith(path, ".yml") || endsWith(path, ".json");
  const std::string named = "options file '" + path + "' given to " + flag + (from.empty() ? "" : " in " + from);
  struct stat info;
  if (stat(path.c_str(), &info) != 0 || access(path.c_str(), R_OK) != 0) {
    if (required)
      fail("cannot read the " + named + "; check the path (relative paths start from the current folder" +
           (from.empty() ? "" : ", not from the including file's folder") + ")");
    return;
  }
  if (S_ISDIR(info.st_mode)) {
    if (required) fail(named + " is a folder; give an options file");
    return;
  }
  if (!S_ISREG(info.st_mode)) return fail(named + " is not a regular file; give an options file");
  char resolved[PATH_MAX];
  const std::string id = realpath(path.c_str(), resolved) ? resolved : path;
  if (std::find(ids_.begin(), ids_.end(), id) != ids_.end())
    return fail("options files include each other: " + chainTo(path) + "; remove one of these includes");
  if ((int)chain_.size() >= kMaxOptionsFileDepth)
    return fail("options files nest more than " + std::to_string(kMaxOptionsFileDepth) + " deep: " + chainTo(path));
  if (++files_read_ > kMaxOptionsFiles)
    return fail("more than " + std::to_string(kMaxOptionsFiles) + " options files to read in all (the last " + named +
                "); include each file once");
  const long limit = yaml ? kMaxYamlFileBytes : kMaxOptionsFileBytes;
  if ((long)info.st_size > limit)
    return fail(named + " has " + std::to_string((long)info.st_size) + " bytes, more than the " +
                std::to_string(limit >> 20) + " MiB an options file may have");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  const std::string bytes = content.str();
  const std::string problem = textProblem(bytes);
  if (!problem.empty()) return fail("options file '" + path + "' " + problem);
  // So is a file that starts like a YAML document.
  if (by_name) yaml = yaml || bytes.compare(0, 6, "%YAML ") == 0 || bytes.compare(0, 3, "---") == 0;
  chain_.push_back(path);
  ids_.push_back(id);
  if (yaml)
    yamlText(bytes, "YAML options file '" + path + "'");
  else
    textFile(path, bytes);
  chain_.pop_back();
  ids_.pop_back();
}

void Scanner::yamlText(const std::string &text, const std::string &what) {
  if (failed()) return;
  std::vector<YamlItem> items;
  const std::string problem = yamlProblem(text, &items);
  if (!problem.empty()) return fail(what + ", " + problem);
  const std::string from = chain_.empty() ? what : chain_.back();
  for (const YamlItem &item : items) {
    const std::string where = from + " line " + std::to_string(item.line);
    if (item.name.empty())
      file(item.value, "!include", true, true, where);
    else
      result.given.push_back({"-" + lower(item.name), item.value, where, currentLayer()});
  }
}

// PETSc's rules for a line (PetscOptionsInsertFilePetsc): '#' starts a comment; an option
// name and at most one value, or "alias -new -old".
void Scanner::textFile(const std::string &path, const std::string &bytes) {
  std::istringstream lines(bytes);
  std::string line;
  for (int number = 1; std::getline(lines, line) && !failed(); ++number) {
    line = line.substr(0, line.find('#'));
    std::replace_if(
        line.begin(), line.end(), [](char c) { return c == '\t' || c == '\r'; }, ' ');
    const std::vector<std::string> w = optionsFileWords(line);
    const std::string where = path + " line " + std::to_string(number);
    if (w.empty()) continue;
    if (lower(w[0]) == "alias") {
      if (w.size() != 3 || !isOptionName(w[1]) || !isOptionName(w[2]))
        fail("options file " + where + ": write an alias as 'alias -new_name -old_name'");
      continue;
    }
    if (!isOptionName(w[0]))
      return fail("options file " + where + " starts with '" + excerpt(w[0]) +
                  "', not an option name: each line is '-name value' (a comment starts with '#')");
    const auto second = std::find_if(w.begin() + 1, w.end(), isOptionName);
    if (second != w.end())
      return fail("options file " + where + " has two options (" + w[0] + ", " + *second +
                  "): put each on its own line");
    if (w.size() > 2)
      return fail("options file " + where + " has more than one value after " + w[0] + " ('" + w[2] +
                  "'): quote a value that holds blanks, \"like this\"");
    words(w, where);
  }
}

bool flagSet(const std::vector<std::string> &args, const std::string &flag) {
  bool set = false;
  for (size_t i = 1; i < args.size(); ++i) {
    if (lower(args[i]) != flag) continue;
    const std::string value = i + 1 < args.size() ? lower(args[i + 1]) : "";
    set = !(value == "false" || value == "0" || value == "no" || value == "off");
  }
  return set;
}

std::vector<std::string> blankSeparated(const std::string &text) {
  std::string spaced = text;
  std::replace_if(
      spaced.begin(), spaced.end(), [](char c) { return c == '\t' || c == '\n' || c == '\r'; }, ' ');
  return optionsFileWords(spaced);
}

} // namespace

OptionsScan scanStartupOptions(const std::vector<std::string> &args, const std::string &petsc_options,
                               const std::string &petsc_options_yaml, const std::string &home) {
  Scanner scan;
  if (!flagSet(args, "-skip_petscrc")) {
    if (!home.empty()) scan.file(home + "/.petscrc", "PETSc at start-up", false, false, "");
    scan.file(".petscrc", "PETSc at start-up", false, false, "");
    scan.file("petscrc", "PETSc at start-up", false, false, "");
  }
  scan.layer = "environment";
  scan.words(blankSeparated(petsc_options), "PETSC_OPTIONS");
  if (!petsc_options_yaml.empty()) scan.yamlText(petsc_options_yaml, "PETSC_OPTIONS_YAML");
  scan.layer = "command line";
  scan.words(std::vector<std::string>(args.begin() + (args.empty() ? 0 : 1), args.end()), "command line");
  std::set<std::string> names;
  for (const OptionGiven &g : scan.result.given) {
    names.insert(g.name);
    if ((int)names.size() > kMaxOptions && scan.result.error.empty())
      scan.result.error = messageText("more than " + std::to_string(kMaxOptions) + " different options (the next: " +
                                      g.name + ", " + g.source + "); PETSc holds at most 512");
  }
  return scan.result;
}

} // namespace tsunagi
