#include "model_table.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include "marshal.hpp"

namespace labecop::lua_detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The data fields a model table may have (docs/lua-models.md, "Fields").
const char* const kDataFields[] = {
    "name",
    "state_dim",
    "obs_dim",
    "actions",
    "discount",
    "max_steps",
    "stochastic_transitions",
    "observation_bounds",
    "reward_bounds",
    "particle_lower_bound_action",
};

// The functions a model table may have (docs/lua-models.md, "Functions"),
// in the order they are read (so the order their problems are reported).
struct FunctionField {
  const char* key;
  const char* deprecated_key;  // the older spelling still accepted, or null
  ScriptFunction ModelTable::*member;
  bool required;
};

const FunctionField kFunctionFields[] = {
    {"initial_state", nullptr, &ModelTable::initial_state, true},
    {"step", nullptr, &ModelTable::step, true},
    {"obs_log_density", "obs_log_likelihood", &ModelTable::obs_log_density, false},
    {"obs_density", "obs_likelihood", &ModelTable::obs_density, false},
    {"obs_log_density_batch", "obs_log_likelihood_batch", &ModelTable::obs_log_density_batch,
     false},
    {"heuristic", nullptr, &ModelTable::heuristic, false},
    {"is_terminal", nullptr, &ModelTable::is_terminal, false},
    {"is_observation_informative", nullptr, &ModelTable::is_observation_informative, false},
    {"sample_consistent_states", nullptr, &ModelTable::sample_consistent_states, false},
    {"predict_gaussian_observation", nullptr, &ModelTable::predict_gaussian_observation, false},
    {"despot_upper_bound", nullptr, &ModelTable::despot_upper_bound, false},
    {"particle_lower_bound", nullptr, &ModelTable::particle_lower_bound, false},
    {"default_policy_action", nullptr, &ModelTable::default_policy_action, false},
    {"state_policy_action", nullptr, &ModelTable::state_policy_action, false},
};

// The payload of read_table_body.
struct TableReading {
  int model_ref = LUA_NOREF;
  ModelTable* table = nullptr;
  Problem problem;
};

// Copies that report failure instead of throwing: they run inside protected
// Lua calls, where an exception must not unwind through Lua's C frames.
bool assign(std::string& to, const char* text, std::size_t length) noexcept {
  try {
    to.assign(text, length);
    return true;
  } catch (...) {
    return false;
  }
}

bool resize(std::vector<double>& v, std::size_t n, double value) noexcept {
  try {
    v.assign(n, value);
    return true;
  } catch (...) {
    return false;
  }
}

bool push_name(std::vector<std::string>& names, const char* text, std::size_t length) noexcept {
  try {
    names.emplace_back(text, length);
    return true;
  } catch (...) {
    return false;
  }
}

bool is_known_key(const char* key) {
  for (const char* field : kDataFields)
    if (std::strcmp(field, key) == 0) return true;
  for (const FunctionField& field : kFunctionFields)
    if (std::strcmp(field.key, key) == 0 ||
        (field.deprecated_key != nullptr && std::strcmp(field.deprecated_key, key) == 0))
      return true;
  return false;
}

// Every key is a field name: a typo must not silently switch a function off.
bool check_keys(lua_State* L, int model, Problem& problem) {
  lua_pushnil(L);
  while (lua_next(L, model) != 0) {
    lua_pop(L, 1);
    const bool is_string = lua_type(L, -1) == LUA_TSTRING;
    if (is_string && is_known_key(lua_tostring(L, -1))) continue;
    if (is_string)
      problem.set(
          "unknown field '%s' in the model table (keep helpers in locals); see "
          "docs/lua-models.md for the fields",
          lua_tostring(L, -1));
    else
      problem.set("the model table has a %s key; its fields are names", luaL_typename(L, -1));
    return false;
  }
  return true;
}

bool read_integer(lua_State* L, int model, Problem& problem, const char* key, int* out,
                  bool required, int min) {
  const int type = lua_getfield(L, model, key);
  bool ok = true;
  if (type == LUA_TNIL) {
    if (required) problem.set("the model table needs '%s' (an integer)", key);
    ok = !required;
  } else if (!lua_isinteger(L, -1) &&
             !(type == LUA_TNUMBER && lua_tonumber(L, -1) == std::floor(lua_tonumber(L, -1)))) {
    problem.set("field '%s' must be an integer, got a %s", key, luaL_typename(L, -1));
    ok = false;
  } else {
    const double v = lua_tonumber(L, -1);
    if (v < min || v > 1e9) {
      problem.set("field '%s' must be an integer >= %d, got %g", key, min, v);
      ok = false;
    } else {
      *out = static_cast<int>(v);
    }
  }
  lua_pop(L, 1);
  return ok;
}

bool read_discount(lua_State* L, int model, Problem& problem, ModelTable& t) {
  if (lua_getfield(L, model, "discount") != LUA_TNUMBER) {
    problem.set("field 'discount' must be a number in [0, 1], got a %s", luaL_typename(L, -1));
    return false;
  }
  t.discount = lua_tonumber(L, -1);
  lua_pop(L, 1);
  if (!(t.discount >= 0.0 && t.discount <= 1.0)) {
    problem.set("field 'discount' must be in [0, 1], got %g", t.discount);
    return false;
  }
  return true;
}

