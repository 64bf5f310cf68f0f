// The Lua sandbox and the errors of script models: every escape attempt and
// every runaway script ends in an Error naming the script, the line and the
// function, and the host (this test process) carries on.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "labecop/error.hpp"
#include "labecop/lua_model.hpp"
#include "labecop/simulator.hpp"

using namespace labecop;

namespace {

// A valid model whose parts can be replaced; the line numbers are fixed:
// line 2 initial_state, 3-5 step (body on line 4), 6-8 the density (body on 7),
// line 9 extra definitions.
std::string model_with(const std::string& step, const std::string& density = "return 0.0",
                       const std::string& extra = "", const std::string& initial = "return 0",
                       const std::string& prefix = "") {
  return prefix +
         "local M = { state_dim = 1, obs_dim = 1, actions = { 'left', 'right' }, discount = 0.9 }\n"
         "function M.initial_state(rng) " +
         initial +
         " end\n"
         "function M.step(s, a, rng)\n"
         "  " +
         step +
         "\n"
         "end\n"
         "function M.obs_log_density(s, a, o)\n"
         "  " +
         density +
         "\n"
         "end\n" +
         extra +
         "\n"
         "return M\n";
}

const std::string kGoodStep = "return s[1] + 1, s[1], -1.0, false";

ModelSpec source_spec(const std::string& source, std::int64_t instruction_limit = 0,
                      std::int64_t memory_mb = 0) {
  ModelSpec spec;
  spec.script_path = "bad_model.lua";
  spec.script_source = source;
  if (instruction_limit > 0) spec.script_options.set("instruction_limit", instruction_limit);
  if (memory_mb > 0) spec.script_options.set("memory_limit_mb", memory_mb);
  return spec;
}

std::optional<Error> load_error(const ModelSpec& spec) {
  try {
    load_lua_model(spec);
  } catch (const Error& e) {
    return e;
  }
  return std::nullopt;
}

// Loads the model (which must load) and calls `call` on a fresh instance.
template <typename Call>
std::optional<Error> call_error(const ModelSpec& spec, Call call) {
  const auto model = load_lua_model(spec)->create_lua();
  try {
    call(*model);
  } catch (const Error& e) {
    return e;
  }
  return std::nullopt;
}

std::optional<Error> step_error(const ModelSpec& spec, int action = 0) {
  return call_error(spec, [action](const Model& m) {
    Rng rng(1);
    double s = 0, sn, o;
    m.step({&s, 1}, action, rng, {&sn, 1}, {&o, 1});
  });
}

std::optional<Error> density_error(const ModelSpec& spec) {
  return call_error(spec, [](const Model& m) {
    double s = 1, o = 0;
    m.obs_log_density({&s, 1}, 0, {&o, 1});
  });
}

#define EXPECT_ERROR(err, code_, text)                                  \
  do {                                                                  \
    ASSERT_TRUE((err).has_value()) << "no error, expected: " << (text); \
    EXPECT_EQ((err)->code(), (code_)) << (err)->what();                 \
    EXPECT_NE(std::string((err)->what()).find(text), std::string::npos) \
        << "message: " << (err)->what();                                \
  } while (0)

}  // namespace

// ---- escapes -----------------------------------------------------------------

struct Escape {
  const char* code;
  const char* message;
};

class SandboxEscape : public ::testing::TestWithParam<Escape> {};

// At the top level of the script: loading fails at line 1 of the script.
TEST_P(SandboxEscape, FailsAtLoadWithTheLine) {
  const auto err = load_error(source_spec(
      model_with(kGoodStep, "return 0.0", "", "return 0", std::string(GetParam().code) + "\n")));
  EXPECT_ERROR(err, ErrorCode::script, GetParam().message);
  EXPECT_EQ(err->line(), 1) << err->what();
  EXPECT_EQ(err->file(), "bad_model.lua");
  EXPECT_NE(std::string(err->what()).find("bad_model.lua:1:"), std::string::npos) << err->what();
}

