// What POMCP and ABT share, checked on both through GoogleTest typed tests:
// UCB1 at the root, the depth cap, the fallback action, tree reuse through
// update(), Tiger decisions and LightDark1D runs. What differs (POMCP's mean
// returns, ABT's frozen Bellman samples) is in pomcp_test.cpp and abt_test.cpp.
// TreeSolver holds the exact checks, TreeSolverRuns the statistical ones
// (ctest label "statistical", see tests/core/solvers/CMakeLists.txt).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "labecop/belief.hpp"
#include "labecop/planner.hpp"
#include "labecop/simulator.hpp"
#include "light_dark_1d/light_dark_1d.hpp"
#include "tiger/tiger.hpp"
#include "tiger_oracle.hpp"
#include "tree_solver_testing.hpp"

using namespace labecop;
using namespace tree_testing;

// The settings each solver is tested with, where they differ. (A named
// namespace, so that ctest names read TreeSolver.Name<solver::Pomcp>.)
namespace solver {

struct Pomcp {
  static constexpr const char* kSolver = "pomcp";
  static constexpr const char* kLabel = "POMCP";
  static std::vector<std::string> extra_params() { return {}; }
  static constexpr std::int64_t kTigerOracleEpisodes = 5000;
  // Sunberg's best observation bins for POMCP on LightDark1D.
  static constexpr double kLightDarkWidth = 0.05;
  static constexpr std::int64_t kLightDarkEpisodes = 40000;
};

struct Abt {
  static constexpr const char* kSolver = "abt";
  static constexpr const char* kLabel = "ABT";
  static std::vector<std::string> extra_params() { return {"estimator"}; }
  // At 5000 episodes ABT still listens at k = 4, n = 4 for some seeds: its
  // rollout-based values favour postponing the reset; 20000 settle it.
  static constexpr std::int64_t kTigerOracleEpisodes = 20000;
  static constexpr double kLightDarkWidth = 1.0;  // 1-wide grid cells
  static constexpr std::int64_t kLightDarkEpisodes = 20000;
};

}  // namespace solver

namespace {

template <class Solver>
std::unique_ptr<Planner> make(const Model& m, const Params& p, std::uint64_t seed) {
  return make_planner(Solver::kSolver, m, p, seed);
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

double root_visits(const Planner& planner) {
  double visits = 0;
  for (double w : planner.last_stats().root_weight) visits += w;
  return visits;
}

template <class Solver>
class TreeSolver : public ::testing::Test {};
template <class Solver>
class TreeSolverRuns : public ::testing::Test {};

using Solvers = ::testing::Types<solver::Pomcp, solver::Abt>;

}  // namespace

TYPED_TEST_SUITE(TreeSolver, Solvers);
TYPED_TEST_SUITE(TreeSolverRuns, Solvers);

TYPED_TEST(TreeSolver, IsRegisteredWithItsParameters) {
  const SolverInfo* info = nullptr;
  for (const auto& s : builtin_solvers())
    if (s.name == TypeParam::kSolver) info = &s;
  ASSERT_NE(info, nullptr);
  std::vector<std::string> names = {"c",
                                    "max_depth",
                                    "reuse_tree",
                                    "discretisation.kind",
                                    "discretisation.width",
                                    "discretisation.threshold"};
  for (const auto& extra : TypeParam::extra_params()) names.push_back(extra);
  for (const auto& name : names) EXPECT_NE(find_param(info->params, name), nullptr) << name;
}

// A deterministic bandit with one step left: every action gets one visit
// first (POMCP: unvisited actions score +inf; ABT: its untried queue), then
// UCB1 over the visited actions decides; every value is the action's reward.
TYPED_TEST(TreeSolver, RootVisitsFollowUcb1) {
  const std::vector<double> rewards = {1.0, 0.6, 0.0};
  Bandit m(rewards);
  auto planner = make<TypeParam>(m, with_c(1.0), 1);
  planner->plan(point_belief(0.0), {0.0, 3}, 1);
  EXPECT_EQ(planner->last_stats().root_weight, (std::vector<double>{1, 1, 1}));
  auto fresh = make<TypeParam>(m, with_c(1.0), 1);
  fresh->plan(point_belief(0.0), {0.0, 60}, 1);
  const PlanStats& st = fresh->last_stats();
  EXPECT_EQ(st.root_weight, ucb1_reference_counts(rewards, 1.0, 60));
  for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(st.root_q[a], rewards[a]);
  EXPECT_EQ(st.action, 0);
  EXPECT_EQ(st.episodes, 60);
  EXPECT_EQ(st.max_depth_reached, 2);
  EXPECT_FALSE(st.fallback_action);
}

// Unvisited actions come in random order (POMCP breaks the +inf tie at
// random, ABT shuffles the untried queue per node): the first action tried
// varies with the seed.
TYPED_TEST(TreeSolver, FirstActionTriedVariesWithTheSeed) {
  Bandit m({0.0, 0.0, 0.0});
  std::vector<int> first(3, 0);
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    auto planner = make<TypeParam>(m, with_c(1.0), seed);
    planner->plan(point_belief(0.0), {0.0, 1}, 1);
    const auto& w = planner->last_stats().root_weight;
    for (int a = 0; a < 3; ++a) first[a] += w[a] == 1.0;
  }
  for (int a = 0; a < 3; ++a) EXPECT_GE(first[a], 10) << a;  // ~20 each expected
}

