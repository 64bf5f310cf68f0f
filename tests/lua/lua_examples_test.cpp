// The shipped Lua examples: their TOML files name them correctly and run, and
// LightDark2D (a model only in Lua) has the densities and rewards it documents.
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "labecop/error.hpp"
#include "labecop/lua_model.hpp"
#include "labecop/registry.hpp"
#include "labecop/simulator.hpp"

using namespace labecop;

namespace {

std::string example(const std::string& name) {
  return std::string(LABECOP_SOURCE_DIR) + "/lua/examples/" + name;
}

// The [model] section of an experiment file as a ModelSpec: the script
// relative to the file, [model.params] and the loader's options. Every other
// key of [model] is refused, as the experiment loader does.
ModelSpec model_spec_of(const std::string& toml_path) {
  const toml::table file = toml::parse_file(toml_path);
  const toml::table& model = *file["model"].as_table();
  ModelSpec spec;
  const ParamTable options = lua_limit_params();
  for (const auto& [key, node] : model) {
    const std::string name(key.str());
    if (name == "script") {
      spec.script_path =
          (std::filesystem::path(toml_path).parent_path() / *node.value<std::string>()).string();
    } else if (name == "params") {
      for (const auto& [pkey, pnode] : *node.as_table()) {
        const std::string pname(pkey.str());
        if (auto i = pnode.value_exact<std::int64_t>())
          spec.params.set(pname, *i);
        else if (auto d = pnode.value_exact<double>())
          spec.params.set(pname, *d);
        else if (auto b = pnode.value_exact<bool>())
          spec.params.set(pname, *b);
        else if (auto s = pnode.value_exact<std::string>())
          spec.params.set(pname, *s);
        else
          ADD_FAILURE() << "unexpected parameter type of " << pname;
      }
    } else if (find_param(options, name) != nullptr) {
      spec.script_options.set(name, *node.value_exact<std::int64_t>());
    } else {
      ADD_FAILURE() << toml_path << ": unknown [model] key " << name;
    }
  }
  for (const char* section : {"planning", "experiment"})
    EXPECT_TRUE(file[section].is_table()) << toml_path << " lacks [" << section << "]";
  EXPECT_TRUE(file["solver"].is_array_of_tables()) << toml_path << " lacks [[solver]]";
  return spec;
}

class AlwaysFirst final : public Planner {
 public:
  explicit AlwaysFirst(int action) : action_(action) {}
  int plan(const ParticleBelief&, const Budget&, int) override { return action_; }
  const PlanStats& last_stats() const override { return stats_; }

 private:
  int action_;
  PlanStats stats_;
};

}  // namespace

class LuaExampleFile : public ::testing::TestWithParam<const char*> {};

TEST_P(LuaExampleFile, LoadsChecksAndRuns) {
  const ModelSpec spec = model_spec_of(example(GetParam()));
  EXPECT_TRUE(std::filesystem::exists(spec.script_path)) << spec.script_path;
  const auto lines = smoke_check(spec);
  EXPECT_GE(lines.size(), 8u);
  const auto model = load_lua_model(spec)->create();
  AlwaysFirst planner(0);  // keep moving: the run ends at max_steps
  SimOptions options;
  options.particles = 300;
  options.budget.episodes = 1;
  options.max_steps = 12;
  const RunResult r = simulate_run(*model, planner, options, 3);
  ASSERT_NE(r.terminal_reason, "error") << r.error;
  EXPECT_EQ(r.steps, 12);
  EXPECT_EQ(r.undiscounted_return, -12.0);
}

INSTANTIATE_TEST_SUITE_P(Shipped, LuaExampleFile,
                         ::testing::Values("light_dark_1d.toml", "light_dark_2d.toml"));