// Inside step: the call fails, naming step and line 4, and the instance
// still works afterwards (action 1 escapes, action 0 does not).
TEST_P(SandboxEscape, FailsInsideAModelFunction) {
  const auto spec = source_spec(
      model_with(std::string("if a == 2 then ") + GetParam().code + " end " + kGoodStep));
  const auto model = load_lua_model(spec)->create_lua();
  Rng rng(1);
  double s = 0, sn = 0, o = 0;
  try {
    model->step({&s, 1}, 1, rng, {&sn, 1}, {&o, 1});
    ADD_FAILURE() << "no error for " << GetParam().code;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::script);
    EXPECT_NE(std::string(e.what()).find(GetParam().message), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("model function 'step'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("stack traceback"), std::string::npos);
    EXPECT_EQ(e.line(), 4);
  }
  const StepResult r = model->step({&s, 1}, 0, rng, {&sn, 1}, {&o, 1});
  EXPECT_EQ(sn, 1.0);
  EXPECT_EQ(r.reward, -1.0);
}

INSTANTIATE_TEST_SUITE_P(
    Blocked, SandboxEscape,
    ::testing::Values(
        Escape{"io.open('/etc/passwd')", "'io.open' is not available"},
        Escape{"io.write('x')", "'io.write' is not available"},
        Escape{"os.execute('touch /tmp/labecop_escape')", "'os.execute' is not available"},
        Escape{"os.getenv('HOME')", "'os.getenv' is not available"},
        Escape{"os.remove('/tmp/x')", "'os.remove' is not available"},
        Escape{"require('os')", "'require' is not available"},
        Escape{"package.loadlib('libc.so.6', 'system')", "'package.loadlib' is not available"},
        Escape{"load('return 1')", "'load' is not available"},
        Escape{"load(string.char(27) .. 'LuaT')", "'load' is not available"},
        Escape{"loadfile('/etc/passwd')", "'loadfile' is not available"},
        Escape{"dofile('/etc/passwd')", "'dofile' is not available"},
        Escape{"string.dump(function() end)", "'string.dump' is not available"},
        Escape{"local f = ('').dump; f(print)", "'string.dump' is not available"},
        Escape{"debug.sethook(function() end, '', 1)", "'debug.sethook' is not available"},
        Escape{"debug.getregistry()", "'debug.getregistry' is not available"},
        Escape{"collectgarbage()", "collectgarbage('collect') is not available"},
        Escape{"collectgarbage('stop')", "collectgarbage('stop') is not available"},
        Escape{"setmetatable({}, { __gc = function() while true do end end })",
               "__gc metamethods are not allowed"},
        Escape{"math.randomseed(1)", "'math.randomseed' is not available"},
        Escape{"print('hello')", "'print' is not available"},
        Escape{"coroutine.wrap(function() end)", "'coroutine.wrap' is not available"}));

TEST(LuaSandbox, AllowedLibrariesWork) {
  // os.clock, os.time, collectgarbage('count'), string, table, math, utf8, pcall.
  const auto spec = source_spec(model_with(
      "local t = os.clock() + os.time() + collectgarbage('count') "
      "local parts = {} for w in string.gmatch('a b c', '%a') do table.insert(parts, w) end "
      "assert(table.concat(parts) == 'abc' and utf8.len('é') == 1 and math.floor(2.5) == 2) "
      "assert(not pcall(error, 'caught')) " +
      kGoodStep));
  const auto model = load_lua_model(spec)->create_lua();
  Rng rng(1);
  double s = 0, sn = 0, o = 0;
  model->step({&s, 1}, 0, rng, {&sn, 1}, {&o, 1});
  EXPECT_EQ(sn, 1.0);
}

TEST(LuaSandbox, BytecodeScriptsAreRefused) {
  const auto err = load_error(source_spec(std::string("\x1bLuaT\x00\x19\x93\r\n\x1a\n", 12)));
  EXPECT_ERROR(err, ErrorCode::script, "attempt to load a binary chunk");
}

// ---- runaway scripts -------------------------------------------------------------

TEST(LuaSandbox, EndlessLoopStopsAtTheInstructionLimit) {
  const auto err = step_error(source_spec(model_with("while true do end"), 100000));
  EXPECT_ERROR(err, ErrorCode::script, "instruction limit of 100000 exceeded");
  EXPECT_EQ(err->line(), 4);
  EXPECT_NE(std::string(err->what()).find("model function 'step'"), std::string::npos);
}

TEST(LuaSandbox, EndlessLoopStopsAtTheDefaultLimit) {
  const auto err = step_error(source_spec(model_with("local i = 0 while true do i = i + 1 end")));
  EXPECT_ERROR(err, ErrorCode::script, "instruction limit of 10000000 exceeded");
}

TEST(LuaSandbox, TheScriptsOwnPcallCannotSwallowTheStop) {
  const auto err = step_error(
      source_spec(model_with("while true do pcall(function() while true do end end) end"), 100000));
  EXPECT_ERROR(err, ErrorCode::script, "instruction limit of 100000 exceeded");
}

TEST(LuaSandbox, EndlessLoopAtTheTopLevel) {
  const auto err =
      load_error(source_spec(model_with(kGoodStep, "return 0.0", "while true do end"), 1000));
  EXPECT_ERROR(err, ErrorCode::script, "instruction limit of 100000 exceeded");  // 100 x
  EXPECT_EQ(err->line(), 9);
}

TEST(LuaSandbox, EndlessTailRecursion) {
  const auto err = step_error(
      source_spec(model_with("local function f(n) return f(n + 1) end return f(1)"), 100000));
  EXPECT_ERROR(err, ErrorCode::script, "instruction limit of 100000 exceeded");
}

TEST(LuaSandbox, MemoryBombStopsAtTheMemoryLimit) {
  const auto spec =
      source_spec(model_with("local t = {} for i = 1, 1e9 do t[i] = string.rep('x', 100) .. i end"),
                  1000000000, 16);
  const auto model = load_lua_model(spec)->create_lua();
  Rng rng(1);
  double s = 0, sn, o;
  try {
    model->step({&s, 1}, 0, rng, {&sn, 1}, {&o, 1});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::script);
    EXPECT_NE(std::string(e.what()).find("memory limit of 16 MB exceeded"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("model function 'step'"), std::string::npos);
  }
  EXPECT_LE(model->memory_in_use(), std::size_t{17} << 20);
}

TEST(LuaSandbox, OneHugeAllocationIsRefused) {
  const auto err =
      step_error(source_spec(model_with("local s = string.rep('x', 2^30)"), 1LL << 40, 16));
  EXPECT_ERROR(err, ErrorCode::script, "memory limit of 16 MB exceeded");
}

TEST(LuaSandbox, MemoryBombInsidePcallEndsAtTheInstructionLimit) {
  const auto err = step_error(source_spec(model_with("while true do pcall(function() local t = {} "
                                                     "while true do t[#t + 1] = {} end end) end"),
                                          2000000, 8));
  EXPECT_ERROR(err, ErrorCode::script, "instruction limit of 2000000 exceeded");
}

TEST(LuaSandbox, RecursionBombIsAStackOverflow) {
  const auto err = step_error(
      source_spec(model_with("local function f(n) return 1 + f(n + 1) end return f(1)")));
  EXPECT_ERROR(err, ErrorCode::script, "stack overflow");
  EXPECT_EQ(err->line(), 4);
}

TEST(LuaSandbox, CStackRecursionBomb) {
  const auto err = step_error(source_spec(model_with(
      "local t = setmetatable({}, { __index = function(t, k) return t[k] end }) return t.x")));
  EXPECT_ERROR(err, ErrorCode::script, "stack overflow");
}

TEST(LuaSandbox, RunStopsCleanlyAndReportsTheError) {
  // step fails on its 4th call; simulate_run reports the error and returns.
  const auto spec = source_spec(
      model_with("calls = calls + 1 if calls == 4 then error('broken on call 4') end " + kGoodStep,
                 "return 0.0", "calls = 0"));
  const auto model = load_lua_model(spec)->create();
  struct First final : Planner {
    int plan(const ParticleBelief&, const Budget&, int) override { return 0; }
    const PlanStats& last_stats() const override { return stats; }
    PlanStats stats;
  } planner;
  SimOptions options;
  options.particles = 1;
  options.budget.episodes = 1;
  const RunResult r = simulate_run(*model, planner, options, 1);
  EXPECT_EQ(r.terminal_reason, "error");
  EXPECT_NE(r.error.find("bad_model.lua:4: broken on call 4"), std::string::npos) << r.error;
}

// ---- library calls and the clock (docs/lua-models.md, "Limits") ---------------------

TEST(LuaLibraryCosts, StringRepInALoopStopsAtTheLimit) {
  const auto err = step_error(
      source_spec(model_with("for i = 1, 1e9 do local x = string.rep('x', 1e7) end " + kGoodStep)));
  EXPECT_ERROR(err, ErrorCode::script,
               "bad_model.lua:4: instruction limit of 10000000 exceeded in string.rep (this call "
               "would cost about 20000000:");
  EXPECT_EQ(err->line(), 4);
  EXPECT_NE(std::string(err->what()).find("stack traceback"), std::string::npos);
}

TEST(LuaLibraryCosts, RepeatingTheEmptyStringCostsOnePerCopy) {
  const auto err = step_error(source_spec(model_with("local x = ('').rep('', 1e15)")));
  EXPECT_ERROR(err, ErrorCode::script,
               "instruction limit of 10000000 exceeded in string.rep (this call would cost about "
               "1000000000000000:");
}

TEST(LuaLibraryCosts, BacktrackingPatternIsRefusedBeforeItRuns) {
  const auto err = step_error(source_spec(
      model_with("local x = string.find(('a'):rep(5000), ('a-'):rep(20) .. 'b') " + kGoodStep)));
  EXPECT_ERROR(err, ErrorCode::script, "instruction limit of 10000000 exceeded in string.find");
  EXPECT_EQ(err->line(), 4);
}

// One repetition item on an n-byte subject: n + m + (n + 1) starts x (n + 1) lengths.
TEST(LuaLibraryCosts, PatternCostIsTheBacktrackingBound) {
  const auto refused =
      step_error(source_spec(model_with("local x = ('a'):rep(1000):find('a*b')"), 1000000));
  EXPECT_ERROR(refused, ErrorCode::script,
               "instruction limit of 1000000 exceeded in string.find (this call would cost about "
               "1003004:");
  EXPECT_FALSE(step_error(
      source_spec(model_with("local x = ('a'):rep(900):find('a*b') " + kGoodStep), 1000000)));
  // Anchored: one start only; plain: a substring search.
  EXPECT_FALSE(step_error(
      source_spec(model_with("local x = ('a'):rep(5000):match('^a*b') " + kGoodStep), 1000000)));
  EXPECT_FALSE(step_error(source_spec(
      model_with("local x = ('a'):rep(5000):find('a*b', 1, true) " + kGoodStep), 1000000)));
}

TEST(LuaLibraryCosts, EveryChargedFunctionStillWorks) {
  const auto spec = source_spec(model_with(
      "local t = { 3, 1, 2 } table.sort(t) table.insert(t, 1, 0) table.remove(t, 1) "
      "local joined = table.concat(t, ',') .. string.format('%d', #('x'):rep(3, '-')) "
      "local n = select('#', table.unpack(t)) + utf8.len('ab') + #('AbC'):lower():upper() "
      "for w in ('a b'):gmatch('%a') do n = n + 1 end "
      "local g = ('a b'):gsub('%s+', '') .. ('ab'):reverse() .. ('abc'):sub(2) "
      "return n, #joined + #g + ('abc'):byte(1) + #string.pack('i4', 7), -1.0, false"));
  const auto model = load_lua_model(spec)->create_lua();
  Rng rng(1);
  double s = 0, sn = 0, o = 0;
  model->step({&s, 1}, 0, rng, {&sn, 1}, {&o, 1});
  EXPECT_EQ(sn, 3 + 2 + 3 + 2);          // unpack, utf8.len, lower/upper, gmatch
  EXPECT_EQ(o, 6 + 2 + 2 + 2 + 97 + 4);  // "1,2,35"; "ab" "ba" "bc"; byte of a; 4 bytes
}

TEST(LuaLibraryCosts, ArgumentErrorsStillNameTheFunction) {
  const auto err = step_error(source_spec(model_with("local x = string.rep('x', {})")));
  EXPECT_ERROR(err, ErrorCode::script, "bad_model.lua:4: bad argument #2 to 'rep'");
}

TEST(LuaLibraryCosts, PcallAroundARefusedCallDoesNotSwallowTheStop) {
  const auto err = step_error(source_spec(
      model_with("while true do pcall(string.rep, 'x', 1e12) end " + kGoodStep), 100000));
  EXPECT_ERROR(err, ErrorCode::script, "instruction limit of 100000 exceeded");
  EXPECT_EQ(err->line(), 4);
}

TEST(LuaTimeLimit, EndlessLoopWithoutInstructionLimitStopsAtTheTimeLimit) {
  auto spec = source_spec(model_with("local i = 0 while true do i = i + 1 end"));
  spec.script_options.set("instruction_limit", std::int64_t{0});
  spec.script_options.set("time_limit_ms", std::int64_t{50});
  const auto err = step_error(spec);
  EXPECT_ERROR(err, ErrorCode::script,
               "model function 'step': bad_model.lua:4: time_limit_ms of 50 ms exceeded (an "
               "endless loop or a slow library call? raise time_limit_ms if the work is real)");
  EXPECT_EQ(err->line(), 4);
  EXPECT_NE(std::string(err->what()).find("stack traceback"), std::string::npos);
}

TEST(LuaTimeLimit, ThePcallOfTheScriptCannotSwallowIt) {
  auto spec = source_spec(model_with("while true do pcall(function() while true do end end) end"));
  spec.script_options.set("instruction_limit", std::int64_t{0});
  spec.script_options.set("time_limit_ms", std::int64_t{50});
  EXPECT_ERROR(step_error(spec), ErrorCode::script, "time_limit_ms of 50 ms exceeded");
}

TEST(LuaTimeLimit, TheMainChunkIsTimedToo) {
  auto spec = source_spec(model_with(kGoodStep, "return 0.0", "while true do end"));
  spec.script_options.set("instruction_limit", std::int64_t{0});
  spec.script_options.set("time_limit_ms", std::int64_t{50});
  const auto err = load_error(spec);
  EXPECT_ERROR(err, ErrorCode::script, "(main chunk): bad_model.lua:9: time_limit_ms of 50 ms");
}

TEST(LuaTimeLimit, IsAModelOptionWithItsRange) {
  auto spec = source_spec(model_with(kGoodStep));
  spec.script_options.set("time_limit_ms", std::int64_t{-1});
  EXPECT_ERROR(load_error(spec), ErrorCode::config, "time_limit_ms");
  EXPECT_EQ(LuaLimits{}.time_limit_ms, 10000);
}

// Lua shortens chunk names over 60 characters to ".../tail"; messages show the full path.
TEST(LuaErrors, LongScriptPathsAreShownInFull) {
  auto spec = source_spec(model_with("error('deep')"));
  spec.script_path = "/a/long/directory/name/that/goes/on/and/on/for/more/than/sixty/bytes/m.lua";
  const auto err = step_error(spec);
  EXPECT_ERROR(err, ErrorCode::script, "'step': " + spec.script_path + ":4: deep");
  EXPECT_EQ(std::string(err->what()).find("..."), std::string::npos) << err->what();
}

TEST(LuaErrors, ADirectoryIsNotAScript) {
  ModelSpec spec;
  spec.script_path = "/";
  EXPECT_ERROR(load_error(spec), ErrorCode::io,
               "cannot read the Lua script '/': it is a directory, not a file");
  spec.script_path = "/dev/zero";
  EXPECT_ERROR(
      load_error(spec), ErrorCode::io,
      "cannot read the Lua script '/dev/zero': it is a character device, not a regular file");
}

// ---- errors: line, function, traceback ----------------------------------------------

TEST(LuaErrors, RuntimeErrorNamesScriptLineFunctionAndTraceback) {
  const auto err = step_error(source_spec(model_with("local x = nil return x.y")));
  EXPECT_ERROR(err, ErrorCode::script, "bad_model.lua:4: attempt to index a nil value");
  EXPECT_EQ(err->line(), 4);
  EXPECT_EQ(err->file(), "bad_model.lua");
  const std::string what = err->what();
  EXPECT_NE(what.find("lua script 'bad_model.lua', model function 'step'"), std::string::npos)
      << what;
  EXPECT_NE(what.find("stack traceback:"), std::string::npos);
}

TEST(LuaErrors, TheInnermostScriptLineIsReported) {
  const auto err = step_error(source_spec(model_with("local v = helper(s) return v", "return 0.0",
                                                     "function helper(s) return s[1] + {} end")));
  EXPECT_ERROR(err, ErrorCode::script, "attempt to perform arithmetic on a table value");
  EXPECT_EQ(err->line(), 9);
  EXPECT_NE(std::string(err->what()).find("bad_model.lua:4:"), std::string::npos)
      << "the traceback shows the caller too: " << err->what();
}

TEST(LuaErrors, ErrorsInArgumentsOfLibraryFunctions) {
  const auto err = step_error(source_spec(model_with("return rng:integer(5, 1)")));
  EXPECT_ERROR(err, ErrorCode::script, "bad_model.lua:4: the interval [5, 1] is empty");
  EXPECT_EQ(err->line(), 4);
}

TEST(LuaErrors, NonStringErrorObjects) {
  EXPECT_ERROR(step_error(source_spec(model_with("error({})"))), ErrorCode::script,
               "(error object is a table value)");
  EXPECT_ERROR(step_error(source_spec(model_with(
                   "error(setmetatable({}, { __tostring = function() return 'custom' end }))"))),
               ErrorCode::script, "custom");
}

TEST(LuaErrors, SyntaxErrorsCarryTheLine) {
  const auto err = load_error(source_spec("local M = {}\nlocal x = = 1\nreturn M\n"));
  EXPECT_ERROR(err, ErrorCode::script, "bad_model.lua:2:");
  EXPECT_EQ(err->line(), 2);
}

TEST(LuaErrors, TheFunctionIsNamed) {
  const auto err = density_error(source_spec(model_with(kGoodStep, "return o[1] .. {}")));
  EXPECT_ERROR(err, ErrorCode::script, "model function 'obs_log_density'");
  EXPECT_EQ(err->line(), 7);
  const auto init =
      call_error(source_spec(model_with(kGoodStep, "return 0.0", "", "return rng:normal(0, -1)")),
                 [](const Model& m) {
                   Rng rng(1);
                   double s;
                   m.sample_initial_state(rng, {&s, 1});
                 });
  EXPECT_ERROR(init, ErrorCode::script, "model function 'initial_state'");
  EXPECT_NE(std::string(init->what()).find("std must be >= 0"), std::string::npos);
  EXPECT_EQ(init->line(), 2);
}

TEST(LuaErrors, GeneratorOutsideItsCall) {
  const auto spec = source_spec(model_with("saved = rng " + kGoodStep, "return saved:uniform()"));
  const auto model = load_lua_model(spec)->create_lua();
  Rng rng(1);
  double s = 0, sn, o;
  model->step({&s, 1}, 0, rng, {&sn, 1}, {&o, 1});
  try {
    model->obs_log_density({&sn, 1}, 0, {&o, 1});
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("the generator can only be used inside the call"),
              std::string::npos)
        << e.what();
  }
  EXPECT_ERROR(
      load_error(source_spec(model_with(kGoodStep, "return 0.0", "local x = math.random()"))),
      ErrorCode::script, "the generator can only be used inside the call");
  EXPECT_ERROR(step_error(source_spec(model_with("return rng.uniform()"))), ErrorCode::script,
               "with a colon");
}

