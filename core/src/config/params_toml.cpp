// Scenario and solver parameters given as TOML text (the C ABI's model and
// planner constructors), checked as the experiment file's tables are.
#include <memory>

#include "diagnostics.hpp"
#include "labecop/config.hpp"
#include "labecop/error.hpp"
#include "toml_tree.hpp"
#include "validator.hpp"

namespace labecop {

using namespace config_detail;

namespace {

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
  Params out;
  Diags diags;
  static const Registry no_registry;  // parameter checks need no registry entries
  Validator validator(no_registry, diags, source, ".", Loc{file, 1, 1, {}});
  check(validator, root, out);
  sort_diagnostics(diags.list());
  if (diags.count() > 0) {
    const Diagnostic& first = diags.list().front();
    throw Error(ErrorCode::config, joined_texts(diags.list()), first.file, first.line,
                first.column);
  }
  return out;
}

}  // namespace

Params parse_params_toml(const std::string& text, const ParamTable& table,
                         const std::string& where) {
  return parse_params_with(text, where, [&](Validator& v, const CNode& root, Params& out) {
    v.check_table(root, table, {}, where, "", out);
  });
}

Params parse_free_params_toml(const std::string& text, const std::string& where) {
  return parse_params_with(text, where, [&](Validator& v, const CNode& root, Params& out) {
    v.flatten_free(root, "", where, out);
  });
}

}  // namespace labecop
