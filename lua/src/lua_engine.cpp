#include "lua_engine.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace labecop::lua_detail {

namespace {

constexpr const char* kRngMetatable = "labecop.rng";
constexpr const char* kSandboxNote = " is not available in the labecop Lua sandbox";

using Stop = EngineContext::Stop;

// How often the wall clock is read: every this many instructions (or units
// charged by library calls), and after this many bytes allocated, so that a
// loop of allocating instructions (`s = s .. s`) cannot outrun the check.
// With a large heap, single instructions can be slow (comparing two long
// strings scans them), so the clock is then read ten times as often.
constexpr std::int64_t kClockCheckEvery = 10000;
constexpr std::size_t kClockCheckBytes = std::size_t{64} << 20;
constexpr std::size_t kLargeHeap = std::size_t{16} << 20;

std::int64_t saturating_add(std::int64_t a, std::int64_t b) {
  return a > std::numeric_limits<std::int64_t>::max() - b ? std::numeric_limits<std::int64_t>::max()
                                                          : a + b;
}

// Reads the clock, starting it at the first reading of the call (so a call
// shorter than kClockCheckEvery instructions never reads it); true once the
// call's time is up.
bool time_is_up(EngineContext& c) {
  const auto now = std::chrono::steady_clock::now();
  c.next_clock_check =
      saturating_add(c.executed, c.used >= kLargeHeap ? kClockCheckEvery / 10 : kClockCheckEvery);
  c.allocated_since_check = 0;
  if (!c.clock_started) {
    c.clock_started = true;
    c.deadline = now + std::chrono::milliseconds(c.time_limit_ms);
    return false;
  }
  return now >= c.deadline;
}

void count_hook(lua_State* L, lua_Debug* ar);

// From now on the hook fires on every instruction and raises each time, so a
// script's own pcall cannot swallow the stop. lua_sethook may be called from
// anywhere, the allocator included (Lua's own interpreter calls it from a
// signal handler).
void stop_call(lua_State* L, EngineContext& c, Stop reason) {
  if (c.stop == Stop::none) c.stop = reason;
  c.interval = 1;
  lua_sethook(L, count_hook, LUA_MASKCOUNT, 1);
}

// Raises the error of the stop at the position of stack level `level`.
void raise_stop(lua_State* L, EngineContext& c, int level) {
  c.in_error_path = true;
  luaL_checkstack(L, 4, nullptr);  // a library call may have filled its frame with results
  luaL_where(L, level);
  if (c.stop == Stop::time)
    lua_pushfstring(L,
                    "time_limit_ms of %I ms exceeded (an endless loop or a slow library call? "
                    "raise time_limit_ms if the work is real)",
                    static_cast<LUAI_UACINT>(c.time_limit_ms));
  else
    lua_pushfstring(L,
                    "instruction limit of %I exceeded (an endless loop? raise "
                    "instruction_limit if the work is real)",
                    static_cast<LUAI_UACINT>(c.budget));
  lua_concat(L, 2);
  lua_error(L);
}

// ---- memory ---------------------------------------------------------------

// Lua calls this for every (re)allocation; refusing one makes Lua collect
// garbage and retry once, then raise a memory error, so the cap is exact.
void* limited_alloc(void* ud, void* ptr, std::size_t osize, std::size_t nsize) {
  auto* c = static_cast<EngineContext*>(ud);
  if (nsize == 0) {
    if (ptr != nullptr) {
      c->used -= osize;
      std::free(ptr);
    }
    return nullptr;
  }
  const std::size_t old = ptr != nullptr ? osize : 0;  // for new blocks osize is a type tag
  if (nsize > old) {
    const std::size_t cap = c->limit + (c->in_error_path ? c->reserve : 0);
    if (c->used - old + nsize > cap) return nullptr;
  }
  void* block = std::realloc(ptr, nsize);
  if (block != nullptr) {
    c->used = c->used - old + nsize;
    if (nsize > old) {
      ++c->allocations;
      c->allocated_since_check += nsize - old;
      if (c->allocated_since_check >= kClockCheckBytes && c->in_call && c->time_limit_ms > 0 &&
          c->stop == Stop::none && !c->in_error_path && time_is_up(*c))
        stop_call(c->state, *c, Stop::time);
    }
  }
  return block;
}

// ---- instructions and time --------------------------------------------------

// Every `interval` VM instructions: counts them, stops the call once the
// budget is spent or (read every kClockCheckEvery) the time is up.
void count_hook(lua_State* L, lua_Debug*) {
  EngineContext& c = context_of(L);
  c.executed = saturating_add(c.executed, c.interval);
  if (c.stop == Stop::none) {
    if (c.budget > 0 && c.executed >= c.budget)
      stop_call(L, c, Stop::instructions);
    else if (c.time_limit_ms > 0 && c.executed >= c.next_clock_check && time_is_up(c))
      stop_call(L, c, Stop::time);
    else
      return;
  }
  raise_stop(L, c, 0);  // level 0 in a hook: the function running the instruction
}

}  // namespace

