// The options run and check share: declared once on each command, parsed once
// into typed values, and handed to the experiment through the C ABI's setters.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "labecop/labecop.h"

namespace cli {

struct RunOptions {
  std::string file;
  std::vector<std::string> sets;     // KEY=VALUE, passed to lbc_experiment_set as given
  std::vector<std::string> solvers;  // labels for lbc_experiment_select_solver
  std::optional<std::int64_t> runs, threads, max_steps, episodes;
  std::optional<std::uint64_t> seed;
  std::optional<double> time_s;
  std::optional<std::string> out;  // set even when empty: "" writes no file
  std::string trace;
  std::int64_t trace_particles = 100;
  bool resume = false;
  // This session's share (docs/cluster.md): --shard K/N, --run-range A:B, --point.
  std::int64_t shard_index = 1, shard_count = 1;
  std::int64_t run_from = 0, run_to = -1;
  std::vector<std::string> points;
  bool paired = false;  // --paired: the paired comparison table after the summary
  std::string format;   // table, json or csv; empty: table on a terminal, else json
  bool quiet = false;
  bool progress = false;
  std::string command_line;  // recorded in the result file's meta record
};

// Adds FILE.toml and the shared options to a run-like command.
void add_run_options(CLI::App& command, RunOptions& options);

// Adds --paired (the paired comparison of every two solvers) to a command.
void add_paired_flag(CLI::App& command, bool& paired);

// Adds --format with the formats a command supports ("table", "json", ...).
void add_format_option(CLI::App& command, std::string& format,
                       const std::vector<std::string>& formats, const std::string& help);

// Opens options.file, applies the options to it and returns body(experiment);
// when that fails, prints the ABI's error and returns 1.
int with_experiment(const RunOptions& options, const std::function<int(lbc_experiment*)>& body);

}  // namespace cli