// ---- wrong results -------------------------------------------------------------

struct BadResult {
  const char* step;
  const char* density;
  ErrorCode code;
  const char* message;
};

class LuaWrongResult : public ::testing::TestWithParam<BadResult> {};

TEST_P(LuaWrongResult, IsReportedWithTheFunctionAndWhereItIsDefined) {
  const BadResult& p = GetParam();
  const auto spec = source_spec(model_with(p.step, p.density));
  const auto err = std::string(p.density) == "return 0.0" ? step_error(spec) : density_error(spec);
  EXPECT_ERROR(err, p.code, p.message);
  const bool in_step = std::string(p.density) == "return 0.0";
  EXPECT_NE(std::string(err->what())
                .find(in_step ? "(defined at bad_model.lua:3)" : "(defined at bad_model.lua:6)"),
            std::string::npos)
      << err->what();
  EXPECT_EQ(err->line(), in_step ? 3 : 6);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, LuaWrongResult,
    ::testing::Values(
        BadResult{"return 1, 0, -1", "return 0.0", ErrorCode::script,
                  "returned 3 values; expected 4 (s_next, o, r, terminal)"},
        BadResult{"return {1, 2}, 0, -1, false", "return 0.0", ErrorCode::script,
                  "result 1 (s_next) has 2 values; expected state_dim = 1"},
        BadResult{"return 'one', 0, -1, false", "return 0.0", ErrorCode::script,
                  "result 1 (s_next) is a string; expected a table of state_dim = 1 numbers"},
        BadResult{"return 1, {'x'}, -1, false", "return 0.0", ErrorCode::script,
                  "result 2 (o): element 1 is a string; expected a number"},
        BadResult{"return 1, {}, -1, false", "return 0.0", ErrorCode::script,
                  "result 2 (o) has 0 values; expected obs_dim = 1"},
        BadResult{"return 1, 0, nil, false", "return 0.0", ErrorCode::script,
                  "result 3 (r) is a nil; expected a number"},
        BadResult{"return 1, 0, -1, 0", "return 0.0", ErrorCode::script,
                  "result 4 (terminal) is a number; expected a boolean"},
        BadResult{"return 0/0, 0, -1, false", "return 0.0", ErrorCode::model,
                  "returned s_next with element 1 = NaN"},
        BadResult{"return 1, math.huge, -1, false", "return 0.0", ErrorCode::model,
                  "returned an observation with element 1 = inf"},
        BadResult{"return 1, 0, 0/0, false", "return 0.0", ErrorCode::model,
                  "returned the reward NaN"},
        BadResult{kGoodStep.c_str(), "return 0/0", ErrorCode::model, "returned NaN"},
        BadResult{kGoodStep.c_str(), "return math.huge", ErrorCode::model, "returned +inf"},
        BadResult{kGoodStep.c_str(), "return 'high'", ErrorCode::script,
                  "the result is a string; expected a number"},
        BadResult{kGoodStep.c_str(), "return", ErrorCode::script,
                  "returned 0 values; expected 1 (a number)"},
        BadResult{kGoodStep.c_str(), "return 1, 2", ErrorCode::script,
                  "returned 2 values; expected 1"}));

