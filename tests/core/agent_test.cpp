// The Agent that the simulator and the C ABI's lbc_planner share.
#include "labecop/agent.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "light_dark_1d/light_dark_1d.hpp"

using namespace labecop;

namespace {

// Always declares (the action that ends a LightDark1D episode) and counts
// the calls the agent makes.
class CountingPlanner final : public Planner {
 public:
  int plan(const ParticleBelief&, const Budget&, int steps_left) override {
    last_steps_left = steps_left;
    stats_.action = LightDark1D::kDeclare;
    return stats_.action;
  }
  void update(int, std::span<const double>, const ParticleBelief&) override { ++observed; }
  void reset() override { ++resets; }
  const PlanStats& last_stats() const override { return stats_; }

  int observed = 0, resets = 0, last_steps_left = 0;

 private:
  PlanStats stats_;
};

}  // namespace

TEST(Agent, ResetDrawsTheInitialBeliefAndResetsThePlanner) {
  LightDark1D model;
  CountingPlanner planner;
  Agent agent(model, planner, 7);
  EXPECT_FALSE(agent.has_belief());
  agent.reset(50);
  EXPECT_TRUE(agent.has_belief());
  EXPECT_EQ(agent.belief().size(), 50u);
  EXPECT_EQ(planner.resets, 1);
  EXPECT_FALSE(agent.has_planned());
  EXPECT_EQ(agent.plan(Budget{0.0, 1}), LightDark1D::kDeclare);
  EXPECT_TRUE(agent.has_planned());
  EXPECT_EQ(planner.last_steps_left, model.max_steps());  // counted from the horizon
}

TEST(Agent, UpdateFiltersThenObservesAndCountsTheStep) {
  LightDark1D model;
  CountingPlanner planner;
  Agent agent(model, planner, 7, /*horizon=*/10);
  agent.reset(20);
  const std::vector<double> o = {0.0};
  agent.update(0, o);
  EXPECT_EQ(planner.observed, 1);
  EXPECT_EQ(agent.steps(), 1);
  agent.plan(Budget{0.0, 1});
  EXPECT_EQ(planner.last_steps_left, 9);
  agent.plan(Budget{0.0, 1}, 3);  // given explicitly
  EXPECT_EQ(planner.last_steps_left, 3);
}

// The simulator's behaviour, now the agent's: after a terminal step the
// episode is over, so the belief and the planner are left as they were.
TEST(Agent, ATerminalStepUpdatesNeitherBeliefNorPlanner) {
  LightDark1D model;
  CountingPlanner planner;
  Agent agent(model, planner, 7);
  agent.reset(20);
  const std::vector<double> before(agent.belief().states().begin(), agent.belief().states().end());
  const std::vector<double> o = {0.0};
  const SirReport& report = agent.update(LightDark1D::kDeclare, o, /*terminal=*/true);
  EXPECT_EQ(report.proposals, 0u);
  EXPECT_EQ(planner.observed, 0);
  EXPECT_EQ(agent.steps(), 1);
  EXPECT_EQ(std::vector<double>(agent.belief().states().begin(), agent.belief().states().end()),
            before);
}

TEST(Agent, SetBeliefKeepsThePlannerAndTheStepCount) {
  LightDark1D model;
  CountingPlanner planner;
  Agent agent(model, planner, 7);
  ParticleBelief b(1);
  const double s = 1.5;
  b.push_back({&s, 1});
  agent.set_belief(b);
  EXPECT_TRUE(agent.has_belief());
  EXPECT_EQ(planner.resets, 0);
  EXPECT_EQ(agent.belief().size(), 1u);
  const std::vector<double> o = {1.5};
  agent.update(0, o);  // a filter was made for the one particle
  EXPECT_EQ(agent.belief().size(), 1u);
}

// A new run on a new model and planner: the agent plans, filters and answers
// with them from then on, and the old planner is not touched again.
TEST(Agent, ResetOnAFreshModelAndPlannerReplacesBoth) {
  LightDark1D first_model;
  CountingPlanner first;
  Agent agent(first_model, first, 7);
  agent.reset(10);
  agent.plan(Budget{0.0, 1});
  const std::vector<double> o = {0.0};
  agent.update(0, o);

  auto fresh_model = std::make_unique<LightDark1D>();
  auto fresh = std::make_unique<CountingPlanner>();
  const Model* fresh_model_address = fresh_model.get();
  const CountingPlanner* fresh_planner = fresh.get();
  agent.reset(30, std::move(fresh_model), std::move(fresh));
  EXPECT_EQ(&agent.model(), fresh_model_address);
  EXPECT_EQ(&agent.planner(), fresh_planner);
  EXPECT_EQ(agent.belief().size(), 30u);
  EXPECT_EQ(agent.steps(), 0);
  EXPECT_FALSE(agent.has_planned());
  EXPECT_EQ(fresh_planner->resets, 1);
  agent.plan(Budget{0.0, 1});
  agent.update(0, o);
  EXPECT_EQ(fresh_planner->observed, 1);
  EXPECT_EQ(first.resets, 1);
  EXPECT_EQ(first.observed, 1);
}
