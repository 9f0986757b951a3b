#include "core/option_repeats.h"
#include "core/options_files.h"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

using namespace tsunagi;

namespace {

// A fresh folder for the files of one test, and the way to write them.
struct Folder {
  std::string path;
  Folder() {
    char name[] = "/tmp/tsunagi_options_files_XXXXXX";
    path = mkdtemp(name);
  }
  ~Folder() { std::filesystem::remove_all(path); }
  std::string write(const std::string &name, const std::string &text) const {
    std::ofstream(path + "/" + name, std::ios::binary) << text;
    return path + "/" + name;
  }
};

OptionsScan scan(const std::vector<std::string> &args, const std::string &petsc_options = "") {
  std::vector<std::string> all = {"tsunagi"};
  all.insert(all.end(), args.begin(), args.end());
  return scanStartupOptions(all, petsc_options, "", "");
}

bool has(const std::string &text, const std::string &part) {
  return text.find(part) != std::string::npos;
}

} // namespace

TEST_CASE("textProblem: plain UTF-8 text only", "[unit]") {
  CHECK(textProblem("-fluid_viscosity 0.01\r\n# 20 \xC2\xB5m, tab\there\n") == "");
  CHECK(has(textProblem("\xEF\xBB\xBF-a 1\n"), "remove the byte-order mark"));
  CHECK(has(textProblem("\xFF\xFE-\0a\0"), "UTF-16"));
  CHECK(has(textProblem(std::string("-a 1\n-\0b", 8)), "NUL byte at line 2, byte offset 6"));
  CHECK(has(textProblem("-a 1\n-b \xC3\x28\n"), "0xC3 at line 2, byte offset 8 is not UTF-8"));
  CHECK(has(textProblem("-a \xC0\xAF"), "0xC0"));     // overlong '/'
  CHECK(has(textProblem("-a \xED\xA0\x80"), "0xED")); // a UTF-16 surrogate
  CHECK(has(textProblem("-a \x1B[1m"), "not plain text: it has the control byte 0x1B at line 1"));
}

TEST_CASE("isOptionName follows PetscOptionsValidKey", "[unit]") {
  CHECK(isOptionName("-fluid_viscosity"));
  CHECK(isOptionName("--help"));
  CHECK(isOptionName("-info")); // strtod reads "-inf", but a letter follows
  CHECK(isOptionName("-e5"));
  CHECK_FALSE(isOptionName("-1.5"));
  CHECK_FALSE(isOptionName("-inf"));
  CHECK_FALSE(isOptionName("-nan"));
  CHECK_FALSE(isOptionName("-"));
  CHECK_FALSE(isOptionName("value"));
}

TEST_CASE("optionsFileWords splits as PETSc's tokenizer", "[unit]") {
  CHECK(optionsFileWords("  -a   \"b c\" d ") == std::vector<std::string>{"-a", "b c", "d"});
  CHECK(optionsFileWords("") == std::vector<std::string>{});
}

TEST_CASE("scan: include cycles are refused and named", "[unit]") {
  Folder f;
  const std::string self = f.write("self.opts", "-options_file " + f.path + "/self.opts\n");
  const OptionsScan one = scan({"-options_file", self});
  CHECK(has(one.error, "include each other: " + self + " \u2192 " + self));
  f.write("a.opts", "-max_steps 1\n-options_file " + f.path + "/b.opts\n");
  f.write("b.opts", "-options_file " + f.path + "/a.opts\n");
  const OptionsScan two = scan({"-options_file", f.path + "/a.opts"});
  CHECK(has(two.error, "a.opts \u2192 " + f.path + "/b.opts \u2192 " + f.path + "/a.opts"));
}

