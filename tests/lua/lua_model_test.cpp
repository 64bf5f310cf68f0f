// The Lua model: identity with the native LightDark1D, the model table, the
// rng, params, errors and the 2-thread determinism of script models.
#include "labecop/lua_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <thread>

#include "labecop/error.hpp"
#include "labecop/leaf.hpp"
#include "labecop/simulator.hpp"
#include "light_dark_1d/light_dark_1d.hpp"

using namespace labecop;

namespace {

std::string example(const std::string& name) {
  return std::string(LABECOP_SOURCE_DIR) + "/lua/examples/" + name;
}

ModelSpec file_spec(const std::string& path, Params params = {}) {
  ModelSpec spec;
  spec.script_path = path;
  spec.params = std::move(params);
  return spec;
}

std::unique_ptr<LuaModel> lua_light_dark(Params params = {}) {
  return load_lua_model(file_spec(example("light_dark_1d.lua"), std::move(params)))->create_lua();
}

// A one-step lookahead over a few belief samples, with the model's leaf
// estimate: enough to drive whole runs through step, is_terminal and the
// heuristic, deterministic given its seed.
class LookaheadPlanner final : public Planner {
 public:
  LookaheadPlanner(const Model& model, std::uint64_t seed)
      : model_(model), rng_(seed), leaf_(model, 10) {}

  int plan(const ParticleBelief& belief, const Budget&, int) override {
    const auto dim = static_cast<std::size_t>(model_.state_dim());
    std::vector<double> s_next(dim), o(static_cast<std::size_t>(model_.obs_dim()));
    int best = 0;
    double best_value = -std::numeric_limits<double>::infinity();
    stats_ = {};
    for (int a = 0; a < model_.num_actions(); ++a) {
      double total = 0.0;
      for (int k = 0; k < 8; ++k) {
        const auto s = belief.state(rng_.below(belief.size()));
        const StepResult r = model_.step(s, a, rng_, s_next, o);
        total += r.reward + (r.terminal ? 0.0 : model_.discount() * leaf_(s_next, a, 2, rng_));
      }
      if (total > best_value) {
        best_value = total;
        best = a;
      }
    }
    stats_.action = best;
    stats_.episodes = 8 * model_.num_actions();
    return best;
  }
  const PlanStats& last_stats() const override { return stats_; }

 private:
  const Model& model_;
  Rng rng_;
  LeafEstimator leaf_;
  PlanStats stats_;
};

SimOptions small_runs() {
  SimOptions options;
  options.budget.episodes = 200;
  options.particles = 200;
  options.max_steps = 30;
  options.record_trace = true;
  return options;
}

void expect_same_runs(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.terminal_reason, b.terminal_reason) << a.error << " / " << b.error;
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.discounted_return, b.discounted_return);
  EXPECT_EQ(a.undiscounted_return, b.undiscounted_return);
  EXPECT_EQ(a.action_counts, b.action_counts);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t t = 0; t < a.trace.size(); ++t) {
    EXPECT_EQ(a.trace[t].state, b.trace[t].state) << "step " << t;
    EXPECT_EQ(a.trace[t].action, b.trace[t].action) << "step " << t;
    EXPECT_EQ(a.trace[t].observation, b.trace[t].observation) << "step " << t;
    EXPECT_EQ(a.trace[t].next_state, b.trace[t].next_state) << "step " << t;
    EXPECT_EQ(a.trace[t].reward, b.trace[t].reward) << "step " << t;
    EXPECT_EQ(a.trace[t].belief_sample, b.trace[t].belief_sample) << "step " << t;
    EXPECT_EQ(a.trace[t].filter.survivors, b.trace[t].filter.survivors) << "step " << t;
  }
}

