#include <gtest/gtest.h>

#include <cmath>

#include "labecop/belief.hpp"
#include "labecop/planner.hpp"
#include "labecop/simulator.hpp"
#include "light_dark_1d/light_dark_1d.hpp"
#include "tiger/tiger.hpp"
#include "tiger_oracle.hpp"
#include "tree_solver_testing.hpp"

using namespace labecop;
using namespace tree_testing;

namespace {

std::unique_ptr<Planner> pomcp(const Model& m, Params p, std::uint64_t seed) {
  return make_planner("pomcp", m, p, seed);
}

Params with_c(double c) {
  Params p;
  p.set("c", c);
  return p;
}

// The SIR belief after |k| listens that all heard the same side (k > 0: left).
ParticleBelief tiger_belief(const Tiger& m, int k, std::uint64_t seed) {
  SirFilter filter(m, {});
  Rng rng(seed);
  ParticleBelief b = filter.initial_belief(rng);
  const double o = k > 0 ? Tiger::kHearLeft : Tiger::kHearRight;
  for (int i = 0; i < std::abs(k); ++i)
    filter.update(b, Tiger::kListen, std::span<const double>(&o, 1), false, rng);
  return b;
}

}  // namespace

TEST(Pomcp, IsRegisteredWithItsParameters) {
  const SolverInfo* info = nullptr;
  for (const auto& s : builtin_solvers())
    if (s.name == "pomcp") info = &s;
  ASSERT_NE(info, nullptr);
  for (const char* name : {"c", "max_depth", "reuse_tree", "discretisation.kind",
                           "discretisation.width", "discretisation.threshold"})
    EXPECT_NE(find_param(info->params, name), nullptr) << name;
}

// A deterministic bandit with one step left: every value is the action's reward
// and the visits follow UCB1 exactly, unvisited actions first.
TEST(Pomcp, RootVisitsFollowUcb1) {
  const std::vector<double> rewards = {1.0, 0.6, 0.0};
  Bandit m(rewards);
  auto planner = pomcp(m, with_c(1.0), 1);
  planner->plan(point_belief(0.0), {0.0, 3}, 1);
  EXPECT_EQ(planner->last_stats().root_weight, (std::vector<double>{1, 1, 1}));
  planner->plan(point_belief(0.0), {0.0, 60}, 1);
  const PlanStats& st = planner->last_stats();
  EXPECT_EQ(st.root_weight, ucb1_reference_counts(rewards, 1.0, 60));
  for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(st.root_q[a], rewards[a]);
  EXPECT_EQ(st.action, 0);
  EXPECT_EQ(st.episodes, 60);
  EXPECT_EQ(st.max_depth_reached, 2);
  EXPECT_FALSE(st.fallback_action);
}

// Unvisited actions are tied at +inf; the tie is broken at random, so the
// first action tried varies with the seed.
TEST(Pomcp, UnvisitedTiesAreBrokenAtRandom) {
  Bandit m({0.0, 0.0, 0.0});
  std::vector<int> first(3, 0);
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    auto planner = pomcp(m, with_c(1.0), seed);
    planner->plan(point_belief(0.0), {0.0, 1}, 1);
    const auto& w = planner->last_stats().root_weight;
    for (int a = 0; a < 3; ++a) first[a] += w[a] == 1.0;
  }
  for (int a = 0; a < 3; ++a) EXPECT_GE(first[a], 10) << a;  // ~20 each expected
}

// Judgement-call decision 1 on a chain (reward 1, heuristic 5, discount 0.5):
// episode 1 ends at a new node at depth 2 (1 + 0.5 * 5 = 3.5); episodes 2 and
// 3 reach depth 3 > max_depth = 2, where the leaf is the heuristic when the
// run goes on (1 + 0.5 * (1 + 0.5 * 5) = 2.75) and 0 when the run ends there
// (1 + 0.5 * 1 = 1.5).
TEST(Pomcp, DepthCapLeafIsHeuristicOrZero) {
  Chain m;
  Params p;
  p.set("max_depth", std::int64_t{2});
  auto planner = pomcp(m, p, 3);
  planner->plan(point_belief(0.0), {0.0, 3}, 10);  // cut by max_depth: heuristic
  EXPECT_DOUBLE_EQ(planner->last_stats().root_q[0], (3.5 + 2.75 + 2.75) / 3);
  EXPECT_EQ(planner->last_stats().max_depth_reached, 3);
  planner->plan(point_belief(0.0), {0.0, 3}, 2);  // cut by the run's end: 0
  EXPECT_DOUBLE_EQ(planner->last_stats().root_q[0], (3.5 + 1.5 + 1.5) / 3);
  p.set("max_depth", std::int64_t{50});
  auto deep = pomcp(m, p, 3);
  deep->plan(point_belief(0.0), {0.0, 3}, 2);  // D_max = min(50, 2)
  EXPECT_DOUBLE_EQ(deep->last_stats().root_q[0], (3.5 + 1.5 + 1.5) / 3);
}

