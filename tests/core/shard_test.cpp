// Shards of an experiment merged by merge_result_files equal the unsharded
// experiment: per-run records and summary (all but plan times), sweeps
// included, in both result-file formats.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "experiment_fixture.hpp"
#include "labecop/error.hpp"
#include "labecop/experiment.hpp"

using namespace labecop;
using labecop::test_support::expect_same_runs;
using labecop::test_support::ExperimentTest;

namespace {

void expect_same_summary(const SolverSummary& a, const SolverSummary& b) {
  EXPECT_EQ(a.point_label, b.point_label);
  EXPECT_EQ(a.solver_label, b.solver_label);
  EXPECT_EQ(a.runs, b.runs);
  EXPECT_EQ(a.failed, b.failed);
  EXPECT_EQ(a.mean, b.mean);
  EXPECT_EQ(a.ci95, b.ci95);
  EXPECT_EQ(a.std, b.std);
  EXPECT_EQ(a.se, b.se);
  EXPECT_EQ(a.mean_steps, b.mean_steps);
  EXPECT_EQ(a.mean_episodes_per_step, b.mean_episodes_per_step);
  EXPECT_EQ(a.actions_per_run, b.actions_per_run);
  EXPECT_EQ(a.params_json, b.params_json);
}

}  // namespace

class ShardTest : public ExperimentTest {
 protected:
  // The fixture's experiment with a sweep over b's unused parameter.
  ExperimentPlan swept(const std::string& out) {
    std::ofstream(path_, std::ios::app) << "\n[[sweep]]\nkey = \"solver.b.k\"\nvalues = [7, 9]\n";
    return plan({"experiment.threads=2", "experiment.output=\"" + out + "\""});
  }
};

TEST_F(ShardTest, AnySplitMergedEqualsTheUnshardedExperiment) {
  for (const std::string ext : {".jsonl", ".csv"}) {
    const ExperimentResult whole =
        run_experiment(registry_, swept((dir_ / ("whole" + ext)).string()), {});
    std::ofstream(path_) << test_support::kExperiment;  // swept() appends the sweep again
    ASSERT_EQ(whole.runs.size(), 32u);
    for (std::int64_t n = 1; n <= 5; ++n) {
      std::vector<std::string> files;
      std::set<std::tuple<std::string, std::string, std::int64_t>> seen;
      for (std::int64_t k = 1; k <= n; ++k) {
        files.push_back(
            (dir_ / ("shard" + std::to_string(k) + "of" + std::to_string(n) + ext)).string());
        RunOptions share;
        share.shard_index = k;
        share.shard_count = n;
        const ExperimentResult part = run_experiment(registry_, swept(files.back()), share);
        std::ofstream(path_) << test_support::kExperiment;
        for (const RunRecord& r : part.runs)
          EXPECT_TRUE(seen.insert({r.point_label, r.solver_label, r.run}).second)
              << "a run in two shards";
      }
      EXPECT_EQ(seen.size(), 32u) << n << " shards";
      const MergedResults merged = merge_result_files(registry_, files);
      EXPECT_TRUE(merged.warnings.empty());
      expect_same_runs(whole, merged.result);
      ASSERT_EQ(merged.result.summaries.size(), 4u);
      for (std::size_t i = 0; i < 4; ++i)
        expect_same_summary(whole.summaries[i], merged.result.summaries[i]);
    }
  }
}

TEST_F(ShardTest, RunRangeAndPointSelectTheirRuns) {
  RunOptions share;
  share.run_from = 3;
  share.run_to = 6;
  share.points = {"1"};
  const ExperimentResult part = run_experiment(registry_, swept(""), share);
  ASSERT_EQ(part.runs.size(), 6u);
  for (const RunRecord& r : part.runs) {
    EXPECT_EQ(r.point, 1u);
    EXPECT_GE(r.run, 3);
    EXPECT_LT(r.run, 6);
  }
  ASSERT_EQ(part.summaries.size(), 2u);
  EXPECT_EQ(part.summaries[0].runs, 3);
  std::ofstream(path_) << test_support::kExperiment;
  share.points = {"solver.b.k=10"};
  try {
    run_experiment(registry_, swept(""), share);
    FAIL() << "an unknown point runs";
  } catch (const Error& e) {
    EXPECT_EQ(
        std::string(e.what()).rfind("--point solver.b.k=10: the experiment has no such sweep point "
                                    "(an index from 0 to 1 or a label: solver.b.k=7; solver.b.k=9)",
                                    0),
        0u)
        << e.what();
  }
}

TEST_F(ShardTest, FilesOfAnotherConfigurationAreRefused) {
  const std::string one = (dir_ / "one.jsonl").string();
  const std::string other = (dir_ / "other.jsonl").string();
  run_experiment(registry_, plan({"experiment.output=\"" + one + "\""}), {});
  run_experiment(registry_, plan({"experiment.output=\"" + other + "\"", "experiment.seed=12"}),
                 {});
  try {
    merge_result_files(registry_, {one, other});
    FAIL() << "merged";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "'" + other + "' was written by a different configuration than '" + one + "'"),
              std::string::npos)
        << e.what();
  }
}
