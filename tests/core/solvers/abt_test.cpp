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

std::unique_ptr<Planner> abt(const Model& m, Params p, std::uint64_t seed) {
  return make_planner("abt", m, p, seed);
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

TEST(Abt, IsRegisteredWithItsParameters) {
  const SolverInfo* info = nullptr;
  for (const auto& s : builtin_solvers())
    if (s.name == "abt") info = &s;
  ASSERT_NE(info, nullptr);
  for (const char* name : {"c", "max_depth", "estimator", "reuse_tree", "discretisation.kind",
                           "discretisation.width", "discretisation.threshold"})
    EXPECT_NE(find_param(info->params, name), nullptr) << name;
}

// A deterministic bandit with one step left: the untried queue gives every
// action one visit, then UCB1 over the visited actions decides; each frozen
// sample is the action's reward.
TEST(Abt, RootVisitsFollowTheUntriedQueueThenUcb1) {
  const std::vector<double> rewards = {1.0, 0.6, 0.0};
  Bandit m(rewards);
  auto planner = abt(m, with_c(1.0), 1);
  planner->plan(point_belief(0.0), {0.0, 3}, 1);
  EXPECT_EQ(planner->last_stats().root_weight, (std::vector<double>{1, 1, 1}));
  auto fresh = abt(m, with_c(1.0), 1);
  fresh->plan(point_belief(0.0), {0.0, 60}, 1);
  const PlanStats& st = fresh->last_stats();
  EXPECT_EQ(st.root_weight, ucb1_reference_counts(rewards, 1.0, 60));
  for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(st.root_q[a], rewards[a]);
  EXPECT_EQ(st.action, 0);
  EXPECT_EQ(st.episodes, 60);
  EXPECT_EQ(st.max_depth_reached, 2);
}

// The untried queue is shuffled per node: the first action varies with the seed.
TEST(Abt, UntriedActionsComeInRandomOrder) {
  Bandit m({0.0, 0.0, 0.0});
  std::vector<int> first(3, 0);
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    auto planner = abt(m, with_c(1.0), seed);
    planner->plan(point_belief(0.0), {0.0, 1}, 1);
    const auto& w = planner->last_stats().root_weight;
    for (int a = 0; a < 3; ++a) first[a] += w[a] == 1.0;
  }
  for (int a = 0; a < 3; ++a) EXPECT_GE(first[a], 10) << a;  // ~20 each expected
}

// Judgement-call decision 1 on a chain (reward 1, heuristic 5, discount 0.5),
// max_depth 2: episode 1 stops after the untried action (1 + 0.5 * 5 = 3.5);
// episodes 2 and 3 reach depth 3, with the heuristic there when the run goes
// on (1 + 0.5 * (1 + 0.5 * 5) = 2.75) and 0 when it ends (1 + 0.5 * 1 = 1.5).
TEST(Abt, DepthCapLeafIsHeuristicOrZero) {
  Chain m;
  Params p;
  p.set("max_depth", std::int64_t{2});
  auto planner = abt(m, p, 3);
  planner->plan(point_belief(0.0), {0.0, 3}, 10);
  EXPECT_DOUBLE_EQ(planner->last_stats().root_q[0], (3.5 + 2.75 + 2.75) / 3);
  EXPECT_EQ(planner->last_stats().max_depth_reached, 3);
  auto run_end = abt(m, p, 3);
  run_end->plan(point_belief(0.0), {0.0, 3}, 2);
  EXPECT_DOUBLE_EQ(run_end->last_stats().root_q[0], (3.5 + 1.5 + 1.5) / 3);
}

