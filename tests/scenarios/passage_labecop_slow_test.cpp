// LABECOP on Passage with the shared default leaf (the open-loop lane value
// under the prior, docs/scenarios.md §Passage.5) at a fixed episode budget. Slow (100
// runs at 3000 episodes per step): ctest label "slow", skip with `ctest -LE slow`.
#include "passage_runs.hpp"

using namespace labecop;
using namespace labecop::passage_runs;

TEST(LabecopPassageSlow, LaneLeafBeatsNeverScanAndScans) {
  const int runs = 100;
  const std::int64_t episodes = 3000;
  const double c = 1000.0;  // the prototype's best on this design (docs/scenarios.md §Passage.7);
                            // the paper's is 420
  const Summary s = run_many(PassageLeaf::lane, runs, episodes, c, 1);
  print("lane", s, episodes, c);
  // The prototype (docs/scenarios.md §Passage.7) measured 458.1 ± 57.7 here and an exploratory run
  // on other seeds 425.6 ± 63.7: the mean is about 2-3 standard errors above the never-scan value,
  // so the point estimate is what we can require at this budget without a flaky bound; the interval
  // is printed.
  EXPECT_GT(s.mean, kNeverScanValue);
  EXPECT_LT(s.mean, kBestPossible);
  EXPECT_GE(s.scans_per_run, 1.0);
  EXPECT_GE(s.runs_with_scan, 0.8);
  EXPECT_GE(s.goal_rate, 0.85);
}
