#include "script_calls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace labecop::lua_detail {

// The data a protected body exchanges with its caller (the engine's payload).
struct Frame {
  const ModelTable* t = nullptr;
  Scratch* scratch = nullptr;
  int ref = LUA_NOREF;  // the function to call
  const double* s = nullptr;
  const double* o = nullptr;
  int action = 0;
  int depth = 0;
  std::size_t n = 0;
  double* s_out = nullptr;
  double* o_out = nullptr;
  double* out = nullptr;
  double value = 0.0;
  bool flag = false;
  std::size_t count = 0;
  Problem problem;  // empty unless the result had the wrong shape
};

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- protected bodies -------------------------------------------------------
// Each runs inside Engine::protected_call: it pushes the arguments, calls the
// script's function, checks the shape of what came back and copies numbers
// out. Shape problems are written to f.problem (no Lua error: the traceback
// would only show this C function); bad numbers are the caller's to check.

Frame& frame_of(lua_State* L) { return *static_cast<Frame*>(context_of(L).payload); }

void push_function(lua_State* L, const Frame& f) { lua_rawgeti(L, LUA_REGISTRYINDEX, f.ref); }

void push_state(lua_State* L, const Frame& f, const double* s) {
  push_filled(L, f.scratch->state, s, f.t->state_dim);
}

void push_rng(lua_State* L, const Frame& f) { lua_rawgeti(L, LUA_REGISTRYINDEX, f.scratch->rng); }

// initial_state(rng) -> s
int initial_state_body(lua_State* L) {
  Frame& f = frame_of(L);
  push_function(L, f);
  push_rng(L, f);
  lua_call(L, 1, LUA_MULTRET);
  if (check_count(L, f.problem, 1, "(the initial state)"))
    read_vector(L, f.problem, 1, f.s_out, f.t->state_dim, "the initial state", "state_dim");
  return 0;
}

// step(s, a, rng) -> s_next, o, r, terminal
int step_body(lua_State* L) {
  Frame& f = frame_of(L);
  const ModelTable& t = *f.t;
  push_function(L, f);
  push_state(L, f, f.s);
  lua_pushinteger(L, f.action + 1);
  push_rng(L, f);
  lua_call(L, 3, LUA_MULTRET);
  Problem& p = f.problem;
  if (!check_count(L, p, 4, "(s_next, o, r, terminal)")) return 0;
  if (!read_vector(L, p, 1, f.s_out, t.state_dim, "result 1 (s_next)", "state_dim")) return 0;
  if (!read_vector(L, p, 2, f.o_out, t.obs_dim, "result 2 (o)", "obs_dim")) return 0;
  if (!read_number(L, p, 3, &f.value, "result 3 (r)")) return 0;
  read_boolean(L, p, 4, &f.flag, "result 4 (terminal)");
  return 0;
}

// obs_log_density(s_next, a, o) or obs_density(s_next, a, o) -> a number
int density_body(lua_State* L) {
  Frame& f = frame_of(L);
  push_function(L, f);
  push_state(L, f, f.s);
  lua_pushinteger(L, f.action + 1);
  push_filled(L, f.scratch->obs, f.o, f.t->obs_dim);
  lua_call(L, 3, LUA_MULTRET);
  if (check_count(L, f.problem, 1, "(a number)"))
    read_number(L, f.problem, 1, &f.value, "the result");
  return 0;
}

// n single density calls inside one protected call.
int density_loop_body(lua_State* L) {
  Frame& f = frame_of(L);
  push_filled(L, f.scratch->obs, f.o, f.t->obs_dim);
  lua_pop(L, 1);
  const auto dim = static_cast<std::size_t>(f.t->state_dim);
  for (std::size_t i = 0; i < f.n; ++i) {
    push_function(L, f);
    push_state(L, f, f.s + i * dim);
    lua_pushinteger(L, f.action + 1);
    lua_rawgeti(L, LUA_REGISTRYINDEX, f.scratch->obs);
    lua_call(L, 3, LUA_MULTRET);
    if (!check_count(L, f.problem, 1, "(a number)") ||
        !read_number(L, f.problem, 1, &f.out[i], "the result")) {
      f.count = i;
      return 0;
    }
    lua_settop(L, 0);
  }
  f.count = f.n;
  return 0;
}

