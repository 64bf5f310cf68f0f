// The experiment of the runner tests (tests/core/experiment_test.cpp,
// resume_test.cpp): two test solvers on LightDark1D, each test in its own
// temporary folder.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "labecop/config.hpp"
#include "labecop/experiment.hpp"
#include "test_planners.hpp"

namespace labecop::test_support {

inline const char* const kExperiment = R"(
[model]
scenario = "light_dark_1d"

[[solver]]
name = "random"
label = "a"

[[solver]]
name = "random"
label = "b"
k = 7

[planning]
time_s = 0
episodes = 20
particles = 200

[experiment]
runs = 8
seed = 11
max_steps = 12
)";

class ExperimentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("labecop_experiment_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "e.toml").string();
    std::ofstream(path_) << kExperiment;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  ExperimentPlan plan(std::vector<std::string> sets = {}) {
    std::vector<Override> overrides;
    for (const auto& s : sets) overrides.push_back(parse_override(s));
    return load_experiment(registry_, {path_, std::nullopt, overrides});
  }

  static std::vector<std::string> lines_of(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }

  std::filesystem::path dir_;
  std::string path_;
  Registry registry_ = test_registry();
};

inline void expect_same_runs(const ExperimentResult& x, const ExperimentResult& y) {
  ASSERT_EQ(x.runs.size(), y.runs.size());
  for (std::size_t i = 0; i < x.runs.size(); ++i) {
    const RunRecord& a = x.runs[i];
    const RunRecord& b = y.runs[i];
    EXPECT_EQ(a.solver_label, b.solver_label);
    EXPECT_EQ(a.run, b.run);
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.result.discounted_return, b.result.discounted_return) << a.solver_label << a.run;
    EXPECT_EQ(a.result.undiscounted_return, b.result.undiscounted_return);
    EXPECT_EQ(a.result.steps, b.result.steps);
    EXPECT_EQ(a.result.mean_episodes, b.result.mean_episodes);
    EXPECT_EQ(a.result.terminal_reason, b.result.terminal_reason);
  }
}

}  // namespace labecop::test_support
