// POMCP's preferred actions (docs/solvers.md §POMCP.5): the history policies
// of RockSample and Tag, the option's error without one, and POMCP with them
// on RockSample(7,8) at a fixed budget.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "labecop/error.hpp"
#include "labecop/registry.hpp"
#include "labecop/scenarios.hpp"
#include "labecop/simulator.hpp"
#include "rock_sample/rock_sample.hpp"
#include "rock_sample_preferred_runs.hpp"
#include "solvers/pomcp.hpp"
#include "tag/tag.hpp"
#include "tree_solver_testing.hpp"

using namespace labecop;

namespace {

std::vector<int> preferred(const HistoryPolicy& policy, const std::vector<double>& summary,
                           int num_actions) {
  std::vector<int> out(static_cast<std::size_t>(num_actions));
  out.resize(static_cast<std::size_t>(policy.preferred_actions(summary, out)));
  return out;
}

std::vector<double> started(const HistoryPolicy& policy) {
  std::vector<double> summary(static_cast<std::size_t>(policy.summary_size()));
  policy.start(summary);
  return summary;
}

void extend(const HistoryPolicy& policy, std::vector<double>& summary, int action, double o) {
  policy.extend(summary, action, {&o, 1});
}

}  // namespace

TEST(PomcpPreferred, RockSampleMovesTowardsUnreadRocksAndChecksThem) {
  const RockSample m;  // (7,8): start (0, 3), rocks at x >= 0, y in 0..6
  const HistoryPolicy& policy = *m.history_policy();
  std::vector<double> h = started(policy);
  // From (0, 3) every rock is unread: NORTH, EAST, SOUTH (no rock lies west),
  // and a CHECK of each of the 8 rocks.
  const std::vector<int> expected = {
      RockSample::kNorth, RockSample::kEast, RockSample::kSouth, 5, 6, 7, 8, 9, 10, 11, 12};
  EXPECT_EQ(preferred(policy, h, m.num_actions()), expected);
  // Two GOOD readings of rock 1 at (0, 1): no more CHECKs of it (net 2).
  extend(policy, h, RockSample::kFirstCheck + 1, RockSample::kGood);
  extend(policy, h, RockSample::kFirstCheck + 1, RockSample::kGood);
  auto p = preferred(policy, h, m.num_actions());
  EXPECT_EQ(std::count(p.begin(), p.end(), RockSample::kFirstCheck + 1), 0);
  EXPECT_EQ(p.size(), expected.size() - 1);
  // On rock 1's cell with net GOOD readings: SAMPLE, and only that.
  extend(policy, h, RockSample::kSouth, RockSample::kNone);
  extend(policy, h, RockSample::kSouth, RockSample::kNone);
  EXPECT_EQ(h[0], 0.0);
  EXPECT_EQ(h[1], 1.0);
  EXPECT_EQ(preferred(policy, h, m.num_actions()), std::vector<int>{RockSample::kSample});
  // Once every rock is collected or read bad: EAST only.
  extend(policy, h, RockSample::kSample, RockSample::kNone);
  for (int r = 0; r < m.rocks(); ++r)
    if (r != 1) extend(policy, h, RockSample::kFirstCheck + r, RockSample::kBad);
  EXPECT_EQ(preferred(policy, h, m.num_actions()), std::vector<int>{RockSample::kEast});
}

std::vector<int> legal(const HistoryPolicy& policy, const std::vector<double>& summary,
                       int num_actions) {
  std::vector<int> out(static_cast<std::size_t>(num_actions));
  out.resize(static_cast<std::size_t>(policy.legal_actions(summary, out)));
  return out;
}