void charge_work(lua_State* L, std::int64_t cost, const char* function) {
  EngineContext& c = context_of(L);
  if (!c.in_call) return;
  if (c.stop != Stop::none) raise_stop(L, c, 1);
  if (c.budget > 0 && cost > c.budget - c.executed) {
    c.executed = c.budget;
    stop_call(L, c, Stop::instructions);
    c.in_error_path = true;
    luaL_checkstack(L, 4, nullptr);
    luaL_where(L, 1);
    lua_pushfstring(L, "instruction limit of %I exceeded in %s (this call ",
                    static_cast<LUAI_UACINT>(c.budget), function);
    if (cost == std::numeric_limits<std::int64_t>::max())
      lua_pushliteral(L, "could cost over 2^63");
    else
      lua_pushfstring(L, "would cost about %I", static_cast<LUAI_UACINT>(cost));
    lua_pushliteral(L,
                    ": one per byte or pattern step, see docs/lua-models.md; raise "
                    "instruction_limit if the work is real)");
    lua_concat(L, 4);
    lua_error(L);
  }
  c.executed = saturating_add(c.executed, cost);
  if (c.time_limit_ms > 0 && c.executed >= c.next_clock_check && time_is_up(c)) {
    stop_call(L, c, Stop::time);
    raise_stop(L, c, 1);
  }
}

