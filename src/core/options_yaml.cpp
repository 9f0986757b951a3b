// yamlProblem (options_files.h): the YAML that PETSc would refuse with a traceback, or that
// would take it down (nesting past its prefix stack, aliases multiplying the file), found
// from LibYAML's event stream, which names aliases without expanding them.
#include "core/options_files.h"

#include <map>
#include <yaml.h>

namespace tsunagi {
namespace {

class YamlCheck {
public:
  std::string run(const std::string &text, std::vector<YamlItem> *items);

private:
  struct Node {
    bool mapping = false;
    bool list_item = false; // a mapping in an option's list of values
    bool expect_key = true; // a mapping's next node is a key
    std::string key;        // a mapping's last key
    int pairs = 0;
    double entries = 1; // the node and everything under it, aliases expanded
    std::string anchor;
    std::string values; // a list's scalars, comma-separated, as PETSc joins them
    bool plain = true;  // a list of scalars only
    int line = 0;       // where it starts
  };
  void event(const yaml_event_t &e);
  void begin(bool mapping, const yaml_char_t *anchor);
  void end();
  void place(double entries); // a finished node joins its parent
  void scalarValue(const std::string &value, const std::string &tag);
  std::string optionName() const; // of a value in the innermost mapping, "" if none
  bool keyNext() const { return !open_.empty() && open_.back().mapping && open_.back().expect_key; }
  void fail(const std::string &message) {
    if (problem_.empty()) problem_ = messageText("line " + std::to_string(line_) + ": " + message);
  }