TEST(PomcpPreferred, RockSampleLegalActionsStayOnTheGridAndSkipSampledRocks) {
  const RockSample m;
  const HistoryPolicy& policy = *m.history_policy();
  std::vector<double> h = started(policy);
  // (0, 3) is no rock and x = 0 has no west: N, E, S and the 8 CHECKs.
  EXPECT_EQ(legal(policy, h, m.num_actions()),
            (std::vector<int>{RockSample::kNorth, RockSample::kEast, RockSample::kSouth, 5, 6, 7, 8,
                              9, 10, 11, 12}));
  // On rock 1 at (0, 1): SAMPLE too; y = 1 still has a south.
  extend(policy, h, RockSample::kSouth, RockSample::kNone);
  extend(policy, h, RockSample::kSouth, RockSample::kNone);
  EXPECT_EQ(legal(policy, h, m.num_actions()),
            (std::vector<int>{RockSample::kNorth, RockSample::kEast, RockSample::kSouth,
                              RockSample::kSample, 5, 6, 7, 8, 9, 10, 11, 12}));
  // Sampled, rock 1 is neither sampled nor checked again.
  extend(policy, h, RockSample::kSample, RockSample::kNone);
  EXPECT_EQ(legal(policy, h, m.num_actions()),
            (std::vector<int>{RockSample::kNorth, RockSample::kEast, RockSample::kSouth, 5, 7, 8, 9,
                              10, 11, 12}));
  // (0, 0): no south either.
  extend(policy, h, RockSample::kSouth, RockSample::kNone);
  EXPECT_EQ(legal(policy, h, m.num_actions()),
            (std::vector<int>{RockSample::kNorth, RockSample::kEast, 5, 7, 8, 9, 10, 11, 12}));
  // Tag's policy names none: every action is legal.
  const Tag tag;
  EXPECT_TRUE(legal(*tag.history_policy(), started(*tag.history_policy()), 5).empty());
}

// From the start, WEST (a bump) and SAMPLE (no rock) are illegal: with
// legal_actions POMCP never tries them, and it tries every legal action.
TEST(PomcpPreferred, LegalActionsAreTheOnlyOnesTried) {
  const RockSample m;
  for (const bool preferred : {false, true}) {
    PomcpOptions o;
    o.c = 20.0;
    o.discretisation.kind = DiscretiserKind::grid;  // width 1: one child per reading
    o.legal_actions = true;
    o.preferred_actions = preferred;
    PomcpPlanner planner(m, o, 7);
    ParticleBelief b0(m.state_dim());
    Rng rng(3);
    std::vector<double> s(static_cast<std::size_t>(m.state_dim()));
    for (int i = 0; i < 500; ++i) {
      m.sample_initial_state(rng, s);
      b0.push_back(s);
    }
    Budget budget;
    budget.episodes = 2000;
    const int a = planner.plan(b0, budget, 90);
    const PlanStats& st = planner.last_stats();
    EXPECT_NE(a, RockSample::kWest);
    EXPECT_NE(a, RockSample::kSample);
    EXPECT_EQ(st.root_weight[RockSample::kWest], 0.0) << preferred;
    EXPECT_EQ(st.root_weight[RockSample::kSample], 0.0) << preferred;
    EXPECT_TRUE(std::isnan(st.root_q[RockSample::kWest]));
    for (int b = 0; b < m.num_actions(); ++b) {
      if (b != RockSample::kWest && b != RockSample::kSample) {
        EXPECT_GT(st.root_weight[static_cast<std::size_t>(b)], 0.0) << b;
      }
    }
  }
}

TEST(PomcpPreferred, TagTagsOnlyOnSameCellAndNeverMovesIntoAWall) {
  const Tag m;
  const HistoryPolicy& policy = *m.history_policy();
  std::vector<double> h = started(policy);
  // Before any observation the robot's cell is unknown: the four moves.
  EXPECT_EQ(preferred(policy, h, 5), (std::vector<int>{0, 1, 2, 3}));
  const int corner = m.cell_index(0, 3);  // row 3 is open from x = 0; x = 0 has no west
  extend(policy, h, Tag::kEast, corner);
  std::vector<int> moves;
  for (int d = 0; d < 4; ++d)
    if (m.next_robot_cell(corner, d) != corner) moves.push_back(d);
  EXPECT_EQ(preferred(policy, h, 5), moves);
  EXPECT_EQ(std::count(moves.begin(), moves.end(), Tag::kWest), 0);
  // "Same cell" after moving EAST: TAG only, and the robot is one cell east.
  extend(policy, h, Tag::kEast, m.num_cells());
  EXPECT_EQ(preferred(policy, h, 5), std::vector<int>{Tag::kTag});
  EXPECT_EQ(h[0], m.next_robot_cell(corner, Tag::kEast));
}