TEST(LuaLightDark2D, DensityIsANormalisedIsotropicGaussian) {
  const auto model = load_lua_model([] {
                       ModelSpec s;
                       s.script_path = example("light_dark_2d.lua");
                       return s;
                     }())
                         ->create();
  const double s[2] = {3.0, -1.0};  // σ = 0.05 + 0.5 * 2 = 1.05
  const double sd = 1.05, h = 0.05;
  double integral = 0.0;
  for (double ox = s[0] - 8; ox <= s[0] + 8; ox += h)
    for (double oy = s[1] - 8; oy <= s[1] + 8; oy += h) {
      const double o[2] = {ox, oy};
      integral += std::exp(model->obs_log_density(s, 0, o)) * h * h;
    }
  EXPECT_NEAR(integral, 1.0, 1e-4);
  const double o[2] = {3.5, -0.2};
  const double expected =
      -0.5 * (0.25 + 0.64) / (sd * sd) - 2 * std::log(sd) - std::log(2 * std::numbers::pi);
  EXPECT_NEAR(model->obs_log_density(s, 1, o), expected, 1e-12);
  EXPECT_EQ(model->obs_log_density(s, 4, o), 0.0);  // declare observes nothing
  EXPECT_FALSE(model->is_observation_informative(4));
  EXPECT_TRUE(model->is_observation_informative(0));

  // Batch = single, including the terminal state.
  const double states[6] = {3.0, -1.0, 5.0, 5.0, 11.0, 11.0};
  double out[3];
  model->obs_log_density_batch(states, 2, o, out);
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(out[i], model->obs_log_density(std::span<const double>(states + 2 * i, 2), 2, o));
  EXPECT_EQ(out[2], 0.0);
}

TEST(LuaLightDark2D, MovesRewardsAndDeclaring) {
  ModelSpec spec;
  spec.script_path = example("light_dark_2d.lua");
  spec.params.set("motion_std", 0.0);
  const auto model = load_lua_model(spec)->create();
  Rng rng(1);
  double s[2] = {0.2, 0.1}, sn[2], o[2];
  StepResult r = model->step(s, 4, rng, sn, o);  // declare inside the goal radius
  EXPECT_EQ(r.reward, 100.0);
  EXPECT_TRUE(r.terminal);
  EXPECT_TRUE(model->is_terminal(sn));
  const double far[2] = {1.0, 1.0};
  r = model->step(far, 4, rng, sn, o);
  EXPECT_EQ(r.reward, -100.0);
  r = model->step(far, 0, rng, sn, o);  // east, no motion noise
  EXPECT_EQ(sn[0], 2.0);
  EXPECT_EQ(sn[1], 1.0);
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_FALSE(r.terminal);
  const double edge[2] = {9.7, -9.9};
  model->step(edge, 0, rng, sn, o);
  EXPECT_EQ(sn[0], 10.0);  // clamped at the bound
  model->step(edge, 3, rng, sn, o);
  EXPECT_EQ(sn[1], -10.0);

  // Observations near the light are precise, far from it they are not.
  double spread_light = 0, spread_dark = 0;
  const double at_light[2] = {4.0, 0.0}, in_dark[2] = {-5.0, 0.0};  // σ after east: 0.05, 4.55
  for (int k = 0; k < 2000; ++k) {
    model->step(at_light, 0, rng, sn, o);
    spread_light += (o[0] - sn[0]) * (o[0] - sn[0]) / 2000;
    model->step(in_dark, 0, rng, sn, o);
    spread_dark += (o[0] - sn[0]) * (o[0] - sn[0]) / 2000;
  }
  EXPECT_NEAR(std::sqrt(spread_light), 0.05, 0.005);
  EXPECT_NEAR(std::sqrt(spread_dark), 4.55, 0.3);

  // The heuristic: 0 at ⊥, 100 at the goal, lower further away.
  const double goal[2] = {0.0, 0.0}, away[2] = {3.0, 2.0}, done[2] = {11.0, 11.0};
  EXPECT_EQ(model->find<LeafHeuristic>()->heuristic(goal, 0, 1), 100.0);
  EXPECT_EQ(model->find<LeafHeuristic>()->heuristic(done, 0, 1), 0.0);
  const double g5 = std::pow(0.95, 5);  // |3| + |2| - 0.5 -> 5 moves
  EXPECT_NEAR(model->find<LeafHeuristic>()->heuristic(away, 0, 1), -(1 - g5) / 0.05 + 100 * g5,
              1e-12);
}

// A model that exists only in Lua runs under every registered solver.
TEST(LuaLightDark2D, EverySolverPlansOnIt) {
  ModelSpec spec;
  spec.script_path = example("light_dark_2d.lua");
  const auto model = load_lua_model(spec)->create();
  const Registry registry;
  ASSERT_FALSE(registry.solvers().empty());
  for (const SolverInfo& solver : registry.solvers()) {
    SCOPED_TRACE(solver.name);
    SimOptions options;
    options.particles = 200;
    options.budget.episodes = 100;
    options.max_steps = 8;
    auto planner = registry.make_planner(solver.name, *model, {}, RunSeeds::of(5).planner);
    const RunResult r = simulate_run(*model, *planner, options, 5);
    ASSERT_NE(r.terminal_reason, "error") << r.error;
    EXPECT_GT(r.steps, 0);
    EXPECT_GT(r.mean_episodes, 0.0);
  }
}
