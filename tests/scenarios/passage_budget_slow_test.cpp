// Issue 12 item 8, "more episodes never make LABECOP worse", on Passage with
// the belief-level leaf and the real belief rejuvenated (docs/solvers.md
// §Shared.2, docs/passage.md §Rejuvenation; docs/results.md "Does LABECOP get
// worse with more episodes?"). Slow (16 runs at 1,000 and at 4,000 episodes per
// step, about 2 minutes on one core): ctest label "slow".
#include <string>

#include "passage_runs.hpp"

using namespace labecop;
using namespace labecop::passage_runs;

namespace {

struct BudgetPair {
  Summary small, large;            // 1,000 and 4,000 episodes per step, the same seeds
  double paired_difference = 0.0;  // mean of large - small over the runs
};

// LABECOP (c 1000, scenarios/passage.toml's) with the lane_path_belief leaf and
// 10 rejuvenation moves (docs/passage.md §Rejuvenation; the file keeps 0).
BudgetPair run_budget_pair(int runs, std::uint64_t seed, int max_depth, const char* label) {
  const double c = 1000.0;
  const int moves = 10;
  PassageConfig config;
  config.leaf = PassageLeaf::lane_path_belief;
  const Passage model(config);
  LabecopOptions options;
  options.c = c;
  options.max_depth = max_depth;  // 0: the default depth
  auto make = [&](const Passage& m, std::uint64_t s) {
    return std::make_unique<LabecopPlanner>(m, options, s);
  };
  BudgetPair r{run_many_with(model, runs, 1000, seed, make, moves),
               run_many_with(model, runs, 4000, seed, make, moves)};
  print((std::string(label) + ", 1000 episodes").c_str(), r.small, 1000, c);
  print((std::string(label) + ", 4000 episodes").c_str(), r.large, 4000, c);
  for (int i = 0; i < runs; ++i)
    r.paired_difference += (r.large.returns[i] - r.small.returns[i]) / runs;
  std::printf("paired mean difference (4000 - 1000): %.1f\n", r.paired_difference);
  return r;
}

}  // namespace

TEST(PassageBudgetSlow, MoreEpisodesAreNotWorseAndDoNotCollide) {
  // Seed 2: not the seeds the budget study of docs/results.md looked at (seed 1).
  const BudgetPair r = run_budget_pair(16, 2, 0, "lane_path_belief");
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
  EXPECT_GE(r.paired_difference, -50.0);
  // With the exact posterior the collisions left are the risks the posterior
  // prices (about 2% on run 6 of seed 1, docs/results.md); on these seeds there
  // is none at the larger budget. A depleted belief made them (seed 1, plain
  // SIR: 1, 2 and 1 collisions at 1,000, 3,000 and 10,000 episodes).
  EXPECT_EQ(r.large.collisions, 0);
  EXPECT_GE(r.large.goal_rate, 0.9);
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
  const BudgetPair r = run_budget_pair(32, 3, 2, "lane_path_belief, max_depth 2");
  // At depth 2 the paired differences without collisions have a standard
  // deviation of about 21 (seed 2) to 33 (seed 1), a standard error of at most
  // 6 over 32 runs: -20 is more than 3 of them below 0, and one extra collision
  // at the larger budget (about -1,500 / 32 = -47 on the mean) fails it.
  EXPECT_GE(r.paired_difference, -20.0);
  EXPECT_GE(r.large.goal_rate, 0.9);
}
