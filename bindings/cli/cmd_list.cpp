// labecop-cli list: the scenarios and solvers with their parameters, from the
// registry JSON of the library (as it is, or as a table).
#include <algorithm>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "abi_text.hpp"
#include "commands.hpp"
#include "display_width.hpp"
#include "json_text.hpp"
#include "options.hpp"

namespace cli {

namespace {

using nlohmann::json;

std::string text_of(const json& entry, const char* key) { return entry.value(key, ""); }

// "[min, max] " when a bound is set, the choices when there are any, else "".
std::string range_text(const json& param) {
  const json& choices = param.value("choices", json::array());
  if (!choices.empty()) return scalar_text(choices) + " ";
  const json& min = param.value("min", json());
  const json& max = param.value("max", json());
  if (!min.is_number() && !max.is_number()) return "";
  return "[" + (min.is_number() ? scalar_text(min) : "-inf") + ", " +
         (max.is_number() ? scalar_text(max) : "inf") + "] ";
}

void print_params(const json& params) {
  std::size_t name_width = 4;
  for (const auto& p : params) name_width = std::max(name_width, display_width(text_of(p, "name")));
  for (const auto& p : params)
    std::printf("    %s  %s  %s  %s%s\n", pad_right(text_of(p, "name"), name_width).c_str(),
                pad_right(text_of(p, "type"), 9).c_str(),
                pad_right(scalar_text(p.value("default", json())), 12).c_str(),
                range_text(p).c_str(), text_of(p, "doc").c_str());
}

void print_entries(const json& entries) {
  for (const auto& entry : entries) {
    std::printf("  %s  %s\n", text_of(entry, "name").c_str(), text_of(entry, "doc").c_str());
    print_params(entry.value("params", json::array()));
  }
}

void print_registry_table(const json& registry) {
  std::printf("scenarios (name, then: parameter  type  default  range  doc)\n");
  print_entries(registry.value("scenarios", json::array()));
  std::printf("\nsolvers\n");
  const json& solvers = registry.value("solvers", json::array());
  if (solvers.empty()) std::printf("  (none in this build)\n");
  print_entries(solvers);
  const json& scripts = registry.value("script_models", json::object());
  const bool available = scripts.value("available", false);
  std::printf("\nscript models (Lua): %s\n", available ? "available" : "not in this build");
  if (available) print_params(scripts.value("options", json::array()));
}

int list(const std::string& format) {
  std::string text;
  if (read_text([](char* b, std::size_t c, std::size_t* n) { return lbc_registry_json(b, c, n); },
                text) != LBC_OK) {
    print_last_error();
    return 1;
  }
  if (format == "json")
    std::printf("%s\n", text.c_str());
  else
    print_registry_table(json::parse(text));
  return 0;
}

}  // namespace

Command add_list_command(CLI::App& app) {
  auto format = std::make_shared<std::string>("table");
  CLI::App* command = app.add_subcommand("list", "scenarios and solvers with their parameters");
  add_format_option(*command, *format, {"table", "json"}, "listing on stdout: table or json");
  return {command, [format] { return list(*format); }};
}

}  // namespace cli
