// "Same seed, same results, whatever the thread count" for one experiment:
// the experiment file `toml` runs through the runner once on one thread and
// once on two, and every run must agree exactly (return and episodes).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "labecop/config.hpp"
#include "labecop/experiment.hpp"
#include "labecop/scenarios.hpp"

namespace run_testing {

inline void expect_same_runs_on_one_and_two_threads(const std::string& toml,
                                                    std::size_t expected_runs) {
  const auto dir = std::filesystem::path(::testing::TempDir()) /
                   ("thread_count_" +
                    std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "e.toml").string();
  std::ofstream(path) << toml;
  labecop::Registry registry;
  labecop::register_native_scenarios(registry);
  labecop::ExperimentResult r[2];
  for (int threads = 1; threads <= 2; ++threads) {
    const std::vector<labecop::Override> sets{
        labecop::parse_override("experiment.threads=" + std::to_string(threads))};
    r[threads - 1] = labecop::run_experiment(
        registry, labecop::load_experiment(registry, {path, std::nullopt, sets}), {});
  }
  std::filesystem::remove_all(dir);
  ASSERT_EQ(r[0].runs.size(), expected_runs);
  ASSERT_EQ(r[1].runs.size(), expected_runs);
  for (std::size_t i = 0; i < expected_runs; ++i) {
    EXPECT_FALSE(r[0].runs[i].failed()) << r[0].first_error;
    EXPECT_EQ(r[0].runs[i].result.discounted_return, r[1].runs[i].result.discounted_return) << i;
    EXPECT_EQ(r[0].runs[i].result.mean_episodes, r[1].runs[i].result.mean_episodes) << i;
  }
}

}  // namespace run_testing