LightDark1DConfig native_config_of(const Params& p) {
  LightDark1DConfig c;
  if (p.has("light")) c.light = p.real("light");
  if (p.has("sigma_min")) c.sigma_min = p.real("sigma_min");
  if (p.has("init_min")) c.init_min = static_cast<int>(p.integer("init_min"));
  if (p.has("init_max")) c.init_max = static_cast<int>(p.integer("init_max"));
  if (p.has("clamp")) c.clamp = static_cast<int>(p.integer("clamp"));
  if (p.has("discount")) c.discount = p.real("discount");
  if (p.has("upper_bound")) c.constant_upper_bound = p.string("upper_bound") == "constant";
  if (p.has("lower_bound")) c.qmdp_default_policy = p.string("lower_bound") == "qmdp";
  return c;
}

}  // namespace

// ---- identity with the native LightDark1D --------------------------------------

class LuaLightDarkIdentity : public ::testing::TestWithParam<int> {
 protected:
  Params params() const {
    Params p;
    if (GetParam() == 1) {  // other parameters, read through `params`
      p.set("light", 4.5);
      p.set("sigma_min", 0.25);
      p.set("init_min", std::int64_t{-12});
      p.set("init_max", std::int64_t{20});
      p.set("clamp", std::int64_t{25});
      p.set("discount", 0.9);
      p.set("upper_bound", std::string("fo_value"));
      p.set("lower_bound", std::string("qmdp"));
    }
    return p;
  }
};

TEST_P(LuaLightDarkIdentity, SameDeclarationsAsTheNativeModel) {
  const LightDark1D native(native_config_of(params()));
  const auto lua = lua_light_dark(params());
  EXPECT_EQ(lua->state_dim(), 1);
  EXPECT_EQ(lua->obs_dim(), 1);
  ASSERT_EQ(lua->num_actions(), native.num_actions());
  for (int a = 0; a < native.num_actions(); ++a) {
    EXPECT_EQ(lua->action_name(a), native.action_name(a));
    EXPECT_EQ(lua->is_observation_informative(a), native.is_observation_informative(a));
  }
  EXPECT_EQ(lua->discount(), native.discount());
  EXPECT_EQ(lua->max_steps(), native.max_steps());
  for (std::size_t c = 0; c < kCapabilityCount; ++c)
    EXPECT_EQ(lua->has(Capability(c)), native.has(Capability(c)))
        << capability_name(Capability(c)).key;
  double lo_n, hi_n, lo_l, hi_l;
  native.observation_bounds({&lo_n, 1}, {&hi_n, 1});
  lua->observation_bounds({&lo_l, 1}, {&hi_l, 1});
  EXPECT_EQ(lo_n, lo_l);
  EXPECT_EQ(hi_n, hi_l);
  const int clamp = static_cast<int>(native.terminal_state()) - 1;
  for (int s = -clamp; s <= clamp + 1; ++s) {
    const double x = s;
    EXPECT_EQ(lua->heuristic({&x, 1}, 0, 1), native.heuristic({&x, 1}, 0, 1)) << "s = " << s;
    EXPECT_EQ(lua->is_terminal({&x, 1}), native.is_terminal({&x, 1})) << "s = " << s;
    EXPECT_EQ(lua->despot_upper_bound({&x, 1}), native.despot_upper_bound({&x, 1})) << s;
    EXPECT_EQ(lua->particle_lower_bound({&x, 1}), native.particle_lower_bound({&x, 1})) << s;
  }
  // DESPOT's hooks.
  double lo_r = 0, hi_r = 0, lo_rl = 1, hi_rl = 1;
  lua->reward_bounds(lo_rl, hi_rl);
  native.reward_bounds(lo_r, hi_r);
  EXPECT_EQ(lo_rl, lo_r);
  EXPECT_EQ(hi_rl, hi_r);
  EXPECT_EQ(lua->particle_lower_bound_action(), native.particle_lower_bound_action());
  Rng rng(17);
  for (int set = 0; set < 50; ++set) {
    const std::size_t n = 1 + rng.below(40);
    std::vector<double> states(n), weights(n);
    for (std::size_t i = 0; i < n; ++i) {
      states[i] = rng.uniform() < 0.1 ? native.terminal_state()
                                      : static_cast<double>(rng.integer(-clamp, clamp));
      weights[i] = rng.uniform();
    }
    EXPECT_EQ(lua->default_policy_action(states, weights),
              native.default_policy_action(states, weights))
        << "set " << set;
  }
}