TEST_CASE("scan: nested files are followed in PETSc's order", "[unit]") {
  Folder f;
  const std::string b = f.write("b.opts", "-fluid_viscosity 0.02 # from b\n");
  const std::string a = f.write("a.opts", "-fluid_viscosity 0.01\n-options_file " + b + "\n\n-quiet\n");
  const OptionsScan s = scan({"-options_file", a, "-Fluid_Viscosity", "1e-3"}, "-max_steps 2");
  REQUIRE(s.error == "");
  REQUIRE(s.given.size() == 5);
  CHECK(s.given[0].source == "PETSC_OPTIONS");
  CHECK(s.given[1].source == a + " line 1");
  CHECK(s.given[2].value == "0.02");
  CHECK(s.given[2].source == b + " line 1");
  CHECK(s.given[3].name == "-quiet");
  CHECK(s.given[3].value == "");
  CHECK(s.given[4].name == "-fluid_viscosity");
  CHECK(s.given[4].source == "command line");
  CHECK(s.given[0].layer == "environment");
  CHECK(s.given[2].layer == "options files");
  CHECK(s.given[4].layer == "command line");
}

TEST_CASE("scan: relative paths start from the current folder", "[unit]") {
  Folder f;
  f.write("inner.opts", "-max_steps 1\n");
  f.write("outer.opts", "-options_file inner.opts\n");
  char here[4096];
  REQUIRE(getcwd(here, sizeof here));
  REQUIRE(chdir(f.path.c_str()) == 0);
  const OptionsScan s = scan({"-options_file", "outer.opts"});
  REQUIRE(chdir(here) == 0);
  CHECK(s.error == "");
  REQUIRE(s.given.size() == 1);
  CHECK(s.given[0].source == "inner.opts line 1");
}

TEST_CASE("scan: depth, count, size, folders and missing files", "[unit]") {
  Folder f;
  for (int k = 0; k < 20; ++k)
    f.write("d" + std::to_string(k) + ".opts", "-options_file " + f.path + "/d" + std::to_string(k + 1) + ".opts\n");
  f.write("d20.opts", "-max_steps 1\n");
  CHECK(has(scan({"-options_file", f.path + "/d0.opts"}).error, "nest more than 16 deep"));
  CHECK(scan({"-options_file", f.path + "/d10.opts"}).error == ""); // 11 deep
  std::string many;
  for (int k = 0; k < 70; ++k) many += "-options_file " + f.path + "/d20.opts\n";
  CHECK(has(scan({"-options_file", f.write("many.opts", many)}).error, "more than 64 options files"));
  const std::string big = f.write("big.opts", "");
  REQUIRE(truncate(big.c_str(), kMaxOptionsFileBytes + 1) == 0);
  CHECK(has(scan({"-options_file", big}).error, "more than the 16 MiB"));
  CHECK(has(scan({"-options_file", f.path}).error, "is a folder"));
  CHECK(has(scan({"-options_file", f.path + "/none.opts"}).error, "cannot read the options file"));
  CHECK(has(scan({"-options_file"}).error, "-options_file (command line) needs a file name"));
  std::string options;
  for (int k = 0; k <= kMaxOptions; ++k) options += "-option" + std::to_string(k) + " 1\n";
  CHECK(has(scan({"-options_file", f.write("all.opts", options)}).error, "more than 500 different options"));
}

TEST_CASE("scan: lines PETSc would refuse", "[unit]") {
  Folder f;
  CHECK(has(scan({"-options_file", f.write("w.opts", "hello world\n")}).error, "w.opts line 1 starts with 'hello'"));
  CHECK(has(scan({"-options_file", f.write("t.opts", "-a 1 -b 2\n")}).error, "two options (-a, -b)"));
  CHECK(has(scan({"-options_file", f.write("v.opts", "-a 1 2\n")}).error, "more than one value after -a"));
  CHECK(scan({"-options_file", f.write("ok.opts", "alias -x -y\n-a \"1 2\"\n")}).error == "");
}

TEST_CASE("scan: ~/.petscrc is read unless -skip_petscrc", "[unit]") {
  Folder f;
  f.write(".petscrc", "\xEF\xBB\xBF-a 1\n");
  CHECK(has(scanStartupOptions({"tsunagi"}, "", "", f.path).error, "byte-order mark"));
  CHECK(scanStartupOptions({"tsunagi", "-skip_petscrc"}, "", "", f.path).error == "");
}