TEST(LuaErrors, DensityForms) {
  auto with_density = [](const std::string& body) {
    return source_spec(
        "local M = { state_dim = 1, obs_dim = 1, actions = { 'a' }, discount = 0.9 }\n"
        "function M.initial_state(rng) return 0 end\n"
        "function M.step(s, a, rng) return 0, 0, 0, false end\n"
        "function M.obs_density(s, a, o) " +
        body +
        " end\n"
        "return M\n");
  };
  EXPECT_ERROR(density_error(with_density("return -0.5")), ErrorCode::model,
               "returned a negative density");
  EXPECT_ERROR(density_error(with_density("return math.huge")), ErrorCode::model, "returned +inf");
  EXPECT_ERROR(density_error(with_density("return 0/0")), ErrorCode::model, "returned NaN");
  // A density is logged; 0 is log-density -inf (probability 0, not an error).
  const auto model = load_lua_model(with_density("return o[1]"))->create();
  double s = 0;
  for (double o : {0.0, 2.0, 0.25})
    EXPECT_EQ(model->obs_log_density({&s, 1}, 0, {&o, 1}), std::log(o));
  // The batch fallback logs too, and names the state that broke.
  const auto batch_err = call_error(with_density("return o[1] - s[1]"), [](const Model& m) {
    double states[3] = {0.0, 0.5, 2.0}, out[3], o = 1.0;
    m.obs_log_density_batch(states, 0, {&o, 1}, out);
  });
  EXPECT_ERROR(batch_err, ErrorCode::model, "returned a negative density (-1.000000) for state 3");
}

