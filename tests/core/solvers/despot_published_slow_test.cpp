// DESPOT against the published DESPOT numbers at the C++ code's defaults
// (K = 500, D = 90, λ = 0.01), with fixed trial budgets so the runs are
// reproducible. Minutes of CPU: labelled slow (`ctest -L slow`; `-LE slow` skips it).
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "labecop/simulator.hpp"
#include "rock_sample/rock_sample.hpp"
#include "run_summary.hpp"
#include "solvers/despot.hpp"
#include "tag/tag.hpp"

using namespace labecop;

namespace {

run_testing::RunSummary run_many(const Model& m, std::int64_t trials, int runs) {
  const DespotOptions o;  // the defaults: K = 500, D = 90, λ = 0.01, ξ = 0.95
  SimOptions opt;
  opt.budget.episodes = trials;
  return run_testing::run_seeded(m, opt, runs, [&](std::uint64_t planner_seed) {
    return std::make_unique<DespotPlanner>(m, o, planner_seed);
  });
}

}  // namespace

// Published (Ye et al., JAIR 2017, from memory in docs/scenarios.md §DespotCode): about 20.9.
TEST(DespotPublished, RockSample7x8) {
  RockSample m;
  const run_testing::RunSummary s = run_many(m, 100, 20);
  std::printf("DESPOT RockSample(7,8) K=500, 100 trials/step: %.2f +- %.2f over 20 runs\n", s.mean,
              s.ci95);
  EXPECT_GT(s.mean, 17.5);
}

// Published: about -6.3.
TEST(DespotPublished, Tag) {
  Tag m;
  const run_testing::RunSummary s = run_many(m, 20, 20);
  std::printf("DESPOT Tag K=500, 20 trials/step: %.2f +- %.2f over 20 runs\n", s.mean, s.ci95);
  EXPECT_GT(s.mean, -9.5);
}
