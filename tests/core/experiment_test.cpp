#include "labecop/experiment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "experiment_fixture.hpp"
#include "labecop/csv.hpp"
#include "labecop/error.hpp"
#include "labecop/json_text.hpp"

using namespace labecop;
using labecop::test_support::expect_same_runs;
using labecop::test_support::ExperimentTest;

TEST_F(ExperimentTest, ResultsDoNotDependOnTheThreadCount) {
  const ExperimentResult one = run_experiment(registry_, plan({"experiment.threads=1"}), {});
  const ExperimentResult two = run_experiment(registry_, plan({"experiment.threads=2"}), {});
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(two.threads, 2);
  ASSERT_EQ(one.runs.size(), 16u);
  EXPECT_TRUE(one.ok());
  expect_same_runs(one, two);
  EXPECT_EQ(one.summary_json, two.summary_json);

  // Common random numbers: run i of each entry has seed derive_seed(11, i);
  // entries a and b differ only in an unused parameter, so they act alike.
  for (std::size_t i = 0; i < 8; ++i) {
    const RunRecord& a = one.runs[i];
    const RunRecord& b = one.runs[8 + i];
    EXPECT_EQ(a.solver_label, "a");
    EXPECT_EQ(b.solver_label, "b");
    EXPECT_EQ(a.seed, derive_seed(11, i));
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.result.discounted_return, b.result.discounted_return);
  }
  // The random policy gives different returns across runs (the seeds differ).
  std::set<double> returns;
  for (std::size_t i = 0; i < 8; ++i) returns.insert(one.runs[i].result.discounted_return);
  EXPECT_GT(returns.size(), 2u);
}

TEST_F(ExperimentTest, SummaryMatchesTheRuns) {
  const ExperimentResult r = run_experiment(registry_, plan(), {});
  ASSERT_EQ(r.summaries.size(), 2u);
  for (std::size_t j = 0; j < 2; ++j) {
    std::vector<double> returns, steps;
    for (const auto& run : r.runs)
      if (run.solver == j) {
        returns.push_back(run.result.discounted_return);
        steps.push_back(run.result.steps);
      }
    const SampleStats st = sample_stats(returns);
    const SolverSummary& s = r.summaries[j];
    EXPECT_EQ(s.runs, 8);
    EXPECT_EQ(s.failed, 0);
    EXPECT_DOUBLE_EQ(s.mean, st.mean);
    EXPECT_DOUBLE_EQ(s.std, st.std);
    EXPECT_DOUBLE_EQ(s.ci95, st.ci95);
    EXPECT_DOUBLE_EQ(s.se, st.std / std::sqrt(8.0));
    double mean_steps = 0;
    for (double x : steps) mean_steps += x / 8.0;
    EXPECT_DOUBLE_EQ(s.mean_steps, mean_steps);
  }
  EXPECT_EQ(r.summaries[1].params_json, "{\"k\":7}");
  // The shape of docs/toml-reference.md, "Summary (--format json)".
  const nlohmann::json j = nlohmann::json::parse(r.summary_json);
  EXPECT_EQ(j.at("model").get<std::string>(), "light_dark_1d");
  EXPECT_EQ(j.at("runs").get<double>(), 8.0);
  EXPECT_EQ(j.at("seed").get<double>(), 11.0);
  const nlohmann::json& results = j.at("results");
  ASSERT_EQ(results.size(), 2u);
  for (const char* key : {"solver", "runs", "mean", "ci95", "std", "mean_steps",
                          "mean_episodes_per_step", "mean_plan_time_s", "params"})
    EXPECT_TRUE(results[0].contains(key)) << key;
  EXPECT_EQ(results[1].at("solver").get<std::string>(), "b");
  EXPECT_DOUBLE_EQ(results[0].at("mean").get<double>(), r.summaries[0].mean);
}

