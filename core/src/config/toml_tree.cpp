// toml++ → the loader's tree (the only file that sees toml++).
#include "toml_tree.hpp"

#include <toml++/toml.h>

#include "labecop/error.hpp"
#include "nesting_scan.hpp"

namespace labecop::config_detail {

const CEntry* CNode::find(const std::string& key) const {
  for (const auto& e : entries)
    if (e.key == key) return &e;
  return nullptr;
}

CEntry* CNode::find(const std::string& key) {
  for (auto& e : entries)
    if (e.key == key) return &e;
  return nullptr;
}

std::string type_phrase(const CNode& n) {
  switch (n.kind) {
    case CNode::Kind::table:
      return "a table";
    case CNode::Kind::array:
      return "an array";
    case CNode::Kind::string:
      return "a string";
    case CNode::Kind::integer:
      return "an integer";
    case CNode::Kind::real:
      return "a floating-point number";
    case CNode::Kind::boolean:
      return "a boolean";
    case CNode::Kind::other:
      return "a " + n.str;
  }
  return "?";
}

void set_loc_recursive(CNode& n, const Loc& loc) {
  n.loc = loc;
  for (auto& e : n.entries) {
    e.key_loc = loc;
    set_loc_recursive(e.value, loc);
  }
  for (auto& i : n.items) set_loc_recursive(i, loc);
}

namespace {

Loc loc_of(const toml::source_region& r, const std::shared_ptr<const std::string>& file) {
  return Loc{file, static_cast<int>(r.begin.line), static_cast<int>(r.begin.column), {}};
}

CNode other(const char* type_name) {
  CNode out;
  out.kind = CNode::Kind::other;
  out.str = type_name;
  return out;
}

// `depth` is the node's nesting (the document's table is 0); the text was
// scanned already, so the guard only keeps a scanner slip from recursing deep.
CNode convert(const toml::node& n, const std::shared_ptr<const std::string>& file, int depth) {
  if (depth > kMaxTomlDepth)
    throw TomlSyntaxError{loc_of(n.source(), file), nested_too_deep("this key or value is")};
  CNode out;
  switch (n.type()) {
    case toml::node_type::table:
      out.kind = CNode::Kind::table;
      for (auto&& [k, v] : *n.as_table())
        out.entries.push_back(
            CEntry{std::string(k.str()), loc_of(k.source(), file), convert(v, file, depth + 1)});
      break;
    case toml::node_type::array:
      out.kind = CNode::Kind::array;
      for (const auto& item : *n.as_array()) out.items.push_back(convert(item, file, depth + 1));
      break;
    case toml::node_type::string:
      out.kind = CNode::Kind::string;
      out.str = n.as_string()->get();
      break;
    case toml::node_type::integer:
      out.kind = CNode::Kind::integer;
      out.integer = n.as_integer()->get();
      break;
    case toml::node_type::floating_point:
      out.kind = CNode::Kind::real;
      out.real = n.as_floating_point()->get();
      break;
    case toml::node_type::boolean:
      out.kind = CNode::Kind::boolean;
      out.boolean = n.as_boolean()->get();
      break;
    case toml::node_type::date:
      out = other("date");
      break;
    case toml::node_type::time:
      out = other("time");
      break;
    case toml::node_type::date_time:
      out = other("date-time");
      break;
    case toml::node_type::none:
      out = other("nothing");
      break;
  }
  out.loc = loc_of(n.source(), file);
  return out;
}

}  // namespace

CNode parse_toml_document(const std::string& text, const std::shared_ptr<const std::string>& file) {
  if (const auto at = find_excess_nesting(text))
    throw TomlSyntaxError{Loc{file, at->line, at->column, {}},
                          nested_too_deep("this key or value is")};
  try {
    const toml::table parsed = toml::parse(text, std::string_view(*file));
    return convert(parsed, file, 0);
  } catch (const toml::parse_error& e) {
    std::string description(e.description());
    // The one integer a user may need beyond int64 is a seed (docs/toml-reference.md).
    if (description.find("not representable in 64 bits") != std::string::npos)
      description +=
          " (TOML integers are at most 9223372036854775807; write a larger seed as a "
          "string of digits, seed = \"18446744073709551615\")";
    throw TomlSyntaxError{loc_of(e.source(), file), description};
  }
}

std::optional<CNode> parse_toml_value(const std::string& text) {
  const std::string document = "v = " + text;
  if (find_excess_nesting(document))
    throw Error(ErrorCode::invalid, nested_too_deep("the value is"));
  try {
    const toml::table parsed = toml::parse(document, std::string_view("--set"));
    return convert(*parsed.get("v"), nullptr, 1);
  } catch (const toml::parse_error&) {
    return std::nullopt;
  } catch (const TomlSyntaxError&) {
    throw Error(ErrorCode::invalid, nested_too_deep("the value is"));
  }
}

}  // namespace labecop::config_detail
