// LABECOP on LightDark1D at a fixed episode budget: a statistical bound with
// fixed seeds (see the justification next to the bound), over 30 runs in
// labecop_light_dark_test.cpp and over 100 in labecop_light_dark_slow_test.cpp.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "labecop/registry.hpp"
#include "labecop/simulator.hpp"
#include "labecop/solvers/labecop.hpp"
#include "light_dark_1d/light_dark_1d.hpp"
#include "run_summary.hpp"

namespace labecop::light_dark_runs {

inline run_testing::RunSummary run_many(int runs, std::int64_t episodes, double c,
                                        std::uint64_t seed) {
  LightDark1D m;
  LabecopOptions o;
  o.c = c;
  std::vector<double> returns;
  double steps = 0;
  for (int i = 0; i < runs; ++i) {
    const std::uint64_t run_seed = derive_seed(seed, static_cast<std::uint64_t>(i));
    LabecopPlanner p(m, o, RunSeeds::of(run_seed).planner);
    SimOptions so;
    so.budget = {0.0, episodes};
    so.particles = 1000;
    const RunResult r = simulate_run(m, p, so, run_seed);
    EXPECT_EQ(r.terminal_reason, "terminal") << r.error;
    returns.push_back(r.discounted_return);
    steps += r.steps;
  }
  return run_testing::summarise(returns, steps);
}

inline void expect_beats_every_open_loop_policy(int runs) {
  const run_testing::RunSummary s = run_many(runs, 1000, 20.0, 1);
  std::printf("labecop light_dark_1d: %d runs, 1000 episodes/step: %.2f +- %.2f, %.1f steps\n",
              runs, s.mean, s.ci95, s.mean_steps);
  // The best open-loop policy we know uses the clamp: nine moves of -10 put
  // every state of b0 (-30..30) at -60, six moves of +10 bring it to 0, then
  // declare: -(1 - γ^15)/(1 - γ) + 100·γ^15 = 35.6. Fewer moves leave the
  // position uncertain and a wrong declaration costs 200 against +100. The
  // prototype of docs/solvers.md §Decisions (P1) measured 47.0 ± 4.6 at this budget (100 runs). We
  // require a mean above 40 over these fixed seeds: the open-loop value plus a margin of 4.4, so a
  // LABECOP that stops using the light's observations fails.
  const double g15 = std::pow(0.95, 15);
  const double open_loop = -(1 - g15) / 0.05 + 100 * g15;
  EXPECT_NEAR(open_loop, 35.6, 0.05);
  EXPECT_GT(s.mean, open_loop + 4.4);
  EXPECT_LT(s.mean, 78.44);  // the fully observed mean of V* over b0 bounds every policy
}

}  // namespace labecop::light_dark_runs
