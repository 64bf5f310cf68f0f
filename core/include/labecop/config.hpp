// Experiment files (TOML): loading against a schema, overrides, sweeps and the
// effective configuration. Every key is checked and every problem is reported
// as `file:line:column: error: ...`. The implementation is core/src/config/;
// toml++ stays inside it: nothing here depends on it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "labecop/params.hpp"
#include "labecop/registry.hpp"

namespace labecop {

namespace config_detail {
struct CNode;  // the loader's own tree node (core/src/config/toml_tree.hpp)
}

// One configuration value, parsed once where it enters (the command line, the
// C ABI) and carried as a value to the node it replaces. `text()` is the value
// as the user wrote it, kept only so that errors can cite it.
class ConfigValue {
 public:
  // TOML value text (`0.5`, `"grid"`, `[1, 2]`, `{ kind = "grid" }`); text
  // that is not TOML is taken as a plain string (so `model.scenario=tiger` works).
  static ConfigValue parse(const std::string& text);
  explicit ConfigValue(std::int64_t x);
  explicit ConfigValue(std::uint64_t x);
  explicit ConfigValue(double x);
  explicit ConfigValue(const std::string& s);

  const std::string& text() const { return text_; }
  const config_detail::CNode& node() const { return *node_; }

 private:
  ConfigValue(std::shared_ptr<const config_detail::CNode> node, std::string text);
  std::shared_ptr<const config_detail::CNode> node_;
  std::string text_;
};

// One `KEY=VALUE` override, applied by dotted path before validation.
// `solver.<label>.x` addresses the [[solver]] entry with that label (or name).
// `origin` is what error messages cite instead of a file position ("--set",
// "--runs", ...).
struct Override {
  std::string key;
  ConfigValue value;
  std::string origin = "--set";
};

// Splits "KEY=VALUE" and parses VALUE; throws Error(invalid) when there is no
// '=' or no key.
Override parse_override(const std::string& key_equals_value, std::string origin = "--set");

// An override whose value is the given text as a string (for --out).
Override string_override(std::string key, const std::string& text, std::string origin);

// One problem found in a configuration.
struct Diagnostic {
  std::string file;  // the TOML file; empty for a value that came from an override
  int line = 0;      // 1-based; 0 when unknown
  int column = 0;
  std::string origin;  // e.g. "--set solver.pomcp.c=abc" when the value is an override
  std::string message;

  // "file:line:column: error: message" (or "origin: error: message").
  std::string text() const;
};

struct SolverEntry {
  std::string label;  // unique in the experiment; defaults to name
  std::string name;   // the registry's solver name
  Params given;       // the keys the file (and overrides) set, coerced to their types
  Params params;      // given + defaults: what the planner is created with
};

struct PlanningSettings {
  double time_s = 1.0;            // wall-clock budget per step; 0 = none
  std::int64_t episodes = 0;      // episode budget per step; 0 = none
  std::int64_t particles = 1000;  // particles of the SIR belief filter
  std::int64_t rejuvenation_moves = 0;  // SirFilter::Options::rejuvenation_moves; 0 = plain SIR
};

struct ExperimentSettings {
  std::int64_t runs = 100;
  std::uint64_t seed = 1;
  std::int64_t threads = 0;    // 0 = all cores
  std::int64_t max_steps = 0;  // 0 = the model's own max_steps()
  std::string output;          // result file (relative to the working directory); "" = none
};

// One value of a sweep axis, as TOML and as JSON text.
struct SweepAssignment {
  std::string key;
  std::string toml;
  std::string json;
};

struct ExperimentConfig {
  std::string source;      // the TOML file it came from (as given)
  ModelSpec model;         // scenario params resolved; script path absolute
  std::string model_name;  // the scenario name, or the script path as written
  std::vector<SolverEntry> solvers;
  PlanningSettings planning;
  ExperimentSettings experiment;
  std::vector<SweepAssignment> point;  // this sweep point's values (empty without sweep)

