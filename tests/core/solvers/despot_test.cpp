#include "solvers/despot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "labecop/error.hpp"
#include "labecop/registry.hpp"
#include "labecop/simulator.hpp"
#include "light_dark_1d/light_dark_1d.hpp"
#include "rock_sample/rock_sample.hpp"
#include "run_summary.hpp"
#include "tag/tag.hpp"
#include "tiger/tiger.hpp"
#include "tiger_oracle.hpp"
#include "tree_solver_testing.hpp"

using namespace labecop;

namespace {

ParticleBelief tiger_belief(int left, int right) {
  ParticleBelief b(1);
  const double l = Tiger::kTigerLeft, r = Tiger::kTigerRight;
  for (int i = 0; i < left; ++i) b.push_back({&l, 1});
  for (int i = 0; i < right; ++i) b.push_back({&r, 1});
  return b;
}

DespotOptions options(int k, int depth = 90) {
  DespotOptions o;
  o.num_scenarios = k;
  o.search_depth = depth;
  return o;
}

run_testing::RunSummary run_many(const Model& m, const DespotOptions& o, std::int64_t trials,
                                 int runs) {
  SimOptions opt;
  opt.budget.episodes = trials;
  opt.particles = 1000;
  return run_testing::run_seeded(m, opt, runs, [&](std::uint64_t planner_seed) {
    return std::make_unique<DespotPlanner>(m, o, planner_seed);
  });
}

}  // namespace

TEST(Despot, CreationFailsWithoutBoundsAndNamesWhatIsMissing) {
  const tree_testing::Bandit plain({1.0, 2.0});  // no bounds and no reward bounds
  try {
    DespotPlanner planner(plain, options(10), 1);
    FAIL() << "expected Error(unsupported)";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::unsupported);
    const std::string msg = e.what();
    EXPECT_NE(msg.find("despot_upper_bound"), std::string::npos) << msg;
    EXPECT_NE(msg.find("particle_lower_bound"), std::string::npos) << msg;
    EXPECT_NE(msg.find("bandit"), std::string::npos) << msg;
  }
  Registry reg;
  const SolverInfo* info = reg.find_solver("despot");
  ASSERT_NE(info, nullptr);
  for (const char* name : {"num_scenarios", "search_depth", "lambda", "xi", "max_policy_sim_len",
                           "discretisation.kind", "discretisation.width"})
    EXPECT_NE(find_param(info->params, name), nullptr) << name;
  EXPECT_EQ(std::get<double>(find_param(info->params, "lambda")->default_value), 0.01);
  EXPECT_EQ(std::get<std::int64_t>(find_param(info->params, "num_scenarios")->default_value), 500);
  // The solver order of the registry: pomcpow before despot.
  std::vector<std::string> names;
  for (const auto& s : reg.solvers()) names.push_back(s.name);
  const auto pos = [&](const std::string& n) { return std::find(names.begin(), names.end(), n); };
  EXPECT_LT(pos("pomcpow"), pos("despot"));
}

