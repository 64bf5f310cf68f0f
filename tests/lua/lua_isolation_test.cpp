// Runs are isolated (docs/lua-models.md, "Instances"): every run of the
// experiment runner gets fresh model instances, one for the world and one for
// the planner, so a script that counts in a global gives the same runs at any
// thread count, each equal to that run made alone.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "labecop/config.hpp"
#include "labecop/experiment.hpp"
#include "labecop/lua_model.hpp"
#include "labecop/registry.hpp"
#include "labecop/scenarios.hpp"
#include "labecop/simulator.hpp"

using namespace labecop;

namespace {

const char* kCounting = R"(
[model]
script = "counting_global.lua"

[[solver]]
name = "pomcpow"

[planning]
time_s = 0
episodes = 40
particles = 30

[experiment]
runs = 6
seed = 5
)";

Registry lua_registry() {
  Registry registry;
  register_native_scenarios(registry);
  registry.set_script_loader(lua_script_loader());
  return registry;
}

// The experiment beside the script, so that its relative path resolves.
ExperimentPlan counting_plan(const Registry& registry, int threads) {
  const std::string path = std::string(LABECOP_SOURCE_DIR) + "/tests/lua/scripts/counting.toml";
  return load_experiment(
      registry,
      {path, kCounting, {parse_override("experiment.threads=" + std::to_string(threads))}});
}

// Run `run` of the plan's only solver by itself, as the runner makes it.
RunResult run_alone(const Registry& registry, const ExperimentPlan& plan, std::int64_t run) {
  const ExperimentConfig& c = plan.points.front();
  const SolverEntry& solver = c.solvers.front();
  const auto factory = registry.make_model(c.model);
  const std::uint64_t seed = derive_seed(c.experiment.seed, static_cast<std::uint64_t>(run));
  const auto world = factory->create();
  const auto agent_model = factory->create();
  const auto planner =
      registry.make_planner(solver.name, *agent_model, solver.params, RunSeeds::of(seed).planner);
  SimOptions sim;
  sim.budget = Budget{c.planning.time_s, c.planning.episodes};
  sim.particles = static_cast<std::size_t>(c.planning.particles);
  return simulate_run(*world, *agent_model, *planner, sim, seed);
}

}  // namespace

TEST(LuaIsolation, AGlobalCounterGivesTheSameRunsAtAnyThreadCount) {
  const Registry registry = lua_registry();
  const std::string trace =
      (std::filesystem::path(::testing::TempDir()) / "labecop_lua_isolation_trace.jsonl").string();
  RunOptions traced;
  traced.trace_path = trace;
  const ExperimentResult one = run_experiment(registry, counting_plan(registry, 1), traced);
  ASSERT_TRUE(one.ok()) << one.first_error;
  ASSERT_EQ(one.runs.size(), 6u);

  // Every run starts on a fresh world instance: its first count is 1.
  std::ifstream in(trace);
  int first_steps = 0;
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json v = nlohmann::json::parse(line);
    if (v.at("type") != "step" || v.at("t") != 0) continue;
    ++first_steps;
    EXPECT_EQ(v.at("state")[0].get<double>(), 1.0) << "run " << v.at("run");
  }
  EXPECT_EQ(first_steps, 6);
  std::filesystem::remove(trace);

  const ExperimentPlan plan = counting_plan(registry, 1);
  for (const int threads : {2, 4}) {
    const ExperimentResult many = run_experiment(registry, counting_plan(registry, threads), {});
    ASSERT_EQ(many.runs.size(), one.runs.size());
    EXPECT_EQ(many.threads, threads);
    for (std::size_t i = 0; i < one.runs.size(); ++i) {
      EXPECT_EQ(many.runs[i].run, one.runs[i].run);
      EXPECT_EQ(many.runs[i].result.undiscounted_return, one.runs[i].result.undiscounted_return)
          << threads << " threads, run " << i;
      EXPECT_EQ(many.runs[i].result.action_counts, one.runs[i].result.action_counts);
    }
  }
  for (const RunRecord& r : one.runs) {
    const RunResult alone = run_alone(registry, plan, r.run);
    EXPECT_EQ(alone.discounted_return, r.result.discounted_return) << "run " << r.run;
    EXPECT_EQ(alone.action_counts, r.result.action_counts) << "run " << r.run;
    EXPECT_EQ(alone.steps, 8);
  }
}