TEST_P(LuaLightDarkIdentity, SameDrawsStepsAndLogDensities) {
  const LightDark1D native(native_config_of(params()));
  const auto lua = lua_light_dark(params());
  Rng rng_native(42), rng_lua(42), choose(7);
  double s_n = 0, s_l = 0;
  int steps = 0;
  for (int episode = 0; episode < 40; ++episode) {
    native.sample_initial_state(rng_native, {&s_n, 1});
    lua->sample_initial_state(rng_lua, {&s_l, 1});
    ASSERT_EQ(s_n, s_l);
    for (int t = 0; t < 30; ++t, ++steps) {
      // Declare rarely, so that episodes are long.
      const int a = choose.uniform() < 0.05 ? LightDark1D::kDeclare
                                            : std::vector<int>{0, 1, 3, 4}[choose.below(4)];
      double sn_n, sn_l, o_n, o_l;
      const StepResult r_n = native.step({&s_n, 1}, a, rng_native, {&sn_n, 1}, {&o_n, 1});
      const StepResult r_l = lua->step({&s_l, 1}, a, rng_lua, {&sn_l, 1}, {&o_l, 1});
      ASSERT_EQ(sn_n, sn_l) << "episode " << episode << " step " << t;
      ASSERT_EQ(o_n, o_l);
      ASSERT_EQ(r_n.reward, r_l.reward);
      ASSERT_EQ(r_n.terminal, r_l.terminal);
      // log Z at the true successor, at other states, single and batch.
      double states[4] = {sn_n, sn_n - 1.0, 3.0, native.terminal_state()};
      double batch_n[4], batch_l[4];
      native.obs_log_density_batch(states, a, {&o_n, 1}, batch_n);
      lua->obs_log_density_batch(states, a, {&o_l, 1}, batch_l);
      for (int i = 0; i < 4; ++i) {
        const double single_n = native.obs_log_density({&states[i], 1}, a, {&o_n, 1});
        EXPECT_EQ(lua->obs_log_density({&states[i], 1}, a, {&o_l, 1}), single_n);
        EXPECT_EQ(batch_l[i], batch_n[i]);
      }
      s_n = sn_n;
      s_l = sn_l;
      if (r_n.terminal) break;
    }
  }
  EXPECT_GT(steps, 500);
  // Both streams were consumed identically.
  EXPECT_EQ(rng_native.next_u64(), rng_lua.next_u64());
}

TEST_P(LuaLightDarkIdentity, SameConsistentStatesForRecovery) {
  const LightDark1D native(native_config_of(params()));
  const auto lua = lua_light_dark(params());
  Rng rng_native(3), rng_lua(3);
  for (double o : {-7.3, 0.2, 9.99, 14.0}) {
    std::vector<double> out_n(50), out_l(50);
    ASSERT_EQ(native.sample_consistent_states(1, {&o, 1}, 50, rng_native, out_n), 50u);
    ASSERT_EQ(lua->sample_consistent_states(1, {&o, 1}, 50, rng_lua, out_l), 50u);
    EXPECT_EQ(out_n, out_l);
  }
  const double o = 1.0;
  std::vector<double> out(5);
  EXPECT_EQ(lua->sample_consistent_states(LightDark1D::kDeclare, {&o, 1}, 5, rng_lua, out), 0u);
}

TEST_P(LuaLightDarkIdentity, SameEpisodesUnderTheSimulator) {
  const LightDark1D native(native_config_of(params()));
  const auto lua = lua_light_dark(params());
  for (std::uint64_t run = 0; run < 3; ++run) {
    const RunSeeds seeds = RunSeeds::of(run);
    LookaheadPlanner planner_native(native, seeds.planner), planner_lua(*lua, seeds.planner);
    const RunResult a = simulate_run(native, planner_native, small_runs(), run);
    const RunResult b = simulate_run(*lua, planner_lua, small_runs(), run);
    ASSERT_NE(a.terminal_reason, "error") << a.error;
    EXPECT_GT(a.steps, 0);
    expect_same_runs(a, b);
  }
}

