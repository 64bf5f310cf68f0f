// labecop-cli check FILE.toml: validate the file with its overrides (building
// each model and one planner per solver), or print the effective configuration.
#include <cstdio>
#include <memory>

#include "abi_text.hpp"
#include "commands.hpp"
#include "options.hpp"

namespace cli {

namespace {

struct CheckOptions {
  RunOptions run;
  bool print_effective = false;
};

void print_problems(const lbc_experiment* e, const std::string& file, int n_errors) {
  std::string report;
  if (read_text(
          [e](char* b, std::size_t c, std::size_t* n) { return lbc_experiment_report(e, b, c, n); },
          report) == LBC_OK &&
      !report.empty()) {
    std::fputs(report.c_str(), stderr);
    std::fprintf(stderr, "%s: %d error%s\n", file.c_str(), n_errors, n_errors == 1 ? "" : "s");
  } else {
    print_last_error();
  }
}

int check(lbc_experiment* e, const CheckOptions& o) {
  int n_errors = 0;
  const int status = lbc_experiment_check(e, &n_errors);
  if (status == LBC_ECONFIG) {
    print_problems(e, o.run.file, n_errors);
    return 1;
  }
  if (status != LBC_OK) {
    print_last_error();
    return 1;
  }
  if (!o.print_effective) {
    std::fprintf(stderr, "%s: ok\n", o.run.file.c_str());
    return 0;
  }
  std::string text;
  if (read_text([e](char* b, std::size_t c,
                    std::size_t* n) { return lbc_experiment_effective_config(e, b, c, n); },
                text) != LBC_OK) {
    print_last_error();
    return 1;
  }
  std::fputs(text.c_str(), stdout);
  return 0;
}

// check validates the whole file and runs nothing, so the options that pick
// a share of the runs or compare their results have nothing to act on; they
// are refused rather than silently ignored. Returns the first one given.
const char* run_only_option(const RunOptions& o) {
  if (o.shard_count > 1) return "--shard";
  if (o.run_from > 0 || o.run_to >= 0) return "--run-range";
  if (!o.points.empty()) return "--point";
  if (o.paired) return "--paired";
  return nullptr;
}

}  // namespace

Command add_check_command(CLI::App& app, const std::string& command_line) {
  auto o = std::make_shared<CheckOptions>();
  o->run.command_line = command_line;
  CLI::App* command = app.add_subcommand("check", "validate the file (and the script it names)");
  add_run_options(*command, o->run);
  command->add_flag("--print-effective", o->print_effective,
                    "print the configuration with every default filled in");
  return {command, [o] {
            if (const char* option = run_only_option(o->run)) {
              std::fprintf(stderr,
                           "labecop-cli check: %s applies to 'run' (and --paired to "
                           "'summarize'); check validates the whole file and runs nothing\n",
                           option);
              return 2;
            }
            return with_experiment(o->run, [&o](lbc_experiment* e) { return check(e, *o); });
          }};
}

}  // namespace cli
