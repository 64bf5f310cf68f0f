// The experiment runner: many runs of each solver on each sweep point, spread
// over worker threads, with results that do not depend on the thread count.
// Run i of every solver is seeded from derive_seed(seed, i) (common random
// numbers); each run is appended to the result file the moment it finishes.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "labecop/config.hpp"
#include "labecop/registry.hpp"
#include "labecop/simulator.hpp"
#include "labecop/statistics.hpp"  // SampleStats, sample_stats

namespace labecop {

// One finished run (the trace is not kept).
struct RunRecord {
  std::size_t point = 0;  // index into ExperimentPlan::points
  std::string point_label;
  std::string sweep_json = "{}";  // the point's sweep values as a JSON object
  std::size_t solver = 0;         // index into the point's solvers
  std::string solver_label;
  std::string solver_name;
  std::int64_t run = 0;
  std::uint64_t seed = 0;  // derive_seed(experiment seed, run)
  RunResult result;
  bool resumed = false;  // read back from an existing result file
  bool failed() const { return result.terminal_reason == "error"; }
};

// One row of the summary: a solver entry at a sweep point.
struct SolverSummary {
  std::size_t point = 0;
  std::string point_label;
  std::string sweep_json = "{}";
  std::string solver_label;
  std::string solver_name;
  std::int64_t runs = 0;    // runs that finished without error (the n of the statistics)
  std::int64_t failed = 0;  // runs that ended in an error
  double mean = 0.0;        // discounted return
  double ci95 = 0.0;        // Student-t 95% half-width (docs/results.md, "Intervals")
  double std = 0.0;
  double se = 0.0;  // standard error std/√runs
  double mean_undiscounted = 0.0;
  double mean_steps = 0.0;
  double mean_episodes_per_step = 0.0;
  double median_episodes_per_step = 0.0;  // median over runs of each run's median
  double mean_plan_time_s = 0.0;
  std::vector<double> actions_per_run;  // mean count of each action (model order)
  std::string params_json = "{}";       // the parameters the file set for this entry
};

struct Progress {
  std::int64_t done = 0;   // runs finished in this session
  std::int64_t total = 0;  // runs to do in this session (resumed runs excluded)
  std::int64_t failed = 0;
  double elapsed_s = 0.0;
  double eta_s = 0.0;       // estimated time remaining
  std::string point_label;  // of the run that just finished
  std::string solver_label;
  double running_mean = 0.0;  // that solver's mean discounted return so far at that point
  std::int64_t solver_runs = 0;
};

struct RunOptions {
  std::vector<std::string> solvers;  // run only these labels (or names); empty = all
  bool resume = false;               // skip runs already in the output file
  std::string command_line;          // recorded in the meta record
  // Called after every run, one call at a time; returning false cancels.
  std::function<bool(const Progress&)> progress;
  const std::atomic<bool>* cancel = nullptr;  // set to stop after the runs in flight
  // Per-step traces (docs/traces.md) as JSON Lines, written as each run
  // finishes; empty = none. Appended to when resuming.
  std::string trace_path;
  std::size_t trace_particles = 100;  // belief sample rows per step
  // This session's share of the work (docs/cluster.md): the (point, run)
  // pairs of the selected points, numbered in plan order, whose number is
  // shard_index - 1 modulo shard_count, and whose run is in [run_from,
  // run_to) (run_to < 0: no upper end). Every solver of a pair runs in the
  // same share, so each share keeps its common random numbers.
  std::int64_t shard_index = 1;  // 1 ... shard_count
  std::int64_t shard_count = 1;
  std::int64_t run_from = 0;
  std::int64_t run_to = -1;
  std::vector<std::string> points;  // sweep points by index (from 0) or label; empty = all
};

// The JSON Lines records of one run's trace (a `step` record per step).
std::string trace_records_json(const Model& model, const RunRecord& record);

struct ExperimentResult {
  std::vector<RunRecord> runs;  // resumed and new, ordered by (point, solver, run)
  std::vector<SolverSummary> summaries;
  std::int64_t new_runs = 0;
  std::int64_t resumed_runs = 0;
  std::int64_t failed_runs = 0;
  bool cancelled = false;
  std::string first_error;  // "<solver> run <i>: <message>" of the first failed run
  int threads = 1;
  std::string model_name;
  std::string summary_json;  // docs/toml-reference.md's --format json object
  bool ok() const { return failed_runs == 0 && !cancelled; }
};

// Runs the plan. Throws Error for problems found before any run starts (a
// model or planner that cannot be built, an unknown --solver, an output file
// that cannot be opened or belongs to another configuration). Failed runs do
// not throw: they are recorded with their message and counted.
ExperimentResult run_experiment(const Registry& registry, const ExperimentPlan& plan,
                                const RunOptions& options);

// The summary rows of `runs` for the plan's points and the selected solvers.
std::vector<SolverSummary> summarise(const ExperimentPlan& plan, std::span<const RunRecord> runs,
                                     const std::vector<std::string>& solvers = {});

// docs/toml-reference.md's summary object: {"model", "runs", "seed", "results": [...]}.
std::string summary_json(const ExperimentPlan& plan, std::span<const SolverSummary> rows);

// The summary rows as CSV, one line each after a header line (the CLI's --format
// csv): point,solver,solver_name,runs,failed,mean,ci95,std,mean_undiscounted,
// mean_steps,mean_episodes_per_step,median_episodes_per_step,mean_plan_time_s,se.
std::string summary_csv(std::span<const SolverSummary> rows);

// The difference of two solver entries at one sweep point over the runs both
// finished (common random numbers: run i of each is seeded alike): the mean
// of return(a) - return(b) with its Student-t interval.
struct PairedComparison {
  std::size_t point = 0;
  std::string point_label;
  std::string solver_a;
  std::string solver_b;
  std::int64_t runs = 0;  // the common runs, the n of the statistics
  double mean_difference = 0.0;
  double ci95 = 0.0;
  double std = 0.0;
  double se = 0.0;
};

// Every pair (a before b in the file) of the selected entries at each point.
std::vector<PairedComparison> paired_comparisons(const ExperimentPlan& plan,
                                                 std::span<const RunRecord> runs,
                                                 const std::vector<std::string>& solvers = {});

// The comparisons as a JSON array and as CSV (a header line, then one line
// each): point,solver_a,solver_b,runs,mean_difference,ci95,std,se.
std::string paired_json(std::span<const PairedComparison> pairs);
std::string paired_csv(std::span<const PairedComparison> pairs);

// The JSON Lines record of one run ({"type":"run", ...}).
std::string run_record_json(const RunRecord& record);

// The runs already in a result file (JSON Lines or CSV, by extension) and
// the configuration fingerprints of its meta records. A record is finished
// when its newline is written: a last line without one was cut short by a
// kill, however complete it looks, and is not read (--resume removes it and
// runs it again). Any other malformed line throws Error(io).
// What a meta record says about the session that wrote it.
struct SessionMeta {
  std::string fingerprint;
  std::string host;
  std::int64_t cpus = 0;
  std::int64_t runs = 0;
  std::string model;             // as the file named it
  std::string effective_config;  // TOML
  // The "params_given" object: {point label: {solver label: params}}, the
  // parameters the file set ("" in files written before it was recorded).
  std::string params_given;
};
struct ResultFileContents {
  std::vector<RunRecord> runs;
  std::vector<SessionMeta> sessions;      // of every meta record, in order
  std::string fingerprint;                // of the first meta record ("" when there is none)
  std::vector<std::string> fingerprints;  // the distinct ones of all meta records, in order
  // The line of the first run record that follows no meta record with a
  // fingerprint (0: none): which configuration wrote it cannot be told.
  int first_unattributed_line = 0;
};
ResultFileContents read_result_file(const std::string& path);

// The experiment that result files hold, summarised without running
// (labecop-cli summarize): the plan of their meta records' configuration,
// with runs the largest any of them planned, and their runs, each (point,
// solver, run) once (a finished record preferred over a failed one). Throws
// Error(config) when the files were written by different configurations and
// Error(io) for unreadable files. Warns when they come from different hosts
// or CPU counts, which matters under a wall-clock budget.
struct MergedResults {
  ExperimentPlan plan;
  ExperimentResult result;  // runs, summaries and summary_json filled in
  std::vector<std::string> warnings;
};
MergedResults merge_result_files(const Registry& registry, const std::vector<std::string>& paths);

// A hash of the configuration without runs, threads and output: the part that
// must match for --resume to add runs to an existing file.
std::string config_fingerprint(const ExperimentPlan& plan);

}  // namespace labecop