// Every registered solver plans identically on both (same seed, episode budget).
TEST_P(LuaLightDarkIdentity, SameEpisodesUnderEverySolver) {
  const LightDark1D native(native_config_of(params()));
  const auto lua = lua_light_dark(params());
  const Registry registry;
  for (const SolverInfo& solver : registry.solvers()) {
    SCOPED_TRACE(solver.name);
    SimOptions options = small_runs();
    options.max_steps = 15;
    const RunSeeds seeds = RunSeeds::of(11);
    Params params;  // DESPOT's default policy runs over every scenario: fewer keep this fast
    if (solver.name == "despot") params.set("num_scenarios", std::int64_t{100});
    auto planner_native = registry.make_planner(solver.name, native, params, seeds.planner);
    auto planner_lua = registry.make_planner(solver.name, *lua, params, seeds.planner);
    const RunResult a = simulate_run(native, *planner_native, options, 11);
    const RunResult b = simulate_run(*lua, *planner_lua, options, 11);
    ASSERT_NE(a.terminal_reason, "error") << a.error;
    expect_same_runs(a, b);
  }
}

INSTANTIATE_TEST_SUITE_P(DefaultAndOtherParams, LuaLightDarkIdentity, ::testing::Values(0, 1));

// ---- the model table: params, the generator, scratch tables ---------------------

namespace {

std::string params_probe_script() {
  return R"(
assert(type(params) == "table")
local seen = { params.light, params.name, params.flag, params.grid.width, params.grid.cells,
               #params.weights, params.weights[2] }
local M = { state_dim = 1, obs_dim = 7, actions = { "only" }, discount = 0.5 }
function M.initial_state(rng) return 0 end
function M.step(s, a, rng)
  return 0, { params.light, params.grid.width, params.grid.cells, params.weights[1],
              params.weights[2], params.flag and 1 or 0, #params.name }, 0, false
end
function M.obs_log_density(s, a, o) return 0 end
return M
)";
}

std::string draws_script() {
  return R"(
local M = { state_dim = 1, obs_dim = 6, actions = { "draw" }, discount = 0.9 }
function M.initial_state(rng) return math.random(-3, 3) end
function M.step(s, a, rng)
  local u = rng:uniform()
  local n = rng:normal(2, 3)
  local i = rng:integer(-5, 5)
  local mu = math.random()
  local mi = math.random(10)
  local mj = math.random(3, 7)
  return s, { u, n, i, mu, mi, mj }, 0, false
end
function M.obs_log_density(s, a, o) return 0 end
return M
)";
}

}  // namespace

TEST(LuaModel, ParamsAreTheGlobalTableParams) {
  Params p;
  p.set("light", 2.5);
  p.set("name", std::string("abc"));
  p.set("flag", true);
  p.set("grid.width", 0.25);
  p.set("grid.cells", std::int64_t{12});
  p.set("weights", std::vector<double>{1.5, -2.0, 7.0});
  ModelSpec spec;
  spec.script_path = "params_probe.lua";
  spec.script_source = params_probe_script();
  spec.params = p;
  const auto model = load_lua_model(spec)->create();
  Rng rng(1);
  double s = 0, sn = 0;
  std::vector<double> o(7);
  model->step({&s, 1}, 0, rng, {&sn, 1}, o);
  EXPECT_EQ(o, (std::vector<double>{2.5, 0.25, 12, 1.5, -2.0, 1, 3}));

  // Without [model.params] `params` is an empty table.
  spec.script_source = "assert(next(params) == nil)\n" + draws_script();
  spec.params = {};
  EXPECT_NO_THROW(load_lua_model(spec));
}