// POMCP's value is the running mean of returns: after the root's two forced
// tries, action 0 leads to the second stage, which tries both of its actions
// (rewards 1 and 0, in either order) and then keeps the better one with c = 0.
// Returns of action 0 over 10 episodes: 0 (its first, a new node), 0.5 * 1,
// 0.5 * 0, then 6 times 0.5: a mean of 3.5 / 9 whatever the order.
TEST(Pomcp, ValuesAreMeanReturns) {
  TwoStage m;
  auto planner = pomcp(m, with_c(0.0), 5);
  planner->plan(point_belief(0.0), {0.0, 10}, 10);
  const PlanStats& st = planner->last_stats();
  EXPECT_EQ(st.root_weight, (std::vector<double>{9, 1}));
  EXPECT_DOUBLE_EQ(st.root_q[0], 3.5 / 9);
  EXPECT_DOUBLE_EQ(st.root_q[1], -10.0);
  EXPECT_EQ(st.action, 0);
}

TEST(Pomcp, NoBudgetOrTerminalBeliefFallsBackToARandomActionWithAFlag) {
  TwoStage m;
  auto planner = pomcp(m, with_c(1.0), 5);
  planner->plan(point_belief(9.0), {0.0, 20}, 10);  // every particle is terminal
  const PlanStats& st = planner->last_stats();
  EXPECT_TRUE(st.fallback_action);
  EXPECT_EQ(st.episodes, 20);
  EXPECT_EQ(st.terminal_samples, 20);
  EXPECT_TRUE(std::isnan(st.root_q[0]) && std::isnan(st.root_q[1]));
  planner->plan(point_belief(0.0), {0.0, 0}, 10);
  EXPECT_TRUE(planner->last_stats().fallback_action);
}

// Tiger, H = 5, uniform belief: Q*(listen) - Q*(open) = 2.76 - (-43.29) = 46.1
// (tiger_oracle). Random rollouts bias every estimate, but the 44-point gap of
// the immediate rewards (-1 against an expected -45) keeps the order.
TEST(Pomcp, TigerPrefersListeningAtTheUniformBelief) {
  Tiger m({5, 0.95});
  auto planner = pomcp(m, with_c(300.0), 11);
  EXPECT_EQ(planner->plan(tiger_belief(m, 0, 1), {0.0, 5000}, 5), Tiger::kListen);
  const PlanStats& st = planner->last_stats();
  EXPECT_GT(st.root_q[0], st.root_q[1] + 10.0);
  EXPECT_GT(st.root_q[0], st.root_q[2] + 10.0);
  // With one step left the leaf is 0: Q̂ is the expected immediate reward.
  planner->plan(tiger_belief(m, 0, 1), {0.0, 5000}, 1);
  EXPECT_DOUBLE_EQ(planner->last_stats().root_q[0], -1.0);
  EXPECT_NEAR(planner->last_stats().root_q[1], -45.0, 8.0);
}

// At each belief (net count k of left-minus-right hearings) and steps left n
// where the oracle's best action wins by at least 5, POMCP picks it: listen
// while |k| <= 1, the door away from the tiger once it is confident enough.
TEST(Pomcp, TigerDecisionsMatchTheOracleWhereTheGapIsLarge) {
  Tiger m({10, 0.95});
  tiger_oracle::Oracle oracle(0.95);
  int checked = 0, opens = 0;
  for (int k = -4; k <= 4; ++k) {
    const ParticleBelief b = tiger_belief(m, k, 100 + static_cast<std::uint64_t>(k + 4));
    for (int n = 1; n <= 5; ++n) {
      auto q = oracle.q(k, n);
      const int best = oracle.action(k, n);
      double second = -1e300;
      for (int a = 0; a < 3; ++a)
        if (a != best) second = std::max(second, q[a]);
      if (q[best] - second < 5.0) continue;
      auto planner = pomcp(m, with_c(300.0), 1000 + static_cast<std::uint64_t>(checked));
      EXPECT_EQ(planner->plan(b, {0.0, 5000}, n), best) << "k " << k << " n " << n;
      ++checked;
      opens += best != Tiger::kListen;
    }
  }
  EXPECT_EQ(checked, 25);  // 15 listens (|k| <= 1), 10 openings (|k| >= 2)
  EXPECT_EQ(opens, 10);
}

