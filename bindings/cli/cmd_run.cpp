// labecop-cli run FILE.toml (or labecop-cli FILE.toml): run the experiment,
// progress on stderr, the summary on stdout.
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>

#include "abi_text.hpp"
#include "commands.hpp"
#include "options.hpp"
#include "progress.hpp"
#include "summary.hpp"

namespace cli {

namespace {

std::atomic<lbc_experiment*> g_running{nullptr};

extern "C" void on_interrupt(int) {
  // lbc_experiment_cancel only sets an atomic flag: safe in a signal handler.
  if (lbc_experiment* e = g_running.load()) lbc_experiment_cancel(e);
}

// Runs with Ctrl-C asking the experiment to stop after the runs in flight.
int run_interruptible(lbc_experiment* e, const RunOptions& o) {
  ProgressState progress;
  progress.tty = isatty(STDERR_FILENO) != 0;
  const bool show = !o.quiet && (progress.tty || o.progress);
  progress.plain = show && !progress.tty;
  g_running = e;
  std::signal(SIGINT, on_interrupt);
  const int status = lbc_experiment_run(e, show ? print_progress : nullptr, &progress);
  std::signal(SIGINT, SIG_DFL);
  g_running = nullptr;
  return status;
}

int run(lbc_experiment* e, const RunOptions& o) {
  const int status = run_interruptible(e, o);
  if (status != LBC_OK && status != LBC_ERUNFAILED && status != LBC_ECANCELLED) {
    print_last_error();
    return 1;
  }
  // Printing the summary calls the ABI again, which replaces the last error.
  const std::string run_error = status != LBC_OK ? lbc_last_error()->message : "";
  print_summary(e,
                !o.format.empty()       ? o.format
                : isatty(STDOUT_FILENO) ? "table"
                                        : "json",
                o.paired);
  if (status == LBC_OK) return 0;
  std::fprintf(stderr, "labecop-cli: %s\n", run_error.c_str());
  return 1;
}

}  // namespace

Command add_run_command(CLI::App& app, const std::string& command_line) {
  auto o = std::make_shared<RunOptions>();
  o->command_line = command_line;
  CLI::App* command = app.add_subcommand("run", "run the experiment the file describes");
  add_run_options(*command, *o);
  return {command,
          [o] { return with_experiment(*o, [&o](lbc_experiment* e) { return run(e, *o); }); }};
}

}  // namespace cli