// obs_log_density_batch(states, a, o, out): fills out[1..#states].
int density_batch_body(lua_State* L) {
  Frame& f = frame_of(L);
  Scratch& x = *f.scratch;
  push_function(L, f);
  push_state_list(L, x, f.s, f.n, f.t->state_dim);
  lua_pushinteger(L, f.action + 1);
  push_filled(L, x.obs, f.o, f.t->obs_dim);
  push_array(L, x.out, nullptr, f.n, &x.out_listed);  // nothing stale to read
  lua_call(L, 4, 0);
  lua_rawgeti(L, LUA_REGISTRYINDEX, x.out);
  for (std::size_t i = 1; i <= f.n; ++i) {
    const int type = lua_rawgeti(L, -1, static_cast<lua_Integer>(i));
    if (type != LUA_TNUMBER) {
      f.problem.set("left out[%zu] = %s; it must set out[1..#states] to numbers", i,
                    lua_typename(L, type));
      return 0;
    }
    f.out[i - 1] = lua_tonumber(L, -1);
    lua_pop(L, 1);
  }
  f.count = f.n;
  return 0;
}

// is_terminal(s) -> a boolean
int is_terminal_body(lua_State* L) {
  Frame& f = frame_of(L);
  push_function(L, f);
  push_state(L, f, f.s);
  lua_call(L, 1, LUA_MULTRET);
  if (check_count(L, f.problem, 1, "(a boolean)"))
    read_boolean(L, f.problem, 1, &f.flag, "the result");
  return 0;
}

// heuristic(s, a_prev, depth) -> a number
int heuristic_body(lua_State* L) {
  Frame& f = frame_of(L);
  push_function(L, f);
  push_state(L, f, f.s);
  lua_pushinteger(L, f.action + 1);
  lua_pushinteger(L, f.depth);
  lua_call(L, 3, LUA_MULTRET);
  if (check_count(L, f.problem, 1, "(a number)"))
    read_number(L, f.problem, 1, &f.value, "the result");
  return 0;
}

// A number of one state: despot_upper_bound(s) or particle_lower_bound(s).
int state_value_body(lua_State* L) {
  Frame& f = frame_of(L);
  push_function(L, f);
  push_state(L, f, f.s);
  lua_call(L, 1, LUA_MULTRET);
  if (check_count(L, f.problem, 1, "(a number)"))
    read_number(L, f.problem, 1, &f.value, "the result");
  return 0;
}

// state_policy_action(s) -> an action index or nil
int state_policy_body(lua_State* L) {
  Frame& f = frame_of(L);
  push_function(L, f);
  push_state(L, f, f.s);
  lua_call(L, 1, LUA_MULTRET);
  read_action(L, f.problem, static_cast<int>(f.t->actions.size()), &f.action);
  return 0;
}

// default_policy_action(states, weights) -> an action index or nil: the
// states as in a batch, weights a scratch array of n numbers (at f.o).
int default_policy_body(lua_State* L) {
  Frame& f = frame_of(L);
  Scratch& x = *f.scratch;
  push_function(L, f);
  push_state_list(L, x, f.s, f.n, f.t->state_dim);
  push_array(L, x.weights, f.o, f.n, &x.weights_listed);
  lua_call(L, 2, LUA_MULTRET);
  read_action(L, f.problem, static_cast<int>(f.t->actions.size()), &f.action);
  return 0;
}

// is_observation_informative(a) -> a boolean
int informative_body(lua_State* L) {
  Frame& f = frame_of(L);
  push_function(L, f);
  lua_pushinteger(L, f.action + 1);
  lua_call(L, 1, LUA_MULTRET);
  if (check_count(L, f.problem, 1, "(a boolean)"))
    read_boolean(L, f.problem, 1, &f.flag, "the result");
  return 0;
}

// predict_gaussian_observation(s_next, a) -> mean, std of a Gaussian
// observation model, or nil where it is not Gaussian.
int gaussian_body(lua_State* L) {
  Frame& f = frame_of(L);
  const int obs_dim = f.t->obs_dim;
  push_function(L, f);
  push_state(L, f, f.s);
  lua_pushinteger(L, f.action + 1);
  lua_call(L, 2, LUA_MULTRET);
  if (lua_gettop(L) == 1 && lua_isnil(L, 1)) {
    f.flag = false;
    return 0;
  }
  if (!check_count(L, f.problem, 2, "(mean, std), or nil")) return 0;
  f.flag = read_vector(L, f.problem, 1, f.o_out, obs_dim, "result 1 (mean)", "obs_dim") &&
           read_vector(L, f.problem, 2, f.out, obs_dim, "result 2 (std)", "obs_dim");
  return 0;
}

