// Overrides: `KEY=VALUE` parsed once into a typed value, then written into the
// tree at the node its dotted key names, before validation.
#include "overrides.hpp"

#include <algorithm>
#include <charconv>
#include <limits>

#include "labecop/error.hpp"
#include "nesting_scan.hpp"
#include "toml_writer.hpp"

namespace labecop {

using config_detail::CNode;

namespace {

std::shared_ptr<const CNode> scalar(CNode::Kind kind, auto set) {
  auto n = std::make_shared<CNode>();
  n->kind = kind;
  set(*n);
  return n;
}

// Shortest text that reads back as `x`, with a '.' or exponent as TOML reals
// have ("inf" and "nan" are TOML words already).
std::string real_text(double x) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// Long text (a hostile key of 100 KB) cut to its start in messages.
std::string abbreviated(const std::string& s) {
  constexpr std::size_t kShown = 120;
  return s.size() <= kShown
             ? s
             : s.substr(0, kShown) + "... (" + std::to_string(s.size()) + " characters)";
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string{} : s.substr(b, e - b + 1);
}

}  // namespace

ConfigValue::ConfigValue(std::shared_ptr<const CNode> node, std::string text)
    : node_(std::move(node)), text_(std::move(text)) {}

ConfigValue ConfigValue::parse(const std::string& text) {
  if (auto node = config_detail::parse_toml_value(text))
    return ConfigValue(std::make_shared<const CNode>(std::move(*node)), text);
  // Not TOML: the text itself, as a string.
  return ConfigValue(scalar(CNode::Kind::string, [&text](CNode& n) { n.str = text; }), text);
}

ConfigValue::ConfigValue(std::int64_t x)
    : ConfigValue(scalar(CNode::Kind::integer, [x](CNode& n) { n.integer = x; }),
                  std::to_string(x)) {}

// TOML integers are signed 64-bit: a larger seed stays the digits, as a string,
// which is how [experiment] seed takes seeds above 2^63 - 1.
ConfigValue::ConfigValue(std::uint64_t x)
    : ConfigValue(x <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())
                      ? scalar(CNode::Kind::integer,
                               [x](CNode& n) { n.integer = static_cast<std::int64_t>(x); })
                      : scalar(CNode::Kind::string, [x](CNode& n) { n.str = std::to_string(x); }),
                  std::to_string(x)) {}

ConfigValue::ConfigValue(double x)
    : ConfigValue(scalar(CNode::Kind::real, [x](CNode& n) { n.real = x; }), real_text(x)) {}

ConfigValue::ConfigValue(const std::string& s)
    : ConfigValue(scalar(CNode::Kind::string, [&s](CNode& n) { n.str = s; }),
                  config_detail::toml_quote(s)) {}

Override parse_override(const std::string& key_equals_value, std::string origin) {
  const auto eq = key_equals_value.find('=');
  if (eq == std::string::npos)
    throw Error(ErrorCode::invalid,
                origin + " '" + key_equals_value + "': expected KEY=VALUE, e.g. solver.pomcp.c=30");
  std::string key = trimmed(key_equals_value.substr(0, eq));
  if (key.empty())
    throw Error(ErrorCode::invalid, origin + " '" + key_equals_value + "': the key is empty");
  try {
    return Override{std::move(key), ConfigValue::parse(trimmed(key_equals_value.substr(eq + 1))),
                    std::move(origin)};
  } catch (const Error& e) {
    throw Error(e.code(), origin + " " + abbreviated(key_equals_value) + ": " + e.what());
  }
}

Override string_override(std::string key, const std::string& text, std::string origin) {
  return Override{std::move(key), ConfigValue(text), std::move(origin)};
}

