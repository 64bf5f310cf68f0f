// POMCP on RockSample(7,8), the DESPOT variant (docs/scenarios.md §RockSample): default
// scenario parameters (leaf = uniformly random rollouts), grid bins of width 1,
// 40 seeded runs at 5000 episodes per step.
//
// The published POMCP/DESPOT figures (about 16.8–21) are out of reach here:
// Silver & Veness' POMCP and the DESPOT code's POMCP roll out with a
// preferred-action prior (no wall bumps, no blind SAMPLE), while our leaf is a
// uniform rollout over 13 actions: SAMPLE off a rock (41 of 49 cells) and a
// move into an edge cost -100.
// Such rollouts make every unexplored branch look far worse than exiting, so
// POMCP learns to go EAST early, checking and sampling only near its path.
// Measured (c, episodes/step, 20 runs unless noted): (3, 5000) 3.8 ± 2.0,
// (10, 5000) 3.1 ± 1.8, (10, 20000) 3.8 ± 2.6, (30, 20000) 4.0 ± 5.3,
// (50, 5000) 7.8 ± 2.4 [10 runs], (100, 5000) 7.0 ± 0.9, (100, 20000)
// 6.9 ± 0.2 [10 runs], (300, 5000) 5.2 ± 4.1 [10 runs], (1000, 5000) 1.8 ± 4.1
// [10 runs]; with the scenario's leaf = "east" instead (10, 5000) 6.8 ± 3.5
// [10 runs], and the robot never leaves (90 steps). c = 100 is the best
// tried; at 40 runs it gives 6.77 ± 0.65 (95% CI), 9.7 steps per run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "labecop/registry.hpp"
#include "labecop/scenarios.hpp"
#include "labecop/simulator.hpp"
#include "rock_sample/rock_sample.hpp"
#include "tree_solver_testing.hpp"

using namespace labecop;
using namespace tree_testing;

// Going EAST from the start (0, 3) is worth 10·γ^6 = 7.351. A run with one
// wall bump or off-rock SAMPLE in its first 10 steps loses at least
// 100·γ^10 = 59.9, which moves the mean of 40 runs by 1.5; so the lower bound
// 0.75 · 7.351 = 5.51 fails if POMCP makes such a mistake in more than about
// one run in 40, or stops exiting (a run that never exits earns at most what it
// samples, and sampling a bad rock costs as much as a good one earns).
TEST(PomcpRockSample, NearlyMatchesGoingEastWithRandomRollouts) {
  Registry registry;
  register_native_scenarios(registry);
  ModelSpec spec;
  spec.scenario = "rock_sample";
  const auto model = registry.make_model(spec)->create();
  const auto& rs = dynamic_cast<const RockSample&>(*model);
  const double east = rs.east_value(rs.start().first);
  EXPECT_NEAR(east, 10 * std::pow(0.95, 6), 1e-12);

  Params p;
  p.set("c", 100.0);
  p.set("discretisation.kind", std::string("grid"));
  p.set("discretisation.width", 1.0);
  constexpr int kRuns = 40;
  constexpr std::int64_t kEpisodes = 5000;

  std::vector<double> returns;
  double steps = 0;
  int exits = 0;
  for (int i = 0; i < kRuns; ++i) {
    const std::uint64_t run_seed = derive_seed(1, std::uint64_t(i));
    auto planner = registry.make_planner("pomcp", *model, p, RunSeeds::of(run_seed).planner);
    SimOptions o;
    o.budget.episodes = kEpisodes;
    const RunResult r = simulate_run(*model, *planner, o, run_seed);
    ASSERT_NE(r.terminal_reason, "error") << r.error;
    returns.push_back(r.discounted_return);
    steps += r.steps;
    exits += r.terminal_reason == "terminal";
  }
  const RunSummary s = summarise(returns, steps);
  RecordProperty("mean", std::to_string(s.mean));
  RecordProperty("ci95", std::to_string(s.ci95));
  std::printf(
      "POMCP RockSample(7,8) c=100, %lld episodes/step: %.2f +- %.2f over %d runs, "
      "%.1f steps, %d exits\n",
      static_cast<long long>(kEpisodes), s.mean, s.ci95, s.runs, s.mean_steps, exits);
  EXPECT_GT(s.mean - s.ci95, 0.75 * east);
  EXPECT_GE(exits, kRuns - 2);
}