// 30 runs of H = 5: never an opening while |k| <= 1, never the tiger's door.
TEST(Pomcp, TigerRunsListenUntilConfidentThenOpenTheRightDoor) {
  Tiger m({5, 0.95});
  int opens = 0, early = 0, wrong = 0;
  std::vector<double> returns;
  for (int run = 0; run < 30; ++run) {
    auto planner = pomcp(m, with_c(300.0), RunSeeds::of(run).planner);
    SimOptions o;
    o.budget.episodes = 5000;
    o.record_trace = true;
    const RunResult r = simulate_run(m, *planner, o, static_cast<std::uint64_t>(run));
    ASSERT_EQ(r.terminal_reason, "max_steps") << r.error;
    returns.push_back(r.discounted_return);
    int k = 0;
    for (const auto& st : r.trace) {
      if (st.action == Tiger::kListen) {
        k += st.observation[0] == Tiger::kHearLeft ? 1 : -1;
        continue;
      }
      ++opens;
      if (std::abs(k) <= 1)
        ++early;
      else if ((k > 0) != (st.action == Tiger::kOpenRight))
        ++wrong;
      k = 0;
    }
  }
  EXPECT_EQ(early, 0);
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(opens, 15);
  // Listening 5 times is worth -4.52; the optimum is 2.76.
  const RunSummary s = summarise(returns, 0);
  EXPECT_GT(s.mean, -4.52);
}

TEST(Pomcp, SameSeedAndBudgetGiveIdenticalRuns) {
  Tiger tiger({5, 0.95});
  LightDark1D light_dark;
  Params p = with_c(100.0);
  p.set("discretisation.width", 0.05);
  for (const Model* m :
       {static_cast<const Model*>(&tiger), static_cast<const Model*>(&light_dark)}) {
    SimOptions o;
    o.budget.episodes = 2000;
    o.record_trace = true;
    o.max_steps = 15;
    RunResult runs[2];
    for (auto& r : runs) {
      auto planner = pomcp(*m, p, 77);
      r = simulate_run(*m, *planner, o, 5);
    }
    expect_identical_runs(runs[0], runs[1]);
  }
}

// reuse_tree keeps the subtree of (executed action, real observation): the new
// root starts with the visits the old search gave it.
TEST(Pomcp, ReuseTreeKeepsTheMatchedSubtree) {
  Tiger m({10, 0.95});
  const ParticleBelief b0 = tiger_belief(m, 0, 1), b1 = tiger_belief(m, 1, 1);
  const double heard_left = Tiger::kHearLeft;
  for (bool reuse : {false, true}) {
    Params p = with_c(300.0);
    p.set("reuse_tree", reuse);
    auto planner = pomcp(m, p, 9);
    planner->plan(b0, {0.0, 3000}, 10);
    planner->observe(Tiger::kListen, std::span<const double>(&heard_left, 1), b1);
    planner->plan(b1, {0.0, 1000}, 9);
    double visits = 0;
    for (double w : planner->last_stats().root_weight) visits += w;
    if (reuse) {
      EXPECT_GT(visits, 1000 + 100);  // ~1/2 of the old listen visits
      EXPECT_LT(visits, 1000 + 3000);
    } else {
      EXPECT_EQ(visits, 1000);
    }
  }
}

// Best open-loop policy of LightDark1D (push every particle into the clamp,
// come back to 0, declare: 15 moves): 35.595, by exhaustive search. POMCP
// with Sunberg's best observation bins (0.05, c = 100) must beat it by more
// than the 95% confidence half-width over 40 runs.
TEST(Pomcp, LightDarkBeatsTheBestOpenLoopPolicy) {
  const double open_loop = light_dark_best_open_loop();
  EXPECT_NEAR(open_loop, -(1 - std::pow(0.95, 15)) / 0.05 + 100 * std::pow(0.95, 15), 1e-9);
  LightDark1D m;
  Params p = with_c(100.0);
  p.set("discretisation.width", 0.05);
  std::vector<double> returns;
  double steps = 0;
  for (int run = 0; run < 40; ++run) {
    auto planner = pomcp(m, p, RunSeeds::of(run).planner);
    SimOptions o;
    o.budget.episodes = 40000;
    const RunResult r = simulate_run(m, *planner, o, static_cast<std::uint64_t>(run));
    ASSERT_NE(r.terminal_reason, "error") << r.error;
    returns.push_back(r.discounted_return);
    steps += r.steps;
  }
  const RunSummary s = summarise(returns, steps);
  RecordProperty("mean", std::to_string(s.mean));
  RecordProperty("ci95", std::to_string(s.ci95));
  std::printf("POMCP LightDark1D: %.2f +- %.2f over %d runs, %.1f steps\n", s.mean, s.ci95, s.runs,
              s.mean_steps);
  EXPECT_GT(s.mean - s.ci95, open_loop + 5.0);
}