// Frozen Bellman samples (§5.3) on the two-stage problem with c = 0: the root
// tries both actions (action 0's first sample is 0: a new node, heuristic 0),
// then always takes action 0; the second stage tries its actions in a random
// order (rewards 1 and 0) and then keeps action 0. Each root sample is
// 0.5 * V(second stage) at that time. With the max estimator V is r_first,
// then 1 for good: action 0's samples sum to 0.5 r_first + 7 * 0.5 over 9.
// With the mean estimator V after m samples is r_first, then (m - 1) / m.
TEST(Abt, BackupsFreezeSamplesOfTheEstimatorsValue) {
  TwoStage m;
  auto planner = abt(m, with_c(0.0), 5);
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
    auto mean = abt(m, p, seed);
    mean->plan(point_belief(0.0), {0.0, 10}, 10);
    const double qm = mean->last_stats().root_q[0];
    const bool first_was_best = std::abs(qm - (0.5 + mean_tail) / 9) < 1e-12;
    EXPECT_TRUE(first_was_best || std::abs(qm - mean_tail / 9) < 1e-12) << qm;
    seen[first_was_best] = true;
  }
  EXPECT_TRUE(seen[0] && seen[1]);  // both orders occur over 20 seeds
}

TEST(Abt, TerminalBeliefFallsBackToARandomActionWithAFlag) {
  TwoStage m;
  auto planner = abt(m, with_c(1.0), 5);
  planner->plan(point_belief(9.0), {0.0, 20}, 10);
  const PlanStats& st = planner->last_stats();
  EXPECT_TRUE(st.fallback_action);
  EXPECT_EQ(st.episodes, 20);
  EXPECT_EQ(st.terminal_samples, 20);
  EXPECT_TRUE(std::isnan(st.root_q[0]) && std::isnan(st.root_q[1]));
}

// Tiger, H = 5, uniform belief: Q*(listen) - Q*(open) = 46.1 (tiger_oracle);
// the 44-point gap of the immediate rewards keeps the order despite rollouts.
TEST(Abt, TigerPrefersListeningAtTheUniformBelief) {
  Tiger m({5, 0.95});
  auto planner = abt(m, with_c(300.0), 11);
  EXPECT_EQ(planner->plan(tiger_belief(m, 0, 1), {0.0, 5000}, 5), Tiger::kListen);
  const PlanStats& st = planner->last_stats();
  EXPECT_GT(st.root_q[0], st.root_q[1] + 10.0);
  EXPECT_GT(st.root_q[0], st.root_q[2] + 10.0);
  auto last = abt(m, with_c(300.0), 11);
  last->plan(tiger_belief(m, 0, 1), {0.0, 5000}, 1);  // one step left: leaf 0
  EXPECT_DOUBLE_EQ(last->last_stats().root_q[0], -1.0);
  EXPECT_NEAR(last->last_stats().root_q[1], -45.0, 8.0);
}

// Where the oracle's best action wins by at least 5, ABT picks it from a fresh
// tree: listen while |k| <= 1, the door away from the tiger when confident.
// (At 5000 episodes ABT still listens at k = 4, n = 4 for some seeds: its
// rollout-based values favour postponing the reset; 20000 settle it.)
TEST(Abt, TigerDecisionsMatchTheOracleWhereTheGapIsLarge) {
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
      auto planner = abt(m, with_c(300.0), 1000 + static_cast<std::uint64_t>(checked));
      EXPECT_EQ(planner->plan(b, {0.0, 20000}, n), best) << "k " << k << " n " << n;
      ++checked;
      opens += best != Tiger::kListen;
    }
  }
  EXPECT_EQ(checked, 25);  // 15 listens (|k| <= 1), 10 openings (|k| >= 2)
  EXPECT_EQ(opens, 10);
}