TEST(LuaErrors, BatchFunctionThatLeavesAGap) {
  const auto spec = source_spec(
      model_with(kGoodStep, "return 0.0",
                 "function M.obs_log_density_batch(states, a, o, out) out[1] = 0 out[3] = 0 end"));
  const auto err = call_error(spec, [](const Model& m) {
    double states[3] = {0, 1, 2}, out[3], o = 0;
    m.obs_log_density_batch(states, 0, {&o, 1}, out);
  });
  EXPECT_ERROR(err, ErrorCode::script, "left out[2] = nil");
  EXPECT_EQ(err->line(), 9);
  const auto nan_spec = source_spec(model_with(kGoodStep, "return 0.0",
                                               "function M.obs_log_density_batch(states, a, o, "
                                               "out) for i = 1, #states do out[i] = 0/0 end end"));
  EXPECT_ERROR(call_error(nan_spec,
                          [](const Model& m) {
                            double states[2] = {0, 1}, out[2], o = 0;
                            m.obs_log_density_batch(states, 0, {&o, 1}, out);
                          }),
               ErrorCode::model, "set out[1] = NaN");
}

TEST(LuaErrors, HeuristicAndTerminalResults) {
  const auto spec = source_spec(model_with(kGoodStep, "return 0.0",
                                           "function M.heuristic(s) return 0/0 end "
                                           "function M.is_terminal(s) return 1 end"));
  EXPECT_ERROR(call_error(spec,
                          [](const Model& m) {
                            double s = 0;
                            m.find<LeafHeuristic>()->heuristic({&s, 1}, 0, 1);
                          }),
               ErrorCode::model,
               "model function 'heuristic' (defined at bad_model.lua:9): returned NaN");
  EXPECT_ERROR(call_error(spec,
                          [](const Model& m) {
                            double s = 0;
                            m.is_terminal({&s, 1});
                          }),
               ErrorCode::script, "the result is a number; expected a boolean");
}