namespace {

// ---- errors ---------------------------------------------------------------

// Records the innermost line of the script and appends a traceback; runs as
// the message handler of every protected call, before the stack unwinds.
int message_handler(lua_State* L) {
  EngineContext& c = context_of(L);
  c.in_error_path = true;
  const char* message = lua_type(L, 1) == LUA_TSTRING ? lua_tostring(L, 1) : nullptr;
  if (message == nullptr) {
    if (luaL_callmeta(L, 1, "__tostring") && lua_type(L, -1) == LUA_TSTRING)
      message = lua_tostring(L, -1);
    else if (lua_type(L, 1) == LUA_TNUMBER)
      message = lua_pushfstring(L, "%f", lua_tonumber(L, 1));
    else
      message = lua_pushfstring(L, "(error object is a %s value)", luaL_typename(L, 1));
  }
  lua_Debug ar;
  for (int level = 1; lua_getstack(L, level, &ar) != 0; ++level) {
    lua_getinfo(L, "Sl", &ar);
    if (ar.currentline > 0 && std::strcmp(ar.source, c.chunkname.c_str()) == 0) {
      c.error_line = ar.currentline;
      break;
    }
  }
  luaL_traceback(L, L, message, 1);
  return 1;
}

int line_in_message(const std::string& message) {
  // Lua prefixes messages with "chunk:line:"; take the first such number.
  for (std::size_t i = message.find(':'); i != std::string::npos; i = message.find(':', i + 1)) {
    std::size_t j = i + 1;
    int line = 0;
    while (j < message.size() && message[j] >= '0' && message[j] <= '9')
      line = line * 10 + (message[j++] - '0');
    if (j > i + 1 && j < message.size() && message[j] == ':') return line;
  }
  return 0;
}

// ---- sandbox --------------------------------------------------------------

int blocked_function(lua_State* L) {
  return luaL_error(L, "'%s'%s%s", lua_tostring(L, lua_upvalueindex(1)), kSandboxNote,
                    lua_tostring(L, lua_upvalueindex(2)));
}

int blocked_module_access(lua_State* L) {  // __index / __newindex of io, os, debug, ...
  const char* key = lua_type(L, 2) == LUA_TSTRING ? lua_tostring(L, 2) : "?";
  return luaL_error(L, "'%s.%s'%s%s", lua_tostring(L, lua_upvalueindex(1)), key, kSandboxNote,
                    lua_tostring(L, lua_upvalueindex(2)));
}

void set_blocked_function(lua_State* L, int table, const char* name, const char* shown,
                          const char* hint) {
  lua_pushstring(L, shown);
  lua_pushstring(L, hint);
  lua_pushcclosure(L, blocked_function, 2);
  lua_setfield(L, table, name);
}

// Leaves on the stack a table whose every missing field raises a clear error.
void push_blocked_module(lua_State* L, const char* module, const char* hint) {
  lua_newtable(L);
  lua_newtable(L);  // its metatable
  for (const char* event : {"__index", "__newindex"}) {
    lua_pushstring(L, module);
    lua_pushstring(L, hint);
    lua_pushcclosure(L, blocked_module_access, 2);
    lua_setfield(L, -2, event);
  }
  lua_pushboolean(L, 0);
  lua_setfield(L, -2, "__metatable");
  lua_setmetatable(L, -2);
}

int safe_collectgarbage(lua_State* L) {
  const char* option = luaL_optstring(L, 1, "collect");
  if (std::strcmp(option, "count") != 0)
    return luaL_error(L, "collectgarbage('%s')%s (only collectgarbage('count') is)", option,
                      kSandboxNote);
  const double kb = lua_gc(L, LUA_GCCOUNT, 0) + lua_gc(L, LUA_GCCOUNTB, 0) / 1024.0;
  lua_pushnumber(L, kb);
  return 1;
}

// Finalizers run with hooks switched off, out of reach of the instruction
// limit, so metatables with __gc are refused.
int safe_setmetatable(lua_State* L) {
  if (lua_type(L, 2) == LUA_TTABLE) {
    lua_pushliteral(L, "__gc");
    if (lua_rawget(L, 2) != LUA_TNIL)
      return luaL_error(L, "__gc metamethods are not allowed in the labecop Lua sandbox");
    lua_pop(L, 1);
  }
  lua_pushvalue(L, lua_upvalueindex(1));  // the original setmetatable
  lua_insert(L, 1);
  lua_call(L, lua_gettop(L) - 1, 1);
  return 1;
}

// ---- the generator --------------------------------------------------------

Rng& current_rng(lua_State* L, bool method) {
  EngineContext& c = context_of(L);
  if (method && lua_touserdata(L, 1) != c.rng_userdata)
    luaL_error(L,
               "call the generator's methods with a colon: rng:uniform(), rng:normal(mean, "
               "std), rng:integer(lo, hi)");
  if (c.rng == nullptr)
    luaL_error(L,
               "the generator can only be used inside the call it was passed to "
               "(initial_state, step, sample_consistent_states)");
  return *c.rng;
}

int rng_uniform(lua_State* L) {
  lua_pushnumber(L, current_rng(L, true).uniform());
  return 1;
}

int rng_normal(lua_State* L) {
  Rng& rng = current_rng(L, true);
  const double mean = luaL_optnumber(L, 2, 0.0);
  const double std = luaL_optnumber(L, 3, 1.0);
  if (!(std >= 0.0)) return luaL_error(L, "rng:normal: std must be >= 0, got %f", std);
  lua_pushnumber(L, rng.normal(mean, std));
  return 1;
}

int draw_integer(lua_State* L, Rng& rng, lua_Integer lo, lua_Integer hi) {
  if (lo > hi) return luaL_error(L, "the interval [%I, %I] is empty", lo, hi);
  if (lo == std::numeric_limits<lua_Integer>::min() &&
      hi == std::numeric_limits<lua_Integer>::max()) {
    lua_pushinteger(L, static_cast<lua_Integer>(rng.next_u64()));
  } else {
    lua_pushinteger(L, rng.integer(lo, hi));
  }
  return 1;
}

int rng_integer(lua_State* L) {
  Rng& rng = current_rng(L, true);
  return draw_integer(L, rng, luaL_checkinteger(L, 2), luaL_checkinteger(L, 3));
}

// math.random with Lua's own conventions, drawing from the call's generator.
int math_random(lua_State* L) {
  Rng& rng = current_rng(L, false);
  switch (lua_gettop(L)) {
    case 0:
      lua_pushnumber(L, rng.uniform());
      return 1;
    case 1: {
      const lua_Integer m = luaL_checkinteger(L, 1);
      if (m == 0) {
        lua_pushinteger(L, static_cast<lua_Integer>(rng.next_u64()));
        return 1;
      }
      return draw_integer(L, rng, 1, m);
    }
    case 2:
      return draw_integer(L, rng, luaL_checkinteger(L, 1), luaL_checkinteger(L, 2));
    default:
      return luaL_error(L, "wrong number of arguments to 'random'");
  }
}

// ---- set-up ---------------------------------------------------------------

void push_param_value(lua_State* L, const ParamValue& value) {
  if (const auto* d = std::get_if<double>(&value)) {
    lua_pushnumber(L, *d);
  } else if (const auto* i = std::get_if<std::int64_t>(&value)) {
    lua_pushinteger(L, *i);
  } else if (const auto* b = std::get_if<bool>(&value)) {
    lua_pushboolean(L, *b ? 1 : 0);
  } else if (const auto* s = std::get_if<std::string>(&value)) {
    lua_pushlstring(L, s->data(), s->size());
  } else if (const auto* list = std::get_if<std::vector<double>>(&value)) {
    lua_createtable(L, static_cast<int>(list->size()), 0);
    for (std::size_t k = 0; k < list->size(); ++k) {
      lua_pushnumber(L, (*list)[k]);
      lua_rawseti(L, -2, static_cast<lua_Integer>(k + 1));
    }
  } else {
    lua_pushnil(L);
  }
}

// params["a.b"] = v becomes params.a.b = v. Works on the key's characters in
// place: no C++ temporaries may live here, a Lua error would skip their
// destructors.
void set_param(lua_State* L, int params, const char* key, std::size_t length,
               const ParamValue& value) {
  lua_pushvalue(L, params);
  std::size_t start = 0;
  for (std::size_t dot = 0; dot < length; ++dot) {
    if (key[dot] != '.') continue;
    lua_pushlstring(L, key + start, dot - start);
    lua_pushvalue(L, -1);
    const int type = lua_rawget(L, -3);
    if (type == LUA_TNIL) {
      lua_pop(L, 1);
      lua_newtable(L);
      lua_pushvalue(L, -2);
      lua_pushvalue(L, -2);
      lua_rawset(L, -5);  // parent[segment] = new table
    } else if (type != LUA_TTABLE) {
      luaL_error(L, "model parameter '%s' is both a value and a table", key);
    }
    lua_remove(L, -2);  // the segment name
    lua_remove(L, -2);  // the parent
    start = dot + 1;
  }
  lua_pushlstring(L, key + start, length - start);
  push_param_value(L, value);
  lua_rawset(L, -3);
  lua_pop(L, 1);
}

constexpr const char* kNoCode = " (the model is the script's own text)";
constexpr const char* kNoSystem = " (no file, process or system access)";

// The base functions that load code, print or reach outside, replaced by ones that raise.
void block_unsafe_globals(lua_State* L, int globals) {
  const char* no_output = " (the library never prints; return values or raise error(...))";
  set_blocked_function(L, globals, "load", "load", kNoCode);
  set_blocked_function(L, globals, "loadfile", "loadfile", kNoCode);
  set_blocked_function(L, globals, "dofile", "dofile", kNoCode);
  set_blocked_function(L, globals, "loadstring", "loadstring", kNoCode);
  set_blocked_function(L, globals, "require", "require", " (put helpers in the script itself)");
  set_blocked_function(L, globals, "print", "print", no_output);
  set_blocked_function(L, globals, "warn", "warn", no_output);
  lua_pushcfunction(L, safe_collectgarbage);
  lua_setfield(L, globals, "collectgarbage");
  lua_getfield(L, globals, "setmetatable");
  lua_pushcclosure(L, safe_setmetatable, 1);
  lua_setfield(L, globals, "setmetatable");

  push_blocked_module(L, "io", kNoSystem);
  lua_setfield(L, globals, "io");
  push_blocked_module(L, "package", " (no modules; put helpers in the script itself)");
  lua_setfield(L, globals, "package");
  push_blocked_module(L, "debug", " (errors come with a traceback already)");
  lua_setfield(L, globals, "debug");
  push_blocked_module(L, "coroutine", "");
  lua_setfield(L, globals, "coroutine");
}

// os keeps only clock and time; string loses dump; math.random draws from the call's generator.
void restrict_os_string_math(lua_State* L, int globals) {
  luaL_requiref(L, LUA_OSLIBNAME, luaopen_os, 0);
  const int full_os = lua_gettop(L);
  push_blocked_module(L, "os", kNoSystem);
  for (const char* kept : {"clock", "time"}) {  // raw: the table refuses assignments
    lua_pushstring(L, kept);
    lua_getfield(L, full_os, kept);
    lua_rawset(L, -3);
  }
  lua_setfield(L, globals, "os");
  lua_pop(L, 1);

  lua_getfield(L, globals, "string");
  set_blocked_function(L, lua_gettop(L), "dump", "string.dump", kNoCode);
  lua_pop(L, 1);

  lua_getfield(L, globals, "math");
  lua_pushcfunction(L, math_random);
  lua_setfield(L, -2, "random");
  set_blocked_function(L, lua_gettop(L), "randomseed", "math.randomseed",
                       " (math.random draws from the generator of the current call)");
  lua_pop(L, 1);
}

// The generator: one userdata whose target is set for each call.
void install_rng_object(lua_State* L) {
  EngineContext& c = context_of(L);
  c.rng_userdata = lua_newuserdatauv(L, 0, 0);
  luaL_newmetatable(L, kRngMetatable);
  const luaL_Reg methods[] = {{"uniform", rng_uniform},
                              {"normal", rng_normal},
                              {"integer", rng_integer},
                              {nullptr, nullptr}};
  luaL_newlib(L, methods);
  lua_setfield(L, -2, "__index");
  lua_pushliteral(L, "rng");
  lua_setfield(L, -2, "__metatable");
  lua_setmetatable(L, -2);
  lua_setfield(L, LUA_REGISTRYINDEX, "labecop.rng_object");
}

int setup_body(lua_State* L) {
  const auto* params = static_cast<const Params*>(context_of(L).payload);
  const luaL_Reg libraries[] = {{LUA_GNAME, luaopen_base},
                                {LUA_MATHLIBNAME, luaopen_math},
                                {LUA_STRLIBNAME, luaopen_string},
                                {LUA_TABLIBNAME, luaopen_table},
                                {LUA_UTF8LIBNAME, luaopen_utf8}};
  for (const auto& lib : libraries) {
    luaL_requiref(L, lib.name, lib.func, 1);
    lua_pop(L, 1);
  }
  lua_pushglobaltable(L);
  const int globals = lua_gettop(L);
  block_unsafe_globals(L, globals);
  restrict_os_string_math(L, globals);
  install_library_costs(L, globals);
  install_rng_object(L);

  lua_newtable(L);
  const int params_table = lua_gettop(L);
  for (auto it = params->values().begin(); it != params->values().end(); ++it)
    set_param(L, params_table, it->first.data(), it->first.size(), it->second);
  lua_setfield(L, globals, "params");
  return 0;
}

struct ScriptRun {
  int ref = LUA_REFNIL;
  int count = 0;
};

int run_chunk_body(lua_State* L) {
  auto* run = static_cast<ScriptRun*>(context_of(L).payload);
  lua_call(L, 0, LUA_MULTRET);
  run->count = lua_gettop(L);
  if (run->count >= 1) {
    lua_pushvalue(L, 1);
    run->ref = luaL_ref(L, LUA_REGISTRYINDEX);
  }
  return 0;
}

}  // namespace

