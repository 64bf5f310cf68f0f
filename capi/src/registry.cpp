// The process-wide registry behind the C ABI, its JSON listing and its typed,
// indexed query.
#include <array>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "factories.hpp"
#include "labecop/json_number.hpp"
#include "labecop/json_text.hpp"
#include "labecop/scenarios.hpp"

#if defined(LABECOP_WITH_LUA) && __has_include("labecop/lua_model.hpp")
#include "labecop/lua_model.hpp"
#define LABECOP_HAVE_SCRIPT_LOADER 1
#endif

namespace lbc_detail {

const labecop::Registry& registry() {
  // A function-local static: built once, and safely when the first calls race.
  static const labecop::Registry instance = [] {
    labecop::Registry r;
    labecop::register_native_scenarios(r);
#ifdef LABECOP_HAVE_SCRIPT_LOADER
    r.set_script_loader(labecop::lua_script_loader());
#endif
    return r;
  }();
  return instance;
}

namespace {

// ordered_json keeps the keys in the order they are written, as they always were.
using Json = nlohmann::ordered_json;

const char* type_key(labecop::ParamType t) {
  switch (t) {
    case labecop::ParamType::real:
      return "real";
    case labecop::ParamType::integer:
      return "integer";
    case labecop::ParamType::boolean:
      return "boolean";
    case labecop::ParamType::string:
      return "string";
    case labecop::ParamType::real_list:
      return "real_list";
  }
  return "?";
}

// labecop's one encoding of a double (infinities as "inf", "-inf"), ordered.
Json number_json(double x) { return Json(labecop::json_number(x)); }

bool is_numeric(labecop::ParamType t) {
  return t == labecop::ParamType::real || t == labecop::ParamType::integer ||
         t == labecop::ParamType::real_list;
}

Json bound_json(const labecop::ParamSpec& s, double bound) {
  if (!is_numeric(s.type)) return nullptr;
  // Integer parameters keep their bounds as doubles; the int64 limits mean "none".
  const bool none =
      std::isinf(bound) || (s.type == labecop::ParamType::integer && std::abs(bound) >= 9.2e18);
  if (none) return nullptr;
  if (s.type == labecop::ParamType::integer) return static_cast<std::int64_t>(bound);
  return number_json(bound);
}

Json default_json(const labecop::ParamValue& value) {
  return std::visit(
      [](const auto& x) -> Json {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, std::vector<double>>) {
          Json list = Json::array();
          for (double d : x) list.push_back(number_json(d));
          return list;
        } else if constexpr (std::is_same_v<T, double>) {
          return number_json(x);
        } else {
          return x;
        }
      },
      value);
}

Json params_json(const labecop::ParamTable& table) {
  Json params = Json::array();
  for (const auto& s : table) {
    Json p;
    p["name"] = s.name;
    p["type"] = type_key(s.type);
    p["default"] = default_json(s.default_value);
    p["doc"] = s.doc;
    p["min"] = bound_json(s, s.min);
    p["max"] = bound_json(s, s.max);
    p["choices"] = s.choices;
    params.push_back(std::move(p));
  }
  return params;
}

// A scenario's or a solver's entry: its name, doc and parameters.
template <class Entry>
Json entries_json(const std::vector<Entry>& entries) {
  Json list = Json::array();
  for (const auto& e : entries)
    list.push_back({{"name", e.name}, {"doc", e.doc}, {"params", params_json(e.params)}});
  return list;
}

}  // namespace

}  // namespace lbc_detail

using namespace lbc_detail;

