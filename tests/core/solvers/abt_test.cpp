// ABT's own behaviour: its backups freeze samples of the estimator's value.
// What it shares with POMCP is checked on both in pomcp_abt_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "labecop/planner.hpp"
#include "tree_solver_testing.hpp"

using namespace labecop;
using namespace tree_testing;

// Frozen Bellman samples (§5.3) on the two-stage problem with c = 0: the root
// tries both actions (action 0's first sample is 0: a new node, heuristic 0),
// then always takes action 0; the second stage tries its actions in a random
// order (rewards 1 and 0) and then keeps action 0. Each root sample is
// 0.5 * V(second stage) at that time. With the max estimator V is r_first,
// then 1 for good: action 0's samples sum to 0.5 r_first + 7 * 0.5 over 9.
// With the mean estimator V after m samples is r_first, then (m - 1) / m.
TEST(Abt, BackupsFreezeSamplesOfTheEstimatorsValue) {
  TwoStage m;
  auto planner = make_planner("abt", m, with_c(0.0), 5);
  planner->plan(point_belief(0.0), {0.0, 10}, 10);
  const PlanStats& st = planner->last_stats();
  EXPECT_EQ(st.root_weight, (std::vector<double>{9, 1}));
  EXPECT_DOUBLE_EQ(st.root_q[1], -10.0);
  const double q = st.root_q[0];
  EXPECT_TRUE(q == 3.5 / 9 || q == 4.0 / 9) << q;

  double mean_tail = 0.0;
  for (int k = 2; k <= 8; ++k) mean_tail += 0.5 * (k - 1) / k;
  bool seen[2] = {false, false};
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    Params p = with_c(0.0);
    p.set("estimator", std::string("mean"));
    auto mean = make_planner("abt", m, p, seed);
    mean->plan(point_belief(0.0), {0.0, 10}, 10);
    const double qm = mean->last_stats().root_q[0];
    const bool first_was_best = std::abs(qm - (0.5 + mean_tail) / 9) < 1e-12;
    EXPECT_TRUE(first_was_best || std::abs(qm - mean_tail / 9) < 1e-12) << qm;
    seen[first_was_best] = true;
  }
  EXPECT_TRUE(seen[0] && seen[1]);  // both orders occur over 20 seeds
}
