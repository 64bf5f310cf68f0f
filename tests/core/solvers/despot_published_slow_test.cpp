// DESPOT against the published DESPOT numbers at the C++ code's defaults
// (K = 500, D = 90, λ = 0.01), with fixed trial budgets so the runs are
// reproducible. Minutes of CPU: labelled slow (`ctest -L slow`; `-LE slow` skips it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "labecop/simulator.hpp"
#include "rock_sample/rock_sample.hpp"
#include "solvers/despot.hpp"
#include "tag/tag.hpp"

using namespace labecop;

namespace {

struct Summary {
  double mean, ci;
};

Summary run_many(const Model& m, std::int64_t trials, int runs) {
  DespotOptions o;  // the defaults: K = 500, D = 90, λ = 0.01, ξ = 0.95
  SimOptions opt;
  opt.budget.episodes = trials;
  double sum = 0, sq = 0;
  for (int run = 0; run < runs; ++run) {
    DespotPlanner planner(m, o, RunSeeds::of(std::uint64_t(run)).planner);
    const RunResult r = simulate_run(m, planner, opt, std::uint64_t(run));
    EXPECT_NE(r.terminal_reason, "error") << r.error;
    sum += r.discounted_return;
    sq += r.discounted_return * r.discounted_return;
  }
  const double mean = sum / runs;
  return {mean, 1.96 * std::sqrt(std::max(0.0, (sq - runs * mean * mean) / (runs - 1) / runs))};
}

}  // namespace

// Published (Ye et al., JAIR 2017, from memory in docs/scenarios.md §DespotCode): about 20.9.
TEST(DespotPublished, RockSample7x8) {
  RockSample m;
  const Summary s = run_many(m, 100, 20);
  std::printf("DESPOT RockSample(7,8) K=500, 100 trials/step: %.2f +- %.2f over 20 runs\n", s.mean,
              s.ci);
  EXPECT_GT(s.mean, 17.5);
}

// Published: about -6.3.
TEST(DespotPublished, Tag) {
  Tag m;
  const Summary s = run_many(m, 20, 20);
  std::printf("DESPOT Tag K=500, 20 trials/step: %.2f +- %.2f over 20 runs\n", s.mean, s.ci);
  EXPECT_GT(s.mean, -9.5);
}