TEST(Despot, BoundsAreWeightScaledSums) {
  // RockSample: the EAST bound in closed form and the MDP upper bound.
  RockSample rs;
  DespotPlanner planner(rs, options(40), 3);
  planner.draw_streams(90);
  const double s[4] = {0, 3, 0b1000, 0};
  std::vector<double> states;
  std::vector<std::int32_t> ids;
  for (int i = 0; i < 40; ++i) {
    states.insert(states.end(), s, s + 4);
    ids.push_back(i);
  }
  const double g6 = std::pow(0.95, 6);
  for (std::size_t n : {std::size_t{40}, std::size_t{20}, std::size_t{1}}) {
    const double w = double(n) / 40.0;
    const auto lb = planner.lower_bound_value({states.data(), 4 * n}, {ids.data(), n}, 0);
    EXPECT_NEAR(lb.value, w * 10 * g6, 1e-12) << n;
    EXPECT_EQ(lb.action, RockSample::kEast);
    EXPECT_NEAR(planner.upper_bound_value({states.data(), 4 * n}), w * rs.mdp_value(0, 3, 0b1000),
                1e-12);
  }
  // Tag: MODE-MDP rollouts. n copies of one state with one scenario follow one
  // trajectory, so the weighted value is exactly n times the single value.
  Tag tag;
  DespotPlanner tp(tag, options(50), 4);
  tp.draw_streams(90);
  const double ts[3] = {double(tag.cell_index(0, 3)), double(tag.cell_index(9, 4)), 0};
  std::vector<double> tstates;
  std::vector<std::int32_t> same_id(50, 7);
  for (int i = 0; i < 50; ++i) tstates.insert(tstates.end(), ts, ts + 3);
  const double one = tp.lower_bound_value({tstates.data(), 3}, {same_id.data(), 1}, 0).value;
  const double ten = tp.lower_bound_value({tstates.data(), 30}, {same_id.data(), 10}, 0).value;
  EXPECT_NEAR(ten, 10 * one, 1e-12);
  // One scenario of the MDP policy from a known state: -1 per move until the
  // catch, never below moving forever; the stream index moves with depth.
  EXPECT_GE(one * 50, -20.0 - 1e-9);
  EXPECT_LE(one * 50, 10.0);
  const double deeper = tp.lower_bound_value({tstates.data(), 3}, {same_id.data(), 1}, 5).value;
  EXPECT_GE(deeper * 50, -20.0 - 1e-9);
  EXPECT_NEAR(tp.upper_bound_value({tstates.data(), 30}), 10.0 / 50.0 * tag.despot_upper_bound(ts),
              1e-12);
}

TEST(Despot, DepthCapRule) {
  LightDark1D m;
  SirFilter filter(m, {500, 10.0});
  Rng rng(1);
  const ParticleBelief b = filter.initial_belief(rng);
  // Cut by the run: one step left, every child is worth exactly 0, so a move's
  // lower bound is its reward minus λ.
  DespotOptions o = options(200, 10);
  DespotPlanner last(m, o, 2);
  last.plan(b, Budget{0.0, 50}, 1);
  for (int a : {0, 1, 3, 4})
    EXPECT_NEAR(last.last_stats().root_q[std::size_t(a)], -1.0 - 0.01, 1e-12);
  // Cut by the solver's search depth D = 1: the root is at depth D - 1, its gap
  // is closed, and the default move is the answer.
  DespotPlanner shallow(m, options(200, 1), 2);
  const int a = shallow.plan(b, Budget{0.0, 50}, 100);
  EXPECT_EQ(a, LightDark1D::kDeclare);  // the particle bound's action
  EXPECT_TRUE(shallow.last_stats().fallback_action);
  EXPECT_EQ(shallow.last_stats().episodes, 1);
  EXPECT_EQ(shallow.root_lower(), shallow.root_upper());
}

TEST(Despot, SameSeedAndTrialBudgetGiveIdenticalRuns) {
  RockSample m;
  SimOptions opt;
  opt.budget.episodes = 15;
  opt.record_trace = true;
  std::vector<double> out[2];
  for (int rep = 0; rep < 2; ++rep) {
    DespotPlanner planner(m, options(60), RunSeeds::of(11).planner);
    const RunResult r = simulate_run(m, planner, opt, 11);
    ASSERT_NE(r.terminal_reason, "error") << r.error;
    out[rep].push_back(r.discounted_return);
    for (const auto& step : r.trace) {
      out[rep].push_back(step.action);
      out[rep].push_back(double(step.plan.episodes));
      for (double q : step.plan.root_q) out[rep].push_back(q);
    }
  }
  EXPECT_EQ(out[0], out[1]);
}