TEST(LuaModel, RngMethodsAndMathRandomDrawFromTheSameStream) {
  ModelSpec spec;
  spec.script_path = "draws.lua";
  spec.script_source = draws_script();
  const auto model = load_lua_model(spec)->create();
  Rng lua_rng(99), reference(99);
  double s = 0, sn = 0;
  model->sample_initial_state(lua_rng, {&s, 1});
  EXPECT_EQ(s, static_cast<double>(reference.integer(-3, 3)));
  for (int t = 0; t < 200; ++t) {
    std::vector<double> o(6);
    model->step({&s, 1}, 0, lua_rng, {&sn, 1}, o);
    EXPECT_EQ(o[0], reference.uniform());
    EXPECT_EQ(o[1], reference.normal(2, 3));
    EXPECT_EQ(o[2], static_cast<double>(reference.integer(-5, 5)));
    EXPECT_EQ(o[3], reference.uniform());
    EXPECT_EQ(o[4], static_cast<double>(reference.integer(1, 10)));
    EXPECT_EQ(o[5], static_cast<double>(reference.integer(3, 7)));
  }
  EXPECT_EQ(lua_rng.next_u64(), reference.next_u64());
}

// The scratch tables are refilled, not reallocated: once warmed up, steps,
// densities and batches of LightDark1D allocate nothing in the Lua state.
TEST(LuaModel, CallsReuseTheirTablesAndAllocateNothing) {
  const auto lua = lua_light_dark();
  Rng rng(5);
  std::vector<double> states(1000), out(1000);
  for (std::size_t i = 0; i < states.size(); ++i) states[i] = static_cast<double>(i % 121) - 60;
  auto work = [&] {
    double s = 0, sn = 0, o = 0;
    for (int t = 0; t < 2000; ++t) {
      const int a = static_cast<int>(rng.below(5));
      lua->step({&s, 1}, a, rng, {&sn, 1}, {&o, 1});
      lua->obs_log_density({&sn, 1}, a, {&o, 1});
      lua->heuristic({&sn, 1}, a, 2);
      lua->is_terminal({&sn, 1});
      s = lua->is_terminal({&sn, 1}) ? 0.0 : sn;
    }
    for (int b = 0; b < 20; ++b)
      lua->obs_log_density_batch(states, 1, std::span<const double>(&states[b], 1), out);
  };
  work();
  work();
  const std::uint64_t warmed = lua->allocations();
  work();
  work();
  EXPECT_EQ(lua->allocations(), warmed);
  EXPECT_LT(lua->memory_in_use(), std::size_t{1} << 20);
}

TEST(LuaModel, BatchOfDifferentSizesSeesExactlyItsStates) {
  const auto spec = [] {
    ModelSpec s;
    s.script_path = "count.lua";
    s.script_source = R"(
local M = { state_dim = 2, obs_dim = 1, actions = { "a" }, discount = 0.9 }
function M.initial_state(rng) return { 0, 0 } end
function M.step(s, a, rng) return s, 0, 0, false end
function M.obs_log_density(s, a, o) return s[1] + 10 * s[2] + o[1] end
function M.obs_log_density_batch(states, a, o, out)
  for i = 1, #states do out[i] = states[i][1] + 10 * states[i][2] + o[1] + 1000 * #states end
end
return M
)";
    return s;
  }();
  const auto model = load_lua_model(spec)->create();
  for (std::size_t n : {5u, 2u, 7u, 1u, 3u}) {
    std::vector<double> states(2 * n), out(n);
    for (std::size_t i = 0; i < n; ++i) {
      states[2 * i] = static_cast<double>(i);
      states[2 * i + 1] = static_cast<double>(n);
    }
    const double o = 0.5;
    model->obs_log_density_batch(states, 0, {&o, 1}, out);
    for (std::size_t i = 0; i < n; ++i)
      EXPECT_EQ(out[i], static_cast<double>(i) + 10.0 * static_cast<double>(n) + 0.5 +
                            1000.0 * static_cast<double>(n))
          << "n = " << n << ", i = " << i;
  }
}

// ---- threads ------------------------------------------------------------------------