struct BadTable {
  const char* source;
  const char* message;
};

class LuaBadModelTable : public ::testing::TestWithParam<BadTable> {};

TEST_P(LuaBadModelTable, FailsAtLoad) {
  EXPECT_ERROR(load_error(source_spec(GetParam().source)), ErrorCode::script, GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, LuaBadModelTable,
    ::testing::Values(
        BadTable{"return nil", "the script must return the model table"},
        BadTable{"return 1, 2", "returned 2 value(s)"},
        BadTable{"return { obs_dim = 1 }", "the model table needs 'state_dim'"},
        BadTable{"return { state_dim = 1.5 }", "field 'state_dim' must be an integer"},
        BadTable{"return { state_dim = 0 }", "field 'state_dim' must be an integer >= 1"},
        BadTable{"return { state_dim = 1, obs_dim = 1, actions = {}, discount = 0.9 }",
                 "field 'actions' must be a non-empty array"},
        BadTable{"return { state_dim = 1, obs_dim = 1, actions = {'a'}, discount = 1.5 }",
                 "field 'discount' must be in [0, 1]"},
        BadTable{"return { state_dim = 1, obs_dim = 1, actions = {'a'}, discount = 0.9 }",
                 "the model table needs the function 'initial_state'"},
        BadTable{"return { state_dim = 1, obs_dim = 1, actions = {'a'}, discount = 0.9, "
                 "initial_state = print, step = print }",
                 "needs 'obs_log_density' (or 'obs_density')"},
        BadTable{"return { state_dim = 1, obs_dim = 1, actions = {'a'}, discount = 0.9, "
                 "heurstic = 1 }",
                 "unknown field 'heurstic' in the model table"},
        BadTable{"return { state_dim = 1, obs_dim = 1, actions = {'a'}, discount = 0.9, "
                 "initial_state = print, step = 3 }",
                 "field 'step' must be a function"}));

TEST(LuaErrors, MissingScriptFile) {
  ModelSpec spec;
  spec.script_path = "/nonexistent/model.lua";
  EXPECT_ERROR(load_error(spec), ErrorCode::not_found, "cannot open the Lua script");
}

TEST(LuaErrors, BadLimitOptions) {
  ModelSpec spec = source_spec(model_with(kGoodStep));
  spec.script_options.set("memory_limit_mb", std::int64_t{0});
  EXPECT_ERROR(load_error(spec), ErrorCode::config, "memory_limit_mb");
  spec.script_options = {};
  spec.script_options.set("instruction_limt", std::int64_t{5});
  EXPECT_ERROR(load_error(spec), ErrorCode::config, "instruction_limt");
}

TEST(LuaErrors, DespotHooks) {
  const auto spec = source_spec(
      model_with(kGoodStep, "return 0.0",
                 "function M.default_policy_action(states, weights) return #states + 5 end "
                 "function M.state_policy_action(s) return 'left' end "
                 "function M.despot_upper_bound(s) return math.huge end"));
  EXPECT_ERROR(call_error(spec,
                          [](const Model& m) {
                            const double states[2] = {0, 1}, weights[2] = {0.5, 0.5};
                            m.find<DefaultPolicy>()->default_policy_action(states, weights);
                          }),
               ErrorCode::script, "the result is not an action index 1..2 (or nil)");
  EXPECT_ERROR(call_error(spec,
                          [](const Model& m) {
                            double s = 0;
                            m.find<StatePolicy>()->state_policy_action({&s, 1});
                          }),
               ErrorCode::script,
               "model function 'state_policy_action' (defined at bad_model.lua:9)");
  EXPECT_ERROR(call_error(spec,
                          [](const Model& m) {
                            double s = 0;
                            m.find<DespotUpperBound>()->despot_upper_bound({&s, 1});
                          }),
               ErrorCode::model, "returned an infinite value");
  EXPECT_ERROR(load_error(source_spec(
                   "return { state_dim = 1, obs_dim = 1, actions = {'a'}, discount = 0.9, "
                   "initial_state = print, step = print, obs_density = print, "
                   "reward_bounds = { min = 1, max = -1 } }")),
               ErrorCode::script, "field 'reward_bounds' must be { min = r_min, max = r_max }");
  EXPECT_ERROR(load_error(source_spec(
                   "return { state_dim = 1, obs_dim = 1, actions = {'a'}, discount = 0.9, "
                   "initial_state = print, step = print, obs_density = print, "
                   "particle_lower_bound_action = 2 }")),
               ErrorCode::script, "'particle_lower_bound_action' must be an action index 1..1");

  // The weights and states a policy sees are exactly the ones passed.
  const auto probe = load_lua_model(source_spec(model_with(
                                        kGoodStep, "return 0.0",
                                        "function M.default_policy_action(states, weights) "
                                        "if #states == 3 and #weights == 3 and weights[2] == 0.25 "
                                        "and states[3][1] == 7 then return 2 end return nil end")))
                         ->create();
  const double states[3] = {1, 2, 7}, weights[3] = {0.5, 0.25, 0.25};
  EXPECT_EQ(probe->find<DefaultPolicy>()->default_policy_action(states, weights), 1);
  EXPECT_EQ(probe->find<DefaultPolicy>()->default_policy_action(
                std::span<const double>(states, 2), std::span<const double>(weights, 2)),
            -1);
  EXPECT_EQ(probe->find<DefaultPolicy>()->default_policy_action(states, weights), 1);
}