// 30 runs of H = 5 with the tree reused between steps: never an opening while
// |k| <= 1, never the tiger's door.
TEST(Abt, TigerRunsListenUntilConfidentThenOpenTheRightDoor) {
  Tiger m({5, 0.95});
  int opens = 0, early = 0, wrong = 0;
  std::vector<double> returns;
  for (int run = 0; run < 30; ++run) {
    auto planner = abt(m, with_c(300.0), RunSeeds::of(run).planner);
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
  const RunSummary s = summarise(returns, 0);
  EXPECT_GT(s.mean, -4.52);  // listening 5 times; the optimum is 2.76
}

TEST(Abt, SameSeedAndBudgetGiveIdenticalRuns) {
  Tiger tiger({5, 0.95});
  LightDark1D light_dark;
  Params p = with_c(100.0);
  for (const Model* m :
       {static_cast<const Model*>(&tiger), static_cast<const Model*>(&light_dark)}) {
    SimOptions o;
    o.budget.episodes = 2000;
    o.record_trace = true;
    o.max_steps = 15;
    RunResult runs[2];
    for (auto& r : runs) {
      auto planner = abt(*m, p, 77);
      r = simulate_run(*m, *planner, o, 5);
    }
    expect_identical_runs(runs[0], runs[1]);
  }
}

// observe() moves the root to the child of (action, discretised observation)
// and keeps its statistics; an observation no search produced starts afresh.
TEST(Abt, ObserveReusesTheMatchedSubtree) {
  Tiger m({10, 0.95});
  const ParticleBelief b0 = tiger_belief(m, 0, 1), b1 = tiger_belief(m, 1, 1);
  for (double o : {Tiger::kHearLeft, 7.0}) {
    auto planner = abt(m, with_c(300.0), 9);
    planner->plan(b0, {0.0, 3000}, 10);
    planner->observe(Tiger::kListen, std::span<const double>(&o, 1), b1);
    planner->plan(b1, {0.0, 1000}, 9);
    double visits = 0;
    for (double w : planner->last_stats().root_weight) visits += w;
    if (o == Tiger::kHearLeft) {
      EXPECT_GT(visits, 1000 + 100);  // ~1/2 of the old listen visits
      EXPECT_LT(visits, 1000 + 3000);
    } else {
      EXPECT_EQ(visits, 1000);
    }
  }
}

// reuse_tree = false rebuilds the tree at every step: after a matched
// observation the root holds only the new step's searches.
TEST(Abt, WithoutReuseEveryStepStartsAfresh) {
  Tiger m({10, 0.95});
  const ParticleBelief b0 = tiger_belief(m, 0, 1), b1 = tiger_belief(m, 1, 1);
  Params p = with_c(300.0);
  p.set("reuse_tree", false);
  auto planner = abt(m, p, 9);
  planner->plan(b0, {0.0, 3000}, 10);
  const double o = Tiger::kHearLeft;
  planner->observe(Tiger::kListen, std::span<const double>(&o, 1), b1);
  planner->plan(b1, {0.0, 1000}, 9);
  double visits = 0;
  for (double w : planner->last_stats().root_weight) visits += w;
  EXPECT_EQ(visits, 1000);
}

// Best open-loop policy of LightDark1D: 35.595 (exhaustive search, see
// tree_solver_testing.hpp). ABT with 1-wide grid cells and c = 100 must beat
// it by more than 5 beyond the 95% confidence half-width over 40 runs.
TEST(Abt, LightDarkBeatsTheBestOpenLoopPolicy) {
  const double open_loop = light_dark_best_open_loop();
  LightDark1D m;
  Params p = with_c(100.0);
  p.set("discretisation.width", 1.0);
  std::vector<double> returns;
  double steps = 0;
  for (int run = 0; run < 40; ++run) {
    auto planner = abt(m, p, RunSeeds::of(run).planner);
    SimOptions o;
    o.budget.episodes = 20000;
    const RunResult r = simulate_run(m, *planner, o, static_cast<std::uint64_t>(run));
    ASSERT_NE(r.terminal_reason, "error") << r.error;
    returns.push_back(r.discounted_return);
    steps += r.steps;
  }
  const RunSummary s = summarise(returns, steps);
  std::printf("ABT LightDark1D: %.2f +- %.2f over %d runs, %.1f steps\n", s.mean, s.ci95, s.runs,
              s.mean_steps);
  EXPECT_GT(s.mean - s.ci95, open_loop + 5.0);
}