TEST_CASE("yamlProblem: nesting, aliases, shape, includes", "[unit]") {
  std::vector<YamlItem> includes;
  // The top-level mapping is one level, each {a: ...} one more.
  const auto nested = [](int levels) {
    std::string text = "x: ";
    for (int k = 1; k < levels; ++k) text += "{a" + std::to_string(k) + ": ";
    return text + "1" + std::string(levels - 1, '}') + "\n";
  };
  CHECK(yamlProblem(nested(kMaxYamlNesting), &includes) == "");
  CHECK(has(yamlProblem(nested(kMaxYamlNesting + 1), &includes), "nests more than 16 levels"));
  std::string laughs = "$$l0: &l0 [a]\n";
  for (int k = 1; k < 9; ++k) {
    laughs += "$$l" + std::to_string(k) + ": &l" + std::to_string(k) + " [";
    for (int j = 0; j < 9; ++j) laughs += (j ? ",*l" : "*l") + std::to_string(k - 1);
    laughs += "]\n";
  }
  CHECK(has(yamlProblem(laughs, &includes), "billion laughs"));
  CHECK(yamlProblem("$$d: &d {viscosity: 0.01}\nfluid:\n  <<: *d\n  cfl: 0.5\n", &includes) == "");
  CHECK(has(yamlProblem("x: *nowhere\n", &includes), "has no anchor"));
  CHECK(has(yamlProblem("- a\n- b\n", &includes), "top level is a list"));
  CHECK(has(yamlProblem("a: [[1, 2]]\n", &includes), "a list inside a list"));
  CHECK(has(yamlProblem("a: [1, 2\nb: 3\n", &includes), "line 2, column 2: YAML syntax error"));
  CHECK(has(yamlProblem("a:\n  <<: 1\n", &includes), "merge key"));
}

// Found by fuzz_options_files: a refusal quoted a YAML scalar's tab, newline or escaped control
// byte raw, and cut a quoted word inside a UTF-8 character.
TEST_CASE("refusals are one line of UTF-8 text without control bytes", "[unit]") {
  CHECK(messageText("a\tb\nc\xff\xC3\xA9") == "a\\x09b\\x0Ac\\xFF\xC3\xA9");
  CHECK(excerpt(std::string(45, 'x')) == std::string(40, 'x') + "...");
  std::string accents;
  for (int k = 0; k < 45; ++k) accents += "\xC3\xA9";
  CHECK(excerpt(accents) == accents.substr(0, 80) + "...");
  std::vector<YamlItem> items;
  const std::string top = yamlProblem("\"a\\tb\\nc\\x01\"\n", &items);
  CHECK(has(top, "the top level is 'a\\x09b\\x0Ac\\x01'"));
  CHECK(has(yamlProblem("a:\n  <<: \"\\e[1m\"\n", &items), "not '\\x1B[1m'"));
  Folder f;
  const std::string error = scan({"-options_file", f.write("w.opts", accents + " 1\n")}).error;
  CHECK(has(error, "starts with '" + accents.substr(0, 80) + "...'"));
  CHECK(textProblem(error) == "");
  CHECK(has(scan({}, "-options_file a\x01\xff").error, "options file 'a\\x01\\xFF'"));
  std::string many;
  for (int k = 0; k < kMaxOptions; ++k) many += "o" + std::to_string(k) + ": 1\n";
  CHECK(has(scan({"-options_file", f.write("m.yaml", many + "\"\\e\": 1\n")}).error, "(the next: -\\x1B,"));
}

TEST_CASE("yamlProblem: the options and includes, in PETSc's order and names", "[unit]") {
  std::vector<YamlItem> items;
  REQUIRE(yamlProblem("max_steps: 1\n$$i: !include more.yaml\nfluid:\n  grid: [16, 8]\n  les:\n    cs: 0.1\n"
                      "$$d: &d {cfl: 0.5}\ndem:\n  <<: *d\n  walls: [{a: 1}]\nquiet:\n",
                      &items) == "");
  REQUIRE(items.size() == 5);
  CHECK((items[0].name == "max_steps" && items[0].value == "1" && items[0].line == 1));
  CHECK((items[1].name == "" && items[1].value == "more.yaml" && items[1].line == 2));
  CHECK((items[2].name == "fluid_grid" && items[2].value == "16,8"));
  CHECK((items[3].name == "fluid_les_cs" && items[3].value == "0.1" && items[3].line == 6));
  CHECK((items[4].name == "quiet" && items[4].value == ""));
}

