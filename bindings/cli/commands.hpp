// The subcommands of labecop-cli. Each adds itself to the app with the options
// it parses into, and returns what runs it once the command line has parsed.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace cli {

struct Command {
  CLI::App* app;             // the subcommand, to tell whether it was given
  std::function<int()> run;  // returns the exit status
};

Command add_run_command(CLI::App& app, const std::string& command_line);
Command add_check_command(CLI::App& app, const std::string& command_line);
Command add_list_command(CLI::App& app);
Command add_summarize_command(CLI::App& app);

// labecop-cli --version: the CLI's and the library's versions and build.
int print_version();

}  // namespace cli
