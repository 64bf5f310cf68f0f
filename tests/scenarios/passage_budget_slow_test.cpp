// Issue 12 item 8, "more episodes never make LABECOP worse", on Passage with
// the belief-level leaf and the real belief rejuvenated (docs/solvers.md
// §Shared.2, docs/passage.md §Rejuvenation; docs/results.md "Does LABECOP get
// worse with more episodes?"). Slow (16 runs at 1,000 and at 4,000 episodes per
// step, about 2 minutes on one core): ctest label "slow".
#include "passage_runs.hpp"

using namespace labecop;
using namespace labecop::passage_runs;

TEST(PassageBudgetSlow, MoreEpisodesAreNotWorseAndDoNotCollide) {
  const int runs = 16;
  const double c = 1000.0;  // scenarios/passage.toml's
  const int moves = 10;     // docs/passage.md §Rejuvenation (scenarios/passage.toml keeps 0)
  PassageConfig config;
  config.leaf = PassageLeaf::lane_path_belief;
  const Passage model(config);
  LabecopOptions options;
  options.c = c;
  auto make = [&](const Passage& m, std::uint64_t s) {
    return std::make_unique<LabecopPlanner>(m, options, s);
  };
  // Seed 2: not the seeds the budget study of docs/results.md looked at (seed 1).
  const Summary small = run_many_with(model, runs, 1000, 2, make, moves);
  const Summary large = run_many_with(model, runs, 4000, 2, make, moves);
  print("lane_path_belief, 1000 episodes", small, 1000, c);
  print("lane_path_belief, 4000 episodes", large, 4000, c);
  double diff = 0.0;
  for (int i = 0; i < runs; ++i) diff += (large.returns[i] - small.returns[i]) / runs;
  std::printf("paired mean difference (4000 - 1000): %.1f\n", diff);
  // The runs are paired (same seeds, same world draws while the actions agree).
  // Without collisions the paired differences have a standard deviation of
  // about 67 (seed 1, the 19 runs without a collision, 1,000 against 3,000
  // episodes), so 3 standard errors over 16 runs are 50: a budget that plans worse in every run by
  // more than a scan's cost fails, and so does one extra collision (it moves
  // the mean by about 1,500 / 16 = 94).
  // Measured here: 529.6 ± 45.5 at 1,000, 483.6 ± 69.6 at 4,000, difference
  // -46.0, no collision: the larger budget scans more (2.69 against 2.06 scans
  // per run): the Bellman max over the weighted beliefs below a SCAN is
  // optimistic and the bias grows with the depth (docs/results.md; the test
  // below cuts the depth). The bound was fixed before this run and is kept; it
  // is close to failing.
  EXPECT_GE(diff, -50.0);
  // With the exact posterior the collisions left are the risks the posterior
  // prices (about 2% on run 6 of seed 1, docs/results.md); on these seeds there
  // is none at the larger budget. A depleted belief made them (seed 1, plain
  // SIR: 1, 2 and 1 collisions at 1,000, 3,000 and 10,000 episodes).
  EXPECT_EQ(large.collisions, 0);
  EXPECT_GE(large.goal_rate, 0.9);
}

// The same question with the search cut at depth 2 (`max_depth = 2`): below a
// SCAN the maximum over LABECOP's weighted beliefs is optimistic and the bias
// builds with the depth (docs/results.md "Does LABECOP get worse with more
// episodes?": a weighted search of one posterior is 30-34 above the same
// posterior resampled with the default depth, 5.0 ± 11.6 at depth 2), and the
// `lane_path_belief` leaf, which values every lane on the same re-weighted
// particles, takes over below that depth. Seed 3, which none of the figures
// used; the bound was fixed before this test first ran.
TEST(PassageBudgetSlow, ShallowSearchMoreEpisodesAreNotWorse) {
  const int runs = 32;
  const double c = 1000.0;
  const int moves = 10;
  PassageConfig config;
  config.leaf = PassageLeaf::lane_path_belief;
  const Passage model(config);
  LabecopOptions options;
  options.c = c;
  options.max_depth = 2;
  auto make = [&](const Passage& m, std::uint64_t s) {
    return std::make_unique<LabecopPlanner>(m, options, s);
  };
  const Summary small = run_many_with(model, runs, 1000, 3, make, moves);
  const Summary large = run_many_with(model, runs, 4000, 3, make, moves);
  print("lane_path_belief, max_depth 2, 1000 episodes", small, 1000, c);
  print("lane_path_belief, max_depth 2, 4000 episodes", large, 4000, c);
  double diff = 0.0;
  for (int i = 0; i < runs; ++i) diff += (large.returns[i] - small.returns[i]) / runs;
  std::printf("paired mean difference (4000 - 1000): %.1f\n", diff);
  // At depth 2 the paired differences without collisions have a standard
  // deviation of about 21 (seed 2) to 33 (seed 1), a standard error of at most
  // 6 over 32 runs: -20 is more than 3 of them below 0, and one extra collision
  // at the larger budget (about -1,500 / 32 = -47 on the mean) fails it.
  EXPECT_GE(diff, -20.0);
  EXPECT_GE(large.goal_rate, 0.9);
}
