// labecop-cli summarize FILES...: the summary of result files (the shards or
// sessions of one experiment) without running anything, as `run` prints it.
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "abi_text.hpp"
#include "commands.hpp"
#include "options.hpp"
#include "summary.hpp"

namespace cli {

namespace {

struct SummarizeOptions {
  std::vector<std::string> files;
  std::string format;
  bool paired = false;
};

int summarize(const SummarizeOptions& o) {
  std::vector<const char*> paths;
  for (const std::string& f : o.files) paths.push_back(f.c_str());
  lbc_experiment* e = nullptr;
  if (lbc_experiment_open_results(&e, paths.data(), paths.size()) != LBC_OK) {
    print_last_error();
    return 1;
  }
  std::string warnings;
  if (read_text(
          [e](char* b, std::size_t c, std::size_t* n) { return lbc_experiment_report(e, b, c, n); },
          warnings) == LBC_OK &&
      !warnings.empty())
    std::fprintf(stderr, "%s", warnings.c_str());
  print_summary(e,
                !o.format.empty()       ? o.format
                : isatty(STDOUT_FILENO) ? "table"
                                        : "json",
                o.paired);
  lbc_experiment_free(e);
  return 0;
}

}  // namespace

Command add_summarize_command(CLI::App& app) {
  auto o = std::make_shared<SummarizeOptions>();
  CLI::App* command = app.add_subcommand(
      "summarize", "summarise result files (shards of one experiment) without running");
  command->add_option("FILES", o->files, "result files (.jsonl or CSV) of one configuration")
      ->type_name("")
      ->required();
  add_format_option(*command, o->format, {"table", "json", "csv"},
                    "summary on stdout: table (default on a terminal), json, csv");
  add_paired_flag(*command, o->paired);
  return {command, [o] { return summarize(*o); }};
}

}  // namespace cli