// sample_consistent_states(a, o, n, rng) -> a list of at most n states, or nil
int consistent_body(lua_State* L) {
  Frame& f = frame_of(L);
  const int state_dim = f.t->state_dim;
  push_function(L, f);
  lua_pushinteger(L, f.action + 1);
  push_filled(L, f.scratch->obs, f.o, f.t->obs_dim);
  lua_pushinteger(L, static_cast<lua_Integer>(f.n));
  push_rng(L, f);
  lua_call(L, 4, LUA_MULTRET);
  if (!check_count(L, f.problem, 1, "(a list of states, or nil)")) return 0;
  if (lua_isnil(L, 1)) {
    f.count = 0;
    return 0;
  }
  if (lua_type(L, 1) != LUA_TTABLE) {
    f.problem.set("the result is a %s; expected a list of states", luaL_typename(L, 1));
    return 0;
  }
  const lua_Unsigned count = lua_rawlen(L, 1);
  if (count > f.n) {
    f.problem.set("returned %llu states; at most n = %zu were asked for",
                  static_cast<unsigned long long>(count), f.n);
    return 0;
  }
  const auto dim = static_cast<std::size_t>(state_dim);
  for (lua_Unsigned i = 1; i <= count; ++i) {
    lua_rawgeti(L, 1, static_cast<lua_Integer>(i));
    if (!read_vector(L, f.problem, lua_gettop(L), f.out + (i - 1) * dim, state_dim, "a state",
                     "state_dim"))
      return 0;
    lua_pop(L, 1);
  }
  f.count = static_cast<std::size_t>(count);
  return 0;
}

// The payload of create_scratch_body.
struct ScratchCreation {
  Scratch* scratch;
  const ModelTable* table;
};

int create_scratch_body(lua_State* L) {
  const auto& c = *static_cast<ScratchCreation*>(context_of(L).payload);
  create_scratch(L, *c.scratch, c.table->state_dim, c.table->obs_dim);
  return 0;
}

const char* nan_or_inf(double x) { return std::isnan(x) ? "NaN" : x > 0 ? "inf" : "-inf"; }

}  // namespace

// ---- the calls ----------------------------------------------------------------

ScriptCalls::ScriptCalls(Engine& engine, const ModelTable& table) : engine_(engine), table_(table) {
  ScratchCreation creation{&scratch_, &table_};
  engine_.protected_call(create_scratch_body, &creation, 0, "(reading the model table)", nullptr);
}

Frame ScriptCalls::frame() {
  Frame f;
  f.t = &table_;
  f.scratch = &scratch_;
  return f;
}

void ScriptCalls::call(lua_CFunction body, Frame& f, const ScriptFunction& function, Rng* rng,
                       std::int64_t budget_scale) {
  f.ref = function.ref;
  engine_.protected_call(body, &f, 0, function.key, rng, budget_scale);
  if (!f.problem.empty()) fail_result(ErrorCode::script, function, f.problem.text);
}

void ScriptCalls::fail_result(ErrorCode code, const ScriptFunction& function,
                              const std::string& what) const {
  int line = 0;
  const std::string where = engine_.where_defined(function.ref, &line);
  engine_.fail(code, function.key, what, line, where);
}

void ScriptCalls::check_vector(const ScriptFunction& function, const char* what,
                               std::span<const double> v) const {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]))
      fail_result(ErrorCode::model, function,
                  std::string("returned ") + what + " with element " + std::to_string(k + 1) +
                      " = " + nan_or_inf(v[k]));
}

void ScriptCalls::check_finite(const ScriptFunction& function, double value) const {
  if (!std::isfinite(value))
    fail_result(ErrorCode::model, function,
                std::string("returned ") + (std::isnan(value) ? "NaN" : "an infinite value"));
}

// A log-density may be -inf (probability 0) but not NaN or +inf; a plain
// density must be >= 0 and finite, and is returned as its log.
double ScriptCalls::checked_density(double value, std::size_t entry) const {
  const std::string at = entry == 0 ? "" : " for state " + std::to_string(entry);
  const ScriptFunction& density = table_.density();
  if (std::isnan(value)) fail_result(ErrorCode::model, density, "returned NaN" + at);
  if (table_.obs_log_density.defined()) {
    if (value == kInf) fail_result(ErrorCode::model, density, "returned +inf" + at);
    return value;
  }
  if (value < 0.0)
    fail_result(ErrorCode::model, density,
                "returned a negative density (" + std::to_string(value) + ")" + at);
  if (value == kInf) fail_result(ErrorCode::model, density, "returned +inf" + at);
  return std::log(value);
}

void ScriptCalls::initial_state(Rng& rng, std::span<double> s) {
  Frame f = frame();
  f.s_out = s.data();
  call(initial_state_body, f, table_.initial_state, &rng);
  check_vector(table_.initial_state, "a state",
               s.first(static_cast<std::size_t>(table_.state_dim)));
}

