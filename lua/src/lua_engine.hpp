// One sandboxed lua_State with a memory cap, an instruction budget per call and
// protected calls that turn Lua errors into labecop::Error (internal to lua/).
//
// Every Lua API call that can allocate runs inside lua_pcall: an allocation
// failure outside protected mode would reach Lua's panic handler, which aborts
// the host. The C++ side only pushes scalars, reads values and calls
// protected_call; the bodies it runs are plain C functions that hold no C++
// object with a destructor, since a Lua error longjmps out of them.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <lua.hpp>
#include <string>
#include <string_view>

#include "labecop/error.hpp"
#include "labecop/lua_model.hpp"
#include "labecop/params.hpp"
#include "labecop/rng.hpp"

namespace labecop::lua_detail {

// Everything the C callbacks (allocator, hook, message handler, rng methods)
// need; it is the allocator's user data, so lua_getallocf finds it from any L.
struct EngineContext {
  // Memory: bytes held and the cap. The message handler and the limit errors
  // may use `reserve` beyond the cap, so a full heap still yields a message.
  std::size_t used = 0;
  std::size_t limit = 0;
  std::size_t reserve = std::size_t{1} << 20;
  bool in_error_path = false;
  std::uint64_t allocations = 0;  // blocks created or grown, for speed diagnostics

  // Instructions: budget of the current call (0 = unlimited), counted by the
  // hook; library calls add their cost (charge_work) to `executed` too.
  std::int64_t budget = 0;
  std::int64_t executed = 0;
  int interval = 1000;
  enum class Stop { none, instructions, time };
  Stop stop = Stop::none;  // once set, every further instruction raises again

  // Wall clock: the limit of the current call (0 = none). The clock is read
  // when `executed` reaches `next_clock_check` or after `allocated_since_check`
  // bytes, and starts at its first reading, so short calls never read it.
  std::int64_t time_limit_ms = 0;
  std::int64_t next_clock_check = 0;
  std::size_t allocated_since_check = 0;
  bool clock_started = false;
  std::chrono::steady_clock::time_point deadline{};
  lua_State* state = nullptr;  // for the allocator, which may stop the call via the hook
  bool in_call = false;

  // The generator of the current call (initial_state, step, ...), else null.
  Rng* rng = nullptr;
  void* rng_userdata = nullptr;

  void* payload = nullptr;  // data of the current protected body

  std::string chunkname;  // "@path": frames of the script have this source
  int error_line = 0;     // innermost script line of the last error
};

EngineContext& context_of(lua_State* L);

// Charges `cost` (about one unit per byte copied or scanned, or per pattern
// step) of the library function `function` ("string.rep") to the budget of
// the current call. Raises a Lua error naming the function when the budget
// cannot pay for it, or when the time limit has passed.
void charge_work(lua_State* L, std::int64_t cost, const char* function);

// Replaces the string, table and utf8 functions whose work grows with their
// input by wrappers that charge it first (library_costs.cpp).
void install_library_costs(lua_State* L, int globals);

class Engine {
 public:
  // Opens a sandboxed state (base, math, string, table, utf8 and the stubs
  // that explain what is missing) and sets the global `params`. `name` is the
  // script as shown in messages.
  Engine(std::string name, const LuaLimits& limits, const Params& params);
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  lua_State* state() const { return L_; }
  EngineContext& context() { return ctx_; }
  const std::string& name() const { return name_; }
  std::size_t memory_in_use() const { return ctx_.used; }
  std::uint64_t allocations() const { return ctx_.allocations; }

  // Loads `source` as text (never bytecode) and runs the chunk with 100 times
  // the per-call instruction budget. Returns a registry reference to the
  // chunk's first result (LUA_REFNIL when none); *count is how many it returned.
  int run_script(std::string_view source, int* count);

  // Runs body(L) in protected mode, with the `nargs` values on top of the stack
  // as its arguments, `rng` reachable from Lua, an instruction budget of
  // `budget_scale` times the limit and the message handler. A Lua error
  // becomes Error(script) naming `function`, the script line and the
  // traceback. The body exchanges data with the caller through `payload`.
  void protected_call(lua_CFunction body, void* payload, int nargs, const char* function, Rng* rng,
                      std::int64_t budget_scale = 1);

  // Throws Error(code) with the standard prefix; `line` 0 when unknown.
  // `defined_at` ("x.lua:12") locates the function when the error has no traceback.
  [[noreturn]] void fail(ErrorCode code, const std::string& function, const std::string& what,
                         int line = 0, const std::string& defined_at = {}) const;

  // Where the function behind a registry reference is defined ("x.lua:12");
  // *line receives the line.
  std::string where_defined(int ref, int* line) const;

 private:
  EngineContext ctx_;
  lua_State* L_ = nullptr;
  std::string name_;
  std::int64_t instruction_limit_ = 0;
  std::int64_t time_limit_ms_ = 0;
  std::string short_source_;  // the script's name as Lua shows it, maybe ".../tail"

  // `text` with Lua's shortened script name replaced by the full one.
  std::string with_full_path(std::string text) const;
};

}  // namespace labecop::lua_detail