// Decision J1 (docs/solvers.md §Shared.3) on a chain (reward 1, heuristic 5, discount 0.5):
// episode 1 ends at a new node at depth 2 (1 + 0.5 * 5 = 3.5); episodes 2 and
// 3 reach depth 3 > max_depth = 2, where the leaf is the heuristic when the
// run goes on (1 + 0.5 * (1 + 0.5 * 5) = 2.75) and 0 when the run ends there
// (1 + 0.5 * 1 = 1.5).
TYPED_TEST(TreeSolver, DepthCapLeafIsHeuristicOrZero) {
  Chain m;
  Params p;
  p.set("max_depth", std::int64_t{2});
  auto planner = make<TypeParam>(m, p, 3);
  planner->plan(point_belief(0.0), {0.0, 3}, 10);  // cut by max_depth: heuristic
  EXPECT_DOUBLE_EQ(planner->last_stats().root_q[0], (3.5 + 2.75 + 2.75) / 3);
  EXPECT_EQ(planner->last_stats().max_depth_reached, 3);
  auto run_end = make<TypeParam>(m, p, 3);
  run_end->plan(point_belief(0.0), {0.0, 3}, 2);  // cut by the run's end: 0
  EXPECT_DOUBLE_EQ(run_end->last_stats().root_q[0], (3.5 + 1.5 + 1.5) / 3);
  p.set("max_depth", std::int64_t{50});
  auto deep = make<TypeParam>(m, p, 3);
  deep->plan(point_belief(0.0), {0.0, 3}, 2);  // D_max = min(50, 2)
  EXPECT_DOUBLE_EQ(deep->last_stats().root_q[0], (3.5 + 1.5 + 1.5) / 3);
}

// TwoStage with c = 0: the root tries both actions, then keeps action 0, whose
// second stage is worth at least 0 against -10 for ending the episode now.
// Action 0's value is where the solvers differ (Pomcp.ValuesAreMeanReturns,
// Abt.BackupsFreezeSamplesOfTheEstimatorsValue).
TYPED_TEST(TreeSolver, TwoStageRootKeepsTheActionThatGoesOn) {
  const PlanStats st = plan_two_stage(TypeParam::kSolver, with_c(0.0), 5);
  EXPECT_EQ(st.root_weight, (std::vector<double>{9, 1}));
  EXPECT_DOUBLE_EQ(st.root_q[1], -10.0);
  EXPECT_EQ(st.action, 0);
}

