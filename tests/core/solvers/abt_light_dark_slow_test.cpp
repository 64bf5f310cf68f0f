// ABT on LightDark1D at 300,000 episodes per step (c 300, width 1, 13 seeded
// runs), where the default estimator falls to ~28 (docs/results.md
// §LightDark1D, "ABT's fall with more search"): with min_action_visits = 5
// the particle-starved belief nodes lose their optimism and ABT stays at its
// 20,000-episode level. Minutes of CPU: ctest label "slow".
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "labecop/simulator.hpp"
#include "light_dark_1d/light_dark_1d.hpp"
#include "run_summary.hpp"
#include "tree_solver_testing.hpp"

using namespace labecop;
using namespace tree_testing;

TEST(AbtLightDarkSlow, MinActionVisitsKeepsTheLevelAtThreeHundredThousandEpisodes) {
  LightDark1D m;
  Params params = with_c(300.0);
  params.set("discretisation.kind", std::string("grid"));
  params.set("discretisation.width", 1.0);
  params.set("min_action_visits", std::int64_t{5});
  std::vector<double> returns;
  double steps = 0;
  for (int i = 0; i < 13; ++i) {
    const std::uint64_t run_seed = derive_seed(1, static_cast<std::uint64_t>(i));
    const auto planner = make_planner("abt", m, params, RunSeeds::of(run_seed).planner);
    SimOptions so;
    so.budget = {0.0, 300000};
    so.particles = 1000;
    const RunResult r = simulate_run(m, *planner, so, run_seed);
    EXPECT_EQ(r.terminal_reason, "terminal") << r.error;
    returns.push_back(r.discounted_return);
    steps += r.steps;
  }
  const run_testing::RunSummary s = run_testing::summarise(returns, steps);
  std::printf(
      "abt light_dark_1d min_action_visits 5: 13 runs, 300000 episodes/step: %.2f +- %.2f, "
      "%.1f steps\n",
      s.mean, s.ci95, s.mean_steps);
  // The CLI measured 57.95 ± 6.78 on these seeds; the default estimator gets
  // 27.78 ± 17.54 and the best open-loop policy 35.6. Above 50 fails a fall
  // back to the default's level by several of its standard errors.
  EXPECT_GT(s.mean, 50.0);
  EXPECT_LT(s.mean, 78.44);  // the fully observed mean of V* over b0 bounds every policy
}
