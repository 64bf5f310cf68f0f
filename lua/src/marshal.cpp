#include "marshal.hpp"

#include <algorithm>

namespace labecop::lua_detail {

void create_scratch(lua_State* L, Scratch& scratch, int state_dim, int obs_dim) {
  lua_getfield(L, LUA_REGISTRYINDEX, "labecop.rng_object");
  scratch.rng = luaL_ref(L, LUA_REGISTRYINDEX);
  lua_createtable(L, state_dim, 0);
  scratch.state = luaL_ref(L, LUA_REGISTRYINDEX);
  lua_createtable(L, obs_dim, 0);
  scratch.obs = luaL_ref(L, LUA_REGISTRYINDEX);
  lua_newtable(L);
  scratch.states = luaL_ref(L, LUA_REGISTRYINDEX);
  lua_newtable(L);
  scratch.pool = luaL_ref(L, LUA_REGISTRYINDEX);
  lua_newtable(L);
  scratch.out = luaL_ref(L, LUA_REGISTRYINDEX);
  lua_newtable(L);
  scratch.weights = luaL_ref(L, LUA_REGISTRYINDEX);
}

void push_filled(lua_State* L, int ref, const double* v, int dim) {
  lua_rawgeti(L, LUA_REGISTRYINDEX, ref);
  for (int k = 0; k < dim; ++k) {
    lua_pushnumber(L, v[k]);
    lua_rawseti(L, -2, k + 1);
  }
}

void push_state_list(lua_State* L, Scratch& scratch, const double* states, std::size_t n,
                     int state_dim) {
  lua_rawgeti(L, LUA_REGISTRYINDEX, scratch.states);
  const int list = lua_gettop(L);
  lua_rawgeti(L, LUA_REGISTRYINDEX, scratch.pool);
  const int pool = list + 1;
  for (std::size_t i = 1; i <= n; ++i) {
    const auto key = static_cast<lua_Integer>(i);
    if (lua_rawgeti(L, pool, key) != LUA_TTABLE) {
      lua_pop(L, 1);
      lua_createtable(L, state_dim, 0);
      lua_pushvalue(L, -1);
      lua_rawseti(L, pool, key);
    }
    const double* s = states + (i - 1) * static_cast<std::size_t>(state_dim);
    for (int k = 0; k < state_dim; ++k) {
      lua_pushnumber(L, s[k]);
      lua_rawseti(L, -2, k + 1);
    }
    lua_rawseti(L, list, key);
  }
  for (std::size_t i = n + 1; i <= scratch.listed; ++i) {
    lua_pushnil(L);
    lua_rawseti(L, list, static_cast<lua_Integer>(i));
  }
  scratch.listed = n;
  lua_pop(L, 1);  // the pool
}

void push_array(lua_State* L, int ref, const double* values, std::size_t n, std::size_t* listed) {
  lua_rawgeti(L, LUA_REGISTRYINDEX, ref);
  for (std::size_t i = 1; i <= std::max(n, *listed); ++i) {
    if (values != nullptr && i <= n)
      lua_pushnumber(L, values[i - 1]);
    else
      lua_pushnil(L);
    lua_rawseti(L, -2, static_cast<lua_Integer>(i));
  }
  *listed = n;
}

bool read_vector(lua_State* L, Problem& problem, int idx, double* out, int dim, const char* what,
                 const char* dim_name) {
  const int type = lua_type(L, idx);
  if (type == LUA_TNUMBER && dim == 1) {
    out[0] = lua_tonumber(L, idx);
    return true;
  }
  if (type != LUA_TTABLE) {
    problem.set("%s is a %s; expected a table of %s = %d numbers%s", what, lua_typename(L, type),
                dim_name, dim, dim == 1 ? " (or a number)" : "");
    return false;
  }
  const lua_Unsigned length = lua_rawlen(L, idx);
  if (length != static_cast<lua_Unsigned>(dim)) {
    problem.set("%s has %llu values; expected %s = %d", what,
                static_cast<unsigned long long>(length), dim_name, dim);
    return false;
  }
  for (int k = 1; k <= dim; ++k) {
    const int t = lua_rawgeti(L, idx, k);
    if (t != LUA_TNUMBER) {
      problem.set("%s: element %d is a %s; expected a number", what, k, lua_typename(L, t));
      lua_pop(L, 1);
      return false;
    }
    out[k - 1] = lua_tonumber(L, -1);
    lua_pop(L, 1);
  }
  return true;
}

bool read_number(lua_State* L, Problem& problem, int idx, double* out, const char* what) {
  const int type = lua_type(L, idx);
  if (type != LUA_TNUMBER) {
    problem.set("%s is a %s; expected a number", what, lua_typename(L, type));
    return false;
  }
  *out = lua_tonumber(L, idx);
  return true;
}

bool read_boolean(lua_State* L, Problem& problem, int idx, bool* out, const char* what) {
  const int type = lua_type(L, idx);
  if (type != LUA_TBOOLEAN) {
    problem.set("%s is a %s; expected a boolean", what, lua_typename(L, type));
    return false;
  }
  *out = lua_toboolean(L, idx) != 0;
  return true;
}

bool read_action(lua_State* L, Problem& problem, int num_actions, int* action) {
  *action = -1;
  if (!check_count(L, problem, 1, "(an action index, or nil)")) return false;
  if (lua_isnil(L, 1)) return true;
  const auto actions = static_cast<lua_Integer>(num_actions);
  int is_integer = 0;
  const lua_Integer a = lua_tointegerx(L, 1, &is_integer);
  if (!is_integer || lua_type(L, 1) != LUA_TNUMBER || a < 1 || a > actions) {
    problem.set("the result is not an action index 1..%lld (or nil)",
                static_cast<long long>(actions));
    return false;
  }
  *action = static_cast<int>(a - 1);
  return true;
}

bool check_count(lua_State* L, Problem& problem, int expected, const char* names) {
  const int got = lua_gettop(L);
  if (got == expected) return true;
  problem.set("returned %d value%s; expected %d %s", got, got == 1 ? "" : "s", expected, names);
  return false;
}

}  // namespace labecop::lua_detail