TEST(Despot, TigerListensUntilConfidentThenOpensTheRightDoor) {
  const int horizon = 20;
  const Tiger m(TigerConfig{horizon, 0.95});  // with its DESPOT bounds
  tiger_oracle::Oracle oracle(0.95);
  // b0: listening is best; the lower-bound Q ranks it first, like the oracle.
  {
    DespotPlanner planner(m, options(500), 5);
    EXPECT_EQ(planner.plan(tiger_belief(500, 500), Budget{0.0, 300}, horizon), Tiger::kListen);
    const auto& q = planner.last_stats().root_q;
    const auto exact = oracle.q(0, horizon);
    EXPECT_GT(q[0], q[1]);
    EXPECT_GT(q[0], q[2]);
    EXPECT_GT(exact[0], exact[1]);
    for (int a = 0; a < 3; ++a) EXPECT_LE(q[std::size_t(a)], exact[std::size_t(a)] + 1.0) << a;
  }
  // Two more HEAR-LEFT than HEAR-RIGHT: P(left) = 0.97, open the right door.
  {
    DespotPlanner planner(m, options(500), 6);
    EXPECT_EQ(planner.plan(tiger_belief(970, 30), Budget{0.0, 300}, horizon), Tiger::kOpenRight);
    const auto& q = planner.last_stats().root_q;
    const auto exact = oracle.q(2, horizon);
    EXPECT_GT(q[2], q[0]);
    EXPECT_GT(q[0], q[1]);
    EXPECT_GT(exact[2], exact[0]);
    EXPECT_GT(exact[0], exact[1]);
  }
  // Whole runs: a door opens only after a net count of two, on the quiet side.
  SimOptions opt;
  opt.budget.episodes = 200;
  opt.record_trace = true;
  double total = 0;
  for (std::uint64_t run = 0; run < 5; ++run) {
    DespotPlanner planner(m, options(300), RunSeeds::of(run).planner);
    const RunResult r = simulate_run(m, planner, opt, run);
    ASSERT_NE(r.terminal_reason, "error") << r.error;
    total += r.discounted_return;
    int k = 0, opens = 0;
    for (const auto& st : r.trace) {
      if (st.action == Tiger::kListen) {
        k += st.observation[0] == Tiger::kHearLeft ? 1 : -1;
        continue;
      }
      ++opens;
      ASSERT_GE(std::abs(k), 2) << "run " << run;
      EXPECT_EQ(st.action, k > 0 ? Tiger::kOpenRight : Tiger::kOpenLeft) << "run " << run;
      k = 0;
    }
    EXPECT_GE(opens, 1) << "run " << run;
  }
  std::printf("DESPOT Tiger H=20: mean %.2f over 5 runs (V*_20 = %.4f)\n", total / 5,
              oracle.value(0, horizon));
}

TEST(Despot, RockSample7x8CheapBudget) {
  RockSample m;
  const run_testing::RunSummary s = run_many(m, options(50), 20, 20);
  std::printf("DESPOT RockSample(7,8) K=50, 20 trials/step: %.2f +- %.2f over 20 runs\n", s.mean,
              s.ci95);
  // Going EAST at once is worth 10·0.95^6 = 7.35; sampling the good rocks is worth more.
  EXPECT_GT(s.mean, 12.0);
}

TEST(Despot, TagCheapBudget) {
  Tag m;
  const run_testing::RunSummary s = run_many(m, options(50), 10, 20);
  std::printf("DESPOT Tag K=50, 10 trials/step: %.2f +- %.2f over 20 runs\n", s.mean, s.ci95);
  EXPECT_GT(s.mean, -12.0);
}

TEST(Despot, BeatsTheBestOpenLoopPolicyOnLightDark1D) {
  LightDark1D m;  // upper bound 100, lower bound "declare now" (docs/scenarios.md §LightDark.2)
  const double open_loop = 35.595;  // pomcpow_test derives it: +10 x9, -10 x6, declare
  const run_testing::RunSummary s = run_many(m, options(500, 10), 300, 100);
  std::printf("DESPOT LightDark1D K=500 D=10, 300 trials/step: %.2f +- %.2f over 100 runs\n",
              s.mean, s.ci95);
  EXPECT_GT(s.mean, open_loop + 10.0);
}