StepResult ScriptCalls::step(std::span<const double> s, int action, Rng& rng,
                             std::span<double> s_next, std::span<double> o) {
  Frame f = frame();
  f.s = s.data();
  f.action = action;
  f.s_out = s_next.data();
  f.o_out = o.data();
  call(step_body, f, table_.step, &rng);
  check_vector(table_.step, "s_next", s_next.first(static_cast<std::size_t>(table_.state_dim)));
  check_vector(table_.step, "an observation", o.first(static_cast<std::size_t>(table_.obs_dim)));
  if (!std::isfinite(f.value))
    fail_result(ErrorCode::model, table_.step,
                "returned the reward " + std::string(std::isnan(f.value) ? "NaN" : "inf"));
  return {f.value, f.flag};
}

double ScriptCalls::obs_log_density(std::span<const double> s_next, int action,
                                    std::span<const double> o) {
  Frame f = frame();
  f.s = s_next.data();
  f.o = o.data();
  f.action = action;
  call(density_body, f, table_.density(), nullptr);
  return checked_density(f.value, 0);
}

void ScriptCalls::obs_log_density_batch(std::span<const double> states, int action,
                                        std::span<const double> o, std::span<double> out) {
  Frame f = frame();
  f.s = states.data();
  f.o = o.data();
  f.action = action;
  f.n = out.size();
  f.out = out.data();
  const bool batch = table_.obs_log_density_batch.defined();
  const ScriptFunction& function = batch ? table_.obs_log_density_batch : table_.density();
  call(batch ? density_batch_body : density_loop_body, f, function, nullptr,
       static_cast<std::int64_t>(f.n));
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!batch) {
      out[i] = checked_density(out[i], i + 1);
    } else if (std::isnan(out[i]) || out[i] == kInf) {
      fail_result(ErrorCode::model, function,
                  std::string("set out[") + std::to_string(i + 1) +
                      "] = " + (std::isnan(out[i]) ? "NaN" : "+inf"));
    }
  }
}

bool ScriptCalls::is_terminal(std::span<const double> s) {
  Frame f = frame();
  f.s = s.data();
  call(is_terminal_body, f, table_.is_terminal, nullptr);
  return f.flag;
}

bool ScriptCalls::is_observation_informative(int action) {
  Frame f = frame();
  f.action = action;
  call(informative_body, f, table_.is_observation_informative, nullptr);
  return f.flag;
}

bool ScriptCalls::predict_gaussian_observation(std::span<const double> s_next, int action,
                                               std::span<double> mean, std::span<double> std) {
  const ScriptFunction& function = table_.predict_gaussian_observation;
  Frame f = frame();
  f.s = s_next.data();
  f.action = action;
  f.o_out = mean.data();
  f.out = std.data();
  call(gaussian_body, f, function, nullptr);
  if (!f.flag) return false;
  const auto dim = static_cast<std::size_t>(table_.obs_dim);
  check_vector(function, "a mean", mean.first(dim));
  for (std::size_t k = 0; k < dim; ++k)
    if (!(std[k] > 0.0) || !std::isfinite(std[k]))
      fail_result(ErrorCode::model, function,
                  "returned std[" + std::to_string(k + 1) + "] = " + std::to_string(std[k]) +
                      "; a std must be positive and finite");
  return true;
}

double ScriptCalls::heuristic(std::span<const double> s, int a_prev, int depth) {
  Frame f = frame();
  f.s = s.data();
  f.action = a_prev;
  f.depth = depth;
  call(heuristic_body, f, table_.heuristic, nullptr);
  check_finite(table_.heuristic, f.value);
  return f.value;
}

std::size_t ScriptCalls::sample_consistent_states(int action, std::span<const double> o,
                                                  std::size_t n, Rng& rng, std::span<double> out) {
  Frame f = frame();
  f.o = o.data();
  f.action = action;
  f.n = n;
  f.out = out.data();
  call(consistent_body, f, table_.sample_consistent_states, &rng);
  check_vector(table_.sample_consistent_states, "a state",
               out.first(f.count * static_cast<std::size_t>(table_.state_dim)));
  return f.count;
}

double ScriptCalls::state_value(const ScriptFunction& function, std::span<const double> s) {
  Frame f = frame();
  f.s = s.data();
  call(state_value_body, f, function, nullptr);
  check_finite(function, f.value);
  return f.value;
}

int ScriptCalls::state_policy_action(std::span<const double> s) {
  Frame f = frame();
  f.s = s.data();
  call(state_policy_body, f, table_.state_policy_action, nullptr);
  return f.action;
}

int ScriptCalls::default_policy_action(std::span<const double> states,
                                       std::span<const double> weights) {
  Frame f = frame();
  f.s = states.data();
  f.o = weights.data();
  f.n = weights.size();
  call(default_policy_body, f, table_.default_policy_action, nullptr,
       static_cast<std::int64_t>(std::max<std::size_t>(1, f.n)));
  return f.action;
}

}  // namespace labecop::lua_detail