TYPED_TEST(TreeSolver, NoBudgetOrTerminalBeliefFallsBackToARandomActionWithAFlag) {
  TwoStage m;
  auto planner = make<TypeParam>(m, with_c(1.0), 5);
  planner->plan(point_belief(9.0), {0.0, 20}, 10);  // every particle is terminal
  const PlanStats& st = planner->last_stats();
  EXPECT_TRUE(st.fallback_action);
  EXPECT_EQ(st.episodes, 20);
  EXPECT_EQ(st.terminal_samples, 20);
  EXPECT_TRUE(std::isnan(st.root_q[0]) && std::isnan(st.root_q[1]));
  auto no_budget = make<TypeParam>(m, with_c(1.0), 5);
  no_budget->plan(point_belief(0.0), {0.0, 0}, 10);
  EXPECT_TRUE(no_budget->last_stats().fallback_action);
}

// Tiger, H = 5, uniform belief: Q*(listen) - Q*(open) = 2.76 - (-43.29) = 46.1
// (tiger_oracle). Random rollouts bias every estimate, but the 44-point gap of
// the immediate rewards (-1 against an expected -45) keeps the order.
TYPED_TEST(TreeSolver, TigerPrefersListeningAtTheUniformBelief) {
  Tiger m({5, 0.95});
  auto planner = make<TypeParam>(m, with_c(300.0), 11);
  EXPECT_EQ(planner->plan(tiger_belief(m, 0, 1), {0.0, 5000}, 5), Tiger::kListen);
  const PlanStats& st = planner->last_stats();
  EXPECT_GT(st.root_q[0], st.root_q[1] + 10.0);
  EXPECT_GT(st.root_q[0], st.root_q[2] + 10.0);
  // With one step left the leaf is 0: Q̂ is the expected immediate reward.
  auto last = make<TypeParam>(m, with_c(300.0), 11);
  last->plan(tiger_belief(m, 0, 1), {0.0, 5000}, 1);
  EXPECT_DOUBLE_EQ(last->last_stats().root_q[0], -1.0);
  EXPECT_NEAR(last->last_stats().root_q[1], -45.0, 8.0);
}

TYPED_TEST(TreeSolver, SameSeedAndBudgetGiveIdenticalRuns) {
  Tiger tiger({5, 0.95});
  LightDark1D light_dark;
  Params p = with_c(100.0);
  p.set("discretisation.width", TypeParam::kLightDarkWidth);
  for (const Model* m :
       {static_cast<const Model*>(&tiger), static_cast<const Model*>(&light_dark)}) {
    SimOptions o;
    o.budget.episodes = 2000;
    o.record_trace = true;
    o.max_steps = 15;
    RunResult runs[2];
    for (auto& r : runs) {
      auto planner = make<TypeParam>(*m, p, 77);
      r = simulate_run(*m, *planner, o, 5);
    }
    expect_identical_runs(runs[0], runs[1]);
  }
}

// update() moves the root to the child of (executed action, discretised
// observation) and keeps its statistics: the new root starts with the visits
// the old search gave it. An observation no search produced starts afresh.
// (reuse_tree is on by default for ABT, off for POMCP.)
TYPED_TEST(TreeSolver, ObserveReusesTheMatchedSubtree) {
  Tiger m({10, 0.95});
  const ParticleBelief b0 = tiger_belief(m, 0, 1), b1 = tiger_belief(m, 1, 1);
  Params p = with_c(300.0);
  p.set("reuse_tree", true);
  for (double o : {Tiger::kHearLeft, 7.0}) {
    auto planner = make<TypeParam>(m, p, 9);
    planner->plan(b0, {0.0, 3000}, 10);
    planner->update(Tiger::kListen, std::span<const double>(&o, 1), b1);
    planner->plan(b1, {0.0, 1000}, 9);
    if (o == Tiger::kHearLeft) {
      EXPECT_GT(root_visits(*planner), 1000 + 100);  // ~1/2 of the old listen visits
      EXPECT_LT(root_visits(*planner), 1000 + 3000);
    } else {
      EXPECT_EQ(root_visits(*planner), 1000);
    }
  }
}

