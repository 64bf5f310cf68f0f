// Moving values between C++ and a Lua stack (internal to lua/): states,
// observations, numbers, booleans and action indices in both directions, and
// the scratch tables that carry them into the script without an allocation
// per call.
//
// Everything here runs inside Engine::protected_call, where a Lua error
// longjmps: no function holds a C++ object with a destructor, and a value of
// the wrong shape is written to a Problem instead of raising a Lua error (the
// traceback would only show the library's C function, not the script).
#pragma once

#include <cstddef>
#include <cstdio>
#include <lua.hpp>

namespace labecop::lua_detail {

// What was wrong with a value the script gave back: set inside a protected
// call and thrown as an Error by the caller once the call has returned. The
// first problem wins; later ones are consequences of it.
struct Problem {
  char text[320];
  Problem() { text[0] = '\0'; }
  bool empty() const { return text[0] == '\0'; }
  void set(const char* message) {
    if (empty()) std::snprintf(text, sizeof text, "%s", message);
  }
  template <typename... Args>
  requires(sizeof...(Args) > 0) void set(const char* format, Args... args) {
    if (empty()) std::snprintf(text, sizeof text, format, args...);
  }
};

// Registry references of the tables refilled on every call instead of
// allocated: a state, an observation, the list of states of a batch, its pool
// of state tables, the output array of a batch and the weights of a particle
// set; `*_listed` is how many entries the list-like ones hold now. `rng` is the
// engine's generator object, so each call pushes it with one lookup.
struct Scratch {
  int rng = LUA_NOREF;
  int state = LUA_NOREF, obs = LUA_NOREF, states = LUA_NOREF, pool = LUA_NOREF, out = LUA_NOREF,
      weights = LUA_NOREF;
  std::size_t listed = 0, out_listed = 0, weights_listed = 0;
};

// Creates the scratch tables (in a protected call: they allocate).
void create_scratch(lua_State* L, Scratch& scratch, int state_dim, int obs_dim);

// Pushes the table behind `ref` after writing v[0..dim) into it.
void push_filled(lua_State* L, int ref, const double* v, int dim);

// Pushes the scratch list of the n states stored row by row at `states` (each
// a pooled state table, refilled), so that #list == n.
void push_state_list(lua_State* L, Scratch& scratch, const double* states, std::size_t n,
                     int state_dim);

// Refills the scratch table behind `ref` with values[0..n) (nil beyond, so
// nothing stale is left from a longer call) and pushes it; `values` null
// leaves n nils for the script to fill. *listed is the length before and after.
void push_array(lua_State* L, int ref, const double* values, std::size_t n, std::size_t* listed);

// A state or observation at `idx`: a table of `dim` numbers, or a number when
// dim is 1. `what` names the value in the problem ("result 1 (s_next)"),
// `dim_name` the field that fixes its length.
bool read_vector(lua_State* L, Problem& problem, int idx, double* out, int dim, const char* what,
                 const char* dim_name);
bool read_number(lua_State* L, Problem& problem, int idx, double* out, const char* what);
bool read_boolean(lua_State* L, Problem& problem, int idx, bool* out, const char* what);
// An action index 1..num_actions or nil at index 1, the only result;
// *action becomes 0-based, or -1 for nil.
bool read_action(lua_State* L, Problem& problem, int num_actions, int* action);

// Whether the function returned exactly `expected` values (`names` lists them
// for the problem).
bool check_count(lua_State* L, Problem& problem, int expected, const char* names);

}  // namespace labecop::lua_detail
