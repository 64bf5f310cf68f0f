// POMCP's own behaviour: values are mean returns, and without tree reuse (its
// default) every plan() builds a new tree. What it shares with ABT is checked
// on both in pomcp_abt_test.cpp.
#include <gtest/gtest.h>

#include <vector>

#include "labecop/planner.hpp"
#include "tree_solver_testing.hpp"

using namespace labecop;
using namespace tree_testing;

// POMCP's value is the running mean of returns: after the root's two forced
// tries, action 0 leads to the second stage, which tries both of its actions
// (rewards 1 and 0, in either order) and then keeps the better one with c = 0.
// Returns of action 0 over 10 episodes: 0 (its first, a new node), 0.5 * 1,
// 0.5 * 0, then 6 times 0.5: a mean of 3.5 / 9 whatever the order.
// (The visits and the ending action's value: TreeSolver.TwoStageRootKeepsTheActionThatGoesOn.)
TEST(Pomcp, ValuesAreMeanReturns) {
  EXPECT_DOUBLE_EQ(plan_two_stage("pomcp", with_c(0.0), 5).root_q[0], 3.5 / 9);
}

// reuse_tree is off by default: planning again on the same planner starts
// from an empty tree, so the counts and values are those of a fresh planner.
TEST(Pomcp, WithoutReuseEveryPlanStartsANewTree) {
  const std::vector<double> rewards = {1.0, 0.6, 0.0};
  Bandit bandit(rewards);
  auto planner = make_planner("pomcp", bandit, with_c(1.0), 1);
  planner->plan(point_belief(0.0), {0.0, 3}, 1);
  planner->plan(point_belief(0.0), {0.0, 60}, 1);
  EXPECT_EQ(planner->last_stats().root_weight, ucb1_reference_counts(rewards, 1.0, 60));
  EXPECT_EQ(planner->last_stats().episodes, 60);

  Chain chain;
  Params p;
  p.set("max_depth", std::int64_t{2});
  auto chain_planner = make_planner("pomcp", chain, p, 3);
  chain_planner->plan(point_belief(0.0), {0.0, 3}, 10);
  chain_planner->plan(point_belief(0.0), {0.0, 3}, 2);
  EXPECT_DOUBLE_EQ(chain_planner->last_stats().root_q[0], (3.5 + 1.5 + 1.5) / 3);
}
