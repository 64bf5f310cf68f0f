// Model::state_error and observation_error of the native scenarios (the C ABI
// asks them before a host's values reach a model, docs/c-api.md §Errors): every
// state and observation a scenario's own step produces must pass, on random
// walks to the end of each run, and values no step can produce must not.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "labecop/registry.hpp"
#include "labecop/rng.hpp"
#include "labecop/scenarios.hpp"

using namespace labecop;

namespace {

std::unique_ptr<Model> make(const std::string& scenario, Params params = {}) {
  Registry registry;
  register_native_scenarios(registry);
  ModelSpec spec;
  spec.scenario = scenario;
  spec.params = std::move(params);
  return registry.make_model(spec)->create();
}

// Random walks of `runs` runs; returns how many values the checks refused.
int refused_on_walks(const Model& m, int runs) {
  Rng rng(7);
  const auto dim = static_cast<std::size_t>(m.state_dim());
  std::vector<double> s(dim), next(dim), o(static_cast<std::size_t>(m.obs_dim()));
  int refused = 0;
  for (int run = 0; run < runs; ++run) {
    m.sample_initial_state(rng, s);
    refused += !m.state_error(s).empty();
    for (int t = 0; t < m.max_steps(); ++t) {
      const int a = static_cast<int>(rng.below(static_cast<std::uint64_t>(m.num_actions())));
      const StepResult r = m.step(s, a, rng, next, o);
      const std::string why = m.state_error(next) + m.observation_error(o);
      EXPECT_TRUE(why.empty()) << m.name() << " refused its own step's values: " << why;
      refused += !why.empty();
      if (r.terminal) break;
      s = next;
    }
  }
  return refused;
}

}  // namespace

TEST(StateChecks, EveryValueAScenarioProducesPasses) {
  for (const char* name : {"tiger", "tag", "rock_sample", "light_dark_1d", "passage"})
    EXPECT_EQ(refused_on_walks(*make(name), 200), 0) << name;
  Params backward;
  backward.set("backward_action", true);  // walks into the start-side wall too
  EXPECT_EQ(refused_on_walks(*make("passage", backward), 200), 0);
}

TEST(StateChecks, ValuesNoStepProducesAreRefused) {
  const auto tiger = make("tiger");
  EXPECT_NE(tiger->state_error(std::vector<double>{1e300}), "");
  EXPECT_NE(tiger->state_error(std::vector<double>{0.5}), "");
  EXPECT_NE(tiger->observation_error(std::vector<double>{0.5}), "");

  const auto tag = make("tag");
  EXPECT_EQ(tag->state_error(std::vector<double>{0, 28, 1}), "");
  EXPECT_EQ(tag->state_error(std::vector<double>{0, 29, 0}),
            "[1] = 29 is not a cell of the opponent (an integer in 0..28)");
  EXPECT_NE(tag->state_error(std::vector<double>{-1, 0, 0}), "");
  EXPECT_NE(tag->state_error(std::vector<double>{0, 0, 2}), "");
  EXPECT_EQ(tag->observation_error(std::vector<double>{29}), "");
  EXPECT_NE(tag->observation_error(std::vector<double>{30}), "");

  const auto rocks = make("rock_sample");
  EXPECT_EQ(rocks->state_error(std::vector<double>{6, 6, 255, 0}), "");
  EXPECT_NE(rocks->state_error(std::vector<double>{7, 0, 0, 0}), "");
  EXPECT_NE(rocks->state_error(std::vector<double>{0, 0, 256, 0}), "");
  EXPECT_NE(rocks->observation_error(std::vector<double>{3}), "");

  const auto ld = make("light_dark_1d");
  EXPECT_EQ(ld->state_error(std::vector<double>{-60}), "");
  EXPECT_EQ(ld->state_error(std::vector<double>{61}), "");  // the terminal state
  EXPECT_NE(ld->state_error(std::vector<double>{62}), "");
  EXPECT_NE(ld->state_error(std::vector<double>{0.5}), "");
}