namespace config_detail {

namespace {

std::vector<std::string> split_dots(const std::string& key) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto dot = key.find('.', start);
    out.push_back(key.substr(start, dot == std::string::npos ? dot : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return out;
}

// The [[solver]] table that `solver.<label>` names (by label, or by the name
// of an entry without a label); nullptr with `error` set when none or several.
CNode* find_solver_table(CNode& root, const std::string& key, const std::string& label,
                         std::string& error) {
  CEntry* solvers = root.find("solver");
  if (!solvers || solvers->value.kind != CNode::Kind::array) {
    error = "'" + key + "': the file has no [[solver]] entries";
    return nullptr;
  }
  std::vector<CNode*> by_label, by_name;
  std::vector<std::string> labels;
  for (auto& t : solvers->value.items) {
    if (t.kind != CNode::Kind::table) continue;
    const CEntry* l = t.find("label");
    const CEntry* n = t.find("name");
    const std::string* ls = l && l->value.kind == CNode::Kind::string ? &l->value.str : nullptr;
    const std::string* ns = n && n->value.kind == CNode::Kind::string ? &n->value.str : nullptr;
    labels.push_back(ls ? *ls : ns ? *ns : "?");
    if (ls && *ls == label)
      by_label.push_back(&t);
    else if (!ls && ns && *ns == label)
      by_name.push_back(&t);
  }
  std::vector<CNode*>& hits = by_label.empty() ? by_name : by_label;
  if (hits.empty()) {
    error = "'" + key + "': no [[solver]] is called '" + label + "'";
    if (auto guess = closest_name(label, labels)) error += "; did you mean '" + *guess + "'?";
    error += " (solvers: " + quoted_list(labels) + ")";
    return nullptr;
  }
  if (hits.size() > 1) {
    error = "'" + key + "': several [[solver]] entries are called '" + label +
            "'; give them distinct labels";
    return nullptr;
  }
  return hits[0];
}

// The table at parts[first .. size-1) below `table`, creating missing tables.
CNode* descend(CNode* table, const std::vector<std::string>& parts, std::size_t first,
               const std::string& key, const Loc& origin, std::string& error) {
  for (std::size_t i = first; i + 1 < parts.size(); ++i) {
    CEntry* e = table->find(parts[i]);
    if (!e) {
      CNode sub;
      sub.kind = CNode::Kind::table;
      sub.loc = origin;
      table->entries.push_back(CEntry{parts[i], origin, std::move(sub)});
      e = &table->entries.back();
    } else if (e->value.kind != CNode::Kind::table) {
      std::string path;
      for (std::size_t k = 0; k <= i; ++k) path += (k ? "." : "") + parts[k];
      error = "'" + key + "': '" + path + "' is " + type_phrase(e->value) + ", not a table";
      return nullptr;
    }
    table = &e->value;
  }
  return table;
}

// 'key', cut short when it is long.
std::string quoted_key(const std::string& key) {
  std::string out(1, '\'');
  out += abbreviated(key);
  out += '\'';
  return out;
}

// The levels of a value below itself: 0 for a scalar.
std::size_t levels_below(const CNode& n) {
  std::size_t deepest = 0;
  for (const auto& e : n.entries) deepest = std::max(deepest, 1 + levels_below(e.value));
  for (const auto& i : n.items) deepest = std::max(deepest, 1 + levels_below(i));
  return deepest;
}

// What an override's errors cite: "--set KEY=VALUE", or "--runs VALUE".
std::string citation(const Override& o) {
  if (o.origin == "--set") return "--set " + abbreviated(o.key + "=" + o.value.text());
  return o.origin + " " + abbreviated(o.value.text());
}

}  // namespace

std::string assign(CNode& root, const std::string& key, CNode value, const Loc& origin) {
  const auto parts = split_dots(key);
  for (const auto& p : parts)
    if (p.empty()) return quoted_key(key) + " is not a dotted key path (an empty part)";
  // The value lands at depth parts.size(): with its own levels the tree must
  // stay as shallow as a file may be (nesting_scan.hpp).
  if (parts.size() + levels_below(value) > static_cast<std::size_t>(kMaxTomlDepth))
    return quoted_key(key) + ": " + nested_too_deep("the key path with its value is");
  if (parts[0] == "sweep") return "[[sweep]] entries cannot be set by a key path";
  std::string error;
  CNode* table = &root;
  std::size_t first = 0;
  if (parts[0] == "solver") {
    if (parts.size() < 3)
      return "'" + key + "': address a solver parameter as solver.<label>.<parameter>";
    table = find_solver_table(root, key, parts[1], error);
    first = 2;
  }
  if (table) table = descend(table, parts, first, key, origin, error);
  if (!table) return error;
  if (CEntry* e = table->find(parts.back())) {
    e->value = std::move(value);
    e->key_loc = origin;
  } else {
    table->entries.push_back(CEntry{parts.back(), origin, std::move(value)});
  }
  return {};
}

void apply_override(CNode& root, const Override& o, Diags& diags) {
  Loc origin;
  origin.origin = citation(o);
  CNode value = o.value.node();
  set_loc_recursive(value, origin);
  if (std::string err = assign(root, o.key, std::move(value), origin); !err.empty())
    diags.add(origin, err);
}

}  // namespace config_detail

}  // namespace labecop