TEST_CASE("scan: YAML files and their includes", "[unit]") {
  Folder f;
  f.write("a.yaml", "$$i: !include " + f.path + "/b.yaml\n");
  f.write("b.yaml", "$$i: !include " + f.path + "/a.yaml\n");
  CHECK(has(scan({"-options_file_yaml", f.path + "/a.yaml"}).error, "include each other"));
  // -options_file reads a .yaml name, or a file that starts as YAML, as YAML.
  CHECK(has(scan({"-options_file", f.write("c.yml", "- a\n")}).error, "top level is a list"));
  CHECK(has(scan({"-options_file", f.write("c.opts", "---\n- a\n")}).error, "top level is a list"));
  const OptionsScan s =
      scan({"-options_file_yaml", f.write("v.yaml", "fluid:\n  Viscosity: 0.01\n"), "-fluid_viscosity", "1e-3"});
  REQUIRE(s.given.size() == 2);
  CHECK((s.given[0].name == "-fluid_viscosity" && s.given[0].source == f.path + "/v.yaml line 2"));
}

TEST_CASE("reportRepeats: a note for a value replaced, an error for a list of items", "[unit]") {
  const RepeatReport twice = reportRepeats({{"-fluid_viscosity", "0.01", "cavity.opts line 4", "options files"},
                                            {"-max_steps", "5", "command line", "command line"},
                                            {"-fluid_viscosity", "1e-3", "command line", "command line"}});
  REQUIRE(twice.notes.size() == 1);
  CHECK(twice.notes[0] ==
        "-fluid_viscosity given twice: 0.01 (cavity.opts line 4) then 1e-3 (command line); using 1e-3");
  CHECK(twice.error == "");
  const RepeatReport thrice = reportRepeats({{"-quiet", "", "a.opts line 1", "options files"},
                                             {"-quiet", "false", "PETSC_OPTIONS", "environment"},
                                             {"-quiet", "true", "command line", "command line"}});
  REQUIRE(thrice.notes.size() == 1);
  CHECK(thrice.notes[0] == "-quiet given 3 times: no value (a.opts line 1), false (PETSC_OPTIONS) then true "
                           "(command line); using true");
  const RepeatReport probes = reportRepeats({{"-probe_line", "a,0,0,0,1,1,0,5", "p.opts line 2", "options files"},
                                             {"-probe_line", "b,0,0,0,1,1,0,5", "q.opts line 1", "options files"}});
  CHECK(probes.notes.empty());
  CHECK(has(probes.error, "-probe_line is given twice in the options files (p.opts line 2, then q.opts line 1)"));
  CHECK(has(probes.error, "put them all in one -probe_line"));
  // The command line replacing a file's list is the usual override.
  const RepeatReport replaced = reportRepeats({{"-probe_line", "a,0,0,0,1,1,0,5", "p.opts line 2", "options files"},
                                               {"-probe_line", "b,0,0,0,1,1,0,5", "command line", "command line"}});
  CHECK(replaced.error == "");
  CHECK(replaced.notes.size() == 1);
  const RepeatReport same = reportRepeats({{"-dem_periodic", "x", "a.opts line 1", "options files"},
                                           {"-dem_periodic", "x", "a.opts line 1", "options files"}});
  CHECK(same.error == "");
  CHECK(same.notes.size() == 1);
}

TEST_CASE("scan: -prefix_push names the options PETSc stores", "[unit]") {
  const OptionsScan s = scan({"-prefix_push", "fluid_", "-viscosity", "0.01", "-prefix_pop", "-fluid_viscosity", "1"});
  REQUIRE(s.given.size() == 2);
  CHECK(s.given[0].name == "-fluid_viscosity");
  CHECK(reportRepeats(s.given).notes.size() == 1);
  CHECK(has(scan({"-prefix_pop"}).error, "without a -prefix_push"));
  const OptionsScan dashes = scan({"--quiet", "-quiet", "-h"});
  REQUIRE(dashes.given.size() == 3);
  CHECK(dashes.given[0].name != dashes.given[1].name);
  CHECK(dashes.given[2].name == "-help");
}
