// LABECOP on Passage with the belief-level leaf (docs/scenarios.md §Passage.5
// "lane_path_belief") at a fixed episode budget: it must beat the best
// never-SCAN policy and it must scan. The default-leaf version of this test is
// passage_labecop_slow_test.cpp (ctest label "slow").
#include "passage_runs.hpp"

using namespace labecop;
using namespace labecop::passage_runs;

TEST(LabecopPassage, PathBeliefLeafBeatsNeverScanAndScans) {
  const int runs = 100;
  const std::int64_t episodes = 1000;
  const double c = 1000.0;  // the prototype's best on this design (docs/scenarios.md §Passage.7);
                            // the paper's is 420
  const Summary s = run_many(PassageLeaf::lane_path_belief, runs, episodes, c, 1);
  print("lane_path_belief", s, episodes, c);
  // The whole 95% interval above the never-scan value (355.1, exact): a
  // LABECOP that does not use its SCAN readings cannot exceed 355.1 in
  // expectation. An exploratory run of this configuration on other seeds
  // gave 510.8 ± 45.2, so the bound leaves about 4 standard errors.
  EXPECT_GT(s.mean - s.ci95, kNeverScanValue);
  EXPECT_LT(s.mean, kBestPossible);
  // Scanning is how it gets there (the prototype of docs/scenarios.md §Passage.7: 1.7 scans per
  // run).
  EXPECT_GE(s.scans_per_run, 1.0);
  EXPECT_GE(s.runs_with_scan, 0.8);
  EXPECT_GE(s.goal_rate, 0.9);
}
