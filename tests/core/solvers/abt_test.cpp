// ABT's own behaviour: its backups freeze samples of the estimator's value.
// What it shares with POMCP is checked on both in pomcp_abt_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "labecop/error.hpp"
#include "labecop/planner.hpp"
#include "tree_solver_testing.hpp"

using namespace labecop;
using namespace tree_testing;

// Frozen Bellman samples (docs/solvers.md §ABT.3) on the two-stage problem with c = 0: the root
// tries both actions (action 0's first sample is 0: a new node, heuristic 0),
// then always takes action 0; the second stage tries its actions in a random
// order (rewards 1 and 0) and then keeps action 0. Each root sample is
// 0.5 * V(second stage) at that time. With the max estimator V is r_first,
// then 1 for good: action 0's samples sum to 0.5 r_first + 7 * 0.5 over 9.
// With the mean estimator V after m samples is r_first, then (m - 1) / m.
// (The visits and the ending action's value: TreeSolver.TwoStageRootKeepsTheActionThatGoesOn.)
TEST(Abt, BackupsFreezeSamplesOfTheEstimatorsValue) {
  const double q = plan_two_stage("abt", with_c(0.0), 5).root_q[0];
  EXPECT_TRUE(q == 3.5 / 9 || q == 4.0 / 9) << q;

  double mean_tail = 0.0;
  for (int k = 2; k <= 8; ++k) mean_tail += 0.5 * (k - 1) / k;
  bool seen[2] = {false, false};
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    Params p = with_c(0.0);
    p.set("estimator", std::string("mean"));
    const double qm = plan_two_stage("abt", p, seed).root_q[0];
    const bool first_was_best = std::abs(qm - (0.5 + mean_tail) / 9) < 1e-12;
    EXPECT_TRUE(first_was_best || std::abs(qm - mean_tail / 9) < 1e-12) << qm;
    seen[first_was_best] = true;
  }
  EXPECT_TRUE(seen[0] && seen[1]);  // both orders occur over 20 seeds
}

// min_action_visits (docs/solvers.md §ABT.3): 1 is the max estimator itself;
// with more visits than any action gets, every belief is valued by the mean
// of its samples, so the root's Q-values are exactly the mean estimator's.
TEST(Abt, MinActionVisitsMovesTheMaxEstimatorTowardsTheMean) {
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    Params one = with_c(0.0), all = with_c(0.0), mean = with_c(0.0);
    one.set("min_action_visits", std::int64_t{1});
    all.set("min_action_visits", std::int64_t{1000});
    mean.set("estimator", std::string("mean"));
    EXPECT_EQ(plan_two_stage("abt", one, seed).root_q,
              plan_two_stage("abt", with_c(0.0), seed).root_q);
    EXPECT_EQ(plan_two_stage("abt", all, seed).root_q, plan_two_stage("abt", mean, seed).root_q);
  }
  Params bad = with_c(0.0);
  bad.set("min_action_visits", std::int64_t{0});
  EXPECT_THROW(plan_two_stage("abt", bad, 1), Error);
}