TEST_F(ExperimentTest, JsonLinesRecordsParse) {
  const std::string out = (dir_ / "res" / "runs.jsonl").string();
  RunOptions options;
  options.command_line = "labecop-cli run e.toml";
  const ExperimentResult r =
      run_experiment(registry_, plan({"experiment.output=\"" + out + "\""}), options);
  const auto lines = lines_of(out);
  ASSERT_EQ(lines.size(), 1u + 16u + 1u);
  const nlohmann::json meta = nlohmann::json::parse(lines.front());
  EXPECT_EQ(meta.at("type").get<std::string>(), "meta");
  for (const char* key : {"labecop", "git", "build_type", "compiler", "host", "threads", "seed",
                          "command_line", "effective_config", "fingerprint"})
    EXPECT_TRUE(meta.contains(key)) << key;
  EXPECT_EQ(meta.at("command_line").get<std::string>(), "labecop-cli run e.toml");
  EXPECT_NE(meta.at("effective_config")
                .get<std::string>()
                .find("[[solver]]\nname = \"random\"\nlabel = \"b\""),
            std::string::npos);
  std::set<std::pair<std::string, double>> seen;
  for (std::size_t i = 1; i + 1 < lines.size(); ++i) {
    const nlohmann::json v = nlohmann::json::parse(lines[i]);
    EXPECT_EQ(v.at("type").get<std::string>(), "run");
    const auto run = static_cast<std::uint64_t>(v.at("run").get<double>());
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx",
                  static_cast<unsigned long long>(derive_seed(11, run)));
    EXPECT_EQ(v.at("seed").get<std::string>(), hex);
    EXPECT_TRUE(v.at("error").is_null());
    EXPECT_TRUE(v.at("discounted_return").is_number());
    EXPECT_TRUE(v.at("terminal_reason").get<std::string>() == "terminal" ||
                v.at("terminal_reason").get<std::string>() == "max_steps");
    // One count per LightDark1D action, summing to the steps; the last
    // reward is a step's (-1) or the declaration's (±100).
    const nlohmann::json& counts = v.at("action_counts");
    ASSERT_EQ(counts.size(), 5u);
    double total = 0.0;
    for (const auto& c : counts) total += c.get<double>();
    EXPECT_EQ(total, v.at("steps").get<double>());
    const double last = v.at("final_reward").get<double>();
    EXPECT_TRUE(last == -1.0 || last == 100.0 || last == -100.0) << last;
    seen.insert({v.at("solver").get<std::string>(), v.at("run").get<double>()});
  }
  EXPECT_EQ(seen.size(), 16u);
  const nlohmann::json summary = nlohmann::json::parse(lines.back());
  EXPECT_EQ(summary.at("type").get<std::string>(), "summary");
  EXPECT_EQ(summary.at("results").size(), 2u);
  EXPECT_FALSE(summary.at("cancelled").get<bool>());
  (void)r;
}

TEST_F(ExperimentTest, FailedRunsAreRecordedAndReported) {
  const std::string out = (dir_ / "fail.csv").string();
  const ExperimentResult r = run_experiment(
      registry_, plan({"solver.b.fail_at_step=0", "experiment.output=\"" + out + "\""}), {});
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.failed_runs, 8);
  EXPECT_EQ(r.first_error.rfind("b run ", 0), 0u) << r.first_error;
  EXPECT_NE(r.first_error.find("test planner: asked to fail at step 0"), std::string::npos);
  ASSERT_EQ(r.summaries.size(), 2u);
  EXPECT_EQ(r.summaries[0].runs, 8);
  EXPECT_EQ(r.summaries[1].runs, 0);
  EXPECT_EQ(r.summaries[1].failed, 8);
  EXPECT_TRUE(std::isnan(r.summaries[1].mean));
  const auto contents = read_result_file(out);
  std::size_t errors = 0;
  for (const auto& run : contents.runs)
    if (run.failed()) {
      ++errors;
      EXPECT_NE(run.result.error.find("asked to fail"), std::string::npos);
    }
  EXPECT_EQ(errors, 8u);
}

TEST_F(ExperimentTest, ProgressReportsAndCancels) {
  std::vector<Progress> seen;
  RunOptions options;
  options.progress = [&seen](const Progress& p) {
    seen.push_back(p);
    return p.done < 3;
  };
  const ExperimentResult r = run_experiment(registry_, plan({"experiment.threads=1"}), options);
  EXPECT_TRUE(r.cancelled);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.new_runs, 3);
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[0].done, 1);
  EXPECT_EQ(seen[2].done, 3);
  EXPECT_EQ(seen[0].total, 16);
  EXPECT_EQ(seen[0].solver_label, "a");  // run 0 of a, then run 0 of b
  EXPECT_EQ(seen[1].solver_label, "b");
  EXPECT_DOUBLE_EQ(seen[0].running_mean, r.runs[0].result.discounted_return);
  EXPECT_GE(seen[2].eta_s, 0.0);

  std::atomic<bool> cancel{true};
  RunOptions stopped;
  stopped.cancel = &cancel;
  EXPECT_EQ(run_experiment(registry_, plan(), stopped).new_runs, 0);
}

