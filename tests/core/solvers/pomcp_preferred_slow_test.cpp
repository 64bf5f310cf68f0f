// POMCP with Silver & Veness's domain knowledge (preferred and legal actions,
// docs/solvers.md §POMCP.5) on RockSample(7,8) at 10,000 episodes per step,
// c 20 (the paper's code's c: the reward range), 10 seeded runs.
#include <gtest/gtest.h>

#include <cstdio>

#include "rock_sample_preferred_runs.hpp"

using namespace labecop;

// The CLI's same 10 runs give 16.41 ± 4.64 (39 steps); with preferred actions
// alone 4.64 ± 2.93 at c 100 and every run ends at 90 steps
// (docs/results.md §RockSample). The published POMCP range is 16.8–20.7. The
// bound 10 fails if the legal actions or the preferred prior stop working
// (the robot then dithers over CHECKs and never exits).
TEST(PomcpPreferredSlow, RockSampleNearsThePublishedRangeAtTenThousandEpisodes) {
  constexpr int kRuns = 10;
  const tree_testing::SeededRuns runs =
      tree_testing::preferred_pomcp_on_rock_sample(20.0, kRuns, 10000);
  const tree_testing::RunSummary& s = runs.summary;
  const int exits = runs.exits;
  std::printf(
      "POMCP RockSample, preferred + legal, c 20, 10000 episodes/step: %.2f +- %.2f over %d "
      "runs, %.1f steps, %d exits\n",
      s.mean, s.ci95, s.runs, s.mean_steps, exits);
  EXPECT_GT(s.mean - s.ci95, 10.0);
  EXPECT_GE(exits, kRuns / 2);
}
