// --resume (docs/toml-reference.md, "Resume"): finished runs are skipped, a
// last line without its newline is run again in both formats, and run records
// that no matching meta record vouches for are refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "experiment_fixture.hpp"
#include "labecop/error.hpp"
#include "labecop/experiment.hpp"

using namespace labecop;
using labecop::test_support::expect_same_runs;

namespace {

class ResumeTest : public labecop::test_support::ExperimentTest {
 protected:
  std::string out_path(const std::string& name, const char* ext) const {
    return (dir_ / (name + "." + ext)).string();
  }
  static std::string set_out(const std::string& out) { return "experiment.output=\"" + out + "\""; }
  static RunOptions resume() {
    RunOptions options;
    options.resume = true;
    return options;
  }
  // Writes `lines`, each with its newline, then `tail` without one.
  static void write_file(const std::string& path, const std::vector<std::string>& lines,
                         const std::string& tail = "") {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    for (const std::string& line : lines) out << line << '\n';
    out << tail;
  }
  // The message of the Error that resuming `plan` throws, "" when none.
  std::string resume_error(const ExperimentPlan& p) {
    try {
      run_experiment(registry_, p, resume());
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
};

// Each (solver, run) of the file once, as a set.
std::set<std::pair<std::string, std::int64_t>> runs_in(const std::string& path) {
  std::set<std::pair<std::string, std::int64_t>> out;
  const ResultFileContents contents = read_result_file(path);
  for (const RunRecord& r : contents.runs) EXPECT_TRUE(out.insert({r.solver_label, r.run}).second);
  return out;
}

}  // namespace

TEST_F(ResumeTest, SkipsFinishedRuns) {
  for (const char* ext : {"jsonl", "csv"}) {
    const std::string out = (dir_ / (std::string("resume.") + ext)).string();
    const std::string set_out = "experiment.output=\"" + out + "\"";
    RunOptions resume;
    resume.resume = true;
    const ExperimentResult first =
        run_experiment(registry_, plan({set_out, "experiment.runs=3"}), resume);
    EXPECT_EQ(first.new_runs, 6);
    EXPECT_EQ(first.resumed_runs, 0);
    const ExperimentResult second = run_experiment(
        registry_, plan({set_out, "experiment.runs=8", "experiment.threads=2"}), resume);
    EXPECT_EQ(second.resumed_runs, 6) << ext;
    EXPECT_EQ(second.new_runs, 10) << ext;
    const ExperimentResult third = run_experiment(registry_, plan({set_out}), resume);
    EXPECT_EQ(third.new_runs, 0) << ext;
    EXPECT_EQ(third.resumed_runs, 16) << ext;

    // Read back, the file holds each run once, and the summary over resumed
    // runs equals that of one uninterrupted experiment.
    const ResultFileContents contents = read_result_file(out);
    EXPECT_EQ(contents.runs.size(), 16u) << ext;
    for (const RunRecord& rec : contents.runs) {
      const RunRecord* same = nullptr;
      for (const RunRecord& t : third.runs)
        if (t.solver_label == rec.solver_label && t.run == rec.run) same = &t;
      ASSERT_NE(same, nullptr);
      EXPECT_EQ(rec.result.action_counts, same->result.action_counts) << ext;
      EXPECT_EQ(rec.result.final_reward, same->result.final_reward) << ext;
    }
    ASSERT_EQ(third.summaries[0].actions_per_run.size(), 5u);
    const ExperimentResult fresh = run_experiment(registry_, plan(), {});
    expect_same_runs(third, fresh);
    ASSERT_EQ(third.summaries.size(), 2u);
    EXPECT_DOUBLE_EQ(third.summaries[0].mean, fresh.summaries[0].mean) << ext;
    EXPECT_DOUBLE_EQ(third.summaries[1].ci95, fresh.summaries[1].ci95) << ext;

    // Another configuration may not add to this file.
    EXPECT_THROW(run_experiment(registry_, plan({set_out, "experiment.seed=12"}), resume), Error);
  }
}

// A killed writer leaves a last line without its newline. Whether it is cut
// short or complete, the reader does not count it and resuming truncates it
// and runs it again: the file ends with every run once, as many as the
// summary counts.
TEST_F(ResumeTest, ALastLineWithoutItsNewlineIsRunAgain) {
  for (const char* ext : {"jsonl", "csv"})
    for (const bool complete : {true, false}) {
      const std::string out = out_path(complete ? "no_newline" : "torn", ext);
      const ExperimentResult fresh = run_experiment(registry_, plan({set_out(out)}), {});
      std::vector<std::string> lines = lines_of(out);
      lines.pop_back();  // the summary: the writer was killed before it
      const std::string last = lines.back();
      lines.pop_back();
      write_file(out, lines, complete ? last : last.substr(0, last.size() / 2));
      EXPECT_EQ(read_result_file(out).runs.size(), 15u) << ext << complete;

      const ExperimentResult resumed = run_experiment(registry_, plan({set_out(out)}), resume());
      EXPECT_EQ(resumed.resumed_runs, 15) << ext << complete;
      EXPECT_EQ(resumed.new_runs, 1) << ext << complete;
      expect_same_runs(resumed, fresh);
      EXPECT_EQ(runs_in(out).size(), 16u) << ext << complete;
      EXPECT_EQ(resumed.summaries[0].runs + resumed.summaries[1].runs, 16);
    }
}

// The case: records written with seed 7, their meta record gone,
// resumed with another seed and solver parameter. Without a meta record no
// configuration can vouch for them, so even the same configuration is refused.
TEST_F(ResumeTest, RunRecordsWithoutAMetaRecordAreRefused) {
  for (const char* ext : {"jsonl", "csv"}) {
    const std::string out = out_path("no_meta", ext);
    run_experiment(registry_, plan({set_out(out), "experiment.seed=7"}), {});
    std::vector<std::string> lines;
    for (const std::string& line : lines_of(out))
      if (line.find("\"meta\"") == std::string::npos && line.rfind("# meta ", 0) != 0)
        lines.push_back(line);
    write_file(out, lines);
    const std::string first_run_line = std::string(ext) == "csv" ? "2" : "1";  // after the header
    const std::string refusal = "--resume: '" + out + "' line " + first_run_line +
                                ": a run record with no meta record before it: cannot tell which "
                                "configuration wrote it; use a new --out file or delete this one";
    EXPECT_EQ(resume_error(plan({set_out(out), "experiment.seed=999", "solver.b.k=1"})), refusal);
    EXPECT_EQ(resume_error(plan({set_out(out), "experiment.seed=7"})), refusal);
    EXPECT_EQ(lines_of(out), lines) << "a refused file is left as it was";
  }
}

TEST_F(ResumeTest, AnEmptyFileOrOneWithOnlyAMetaRecordResumes) {
  for (const char* ext : {"jsonl", "csv"}) {
    const std::string out = out_path("empty", ext);
    write_file(out, {});
    const ExperimentResult from_empty = run_experiment(registry_, plan({set_out(out)}), resume());
    EXPECT_EQ(from_empty.new_runs, 16) << ext;
    EXPECT_EQ(from_empty.resumed_runs, 0) << ext;

    // The meta record (and the CSV header) of a session killed before its first run.
    std::vector<std::string> head = lines_of(out);
    head.resize(std::string(ext) == "csv" ? 2 : 1);
    write_file(out, head);
    const ExperimentResult from_meta = run_experiment(registry_, plan({set_out(out)}), resume());
    EXPECT_EQ(from_meta.new_runs, 16) << ext;
    expect_same_runs(from_meta, from_empty);
    EXPECT_EQ(runs_in(out).size(), 16u) << ext;
  }
}

// Runs appended under the meta record of another configuration taint the file.
TEST_F(ResumeTest, AMetaRecordOfAnotherConfigurationAnywhereIsRefused) {
  const std::string out = out_path("mixed", "jsonl");
  const std::string other = out_path("other", "jsonl");
  run_experiment(registry_, plan({set_out(out), "experiment.runs=2"}), {});
  run_experiment(registry_, plan({set_out(other), "experiment.runs=2", "experiment.seed=12"}), {});
  std::vector<std::string> lines = lines_of(out);
  for (const std::string& line : lines_of(other)) lines.push_back(line);
  write_file(out, lines);
  EXPECT_EQ(read_result_file(out).fingerprints.size(), 2u);
  EXPECT_EQ(resume_error(plan({set_out(out)})),
            "--resume: '" + out +
                "' was written by a different configuration (only runs, threads and output may "
                "change); choose another --out");
}

// Only a last line without newline can be torn; a finished malformed line is
// damage the reader reports with its line, also at the end of the file.
TEST_F(ResumeTest, AMalformedFinishedLineIsAnError) {
  for (const char* ext : {"jsonl", "csv"}) {
    const std::string out = out_path("malformed", ext);
    run_experiment(registry_, plan({set_out(out), "experiment.runs=1"}), {});
    std::vector<std::string> lines = lines_of(out);
    lines.back() = "{\"type\":\"run\",";  // replaces the summary
    write_file(out, lines);
    try {
      read_result_file(out);
      ADD_FAILURE() << ext << ": no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::io);
      EXPECT_EQ(e.line(), static_cast<int>(lines.size())) << ext;
      EXPECT_EQ(std::string(e.what()), "the result file '" + out + "' has a malformed " +
                                           (std::string(ext) == "csv" ? "row" : "record") +
                                           "; repair or delete that line, or use a new --out file");
    }
  }
}

// A run record whose integer field is missing, fractional or beyond its type
// is malformed: the reader used to cast NaN to an integer (undefined; the
// fuzz_result_file target found it, tests/fuzz/findings/fuzz_result_file).
TEST_F(ResumeTest, ARunRecordWithANonIntegerCountIsMalformed) {
  const std::string out = out_path("bad_integer", "jsonl");
  run_experiment(registry_, plan({set_out(out), "experiment.runs=1"}), {});
  const std::vector<std::string> lines = lines_of(out);
  const std::string& run_line = lines.at(1);
  const std::size_t steps = run_line.find("\"steps\":");
  ASSERT_NE(steps, std::string::npos);
  const std::size_t value_end = run_line.find_first_of(",}", steps);
  for (const std::string value : {"null", "2.5", "1e300", "\"x\""}) {
    std::vector<std::string> changed = {lines.at(0),
                                        run_line.substr(0, steps) + "\"steps\":" + value +
                                            run_line.substr(value_end)};
    write_file(out, changed);
    try {
      read_result_file(out);
      ADD_FAILURE() << value << ": no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.line(), 2) << value;
      EXPECT_EQ(std::string(e.what()),
                "the result file '" + out +
                    "' has a malformed run record (its 'steps' is not an integer); repair or "
                    "delete that line, or use a new --out file")
          << value;
    }
  }
}

// A trace file appended to by a resumed session loses a torn last line first,
// so every line of it stays a whole record.
TEST_F(ResumeTest, ATornTraceLineIsDroppedBeforeAppending) {
  const std::string out = out_path("traced", "jsonl");
  const std::string trace = out_path("trace", "jsonl");
  RunOptions options = resume();
  options.trace_path = trace;
  run_experiment(registry_, plan({set_out(out), "experiment.runs=2"}), options);
  std::vector<std::string> lines = lines_of(trace);
  const std::string torn = lines.back().substr(0, 10);
  lines.pop_back();
  write_file(trace, lines, torn);
  run_experiment(registry_, plan({set_out(out), "experiment.runs=3"}), options);
  const std::vector<std::string> after = lines_of(trace);
  EXPECT_GT(after.size(), lines.size());
  for (const std::string& line : after)
    EXPECT_FALSE(nlohmann::json::parse(line, nullptr, false).is_discarded()) << line;
}