extern "C" LBC_API int lbc_registry_json(char* buf, size_t capacity, size_t* needed) {
  return guard([&] {
    const labecop::Registry& r = registry();
    const labecop::ScriptLoader* loader = r.script_loader();
    Json j;
    j["version"] = LBC_VERSION_STRING;
    j["abi"] = LBC_ABI_VERSION;
    j["scenarios"] = entries_json(r.scenarios());
    j["solvers"] = entries_json(r.solvers());
    j["script_models"] = {
        {"available", loader != nullptr},
        {"options", params_json(loader ? loader->options : labecop::ParamTable{})}};
    // labecop's one number format; a stray invalid byte in a doc string
    // (docs come from C++ and Lua sources) becomes U+FFFD, not a failure.
    return copy_text(labecop::json_text(j), buf, capacity, needed);
  });
}

// ---- the typed registry -------------------------------------------------------

namespace {

// One parameter as the typed query hands it out; the strings and arrays it
// points into belong to the process-wide registry.
struct ParamView {
  const labecop::ParamSpec* spec;
  std::string default_text;
  std::vector<const char*> choices;
};

struct EntryView {
  const char* name;
  const char* doc;
  std::vector<ParamView> params;
};

std::vector<ParamView> param_views(const labecop::ParamTable& table) {
  std::vector<ParamView> views;
  for (const labecop::ParamSpec& spec : table) {
    ParamView v{&spec, labecop::format_param_value(spec.default_value), {}};
    for (const std::string& c : spec.choices) v.choices.push_back(c.c_str());
    views.push_back(std::move(v));
  }
  return views;
}

template <class Entry>
std::vector<EntryView> entry_views(const std::vector<Entry>& entries) {
  std::vector<EntryView> views;
  for (const auto& e : entries)
    views.push_back({e.name.c_str(), e.doc.c_str(), param_views(e.params)});
  return views;
}

constexpr int kKinds = 3;

// The registry's entries per LBC_REGISTRY_* kind, built once.
const std::vector<EntryView>& entries_of(int kind) {
  static const std::array<std::vector<EntryView>, kKinds> views = [] {
    const labecop::Registry& r = registry();
    std::vector<EntryView> scripts;
    if (const labecop::ScriptLoader* loader = r.script_loader())
      scripts.push_back({"script",
                         "script (Lua) models: the engine's options, the [model] keys of a script "
                         "model (docs/lua-models.md)",
                         param_views(loader->options)});
    return std::array<std::vector<EntryView>, kKinds>{entry_views(r.scenarios()),
                                                      entry_views(r.solvers()), std::move(scripts)};
  }();
  return views[static_cast<std::size_t>(kind)];
}

// The entries of `kind`, or nullptr with the error set.
const std::vector<EntryView>* checked_kind(const char* fn, int kind) {
  if (kind >= 0 && kind < kKinds) return &entries_of(kind);
  invalid(std::string(fn) + ": kind " + std::to_string(kind) +
          " is none of LBC_REGISTRY_SCENARIOS (0), LBC_REGISTRY_SOLVERS (1), "
          "LBC_REGISTRY_SCRIPT_MODELS (2)");
  return nullptr;
}

const EntryView* checked_entry(const char* fn, int kind, std::size_t index) {
  const std::vector<EntryView>* entries = checked_kind(fn, kind);
  if (!entries) return nullptr;
  if (index < entries->size()) return &(*entries)[index];
  invalid(std::string(fn) + ": entry index " + std::to_string(index) +
          " >= " + std::to_string(entries->size()) + " entries of kind " + std::to_string(kind));
  return nullptr;
}

int lbc_param_type(labecop::ParamType t) {
  switch (t) {
    case labecop::ParamType::real:
      return LBC_PARAM_REAL;
    case labecop::ParamType::integer:
      return LBC_PARAM_INTEGER;
    case labecop::ParamType::boolean:
      return LBC_PARAM_BOOLEAN;
    case labecop::ParamType::string:
      return LBC_PARAM_STRING;
    case labecop::ParamType::real_list:
      return LBC_PARAM_REAL_LIST;
  }
  return -1;
}

// A bound as the typed query reports it: infinite when there is none.
double typed_bound(const labecop::ParamSpec& s, double bound, double none) {
  const Json j = bound_json(s, bound);
  return j.is_null() ? none : bound;
}

void fill_param(const ParamView& v, lbc_param_info* info) {
  const labecop::ParamSpec& s = *v.spec;
  info->name = s.name.c_str();
  info->doc = s.doc.c_str();
  info->type = lbc_param_type(s.type);
  info->min = typed_bound(s, s.min, -INFINITY);
  info->max = typed_bound(s, s.max, INFINITY);
  info->default_real = 0.0;
  info->default_integer = 0;
  info->default_boolean = 0;
  info->default_string = nullptr;
  info->default_list = nullptr;
  info->default_list_len = 0;
  std::visit(
      [info](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, double>) {
          info->default_real = x;
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          info->default_integer = x;
        } else if constexpr (std::is_same_v<T, bool>) {
          info->default_boolean = x ? 1 : 0;
        } else if constexpr (std::is_same_v<T, std::string>) {
          info->default_string = x.c_str();
        } else {
          info->default_list = x.data();
          info->default_list_len = x.size();
        }
      },
      s.default_value);
  info->choices = v.choices.empty() ? nullptr : v.choices.data();
  info->num_choices = v.choices.size();
  info->default_text = v.default_text.c_str();
}

}  // namespace

