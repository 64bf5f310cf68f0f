#include "options.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <tuple>
#include <type_traits>
#include <utility>

#include "abi_text.hpp"

namespace cli {

namespace {

// A whole number in decimal digits, as the ABI setter's type holds it. CLI11's
// own conversion is not used: it reads "010" as octal and lets an overflowing
// number through as the type's largest value.
template <class Int>
Int parse_whole_number(const std::string& flag, const std::string& text) {
  if (!text.empty() && text[0] == '-')
    throw CLI::ValidationError(flag + " needs a whole number of 0 or more, got '" + text + "'");
  Int value{};
  const char* end = text.data() + text.size();
  const auto [stop, status] = std::from_chars(text.data(), end, value);
  if (status == std::errc::result_out_of_range)
    throw CLI::ValidationError(
        fmt::format("{} is at most {}, got '{}'", flag, std::numeric_limits<Int>::max(), text));
  if (status != std::errc{} || stop != end)
    throw CLI::ValidationError(flag + " needs a whole number, got '" + text + "'");
  return value;
}

// A finite number of seconds, read as strtod reads it (so "+2" and "1e-3" work).
double parse_seconds(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno != 0 || !std::isfinite(x))
    throw CLI::ValidationError(flag + " needs a number of seconds, got '" + text + "'");
  return x;
}

template <class Int>
void add_whole_number(CLI::App& command, const std::string& flag, const std::string& type_name,
                      std::optional<Int>& target, const std::string& help) {
  command
      .add_option_function<std::string>(
          flag,
          [&target, flag](const std::string& text) {
            target = parse_whole_number<Int>(flag, text);
          },
          help)
      ->type_name(type_name)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

void add_budget_options(CLI::App& command, RunOptions& o) {
  add_whole_number(command, "--runs", "N", o.runs, "runs per solver ([experiment] runs)");
  add_whole_number(command, "--seed", "S", o.seed, "experiment seed; run i uses derive_seed(S, i)");
  add_whole_number(command, "--threads", "T", o.threads,
                   "worker threads; 0 = all cores (results do not depend on it)");
  add_whole_number(command, "--max-steps", "K", o.max_steps,
                   "steps per run; 0 = the model's default");
  add_whole_number(command, "--episodes", "N", o.episodes,
                   "episode budget per step ([planning] episodes; 0 = none)");
  command
      .add_option_function<std::string>(
          "--time", [&o](const std::string& text) { o.time_s = parse_seconds("--time", text); },
          "seconds per step ([planning] time_s; 0 = none)")
      ->type_name("S")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

void add_selection_options(CLI::App& command, RunOptions& o) {
  command.add_option("--solver", o.solvers, "run only this [[solver]] entry (repeatable)")
      ->type_name("LABEL")
      ->allow_extra_args(false);
  command
      .add_option("--set", o.sets,
                  "override a key by its dotted path, VALUE as TOML (repeatable),\n"
                  "e.g. --set model.params.light=8 --set solver.pomcp.c=30")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false)
      ->each([](const std::string& kv) {
        if (kv.find('=') == std::string::npos || kv[0] == '=')
          throw CLI::ValidationError("needs KEY=VALUE, got '" + kv + "'");
      });
}

// "K/N" or "A:B": two whole numbers around sep.
std::pair<std::int64_t, std::int64_t> parse_pair(const std::string& flag, const std::string& text,
                                                 char sep, const std::string& shape) {
  const std::size_t at = text.find(sep);
  if (at == std::string::npos)
    throw CLI::ValidationError(flag + " needs " + shape + ", got '" + text + "'");
  return {parse_whole_number<std::int64_t>(flag, text.substr(0, at)),
          parse_whole_number<std::int64_t>(flag, text.substr(at + 1))};
}

void add_share_options(CLI::App& command, RunOptions& o) {
  command
      .add_option_function<std::string>(
          "--shard",
          [&o](const std::string& text) {
            std::tie(o.shard_index, o.shard_count) = parse_pair("--shard", text, '/', "K/N");
            if (o.shard_count < 1 || o.shard_index < 1 || o.shard_index > o.shard_count)
              throw CLI::ValidationError("--shard needs K/N with 1 <= K <= N, got '" + text + "'");
          },
          "run only shard K of N: the (point, run) pairs numbered K-1 modulo N")
      ->type_name("K/N")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  command
      .add_option_function<std::string>(
          "--run-range",
          [&o](const std::string& text) {
            std::tie(o.run_from, o.run_to) = parse_pair("--run-range", text, ':', "A:B");
            if (o.run_to <= o.run_from)
              throw CLI::ValidationError("--run-range needs A:B with A < B (runs A to B-1), got '" +
                                         text + "'");
          },
          "run only runs A to B-1 (run indices from 0)")
      ->type_name("A:B")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  command
      .add_option("--point", o.points,
                  "run only this sweep point, by index from 0 or label (repeatable)")
      ->type_name("P")
      ->allow_extra_args(false);
}

void add_output_options(CLI::App& command, RunOptions& o) {
  command
      .add_option("--out", o.out, "per-run records (JSON Lines if PATH ends in .jsonl, else CSV)")
      ->type_name("PATH")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  command
      .add_option("--trace", o.trace,
                  "per-step traces: state, action, observation, reward, belief sample")
      ->type_name("PATH.jsonl")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  command
      .add_option_function<std::string>(
          "--trace-particles",
          [&o](const std::string& text) {
            o.trace_particles = parse_whole_number<std::int64_t>("--trace-particles", text);
          },
          "belief rows per traced step (default 100)")
      ->type_name("N")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
  command.add_flag("--resume", o.resume, "skip the runs already in --out");
  add_format_option(command, o.format, {"table", "json", "csv"},
                    "summary on stdout: table (default on a terminal), json, csv");
  add_paired_flag(command, o.paired);
  command.add_flag("-q,--quiet", o.quiet, "no progress on stderr");
  command.add_flag("--progress", o.progress, "progress on stderr even when it is not a terminal");
}

// Opens o.file into *out (NULL or an experiment to free when it fails) and
// applies the options, returning the first status that is not LBC_OK.
int open_experiment(const RunOptions& o, lbc_experiment** out) {
  int s = lbc_experiment_open(out, o.file.c_str());
  if (s != LBC_OK) return s;
  lbc_experiment* e = *out;
  // The order is the one the ABI has always seen: overrides by path first, the
  // typed ones after them, so --runs wins over --set experiment.runs=...
  for (const auto& kv : o.sets)
    if ((s = lbc_experiment_set(e, kv.c_str())) != LBC_OK) return s;
  if (o.runs && (s = lbc_experiment_set_runs(e, *o.runs)) != LBC_OK) return s;
  if (o.seed && (s = lbc_experiment_set_seed(e, *o.seed)) != LBC_OK) return s;
  if (o.threads && (s = lbc_experiment_set_threads(e, *o.threads)) != LBC_OK) return s;
  if (o.max_steps && (s = lbc_experiment_set_max_steps(e, *o.max_steps)) != LBC_OK) return s;
  if (o.episodes && (s = lbc_experiment_set_episodes(e, *o.episodes)) != LBC_OK) return s;
  if (o.time_s && (s = lbc_experiment_set_time(e, *o.time_s)) != LBC_OK) return s;
  for (const auto& label : o.solvers)
    if ((s = lbc_experiment_select_solver(e, label.c_str())) != LBC_OK) return s;
  if (o.out && (s = lbc_experiment_set_output(e, o.out->c_str())) != LBC_OK) return s;
  if (!o.trace.empty() &&
      (s = lbc_experiment_set_trace(e, o.trace.c_str(), o.trace_particles)) != LBC_OK)
    return s;
  if ((s = lbc_experiment_set_resume(e, o.resume ? 1 : 0)) != LBC_OK) return s;
  if ((s = lbc_experiment_set_shard(e, o.shard_index, o.shard_count)) != LBC_OK) return s;
  if ((s = lbc_experiment_set_run_range(e, o.run_from, o.run_to)) != LBC_OK) return s;
  for (const auto& point : o.points)
    if ((s = lbc_experiment_select_point(e, point.c_str())) != LBC_OK) return s;
  return lbc_experiment_set_command_line(e, o.command_line.c_str());
}

}  // namespace

void add_format_option(CLI::App& command, std::string& format,
                       const std::vector<std::string>& formats, const std::string& help) {
  std::string names;
  for (std::size_t i = 0; i < formats.size(); ++i)
    names += (i == 0 ? "" : i + 1 == formats.size() ? " or " : ", ") + formats[i];
  command.add_option("--format", format, help)
      ->type_name("F")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeLast)
      ->each([formats, names](const std::string& f) {
        if (std::find(formats.begin(), formats.end(), f) == formats.end())
          throw CLI::ValidationError("must be " + names + ", got '" + f + "'");
      });
}

void add_paired_flag(CLI::App& command, bool& paired) {
  command.add_flag("--paired", paired,
                   "also the paired comparison of every two solvers over their common runs");
}

void add_run_options(CLI::App& command, RunOptions& o) {
  command.add_option("FILE.toml", o.file, "the experiment file")->type_name("")->required();
  add_budget_options(command, o);
  add_selection_options(command, o);
  add_share_options(command, o);
  add_output_options(command, o);
}

int with_experiment(const RunOptions& options, const std::function<int(lbc_experiment*)>& body) {
  lbc_experiment* e = nullptr;
  int status = 1;
  if (open_experiment(options, &e) == LBC_OK)
    status = body(e);
  else
    print_last_error();
  lbc_experiment_free(e);
  return status;
}

}  // namespace cli
