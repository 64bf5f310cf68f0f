// The schema check of one tree: each section in turn, every problem reported
// with its position, and the configuration the tree describes.
#include "validator.hpp"

#include <algorithm>
#include <charconv>
#include <optional>

#include "labecop/error.hpp"
#include "labecop/input_file.hpp"
#include "schema.hpp"

namespace labecop::config_detail {

namespace fs = std::filesystem;

namespace {

std::string spec_type_phrase(ParamType t) {
  switch (t) {
    case ParamType::real:
      return "a number";
    case ParamType::integer:
      return "an integer";
    case ParamType::boolean:
      return "a boolean (true or false)";
    case ParamType::string:
      return "a string";
    case ParamType::real_list:
      return "a number or an array of numbers";
  }
  return "?";
}

// Converts a scalar or numeric array; nullopt for anything else.
std::optional<ParamValue> to_value(const CNode& n) {
  switch (n.kind) {
    case CNode::Kind::string:
      return ParamValue(n.str);
    case CNode::Kind::integer:
      return ParamValue(n.integer);
    case CNode::Kind::real:
      return ParamValue(n.real);
    case CNode::Kind::boolean:
      return ParamValue(n.boolean);
    case CNode::Kind::array: {
      std::vector<double> v;
      for (const auto& i : n.items) {
        if (!i.is_number()) return std::nullopt;
        v.push_back(i.number());
      }
      return ParamValue(std::move(v));
    }
    default:
      return std::nullopt;
  }
}

bool type_fits(ParamType t, const CNode& n) {
  switch (t) {
    case ParamType::real:
      return n.is_number();
    case ParamType::integer:
      return n.kind == CNode::Kind::integer;
    case ParamType::boolean:
      return n.kind == CNode::Kind::boolean;
    case ParamType::string:
      return n.kind == CNode::Kind::string;
    case ParamType::real_list:
      if (n.is_number()) return true;
      if (n.kind != CNode::Kind::array) return false;
      for (const auto& i : n.items)
        if (!i.is_number()) return false;
      return true;
  }
  return false;
}

// The keys valid at `prefix` ("" = the table itself): extra keys, then specs
// (an extra key that is also a spec is listed once, in the specs' order).
std::vector<std::string> keys_at(const ParamTable& specs, const std::vector<std::string>& extra,
                                 const std::string& prefix) {
  std::vector<std::string> out;
  for (const auto& e : extra)
    if (!find_param(specs, e)) out.push_back(e);
  for (const auto& s : specs)
    if (s.name.compare(0, prefix.size(), prefix) == 0) out.push_back(s.name.substr(prefix.size()));
  return out;
}

}  // namespace

Validator::Validator(const Registry& registry, Diags& diags, std::string source, fs::path base_dir,
                     Loc file_start, bool records_only)
    : registry_(registry),
      diags_(diags),
      source_(std::move(source)),
      base_dir_(std::move(base_dir)),
      file_start_(std::move(file_start)),
      records_only_(records_only) {}

// ---- the document and its fixed sections ---------------------------------------

struct Validator::Sections {
  const CEntry* model = nullptr;
  const CEntry* solver = nullptr;
  const CEntry* planning = nullptr;
  const CEntry* experiment = nullptr;
};

ValidatedPoint Validator::validate(const CNode& root) {
  ValidatedPoint out;
  out.config.source = source_;
  const Sections s = find_sections(root);

  if (!s.model)
    diags_.add(file_start_, "missing [model] table: give scenario = \"...\" or script = \"...\"");
  else
    validate_model(*s.model, out);

  if (!s.solver)
    diags_.add(file_start_, "missing [[solver]]: name at least one solver to run");
  else
    validate_solvers(*s.solver, out);

  validate_settings(s, out.config);
  return out;
}

// The top-level sections; checks `schema` and reports unknown keys on the way.
Validator::Sections Validator::find_sections(const CNode& root) {
  Sections s;
  for (const auto& e : root.entries) {
    if (e.key == "model")
      s.model = &e;
    else if (e.key == "solver")
      s.solver = &e;
    else if (e.key == "planning")
      s.planning = &e;
    else if (e.key == "experiment")
      s.experiment = &e;
    else if (e.key == "sweep")
      continue;  // expanded before validation
    else if (e.key == "schema")
      check_schema(e);
    else
      diags_.add(e.key_loc, unknown_key_message(e.key, "the top level", kRootKeys));
  }
  return s;
}

// [planning] and [experiment], with their defaults.
void Validator::validate_settings(const Sections& s, ExperimentConfig& out) {
  Params planning_values, experiment_values;
  if (s.planning && expect_table(*s.planning, "[planning]"))
    check_table(s.planning->value, planning_table(), {}, "[planning]", "", planning_values);
  std::optional<std::uint64_t> seed;
  if (s.experiment && expect_table(*s.experiment, "[experiment]")) {
    // A seed takes the whole uint64 range, more than a TOML integer holds.
    check_table(s.experiment->value, experiment_table(), {"seed"}, "[experiment]", "",
                experiment_values);
    if (const CEntry* e = s.experiment->value.find("seed")) seed = seed_of(*e);
  }
  out.planning =
      planning_params().options(planning_values.resolved(planning_table(), "[planning]"));
  out.experiment =
      experiment_params().options(experiment_values.resolved(experiment_table(), "[experiment]"));
  if (seed) out.experiment.seed = *seed;

  if (out.planning.time_s <= 0.0 && out.planning.episodes <= 0)
    diags_.add(s.planning ? s.planning->key_loc : file_start_,
               "[planning] sets no budget: give time_s > 0 or episodes > 0 (or both; the "
               "first limit reached ends planning)");
}

void Validator::check_schema(const CEntry& e) {
  if (e.value.kind != CNode::Kind::integer)
    diags_.add(e.value.loc, "'schema' must be an integer, got " + type_phrase(e.value));
  else if (e.value.integer != 1)
    diags_.add(e.value.loc, "unsupported schema " + std::to_string(e.value.integer) +
                                " (this labecop reads schema 1)");
}

// `seed`: an integer >= 0, or, above the largest TOML integer (2^63 - 1), a
// string of decimal digits up to 2^64 - 1 (docs/toml-reference.md §[experiment]).
std::optional<std::uint64_t> Validator::seed_of(const CEntry& e) {
  constexpr const char* kRange = " is outside [0, 18446744073709551615] in [experiment]";
  const CNode& v = e.value;
  if (v.kind == CNode::Kind::integer) {
    if (v.integer >= 0) return static_cast<std::uint64_t>(v.integer);
    diags_.add(v.loc, "'seed' = " + std::to_string(v.integer) + kRange);
    return std::nullopt;
  }
  if (v.kind == CNode::Kind::string) {
    std::uint64_t seed = 0;
    const char* end = v.str.data() + v.str.size();
    const bool digits =
        !v.str.empty() && v.str.find_first_not_of("0123456789") == std::string::npos;
    const auto [stop, status] = std::from_chars(v.str.data(), end, seed);
    if (digits && status == std::errc{} && stop == end) return seed;
    if (digits) {
      diags_.add(v.loc, "'seed' = \"" + v.str + "\"" + kRange);
      return std::nullopt;
    }
  }
  std::string got = type_phrase(v);
  if (v.kind == CNode::Kind::string) got += " (\"" + v.str + "\")";
  diags_.add(v.loc,
             "'seed' in [experiment] must be an integer, or a string of decimal digits for seeds "
             "above 9223372036854775807, got " +
                 got);
  return std::nullopt;
}

bool Validator::expect_table(const CEntry& e, const std::string& what) {
  if (e.value.kind == CNode::Kind::table) return true;
  diags_.add(e.value.loc,
             "'" + e.key + "' must be a table " + what + ", got " + type_phrase(e.value));
  return false;
}

const std::string* Validator::string_of(const CEntry& e, const std::string& where) {
  if (e.value.kind == CNode::Kind::string) return &e.value.str;
  diags_.add(e.value.loc,
             "'" + e.key + "' in " + where + " must be a string, got " + type_phrase(e.value));
  return nullptr;
}

// ---- parameter tables -------------------------------------------------------------

// Checks one value against its declared spec and stores it.
void Validator::check_value(const ParamSpec& spec, const CNode& value, const std::string& where,
                            Params& out) {
  if (!type_fits(spec.type, value)) {
    std::string msg = "'" + spec.name + "' in " + where + " must be " +
                      spec_type_phrase(spec.type) + ", got " + type_phrase(value);
    if (value.kind == CNode::Kind::string && spec.type != ParamType::string)
      msg += " (\"" + value.str + "\"; write numbers and booleans without quotes)";
    diags_.add(value.loc, msg);
    return;
  }
  const ParamValue v = *to_value(value);
  if (std::string why = check_param(spec, v); !why.empty()) {
    diags_.add(value.loc, why + " in " + where);
    return;
  }
  out.set(spec.name, coerce_param(spec, v));
}

void Validator::check_table(const CNode& table, const ParamTable& specs,
                            const std::vector<std::string>& extra, const std::string& where,
                            const std::string& prefix, Params& out) {
  for (const auto& e : table.entries) {
    if (prefix.empty() && std::find(extra.begin(), extra.end(), e.key) != extra.end()) continue;
    const std::string name = prefix + e.key;
    if (const ParamSpec* spec = find_param(specs, name)) {
      check_value(*spec, e.value, where, out);
      continue;
    }
    const std::string group = name + ".";
    const bool is_group = std::any_of(specs.begin(), specs.end(), [&](const ParamSpec& s) {
      return s.name.compare(0, group.size(), group) == 0;
    });
    if (is_group) {
      if (e.value.kind == CNode::Kind::table) {
        check_table(e.value, specs, extra, where, group, out);
      } else {
        diags_.add(e.value.loc, "'" + name + "' in " + where + " must be a table with keys " +
                                    quoted_list(keys_at(specs, {}, group)) + ", got " +
                                    type_phrase(e.value));
      }
      continue;
    }
    std::string place = where;
    if (!prefix.empty()) {
      place = '\'';
      place.append(prefix, 0, prefix.size() - 1).append("' of ").append(where);
    }
    const std::vector<std::string> valid =
        keys_at(specs, prefix.empty() ? extra : std::vector<std::string>{}, prefix);
    diags_.add(e.key_loc, unknown_key_message(e.key, place, valid));
  }
}

void Validator::flatten_free(const CNode& table, const std::string& prefix,
                             const std::string& where, Params& out) {
  for (const auto& e : table.entries) {
    if (e.value.kind == CNode::Kind::table) {
      flatten_free(e.value, prefix + e.key + ".", where, out);
      continue;
    }
    if (auto v = to_value(e.value))
      out.set(prefix + e.key, *v);
    else
      diags_.add(e.value.loc, "'" + prefix + e.key + "' in " + where + " is " +
                                  type_phrase(e.value) +
                                  "; script parameters are numbers, booleans, strings or "
                                  "arrays of numbers");
  }
}

// ---- [model] ------------------------------------------------------------------------

void Validator::validate_model(const CEntry& model, ValidatedPoint& out) {
  out.model_loc = model.key_loc;
  if (!expect_table(model, "[model]")) return;
  const CNode& t = model.value;
  const CEntry* scenario = t.find("scenario");
  const CEntry* script = t.find("script");
  const CEntry* params = t.find("params");
  if (const CEntry* host = t.find("host")) {
    validate_host_model(*host, scenario || script || params, out.config);
    return;
  }

  if (scenario && script) {
    diags_.add(script->key_loc, "[model] names both a scenario and a script; keep one");
  } else if (!scenario && !script) {
    diags_.add(model.key_loc,
               "[model] needs scenario = \"...\" (a native scenario) or script = \"...\" (a "
               "Lua model, relative to this file)");
  }
  const Params options = script_options(t, script != nullptr);

  const ScenarioInfo* info = nullptr;
  if (scenario && !script) info = find_scenario(*scenario, out.config);
  if (script && !scenario) resolve_script(*script, out.config);
  const ScriptLoader* loader = registry_.script_loader();
  if (loader && script)
    out.config.model.script_options = options.resolved(loader->options, "[model]");
  model_params(model, params, info, script != nullptr, out.config.model);
}

// Script options are the [model] keys other than scenario, script and params.
Params Validator::script_options(const CNode& model, bool is_script) {
  const ScriptLoader* loader = registry_.script_loader();
  std::vector<std::string> valid = {"scenario", "script", "host", "params"};
  if (loader)
    for (const auto& o : loader->options) valid.push_back(o.name);
  Params options;
  for (const auto& e : model.entries) {
    if (e.key == "scenario" || e.key == "script" || e.key == "params") continue;
    const ParamSpec* ospec = loader ? find_param(loader->options, e.key) : nullptr;
    if (ospec && is_script) {
      check_value(*ospec, e.value, "[model]", options);
    } else if (ospec) {
      diags_.add(e.key_loc, "'" + e.key + "' in [model] applies to script models only");
    } else {
      diags_.add(e.key_loc, unknown_key_message(e.key, "[model]", valid));
    }
  }
  return options;
}

const ScenarioInfo* Validator::find_scenario(const CEntry& scenario, ExperimentConfig& out) {
  const std::string* name = string_of(scenario, "[model]");
  if (!name) return nullptr;
  const ScenarioInfo* info = registry_.find_scenario(*name);
  if (!info) {
    std::vector<std::string> names;
    for (const auto& s : registry_.scenarios()) names.push_back(s.name);
    std::string msg = "unknown scenario '" + *name + "'";
    if (auto guess = closest_name(*name, names)) msg += "; did you mean '" + *guess + "'?";
    diags_.add(scenario.value.loc, msg + " (valid scenarios: " + quoted_list(names) + ")");
    return nullptr;
  }
  out.model.scenario = *name;
  out.model_name = *name;
  return info;
}

// A host model (bound by the embedding program) stands alone: it has no
// parameters of its own to check.
void Validator::validate_host_model(const CEntry& host, bool has_other_keys,
                                    ExperimentConfig& out) {
  const std::string* name = string_of(host, "[model]");
  if (!name) return;
  if (has_other_keys)
    diags_.add(host.key_loc,
               "[model] with host = \"...\" takes no other key (scenario, script, "
               "params or script options)");
  const std::vector<std::string> bound = registry_.host_model_names();
  if (!records_only_ && !registry_.find_host_model(*name)) {
    diags_.add(host.value.loc, "unknown host model '" + *name + "' (" +
                                   (bound.empty() ? std::string("no host model is bound; the "
                                                                "program binds them by name")
                                                  : "bound host models: " + quoted_list(bound)) +
                                   ")");
    return;
  }
  out.model.host = *name;
  out.model_name = *name;
}

// A script path is relative to the experiment file.
void Validator::resolve_script(const CEntry& script, ExperimentConfig& out) {
  const std::string* path = string_of(script, "[model]");
  if (!path) return;
  fs::path p(*path);
  if (p.is_relative()) p = base_dir_ / p;
  p = p.lexically_normal();
  out.model_name = *path;
  out.model.script_path = p.string();
  if (records_only_) return;
  if (!registry_.script_loader()) {
    diags_.add(script.value.loc, "this build of labecop has no script models (built without Lua)");
  } else {
    bool missing = false;
    if (auto problem = input_file_problem(p.string(), kScriptFile, &missing))
      diags_.add(
          script.value.loc,
          missing ? "script '" + *path + "' not found (looked for " + p.string() + ")"
                  : "cannot read the Lua script '" + *path + "' (" + p.string() + "): " + *problem);
  }
}

// [model.params]: checked against the scenario's table, or taken whole for a script.
void Validator::model_params(const CEntry& model, const CEntry* params, const ScenarioInfo* info,
                             bool is_script, ModelSpec& spec) {
  Params given;
  if (params && expect_table(*params, "[model.params]")) {
    if (info) {
      check_table(params->value, info->params, {},
                  "[model.params] of scenario '" + info->name + "'", "", given);
    } else if (is_script) {
      flatten_free(params->value, "", "[model.params]", given);
    }
  }
  if (!info) {
    spec.params = given;
    return;
  }
  try {
    spec.params = given.resolved(info->params, "scenario " + info->name);
  } catch (const Error& e) {
    diags_.add(model.key_loc, e.what());
  }
}

// ---- [[solver]] ---------------------------------------------------------------------

void Validator::validate_solvers(const CEntry& solver, ValidatedPoint& out) {
  const bool array_of_tables =
      solver.value.kind == CNode::Kind::array &&
      std::all_of(solver.value.items.begin(), solver.value.items.end(),
                  [](const CNode& n) { return n.kind == CNode::Kind::table; });
  if (!array_of_tables) {
    diags_.add(solver.value.loc,
               "'solver' must be an array of tables: write each solver as a [[solver]] section"
               " (got " +
                   type_phrase(solver.value) + ")");
    return;
  }
  if (solver.value.items.empty()) {
    diags_.add(solver.value.loc, "'solver' is empty: name at least one solver to run");
    return;
  }
  std::vector<std::string> solver_names;
  for (const auto& s : registry_.solvers()) solver_names.push_back(s.name);

  for (const CNode& t : solver.value.items) {
    SolverEntry entry = validate_solver(t, solver_names);
    check_label_unique(t, entry, out);
    out.solver_locs.push_back(t.loc);
    out.config.solvers.push_back(std::move(entry));
  }
}

// One [[solver]] table: its name, label and parameters (given and resolved).
SolverEntry Validator::validate_solver(const CNode& t,
                                       const std::vector<std::string>& solver_names) {
  SolverEntry entry;
  const CEntry* name = t.find("name");
  const CEntry* label = t.find("label");
  const SolverInfo* info = nullptr;
  if (!name) {
    diags_.add(t.loc,
               "[[solver]] needs name = \"...\" (one of: " + quoted_list(solver_names) + ")");
  } else if (const std::string* n = string_of(*name, "[[solver]]")) {
    info = registry_.find_solver(*n);
    if (!info) {
      std::string msg = "unknown solver '" + *n + "'";
      if (auto guess = closest_name(*n, solver_names)) msg += "; did you mean '" + *guess + "'?";
      diags_.add(name->value.loc, msg + " (valid solvers: " + quoted_list(solver_names) + ")");
    }
    entry.name = *n;
  }
  entry.label = entry.name;
  if (label) {
    if (const std::string* l = string_of(*label, "[[solver]]")) {
      if (l->empty())
        diags_.add(label->value.loc, "'label' in [[solver]] must not be empty");
      else
        entry.label = *l;
    }
  }
  if (!info) return entry;
  const std::string where = "[[solver]] '" + entry.label + "'";
  check_table(t, info->params, {"name", "label"}, where, "", entry.given);
  try {
    entry.params = entry.given.resolved(info->params, "solver " + info->name);
  } catch (const Error& e) {
    diags_.add(t.loc, e.what());
  }
  return entry;
}

void Validator::check_label_unique(const CNode& t, const SolverEntry& entry,
                                   const ValidatedPoint& out) {
  const CEntry* name = t.find("name");
  const CEntry* label = t.find("label");
  for (std::size_t k = 0; k < out.config.solvers.size(); ++k) {
    if (!entry.label.empty() && out.config.solvers[k].label == entry.label) {
      const Loc& first = out.solver_locs[k];
      diags_.add(label ? label->value.loc : (name ? name->value.loc : t.loc),
                 "two [[solver]] entries are called '" + entry.label + "' (the first at line " +
                     std::to_string(first.line) + "); give each a distinct label = \"...\"");
    }
  }
}

}  // namespace labecop::config_detail