  std::vector<Node> open_;
  std::map<std::string, double> anchors_; // entries of each anchored node
  double total_ = 0;
  int line_ = 1;
  std::string problem_;
  std::vector<YamlItem> *items_ = nullptr;
};

std::string YamlCheck::run(const std::string &text, std::vector<YamlItem> *items) {
  items_ = items;
  yaml_parser_t parser;
  if (!yaml_parser_initialize(&parser)) return "cannot start the YAML parser";
  yaml_parser_set_input_string(&parser, (const unsigned char *)text.data(), text.size());
  for (bool done = false; !done && problem_.empty();) {
    yaml_event_t e;
    if (!yaml_parser_parse(&parser, &e)) {
      problem_ = "line " + std::to_string(parser.problem_mark.line + 1) + ", column " +
                 std::to_string(parser.problem_mark.column + 1) +
                 ": YAML syntax error: " + (parser.problem ? parser.problem : "?") +
                 (parser.context ? std::string(" ") + parser.context : "");
      break;
    }
    line_ = (int)e.start_mark.line + 1;
    done = e.type == YAML_STREAM_END_EVENT;
    event(e);
    yaml_event_delete(&e);
  }
  yaml_parser_delete(&parser);
  return problem_;
}

void YamlCheck::event(const yaml_event_t &e) {
  switch (e.type) {
  case YAML_SCALAR_EVENT: {
    const std::string value((const char *)e.data.scalar.value, e.data.scalar.length);
    const std::string tag = e.data.scalar.tag ? (const char *)e.data.scalar.tag : "";
    if (open_.empty() && !value.empty())
      return fail("the top level is '" + excerpt(value) + "', not a mapping of option names to values");
    if (keyNext())
      open_.back().key = value;
    else
      scalarValue(value, tag);
    if (e.data.scalar.anchor) anchors_[(const char *)e.data.scalar.anchor] = 1;
    return place(1);
  }
  case YAML_ALIAS_EVENT: {
    const std::string name = (const char *)e.data.alias.anchor;
    const auto found = anchors_.find(name);
    if (found == anchors_.end()) return fail("the alias *" + name + " has no anchor &" + name + " before it");
    if (keyNext()) return fail("the alias *" + name + " stands where an option name must be");
    if (!open_.empty() && !open_.back().mapping) open_.back().plain = false;
    return place(found->second);
  }
  case YAML_SEQUENCE_START_EVENT:
    return begin(false, e.data.sequence_start.anchor);
  case YAML_MAPPING_START_EVENT:
    return begin(true, e.data.mapping_start.anchor);
  case YAML_SEQUENCE_END_EVENT:
  case YAML_MAPPING_END_EVENT:
    return end();
  default:
    return; // stream and document boundaries
  }
}

void YamlCheck::begin(bool mapping, const yaml_char_t *anchor) {
  if (open_.empty() && !mapping) return fail("the top level is a list, not a mapping of option names to values");
  if (keyNext()) return fail("a list or mapping stands where an option name must be");
  const bool in_list = !open_.empty() && !open_.back().mapping;
  // A list of values under a name: the merge key "<<" takes a list of mappings instead.
  const bool value_list = in_list && open_.size() >= 2 && open_[open_.size() - 2].key != "<<";
  if (!mapping && value_list) return fail("a list inside a list: an option takes one list of values");
  if (in_list) open_.back().plain = false;
  Node node;
  node.mapping = mapping;
  node.list_item = mapping && value_list;
  node.line = line_;
  if (anchor) node.anchor = (const char *)anchor;
  open_.push_back(node);
  if ((int)open_.size() > kMaxYamlNesting)
    fail("nests more than " + std::to_string(kMaxYamlNesting) +
         " levels deep; PETSc reads option names "
         "from at most 25 levels");
}

void YamlCheck::end() {
  if (open_.empty()) return;
  const Node node = open_.back();
  open_.pop_back();
  line_ = node.line; // messages and a list's option name the line where it starts
  if (node.list_item && node.pairs > 1)
    return fail("a mapping of " + std::to_string(node.pairs) +
                " entries in a list of values: PETSc takes one "
                "'name: value' per list item");
  if (!node.anchor.empty()) anchors_[node.anchor] = node.entries;
  if (!node.mapping && node.plain && !optionName().empty()) items_->push_back({optionName(), node.values, line_});
  place(node.entries);
}

void YamlCheck::scalarValue(const std::string &value, const std::string &tag) {
  if (open_.empty()) return;
  Node &parent = open_.back();
  if (!parent.mapping) {
    parent.values += (parent.values.empty() || value.empty() ? "" : ",") + value;
  } else if (parent.key == "<<") {
    fail("the merge key << takes a mapping or a list of mappings, not '" + excerpt(value) + "'");
  } else if (parent.key.compare(0, 2, "$$") == 0) {
    if (tag.size() >= 8 && tag.compare(tag.size() - 8, 8, "!include") == 0) items_->push_back({"", value, line_});
  } else if (!optionName().empty()) {
    items_->push_back({optionName(), value, line_});
  }
}

// PETSc names a value by the keys of the mappings around it, joined by '_'; the merge key
// "<<" adds nothing, a "$$" key hides what is under it.
std::string YamlCheck::optionName() const {
  std::string name;
  for (const Node &node : open_) {
    if (!node.mapping || node.key.compare(0, 2, "$$") == 0) return ""; // through a list, or hidden
    if (node.key != "<<") name += (name.empty() ? "" : "_") + node.key;
  }
  return name;
}

void YamlCheck::place(double entries) {
  if (!problem_.empty()) return;
  double &sum = open_.empty() ? total_ : open_.back().entries;
  sum += entries;
  if (sum > kMaxYamlEntries || entries > kMaxYamlEntries)
    return fail("its aliases expand the file to more than " + std::to_string((long)kMaxYamlEntries) +
                " entries (a \"billion laughs\"): use fewer aliases (*name), or aliases of smaller parts");
  if (open_.empty() || !open_.back().mapping) return;
  Node &parent = open_.back();
  if (!parent.expect_key) ++parent.pairs;
  parent.expect_key = !parent.expect_key;
}

} // namespace

std::string yamlProblem(const std::string &text, std::vector<YamlItem> *items) {
  return YamlCheck().run(text, items);
}

} // namespace tsunagi