EngineContext& context_of(lua_State* L) {
  void* ud = nullptr;
  lua_getallocf(L, &ud);
  return *static_cast<EngineContext*>(ud);
}

Engine::Engine(std::string name, const LuaLimits& limits, const Params& params)
    : name_(std::move(name)),
      instruction_limit_(limits.instruction_limit),
      time_limit_ms_(limits.time_limit_ms) {
  ctx_.limit = static_cast<std::size_t>(limits.memory_limit_mb) << 20;
  ctx_.chunkname = "@" + name_;
  L_ = lua_newstate(limited_alloc, &ctx_);
  if (L_ == nullptr)
    throw Error(ErrorCode::script,
                "lua script '" + name_ + "': cannot create a Lua state within the memory limit",
                name_);
  ctx_.state = L_;
  try {
    protected_call(setup_body, const_cast<Params*>(&params), 0, "(sandbox set-up)", nullptr);
  } catch (...) {
    lua_close(L_);
    throw;
  }
  // Lua shortens long chunk names to ".../tail" in its messages; an empty
  // chunk of the same name tells how, so fail() can restore the full path.
  if (luaL_loadbufferx(L_, "", 0, ctx_.chunkname.c_str(), "t") == LUA_OK) {
    lua_Debug ar;
    lua_getinfo(L_, ">S", &ar);
    short_source_ = ar.short_src;
  } else {
    lua_pop(L_, 1);
  }
}

