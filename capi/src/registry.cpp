// The process-wide registry behind the C ABI, and its JSON listing.
#include <cmath>
#include <nlohmann/json.hpp>

#include "internal.hpp"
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