  // "key=value, key=value", or "" without a sweep.
  std::string point_label() const;
  // This configuration as TOML with every default filled in; loading it
  // again gives the same configuration.
  std::string effective_toml() const;
};

struct SweepAxis {
  std::string key;
  std::vector<std::string> values_toml;
};

// A loaded experiment file: the configuration without sweep, the sweep axes
// and one fully validated configuration per sweep point (just `base` when
// there is no sweep). Points vary the first axis slowest.
struct ExperimentPlan {
  ExperimentConfig base;
  std::vector<SweepAxis> sweep;
  std::vector<ExperimentConfig> points;

  // base.effective_toml() followed by the [[sweep]] tables.
  std::string effective_toml() const;
};

struct ConfigInput {
  std::string path;                 // the TOML file (also what errors cite)
  std::optional<std::string> text;  // its contents; read from `path` when absent
  std::vector<Override> overrides;  // applied in order
  // The plan will only summarise result records, never build the model
  // (merge_result_files): a [model] host name need not be bound and a script
  // need not exist, since the files' fingerprints, not the model, say which
  // configuration wrote them (docs/cluster.md "Merging").
  bool records_only = false;
};

struct ConfigCheck {
  std::vector<Diagnostic> diagnostics;  // at most max_errors, in file order per pass
  bool truncated = false;               // more problems were found than reported
  std::optional<ExperimentPlan> plan;   // set when there is no diagnostic
  std::string source_path;              // the file checked, and its text (for excerpts)
  std::string source_text;

  bool ok() const { return diagnostics.empty(); }
  // One line per diagnostic; with `excerpts`, each followed by the source line
  // and a caret under the column (as compilers do).
  std::string render(bool excerpts) const;
};

inline constexpr std::size_t kMaxConfigErrors = 20;

// Loads and validates; collects every problem (up to kMaxConfigErrors) and,
// with `deep`, also builds each model and one planner per solver so that model
// and solver errors (bad parameter combinations, a broken script, a solver that
// the model cannot support) are found too. Throws only Error(not_found / io)
// when the file cannot be read.
ConfigCheck check_experiment(const Registry& registry, const ConfigInput& input, bool deep);

// Throws Error(config) carrying every message of a failed check joined by
// '\n', with the file, line and column of the first.
[[noreturn]] void throw_config_error(const ConfigCheck& check);

// As check_experiment without `deep`, but throws Error(config) carrying every
// message joined by '\n' and the file, line and column of the first.
ExperimentPlan load_experiment(const Registry& registry, const ConfigInput& input);

// Parses TOML text of scenario or solver parameters (e.g. "noise = 0.5\n
// discretisation = { kind = \"grid\" }") into Params checked against `table`
// (nested tables flatten to dotted names); `where` names the thing in errors.
// Throws Error(config) with every problem. Empty text gives empty Params.
Params parse_params_toml(const std::string& text, const ParamTable& table,
                         const std::string& where);

// A parameter given as a typed value rather than TOML text (the C ABI's
// lbc_params); `origin` is what its errors cite ("lbc_params_set_real c").
struct TypedParam {
  std::string name;  // dotted for nested tables: "discretisation.width"
  ParamValue value;
  std::string origin;
};

// Checks typed values against `table` as parse_params_toml checks text: the
// same rules and messages, each cited at its origin instead of a line.
Params check_typed_params(const std::vector<TypedParam>& given, const ParamTable& table,
                          const std::string& where);

// As parse_params_toml for free-form parameters (script models): every key is
// taken, with numbers, booleans, strings and arrays of numbers as values.
Params parse_free_params_toml(const std::string& text, const std::string& where);

// Edit distance (optimal string alignment: a swap of neighbours is one edit), for "did you mean"
// suggestions.
std::size_t edit_distance(const std::string& a, const std::string& b);
// The candidate nearest to `word` when it is close enough to be a likely typo.
std::optional<std::string> closest_name(const std::string& word,
                                        const std::vector<std::string>& candidates);

}  // namespace labecop