Engine::~Engine() { lua_close(L_); }

int Engine::run_script(std::string_view source, int* count) {
  const int status =
      luaL_loadbufferx(L_, source.data(), source.size(), ctx_.chunkname.c_str(), "t");
  if (status != LUA_OK) {
    std::string message = lua_type(L_, -1) == LUA_TSTRING ? lua_tostring(L_, -1) : "?";
    lua_pop(L_, 1);
    if (status == LUA_ERRMEM) message = "the memory limit is too small to load the script";
    fail(ErrorCode::script, "(loading the script)", message, line_in_message(message));
  }
  ScriptRun run;
  protected_call(run_chunk_body, &run, 1, "(main chunk)", nullptr, 100);
  *count = run.count;
  return run.ref;
}

void Engine::protected_call(lua_CFunction body, void* payload, int nargs, const char* function,
                            Rng* rng, std::int64_t budget_scale) {
  lua_State* L = L_;
  lua_checkstack(L, 4);
  const int base = lua_gettop(L) - nargs;
  lua_pushcfunction(L, message_handler);
  lua_pushcfunction(L, body);
  lua_rotate(L, base + 1, 2);  // handler, body, arguments...

  ctx_.payload = payload;
  ctx_.rng = rng;
  ctx_.error_line = 0;
  ctx_.in_error_path = false;
  ctx_.stop = EngineContext::Stop::none;
  ctx_.executed = 0;
  ctx_.time_limit_ms = time_limit_ms_;
  ctx_.clock_started = false;
  ctx_.next_clock_check = kClockCheckEvery;
  ctx_.allocated_since_check = 0;
  ctx_.budget = 0;
  if (instruction_limit_ > 0) {
    const std::int64_t scale = std::max<std::int64_t>(1, budget_scale);
    ctx_.budget = scale > std::numeric_limits<std::int64_t>::max() / instruction_limit_
                      ? std::numeric_limits<std::int64_t>::max()
                      : instruction_limit_ * scale;
  }
  if (ctx_.budget > 0 || time_limit_ms_ > 0) {
    ctx_.interval =
        static_cast<int>(ctx_.budget > 0 ? std::min<std::int64_t>(ctx_.budget, 1000) : 1000);
    lua_sethook(L, count_hook, LUA_MASKCOUNT, ctx_.interval);  // also restarts the count
  } else {
    lua_sethook(L, nullptr, 0, 0);
  }
  ctx_.in_call = true;

  const int status = lua_pcall(L, nargs, 0, base + 1);
  ctx_.in_call = false;
  ctx_.rng = nullptr;
  ctx_.payload = nullptr;
  if (status == LUA_OK) {
    lua_settop(L, base);
    return;
  }
  std::string message = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : "(no message)";
  lua_settop(L, base);
  if (status == LUA_ERRMEM) {
    message = "memory limit of " + std::to_string(ctx_.limit >> 20) +
              " MB exceeded (raise memory_limit_mb if the data is real)";
  } else if (status == LUA_ERRERR) {
    message = "error while handling an error (out of memory or instructions?): " + message;
  }
  fail(ErrorCode::script, function, message, ctx_.error_line);
}

void Engine::fail(ErrorCode code, const std::string& function, const std::string& what, int line,
                  const std::string& defined_at) const {
  std::string where =
      !function.empty() && function.front() == '(' ? function : "model function '" + function + "'";
  if (!defined_at.empty()) where += " (defined at " + defined_at + ")";
  throw Error(code, "lua script '" + name_ + "', " + with_full_path(where + ": " + what), name_,
              line);
}

std::string Engine::with_full_path(std::string text) const {
  if (short_source_.empty() || short_source_ == name_) return text;
  for (std::size_t at = text.find(short_source_); at != std::string::npos;
       at = text.find(short_source_, at + name_.size()))
    text.replace(at, short_source_.size(), name_);
  return text;
}

std::string Engine::where_defined(int ref, int* line) const {
  lua_rawgeti(L_, LUA_REGISTRYINDEX, ref);
  lua_Debug ar;
  lua_getinfo(L_, ">S", &ar);
  *line = ar.linedefined;
  return std::string(ar.short_src) + ":" + std::to_string(ar.linedefined);
}

}  // namespace labecop::lua_detail
