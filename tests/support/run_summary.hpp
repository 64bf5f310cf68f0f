// What the statistical tests assert on after many seeded runs: the mean ± 95%
// half-width of the discounted returns (labecop::sample_stats) and the mean
// number of steps.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "labecop/simulator.hpp"
#include "labecop/statistics.hpp"

namespace run_testing {

struct RunSummary {
  double mean = 0.0, ci95 = 0.0, mean_steps = 0.0;
  int runs = 0;
};

inline RunSummary summarise(const std::vector<double>& returns, double steps) {
  const labecop::SampleStats stats = labecop::sample_stats(returns);
  RunSummary s;
  s.runs = static_cast<int>(stats.n);
  s.mean = stats.mean;
  s.ci95 = stats.ci95;
  s.mean_steps = steps / s.runs;
  return s;
}

// Runs 0 .. runs - 1, run i with seed i and the planner make_planner(the
// planner seed of i); a run that ends in error fails the test.
template <class MakePlanner>
RunSummary run_seeded(const labecop::Model& model, const labecop::SimOptions& sim, int runs,
                      MakePlanner make_planner) {
  std::vector<double> returns;
  double steps = 0.0;
  for (int run = 0; run < runs; ++run) {
    const auto seed = static_cast<std::uint64_t>(run);
    const auto planner = make_planner(labecop::RunSeeds::of(seed).planner);
    const labecop::RunResult r = labecop::simulate_run(model, *planner, sim, seed);
    EXPECT_NE(r.terminal_reason, "error") << r.error;
    returns.push_back(r.discounted_return);
    steps += r.steps;
  }
  return summarise(returns, steps);
}

}  // namespace run_testing
