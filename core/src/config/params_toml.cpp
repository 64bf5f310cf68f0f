// Scenario and solver parameters given as TOML text or as typed values (the C
// ABI's model and planner constructors), checked as the experiment file's
// tables are.
#include <memory>
#include <type_traits>
#include <utility>

#include "diagnostics.hpp"
#include "labecop/config.hpp"
#include "labecop/error.hpp"
#include "toml_tree.hpp"
#include "validator.hpp"

namespace labecop {

using namespace config_detail;

namespace {

// Checks a parsed table with `check` (which fills the result), throwing every
// problem as one Error(config) cited at the first.
template <class Check>
Params check_tree(const CNode& root, const std::shared_ptr<const std::string>& file,
                  Check&& check) {
  Params out;
  Diags diags;
  static const Registry no_registry;  // parameter checks need no registry entries
  Validator validator(no_registry, diags, *file, ".", Loc{file, 1, 1, {}});
  check(validator, root, out);
  sort_diagnostics(diags.list());
  if (diags.count() > 0) {
    const Diagnostic& first = diags.list().front();
    throw Error(ErrorCode::config, joined_texts(diags.list()),
                first.origin.empty() ? first.file : first.origin, first.line, first.column);
  }
  return out;
}

// Parses parameter text and checks it with `check` (which fills `out`).
template <class Check>
Params parse_params_with(const std::string& text, const std::string& where, Check&& check) {
  const std::string source = "<" + where + ">";
  const auto file = std::make_shared<const std::string>(source);
  CNode root;
  try {
    root = parse_toml_document(text, file);
  } catch (const TomlSyntaxError& e) {
    Diagnostic d;
    d.file = source;
    d.line = e.loc.line;
    d.column = e.loc.column;
    d.message = e.description;
    throw Error(ErrorCode::config, d.text(), d.file, d.line, d.column);
  }
  return check_tree(root, file, std::forward<Check>(check));
}

// The node a TOML value of the same type would have parsed into.
CNode node_of(const ParamValue& value, const Loc& loc) {
  CNode n;
  n.loc = loc;
  std::visit(
      [&n, &loc](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, double>) {
          n.kind = CNode::Kind::real;
          n.real = x;
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          n.kind = CNode::Kind::integer;
          n.integer = x;
        } else if constexpr (std::is_same_v<T, bool>) {
          n.kind = CNode::Kind::boolean;
          n.boolean = x;
        } else if constexpr (std::is_same_v<T, std::string>) {
          n.kind = CNode::Kind::string;
          n.str = x;
        } else {
          n.kind = CNode::Kind::array;
          for (double d : x) n.items.push_back(node_of(d, loc));
        }
      },
      value);
  return n;
}

}  // namespace

Params parse_params_toml(const std::string& text, const ParamTable& table,
                         const std::string& where) {
  return parse_params_with(text, where, [&](Validator& v, const CNode& root, Params& out) {
    v.check_table(root, table, {}, where, "", out);
  });
}

Params check_typed_params(const std::vector<TypedParam>& given, const ParamTable& table,
                          const std::string& where) {
  CNode root;
  for (const TypedParam& p : given) {
    const Loc loc{nullptr, 0, 0, p.origin};
    root.entries.push_back(CEntry{p.name, loc, node_of(p.value, loc)});
  }
  const auto file = std::make_shared<const std::string>("<" + where + ">");
  return check_tree(root, file, [&](Validator& v, const CNode& tree, Params& out) {
    v.check_table(tree, table, {}, where, "", out);
  });
}

Params parse_free_params_toml(const std::string& text, const std::string& where) {
  return parse_params_with(text, where, [&](Validator& v, const CNode& root, Params& out) {
    v.flatten_free(root, "", where, out);
  });
}

}  // namespace labecop