TEST(LuaModel, TwoThreadsGiveTheSingleThreadedResults) {
  const auto factory = load_lua_model(file_spec(example("light_dark_2d.lua")));
  SimOptions options = small_runs();
  options.max_steps = 20;
  options.particles = 100;
  auto run_on = [&](const Model& model, std::uint64_t run) {
    LookaheadPlanner planner(model, RunSeeds::of(run).planner);
    return simulate_run(model, planner, options, run);
  };
  const std::vector<std::uint64_t> runs = {0, 1, 2, 3};
  std::vector<RunResult> single;
  {
    const auto model = factory->create();
    for (auto run : runs) single.push_back(run_on(*model, run));
  }
  std::vector<RunResult> threaded(runs.size());
  std::thread a([&] {
    const auto model = factory->create();
    for (std::size_t i = 0; i < runs.size(); i += 2) threaded[i] = run_on(*model, runs[i]);
  });
  std::thread b([&] {
    const auto model = factory->create();
    for (std::size_t i = 1; i < runs.size(); i += 2) threaded[i] = run_on(*model, runs[i]);
  });
  a.join();
  b.join();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    SCOPED_TRACE("run " + std::to_string(runs[i]));
    ASSERT_NE(single[i].terminal_reason, "error") << single[i].error;
    EXPECT_GT(single[i].steps, 0);
    expect_same_runs(single[i], threaded[i]);
  }
}

// ---- loader, registry, smoke check ----------------------------------------------------

TEST(LuaModel, RegistryLoadsScriptsThroughTheLoader) {
  Registry registry;
  register_lua_loader(registry);
  ASSERT_NE(registry.script_loader(), nullptr);
  std::vector<std::string> options;
  for (const auto& spec : registry.script_loader()->options) options.push_back(spec.name);
  EXPECT_EQ(options,
            (std::vector<std::string>{"memory_limit_mb", "instruction_limit", "time_limit_ms"}));
  ModelSpec spec = file_spec(example("light_dark_1d.lua"));
  spec.script_options.set("memory_limit_mb", std::int64_t{32});
  const auto factory = registry.make_model(spec);
  const auto model = factory->create();
  EXPECT_EQ(model->name(), "light_dark_1d_lua");
  EXPECT_EQ(model->num_actions(), 5);
}

TEST(LuaModel, SmokeCheckCallsEveryFunction) {
  const auto lines = smoke_check(file_spec(example("light_dark_1d.lua")));
  std::string all;
  for (const auto& l : lines) all += l + "\n";
  for (const char* expected :
       {"model 'light_dark_1d_lua': state_dim 1, obs_dim 1, 5 actions, discount 0.95, max_steps "
        "100",
        "initial_state -> {", "step(s, -10) -> s_next", "step(s, 0) -> s_next {61}",
        "(uninformative action)", "obs_log_density_batch over 5 states agrees",
        "heuristic(s, -10, 1) -> ", "observation_bounds -> {-60} .. {60}",
        "sample_consistent_states(n = 4) -> 4 states",
        "optional functions: heuristic is_terminal obs_log_density_batch "
        "sample_consistent_states"})
    EXPECT_NE(all.find(expected), std::string::npos) << expected << "\nin:\n" << all;
  EXPECT_EQ(all.find("deprecated"), std::string::npos) << all;

  const auto lines_2d = smoke_check(file_spec(example("light_dark_2d.lua")));
  EXPECT_NE(lines_2d.front().find("state_dim 2, obs_dim 2, 5 actions"), std::string::npos);

  // A batch that disagrees with the single density is caught.
  ModelSpec bad;
  bad.script_path = "disagree.lua";
  bad.script_source = R"(
local M = { state_dim = 1, obs_dim = 1, actions = { "a" }, discount = 0.9 }
function M.initial_state(rng) return 0 end
function M.step(s, a, rng) return s[1] + 1, 0, 0, false end
function M.obs_log_density(s, a, o) return -s[1] end
function M.obs_log_density_batch(states, a, o, out) for i = 1, #states do out[i] = 0 end end
return M
)";
  try {
    smoke_check(bad);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::model);
    EXPECT_NE(std::string(e.what()).find("the batch log-density disagrees"), std::string::npos)
        << e.what();
  }
}

// ---- names: the C++ Model's spellings, and the deprecated Lua ones -----------------

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

ModelSpec text_spec(const std::string& source) {
  ModelSpec spec;
  spec.script_path = "names.lua";
  spec.script_source = source;
  return spec;
}

std::optional<Error> load_error_of(const std::string& source) {
  try {
    load_lua_model(text_spec(source));
  } catch (const Error& e) {
    return e;
  }
  return std::nullopt;
}