// reuse_tree = false rebuilds the tree at every step: after a matched
// observation the root holds only the new step's searches.
TYPED_TEST(TreeSolver, WithoutReuseEveryStepStartsAfresh) {
  Tiger m({10, 0.95});
  const ParticleBelief b0 = tiger_belief(m, 0, 1), b1 = tiger_belief(m, 1, 1);
  Params p = with_c(300.0);
  p.set("reuse_tree", false);
  auto planner = make<TypeParam>(m, p, 9);
  planner->plan(b0, {0.0, 3000}, 10);
  const double o = Tiger::kHearLeft;
  planner->update(Tiger::kListen, std::span<const double>(&o, 1), b1);
  planner->plan(b1, {0.0, 1000}, 9);
  EXPECT_EQ(root_visits(*planner), 1000);
}

// At each belief (net count k of left-minus-right hearings) and steps left n
// where the oracle's best action wins by at least 5, the solver picks it from
// a fresh tree: listen while |k| <= 1, the door away from the tiger once it is
// confident enough.
TYPED_TEST(TreeSolverRuns, TigerDecisionsMatchTheOracleWhereTheGapIsLarge) {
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
      auto planner = make<TypeParam>(m, with_c(300.0), 1000 + static_cast<std::uint64_t>(checked));
      EXPECT_EQ(planner->plan(b, {0.0, TypeParam::kTigerOracleEpisodes}, n), best)
          << "k " << k << " n " << n;
      ++checked;
      opens += best != Tiger::kListen;
    }
  }
  EXPECT_EQ(checked, 25);  // 15 listens (|k| <= 1), 10 openings (|k| >= 2)
  EXPECT_EQ(opens, 10);
}

// 30 runs of H = 5 (reuse_tree as the solver's default): never an opening
// while |k| <= 1, never the tiger's door.
TYPED_TEST(TreeSolverRuns, TigerRunsListenUntilConfidentThenOpenTheRightDoor) {
  Tiger m({5, 0.95});
  int opens = 0, early = 0, wrong = 0;
  std::vector<double> returns;
  for (int run = 0; run < 30; ++run) {
    auto planner = make<TypeParam>(m, with_c(300.0), RunSeeds::of(run).planner);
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

// Best open-loop policy of LightDark1D (push every particle into the clamp,
// come back to 0, declare: 15 moves): 35.595, by exhaustive search (see
// tree_solver_testing.hpp). With c = 100 and the solver's observation cells
// the solver must beat it by more than 5 beyond the 95% confidence half-width
// over 40 runs.
TYPED_TEST(TreeSolverRuns, LightDarkBeatsTheBestOpenLoopPolicy) {
  const double open_loop = light_dark_best_open_loop();
  EXPECT_NEAR(open_loop, -(1 - std::pow(0.95, 15)) / 0.05 + 100 * std::pow(0.95, 15), 1e-9);
  LightDark1D m;
  Params p = with_c(100.0);
  p.set("discretisation.width", TypeParam::kLightDarkWidth);
  std::vector<double> returns;
  double steps = 0;
  for (int run = 0; run < 40; ++run) {
    auto planner = make<TypeParam>(m, p, RunSeeds::of(run).planner);
    SimOptions o;
    o.budget.episodes = TypeParam::kLightDarkEpisodes;
    const RunResult r = simulate_run(m, *planner, o, static_cast<std::uint64_t>(run));
    ASSERT_NE(r.terminal_reason, "error") << r.error;
    returns.push_back(r.discounted_return);
    steps += r.steps;
  }
  const RunSummary s = summarise(returns, steps);
  this->RecordProperty("mean", std::to_string(s.mean));
  this->RecordProperty("ci95", std::to_string(s.ci95));
  std::printf("%s LightDark1D: %.2f +- %.2f over %d runs, %.1f steps\n", TypeParam::kLabel, s.mean,
              s.ci95, s.runs, s.mean_steps);
  EXPECT_GT(s.mean - s.ci95, open_loop + 5.0);
}