extern "C" {

LBC_API int lbc_registry_count(int kind, size_t* count) {
  return guard([&] {
    if (!count) return invalid("lbc_registry_count: count is NULL");
    const std::vector<EntryView>* entries = checked_kind("lbc_registry_count", kind);
    if (!entries) return LBC_EINVAL;
    *count = entries->size();
    return LBC_OK;
  });
}

LBC_API int lbc_registry_find(int kind, const char* name, size_t* index) {
  return guard([&] {
    if (!name || !index) return invalid("lbc_registry_find: name or index is NULL");
    const std::vector<EntryView>* entries = checked_kind("lbc_registry_find", kind);
    if (!entries) return LBC_EINVAL;
    std::vector<std::string> names;
    for (std::size_t i = 0; i < entries->size(); ++i) {
      if (std::strcmp((*entries)[i].name, name) == 0) {
        *index = i;
        return LBC_OK;
      }
      names.emplace_back((*entries)[i].name);
    }
    const char* what = kind == LBC_REGISTRY_SCENARIOS ? "scenario"
                       : kind == LBC_REGISTRY_SOLVERS ? "solver"
                                                      : "script model";
    throw_unknown_name(what, name, names);
  });
}

LBC_API int lbc_registry_entry_init(lbc_registry_entry* entry, size_t size) {
  return init_struct("lbc_registry_entry_init", entry, size);
}

LBC_API int lbc_registry_get_entry(int kind, size_t index, lbc_registry_entry* entry) {
  return guard([&] {
    if (int s = check_struct("lbc_registry_get_entry", entry, "entry")) return s;
    const EntryView* e = checked_entry("lbc_registry_get_entry", kind, index);
    if (!e) return LBC_EINVAL;
    entry->name = e->name;
    entry->doc = e->doc;
    entry->num_params = e->params.size();
    return LBC_OK;
  });
}

LBC_API int lbc_param_info_init(lbc_param_info* param, size_t size) {
  return init_struct("lbc_param_info_init", param, size);
}

LBC_API int lbc_registry_get_param(int kind, size_t index, size_t param, lbc_param_info* info) {
  return guard([&] {
    if (int s = check_struct("lbc_registry_get_param", info, "info")) return s;
    const EntryView* e = checked_entry("lbc_registry_get_param", kind, index);
    if (!e) return LBC_EINVAL;
    if (param >= e->params.size())
      return invalid("lbc_registry_get_param: parameter index " + std::to_string(param) +
                     " >= the " + std::to_string(e->params.size()) + " parameters of '" + e->name +
                     "'");
    fill_param(e->params[param], info);
    return LBC_OK;
  });
}

}  // extern "C"
