// Seeded LABECOP runs on Passage at a fixed episode budget, summarised, for the
// statistical tests in passage_labecop_test.cpp and passage_labecop_slow_test.cpp.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <memory>
#include <vector>

#include "labecop/simulator.hpp"
#include "labecop/solvers/labecop.hpp"
#include "labecop/statistics.hpp"
#include "passage/passage.hpp"

namespace labecop::passage_runs {

// docs/scenarios.md §Passage.6: lane 1 (or 7) straight up, exact.
constexpr double kNeverScanValue = 355.1;
// No policy beats the 5-move FORWARD path through lane 4: -(1 - γ^4)/(1 - γ) + 1000 γ^4.
constexpr double kBestPossible = 810.8;

struct Summary {
  int runs = 0;
  double mean = 0.0, ci95 = 0.0;
  double scans_per_run = 0.0, runs_with_scan = 0.0, goal_rate = 0.0, steps = 0.0;
  int depletions = 0;  // SIR updates that found no surviving particle
  int collisions = 0;  // runs that ended with the collision reward
  std::vector<double> returns;  // per run, in seed order
};

// Runs `runs` seeded runs with planners from make_planner(model, planner_seed),
// the real belief rejuvenated with `rejuvenation_moves` (docs/solvers.md §Shared.2).
template <class MakePlanner>
Summary run_many_with(const Passage& model, int runs, std::int64_t episodes, std::uint64_t seed,
                      MakePlanner make_planner, int rejuvenation_moves = 0) {
  SimOptions sim;
  sim.budget = {0.0, episodes};
  sim.particles = 1000;
  sim.rejuvenation_moves = rejuvenation_moves;
  Summary s;
  s.runs = runs;
  std::vector<double> returns;
  for (int i = 0; i < runs; ++i) {
    const std::uint64_t run_seed = derive_seed(seed, static_cast<std::uint64_t>(i));
    auto planner = make_planner(model, RunSeeds::of(run_seed).planner);
    const RunResult r = simulate_run(model, *planner, sim, run_seed);
    EXPECT_NE(r.terminal_reason, "error") << r.error;
    returns.push_back(r.discounted_return);
    const int scans = r.action_counts[Passage::kScan];
    s.scans_per_run += scans;
    s.runs_with_scan += scans > 0;
    s.steps += r.steps;
    s.depletions += r.depletions;
    s.goal_rate += r.terminal_reason == "terminal" && r.final_reward == 1000.0;
    s.collisions += r.terminal_reason == "terminal" && r.final_reward == -1000.0;
  }
  s.returns = returns;
  const SampleStats stats = sample_stats(returns);
  s.mean = stats.mean;
  s.ci95 = stats.ci95;
  s.scans_per_run /= runs;
  s.runs_with_scan /= runs;
  s.goal_rate /= runs;
  s.steps /= runs;
  return s;
}

inline Summary run_many(PassageLeaf leaf, int runs, std::int64_t episodes, double c,
                        std::uint64_t seed) {
  PassageConfig config;
  config.leaf = leaf;
  const Passage model(config);
  LabecopOptions options;
  options.c = c;
  return run_many_with(model, runs, episodes, seed, [&](const Passage& m, std::uint64_t s) {
    return std::make_unique<LabecopPlanner>(m, options, s);
  });
}

inline void print(const char* label, const Summary& s, std::int64_t episodes, double c) {
  std::printf(
      "labecop passage %s: %d runs, %lld episodes/step, c = %.0f: %.1f +- %.1f (95%% CI), "
      "%.2f scans/run, %.0f%% of runs scan, goal rate %.2f, %.1f steps, %d SIR depletions\n",
      label, s.runs, static_cast<long long>(episodes), c, s.mean, s.ci95, s.scans_per_run,
      100.0 * s.runs_with_scan, s.goal_rate, s.steps, s.depletions);
}

}  // namespace labecop::passage_runs