TEST_F(ExperimentTest, SolverSelectionAndSweeps) {
  RunOptions only_b;
  only_b.solvers = {"b"};
  const ExperimentResult r = run_experiment(registry_, plan(), only_b);
  ASSERT_EQ(r.summaries.size(), 1u);
  EXPECT_EQ(r.summaries[0].solver_label, "b");
  EXPECT_EQ(r.runs.size(), 8u);
  only_b.solvers = {"c"};
  EXPECT_THROW(run_experiment(registry_, plan(), only_b), Error);

  std::ofstream(path_, std::ios::app)
      << "\n[[sweep]]\nkey = \"model.params.light\"\nvalues = [2, 8]\n";
  const ExperimentResult s = run_experiment(registry_, plan({"experiment.runs=2"}), {});
  ASSERT_EQ(s.summaries.size(), 4u);
  EXPECT_EQ(s.summaries[0].point_label, "model.params.light=2");
  EXPECT_EQ(s.summaries[2].point_label, "model.params.light=8");
  EXPECT_EQ(s.summaries[3].solver_label, "b");
  const nlohmann::json j = nlohmann::json::parse(s.summary_json);
  EXPECT_EQ(j.at("results")[2].at("sweep").at("model.params.light").get<double>(), 8.0);
}

// Result files keep the bytes of earlier versions: shortest round-trip
// numbers (17, not nlohmann's 17.0), NaN as null and ±inf as strings.
TEST(JsonText, NumbersEscapesAndKeyOrder) {
  nlohmann::ordered_json j;
  j["s"] = "a\"b\\c\n\x01";
  j["nan"] = json_number(std::nan(""));
  j["inf"] = json_number(-INFINITY);
  j["x"] = json_number(0.1);
  j["whole"] = json_number(-17.0);
  j["small"] = json_number(0.0001);
  j["big"] = std::uint64_t{18446744073709551615ULL};
  j["list"] = nlohmann::ordered_json::array({1, true, nullptr});
  EXPECT_EQ(json_text(j),
            "{\"s\":\"a\\\"b\\\\c\\n\\u0001\",\"nan\":null,\"inf\":\"-inf\",\"x\":0.1,"
            "\"whole\":-17,\"small\":1e-04,\"big\":18446744073709551615,\"list\":[1,true,null]}");
  const double third = 1.0 / 3.0;
  EXPECT_EQ(nlohmann::json::parse(json_text(nlohmann::json(third))).get<double>(), third);
  EXPECT_TRUE(std::isinf(number_from_json(nlohmann::json::parse(json_text(j))["inf"])));
}

TEST(Csv, QuotingAndSplitting) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two lines\"");  // one record per line
  EXPECT_EQ(csv_number(INFINITY), "");
  EXPECT_EQ(csv_number(200.0), "200");
  const std::vector<std::string> fields = {"a", "b,c", "d\"e", ""};
  EXPECT_EQ(csv_split("a,\"b,c\",\"d\"\"e\","), fields);
}

TEST_F(ExperimentTest, TracesRecordEveryStepOfEveryRun) {
  const std::string trace = (dir_ / "trace.jsonl").string();
  RunOptions options;
  options.trace_path = trace;
  options.trace_particles = 5;
  const ExperimentResult r = run_experiment(registry_, plan(), options);
  const auto lines = lines_of(trace);
  ASSERT_FALSE(lines.empty());
  const nlohmann::json head = nlohmann::json::parse(lines.front());
  EXPECT_EQ(head.at("type").get<std::string>(), "trace_meta");
  EXPECT_EQ(head.at("model").get<std::string>(), "light_dark_1d");
  EXPECT_EQ(head.at("actions").size(), 5u);
  // Per (solver, run): the step records, in step order, add up to the run.
  std::map<std::pair<std::string, double>, std::pair<int, double>> per_run;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const nlohmann::json v = nlohmann::json::parse(lines[i]);
    ASSERT_EQ(v.at("type").get<std::string>(), "step");
    auto& [steps, reward] = per_run[{v.at("solver").get<std::string>(), v.at("run").get<double>()}];
    EXPECT_EQ(v.at("t").get<double>(), steps);
    ++steps;
    reward += v.at("reward").get<double>();
    EXPECT_EQ(v.at("state").size(), 1u);
    EXPECT_EQ(v.at("observation").size(), 1u);
    EXPECT_LE(v.at("belief").size(), 5u);
    EXPECT_GE(v.at("belief").size(), 1u);
    EXPECT_EQ(v.at("belief")[0].size(), 1u);
  }
  ASSERT_EQ(per_run.size(), r.runs.size());
  for (const RunRecord& rec : r.runs) {
    const auto& [steps, reward] = per_run.at({rec.solver_label, static_cast<double>(rec.run)});
    EXPECT_EQ(steps, rec.result.steps);
    EXPECT_NEAR(reward, rec.result.undiscounted_return, 1e-9);
    EXPECT_TRUE(rec.result.trace.empty()) << "traces are written, not kept in memory";
  }
}