TEST(PomcpPreferred, OptionNeedsAModelWithAHistoryPolicy) {
  const tree_testing::Bandit plain({1.0, 2.0});
  PomcpOptions o;
  o.preferred_actions = true;
  try {
    PomcpPlanner planner(plain, o, 1);
    FAIL() << "expected Error(config)";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::config);
    EXPECT_EQ(std::string(e.what()),
              "pomcp: preferred_actions = true needs a model with a history policy; 'bandit' "
              "has none (rock_sample and tag have one)");
  }
  o.preferred_actions = false;
  o.legal_actions = true;
  EXPECT_THROW(
      {
        try {
          PomcpPlanner planner(plain, o, 1);
        } catch (const Error& e) {
          EXPECT_EQ(e.code(), ErrorCode::config);
          EXPECT_EQ(std::string(e.what()).rfind("pomcp: legal_actions = true needs a model", 0), 0u)
              << e.what();
          throw;
        }
      },
      Error);
}

// Tag at 1000 episodes per step, c 10, grid width 1, 20 seeded runs. Without
// preferred actions POMCP gets −14.66 ± 1.46 here (100 runs; docs/results.md):
// its random rollouts TAG blindly at −10 a time. With them (TAG only on "same
// cell") the CLI's 30 runs give −6.56 ± 2.14, level with the published POMCP
// (about −7.1). The bound −10 fails if the rollouts or the prior stop using
// the history (the robot's cell and the last observation).
TEST(PomcpPreferred, TagReachesThePublishedLevelAtAThousandEpisodes) {
  Registry registry;
  register_native_scenarios(registry);
  ModelSpec spec;
  spec.scenario = "tag";
  const auto model = registry.make_model(spec)->create();
  Params p;
  p.set("c", 10.0);
  p.set("discretisation.kind", std::string("grid"));
  p.set("discretisation.width", 1.0);
  p.set("preferred_actions", true);
  constexpr int kRuns = 20;
  const tree_testing::SeededRuns runs =
      tree_testing::run_cli_seeds(registry, *model, "pomcp", p, kRuns, 1000);
  const tree_testing::RunSummary& s = runs.summary;
  std::printf("POMCP Tag, preferred actions, 1000 episodes/step: %.2f +- %.2f over %d runs\n",
              s.mean, s.ci95, s.runs);
  EXPECT_GT(s.mean - s.ci95, -10.0);
}

// RockSample(7,8) at 1000 episodes per step, c 100 (scenarios/rock_sample.toml),
// 20 seeded runs. With preferred actions alone POMCP bumps into walls and
// samples empty cells in the tree (−100 each) and never exits: 3.69 ± 1.98
// over 10 runs (docs/results.md §RockSample). With the paper's legal actions
// as well it gets 9.38 ± 4.72 there, and 10.93 ± 2.61 (75 steps) in this
// test. The bound fails if illegal actions come back into the tree or the
// rollouts.
TEST(PomcpPreferred, RockSampleLegalActionsLiftPreferredPomcpAtAThousandEpisodes) {
  constexpr int kRuns = 20;
  const tree_testing::SeededRuns runs =
      tree_testing::preferred_pomcp_on_rock_sample(100.0, kRuns, 1000);
  const tree_testing::RunSummary& s = runs.summary;
  std::printf(
      "POMCP RockSample, preferred + legal actions, 1000 episodes/step: %.2f +- %.2f over %d "
      "runs, %.1f steps\n",
      s.mean, s.ci95, s.runs, s.mean_steps);
  EXPECT_GT(s.mean - s.ci95, 5.0);
}