// A 1-D model whose density (named `density`, a plain density when `plain`)
// is log Z = -s, and whose batch form is defined under `batch` when given.
std::string names_script(const std::string& density, bool plain, const std::string& batch = "") {
  std::string source = R"(
local M = { state_dim = 1, obs_dim = 1, actions = { "a" }, discount = 0.9 }
function M.initial_state(rng) return 1 end
function M.step(s, a, rng) return s[1] + 1, 0, 0, false end
)";
  source += "function M." + density + "(s, a, o) return " + (plain ? "math.exp(-s[1])" : "-s[1]") +
            " end\n";
  if (!batch.empty())
    source += "function M." + batch +
              "(states, a, o, out) for i = 1, #states do out[i] = -states[i][1] end end\n";
  return source + "return M\n";
}

}  // namespace

TEST(LuaNames, TheExamplesUseTheModelInterfaceNames) {
  for (const char* file : {"light_dark_1d.lua", "light_dark_2d.lua"}) {
    const std::string text = read_text(example(file));
    EXPECT_NE(text.find("function model.obs_log_density("), std::string::npos) << file;
    EXPECT_NE(text.find("function model.obs_log_density_batch("), std::string::npos) << file;
    EXPECT_EQ(text.find("likelihood"), std::string::npos) << file;
  }
}

TEST(LuaNames, NewAndDeprecatedNamesGiveTheSameDensities) {
  const double o = 0.0;
  const double states[3] = {0.5, 1.0, 2.0};
  for (const bool plain : {false, true}) {
    SCOPED_TRACE(plain ? "plain density" : "log-density");
    const std::string name = plain ? "obs_density" : "obs_log_density";
    const std::string old_name = plain ? "obs_likelihood" : "obs_log_likelihood";
    for (const std::string& batch : {std::string(), std::string("obs_log_density_batch"),
                                     std::string("obs_log_likelihood_batch")}) {
      SCOPED_TRACE("batch '" + batch + "'");
      const auto current =
          load_lua_model(text_spec(names_script(name, plain, batch)))->create_lua();
      const auto deprecated =
          load_lua_model(text_spec(names_script(old_name, plain, batch)))->create_lua();
      EXPECT_EQ(current->has_batch_density(), !batch.empty());
      EXPECT_EQ(deprecated->has_batch_density(), !batch.empty());
      double out_current[3], out_deprecated[3];
      current->obs_log_density_batch(states, 0, {&o, 1}, out_current);
      deprecated->obs_log_density_batch(states, 0, {&o, 1}, out_deprecated);
      for (int i = 0; i < 3; ++i) {
        const double single = current->obs_log_density({&states[i], 1}, 0, {&o, 1});
        EXPECT_EQ(single, plain ? std::log(std::exp(-states[i])) : -states[i]);
        EXPECT_EQ(deprecated->obs_log_density({&states[i], 1}, 0, {&o, 1}), single);
        EXPECT_EQ(out_current[i], out_deprecated[i]);
      }
      const bool old_batch = batch == "obs_log_likelihood_batch";
      EXPECT_EQ(current->deprecation_notes().size(), old_batch ? 1u : 0u);
      EXPECT_EQ(deprecated->deprecation_notes().size(), old_batch ? 2u : 1u);
      EXPECT_EQ(deprecated->deprecation_notes().front(),
                "'" + old_name + "' is a deprecated name; call it '" + name + "'");
    }
  }
}

