// labecop-cli: experiments from TOML files, over the C ABI only (labecop.h).
// main parses the command line (CLI11) and hands it to one of the commands.
//
// stdout carries only results; progress and messages go to stderr. Exit 0 on
// success, 1 on a failed run or bad input, 2 on bad command-line usage.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "commands.hpp"

namespace {

// The shapes of a command line, which CLI11's own usage line cannot show (the
// FILE.toml shorthand); the options come from the commands' declarations.
const char* const kSynopsis =
    "usage: labecop-cli FILE.toml [options]          run the experiment (same as 'run')\n"
    "       labecop-cli run FILE.toml [options]      run the experiment the file describes\n"
    "       labecop-cli check FILE.toml [options]    validate the file (and the script it names)\n"
    "       labecop-cli summarize FILES... [options] summarise result files without running\n"
    "       labecop-cli list [--format table|json]   scenarios and solvers with their parameters\n"
    "       labecop-cli --version | --help\n";

const char* const kExitStatus = "exit status: 0 success, 1 a failed run or bad input, 2 bad usage";

int usage_error(const std::string& message) {
  std::fprintf(stderr, "labecop-cli: %s\n%s(labecop-cli --help for the options)\n", message.c_str(),
               kSynopsis);
  return 2;
}

std::string joined(int argc, char** argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) line += (i ? " " : "") + std::string(argv[i]);
  return line;
}

// The arguments after the program name, with the shorthands spelled out:
// "FILE.toml ..." is "run FILE.toml ...", and "help" and "version" are flags.
std::vector<std::string> command_words(int argc, char** argv) {
  std::vector<std::string> words(argv + 1, argv + argc);
  if (words.empty()) return words;
  const std::string& first = words[0];
  if (first == "help") {
    words[0] = "--help";
  } else if (first == "version") {
    words[0] = "--version";
  } else if (first.size() > 5 && first.ends_with(".toml")) {
    words.insert(words.begin(), "run");
  }
  return words;
}

std::string help_text(const CLI::App& app, const std::vector<cli::Command>& commands) {
  for (const auto& c : commands)
    if (c.app->parsed()) return c.app->help(app.get_name());
  std::string text = app.help();
  for (const auto& c : commands) text += "\n" + c.app->help(app.get_name());
  return text + "\n" + kExitStatus + "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kSynopsis, "labecop-cli"};
  app.set_help_flag("-h,--help", "this help");
  bool version = false;
  app.add_flag("--version", version, "the CLI's and the library's versions");
  const std::string command_line = joined(argc, argv);
  const std::vector<cli::Command> commands = {
      cli::add_run_command(app, command_line), cli::add_check_command(app, command_line),
      cli::add_summarize_command(app), cli::add_list_command(app)};
  app.require_subcommand(0, 1);

  std::vector<std::string> words = command_words(argc, argv);
  if (words.empty()) return usage_error("no command given");
  if (!words[0].starts_with('-') &&
      std::none_of(commands.begin(), commands.end(),
                   [&](const cli::Command& c) { return c.app->get_name() == words[0]; }))
    return usage_error("unknown command '" + words[0] +
                       "' (commands: run, check, summarize, list)");
  std::reverse(words.begin(), words.end());  // CLI11 takes them last first
  try {
    app.parse(words);
  } catch (const CLI::CallForHelp&) {
    std::fputs(help_text(app, commands).c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    return usage_error(e.what());
  }
  try {
    if (version) return cli::print_version();
    for (const auto& c : commands)
      if (c.app->parsed()) return c.run();
    return usage_error("no command given (commands: run, check, summarize, list)");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "labecop-cli: %s\n", e.what());
    return 1;
  }
}