bool read_name(lua_State* L, int model, Problem& problem, ModelTable& t) {
  const int type = lua_getfield(L, model, "name");
  if (type == LUA_TSTRING) {
    std::size_t length = 0;
    const char* text = lua_tolstring(L, -1, &length);
    if (!assign(t.name, text, length)) {
      luaL_error(L, "out of memory");  // longjmps
      return false;
    }
  } else if (type != LUA_TNIL) {
    problem.set("field 'name' must be a string, got a %s", luaL_typename(L, -1));
    return false;
  }
  lua_pop(L, 1);
  return true;
}

bool read_actions(lua_State* L, int model, Problem& problem, ModelTable& t) {
  if (lua_getfield(L, model, "actions") != LUA_TTABLE || lua_rawlen(L, -1) == 0) {
    problem.set("field 'actions' must be a non-empty array of action names");
    return false;
  }
  const auto num_actions = static_cast<lua_Integer>(lua_rawlen(L, -1));
  for (lua_Integer a = 1; a <= num_actions; ++a) {
    const int type = lua_rawgeti(L, -1, a);
    if (type != LUA_TSTRING && type != LUA_TNUMBER) {
      problem.set("actions[%lld] is a %s; expected a name (a string)", static_cast<long long>(a),
                  lua_typename(L, type));
      return false;
    }
    std::size_t length = 0;
    const char* text = lua_tolstring(L, -1, &length);
    if (!push_name(t.actions, text, length)) {
      luaL_error(L, "out of memory");  // longjmps
      return false;
    }
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
  return true;
}

// One key holding a function, or nothing when the key is absent and optional.
bool read_function_key(lua_State* L, int model, Problem& problem, const char* key,
                       ScriptFunction& out, bool required) {
  const int type = lua_getfield(L, model, key);
  if (type == LUA_TFUNCTION) {
    out.ref = luaL_ref(L, LUA_REGISTRYINDEX);
    out.key = key;
    return true;
  }
  lua_pop(L, 1);
  if (type == LUA_TNIL && !required) return true;
  problem.set(type == LUA_TNIL ? "the model table needs the function '%s'"
                               : "field '%s' must be a function",
              key);
  return false;
}

// A function under its name or its deprecated spelling, not both.
bool read_function(lua_State* L, int model, Problem& problem, const FunctionField& field,
                   ModelTable& t) {
  ScriptFunction& out = t.*field.member;
  if (field.deprecated_key == nullptr)
    return read_function_key(L, model, problem, field.key, out, field.required);
  ScriptFunction current, deprecated;
  if (!read_function_key(L, model, problem, field.key, current, false) ||
      !read_function_key(L, model, problem, field.deprecated_key, deprecated, false))
    return false;
  if (current.defined() && deprecated.defined()) {
    problem.set("the model table defines both '%s' and '%s', its deprecated name; keep '%s'",
                field.key, field.deprecated_key, field.key);
    return false;
  }
  out = current.defined() ? current : deprecated;
  if (field.required && !out.defined()) {
    problem.set("the model table needs the function '%s'", field.key);
    return false;
  }
  return true;
}

bool read_functions(lua_State* L, int model, Problem& problem, ModelTable& t) {
  for (const FunctionField& field : kFunctionFields)
    if (!read_function(L, model, problem, field, t)) return false;
  if (!t.obs_log_density.defined() && !t.obs_density.defined()) {
    problem.set("the model table needs 'obs_log_density' (or 'obs_density')");
    return false;
  }
  if (t.obs_log_density.defined() && t.obs_density.defined()) {
    problem.set("define one of '%s' and '%s', not both", t.obs_log_density.key, t.obs_density.key);
    return false;
  }
  return true;
}

bool read_stochastic(lua_State* L, int model, Problem& problem, ModelTable& t) {
  const int type = lua_getfield(L, model, "stochastic_transitions");
  if (type == LUA_TBOOLEAN) {
    t.stochastic_transitions = lua_toboolean(L, -1) != 0;
  } else if (type != LUA_TNIL) {
    problem.set("field 'stochastic_transitions' must be a boolean, got a %s", luaL_typename(L, -1));
    return false;
  }
  lua_pop(L, 1);
  return true;
}

bool read_observation_bounds(lua_State* L, int model, Problem& problem, ModelTable& t) {
  if (!resize(t.obs_lo, static_cast<std::size_t>(t.obs_dim), -kInf) ||
      !resize(t.obs_hi, static_cast<std::size_t>(t.obs_dim), kInf)) {
    luaL_error(L, "out of memory");  // longjmps
    return false;
  }
  const int type = lua_getfield(L, model, "observation_bounds");
  if (type == LUA_TTABLE) {
    const int bounds = lua_gettop(L);
    const char* names[2] = {"lower", "upper"};
    double* targets[2] = {t.obs_lo.data(), t.obs_hi.data()};
    for (int side = 0; side < 2; ++side) {
      lua_getfield(L, bounds, names[side]);
      char what[64];
      std::snprintf(what, sizeof what, "observation_bounds.%s", names[side]);
      if (!read_vector(L, problem, lua_gettop(L), targets[side], t.obs_dim, what, "obs_dim"))
        return false;
      lua_pop(L, 1);
    }
    for (std::size_t k = 0; k < t.obs_lo.size(); ++k)
      if (!(t.obs_lo[k] <= t.obs_hi[k])) {
        problem.set("observation_bounds: lower[%zu] > upper[%zu]", k + 1, k + 1);
        return false;
      }
  } else if (type != LUA_TNIL) {
    problem.set("field 'observation_bounds' must be a table {lower = {...}, upper = {...}}");
    return false;
  }
  lua_pop(L, 1);
  return true;
}

bool read_reward_bounds(lua_State* L, int model, Problem& problem, ModelTable& t) {
  const int type = lua_getfield(L, model, "reward_bounds");
  if (type == LUA_TTABLE) {
    const int bounds = lua_gettop(L);
    const bool have_min = lua_getfield(L, bounds, "min") == LUA_TNUMBER;
    const bool have_max = lua_getfield(L, bounds, "max") == LUA_TNUMBER;
    t.reward_min = lua_tonumber(L, -2);
    t.reward_max = lua_tonumber(L, -1);
    lua_pop(L, 2);
    if (!have_min || !have_max || !std::isfinite(t.reward_min) || !std::isfinite(t.reward_max) ||
        t.reward_min > t.reward_max) {
      problem.set(
          "field 'reward_bounds' must be { min = r_min, max = r_max } with finite "
          "r_min <= r_max");
      return false;
    }
    t.has_reward_bounds = true;
  } else if (type != LUA_TNIL) {
    problem.set("field 'reward_bounds' must be a table { min = r_min, max = r_max }");
    return false;
  }
  lua_pop(L, 1);
  return true;
}

bool read_lower_bound_action(lua_State* L, int model, Problem& problem, ModelTable& t) {
  int action = 1;
  if (!read_integer(L, model, problem, "particle_lower_bound_action", &action, false, 1))
    return false;
  if (action > static_cast<int>(t.actions.size())) {
    problem.set("field 'particle_lower_bound_action' must be an action index 1..%d",
                static_cast<int>(t.actions.size()));
    return false;
  }
  t.lower_bound_action = action - 1;
  return true;
}

// Reads the model table into a ModelTable, field by field in a fixed order,
// stopping at the first problem.
int read_table_body(lua_State* L) {
  TableReading& r = *static_cast<TableReading*>(context_of(L).payload);
  ModelTable& t = *r.table;
  Problem& p = r.problem;
  lua_rawgeti(L, LUA_REGISTRYINDEX, r.model_ref);
  const int model = lua_gettop(L);
  (void)(check_keys(L, model, p) &&  //
         read_integer(L, model, p, "state_dim", &t.state_dim, true, 1) &&
         read_integer(L, model, p, "obs_dim", &t.obs_dim, true, 1) &&
         read_integer(L, model, p, "max_steps", &t.max_steps, false, 1) &&
         read_discount(L, model, p, t) && read_name(L, model, p, t) &&
         read_actions(L, model, p, t) && read_functions(L, model, p, t) &&
         read_stochastic(L, model, p, t) && read_observation_bounds(L, model, p, t) &&
         read_reward_bounds(L, model, p, t) && read_lower_bound_action(L, model, p, t));
  return 0;
}

std::string stem(const std::string& path) {
  std::string base = path.substr(path.find_last_of("/\\") + 1);
  const auto dot = base.rfind('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

}  // namespace

ModelTable load_model_table(Engine& engine, std::string_view source, const std::string& file_name) {
  lua_State* L = engine.state();
  int count = 0;
  const int model_ref = engine.run_script(source, &count);
  lua_rawgeti(L, LUA_REGISTRYINDEX, model_ref);
  const int type = lua_type(L, -1);
  lua_pop(L, 1);
  if (count != 1 || type != LUA_TTABLE)
    engine.fail(ErrorCode::script, "(main chunk)",
                "the script must return the model table (one table), but returned " +
                    std::to_string(count) + " value(s)" +
                    (count >= 1 ? std::string(", the first a ") + lua_typename(L, type) : ""));

  ModelTable table;
  TableReading reading;
  reading.model_ref = model_ref;
  reading.table = &table;
  engine.protected_call(read_table_body, &reading, 0, "(reading the model table)", nullptr);
  if (!reading.problem.empty())
    engine.fail(ErrorCode::script, "(the model table)", reading.problem.text);
  if (table.name.empty()) table.name = stem(file_name);
  return table;
}

std::vector<DeprecatedKey> deprecated_keys(const ModelTable& table) {
  std::vector<DeprecatedKey> keys;
  for (const FunctionField& field : kFunctionFields) {
    const ScriptFunction& f = table.*field.member;
    if (field.deprecated_key != nullptr && f.defined() && std::strcmp(f.key, field.key) != 0)
      keys.push_back({f.key, field.key});
  }
  return keys;
}

}  // namespace labecop::lua_detail