// The example written with the old names runs the same episodes, draw for
// draw, and `check` says which names are deprecated.
TEST(LuaNames, DeprecatedNamesRunIdentically) {
  const std::string source = read_text(example("light_dark_1d.lua"));
  const std::string old_source = replace_all(source, "obs_log_density", "obs_log_likelihood");
  ASSERT_NE(old_source.find("function model.obs_log_likelihood_batch("), std::string::npos);
  ModelSpec current = file_spec(example("light_dark_1d.lua"));
  ModelSpec deprecated = current;
  deprecated.script_source = old_source;
  const auto a = load_lua_model(current)->create_lua();
  const auto b = load_lua_model(deprecated)->create_lua();
  for (std::uint64_t run = 0; run < 2; ++run) {
    const RunSeeds seeds = RunSeeds::of(run);
    LookaheadPlanner planner_a(*a, seeds.planner), planner_b(*b, seeds.planner);
    const RunResult ra = simulate_run(*a, planner_a, small_runs(), run);
    const RunResult rb = simulate_run(*b, planner_b, small_runs(), run);
    ASSERT_NE(ra.terminal_reason, "error") << ra.error;
    expect_same_runs(ra, rb);
  }
  const Registry registry;
  auto planner_a = registry.make_planner("labecop", *a, {}, RunSeeds::of(3).planner);
  auto planner_b = registry.make_planner("labecop", *b, {}, RunSeeds::of(3).planner);
  SimOptions options = small_runs();
  options.max_steps = 10;
  expect_same_runs(simulate_run(*a, *planner_a, options, 3),
                   simulate_run(*b, *planner_b, options, 3));

  std::string all;
  for (const auto& line : smoke_check(deprecated)) all += line + "\n";
  for (const char* expected :
       {"optional functions: heuristic is_terminal obs_log_density_batch",
        "deprecated: 'obs_log_likelihood' is a deprecated name; call it 'obs_log_density'\n",
        "deprecated: 'obs_log_likelihood_batch' is a deprecated name; call it "
        "'obs_log_density_batch'\n"})
    EXPECT_NE(all.find(expected), std::string::npos) << expected << "\nin:\n" << all;
}

// Errors name the function as the script spells it.
TEST(LuaNames, MessagesUseTheScriptsSpelling) {
  for (const char* name : {"obs_log_density", "obs_log_likelihood"}) {
    const auto model =
        load_lua_model(text_spec(replace_all(names_script(name, false), "-s[1]", "0/0")))->create();
    const double s = 0, o = 0;
    try {
      model->obs_log_density({&s, 1}, 0, {&o, 1});
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::model);
      EXPECT_NE(std::string(e.what()).find("model function '" + std::string(name) +
                                           "' (defined at names.lua:5): returned NaN"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(LuaNames, BothSpellingsOfOneFunctionAreAnError) {
  const struct {
    const char* name;
    const char* deprecated;
    bool plain;
  } pairs[] = {{"obs_log_density", "obs_log_likelihood", false},
               {"obs_density", "obs_likelihood", true}};
  for (const auto& pair : pairs) {
    std::string source = names_script(pair.name, pair.plain);
    source.insert(source.rfind("return M"),
                  "function M." + std::string(pair.deprecated) + "(s, a, o) return 0 end\n");
    const auto err = load_error_of(source);
    ASSERT_TRUE(err.has_value()) << pair.name;
    EXPECT_EQ(err->code(), ErrorCode::script);
    EXPECT_NE(std::string(err->what())
                  .find("the model table defines both '" + std::string(pair.name) + "' and '" +
                        pair.deprecated + "', its deprecated name; keep '" + pair.name + "'"),
              std::string::npos)
        << err->what();
  }
  std::string both_batches = names_script("obs_log_density", false, "obs_log_density_batch");
  both_batches.insert(both_batches.rfind("return M"),
                      "function M.obs_log_likelihood_batch(states, a, o, out) end\n");
  const auto err = load_error_of(both_batches);
  ASSERT_TRUE(err.has_value());
  EXPECT_NE(std::string(err->what())
                .find("defines both 'obs_log_density_batch' and 'obs_log_likelihood_batch'"),
            std::string::npos)
      << err->what();
  // A log-density and a plain density, whatever their spelling, are still one too many.
  std::string mixed = names_script("obs_log_likelihood", false);
  mixed.insert(mixed.rfind("return M"), "function M.obs_density(s, a, o) return 1 end\n");
  const auto mixed_err = load_error_of(mixed);
  ASSERT_TRUE(mixed_err.has_value());
  EXPECT_NE(std::string(mixed_err->what())
                .find("define one of 'obs_log_likelihood' and 'obs_density', not both"),
            std::string::npos)
      << mixed_err->what();
}
