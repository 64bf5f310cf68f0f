// DESPOT on Passage with the paper's K = 300 and D = 8 (docs/solvers.md §Shared.10) at a
// fixed trial budget. Its bounds are the scenario's (V_FO above, the prior lane
// policy below), so it must beat the never-SCAN policy and it must scan.
#include "passage_runs.hpp"
#include "tree_solver_testing.hpp"

using namespace labecop;
using namespace labecop::passage_runs;

TEST(DespotPassage, BeatsNeverScanAndScans) {
  const Passage model;
  Params p;
  p.set("num_scenarios", std::int64_t{300});
  p.set("search_depth", std::int64_t{8});
  p.set("lambda", 0.01);
  p.set("discretisation.kind", std::string("distance"));
  p.set("discretisation.threshold", 0.1);
  const int runs = 60;
  const std::int64_t trials = 300;
  const Summary s =
      run_many_with(model, runs, trials, 1, [&](const Passage& m, std::uint64_t seed) {
        return tree_testing::make_planner("despot", m, p, seed);
      });
  std::printf(
      "despot passage: %d runs, %lld trials/step: %.1f +- %.1f, %.2f scans/run, goal %.2f\n",
      s.runs, static_cast<long long>(trials), s.mean, s.ci95, s.scans_per_run, s.goal_rate);
  // The 100-run, 3000-trial experiment gave 517.5 ± 56.2 with 1.54 scans/run
  // and 96% goals (docs/results.md); 30 runs at 300 trials gave 502.5 ± 136.
  EXPECT_GT(s.mean - s.ci95, kNeverScanValue);
  EXPECT_LT(s.mean, kBestPossible);
  EXPECT_GE(s.scans_per_run, 0.8);
  EXPECT_GE(s.goal_rate, 0.85);
}
