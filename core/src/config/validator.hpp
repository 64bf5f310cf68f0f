// Checks a tree against the schema and builds the configuration it describes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "diagnostics.hpp"
#include "labecop/config.hpp"
#include "toml_tree.hpp"

namespace labecop::config_detail {

// One validated configuration and the positions that deep checks cite.
struct ValidatedPoint {
  ExperimentConfig config;
  Loc model_loc;
  std::vector<Loc> solver_locs;
};

class Validator {
 public:
  Validator(const Registry& registry, Diags& diags, std::string source,
            std::filesystem::path base_dir, Loc file_start, bool records_only = false);

  // The whole document; every problem goes to the diagnostics.
  ValidatedPoint validate(const CNode& root);

  // Validates the keys of `table` against `specs` (dotted names for nested
  // tables), skipping `extra` keys the caller handles itself.
  void check_table(const CNode& table, const ParamTable& specs,
                   const std::vector<std::string>& extra, const std::string& where,
                   const std::string& prefix, Params& out);

  // Takes every key of `table` (script parameters: no declared specs).
  void flatten_free(const CNode& table, const std::string& prefix, const std::string& where,
                    Params& out);

 private:
  struct Sections;
  Sections find_sections(const CNode& root);
  void validate_settings(const Sections& s, ExperimentConfig& out);
  void check_schema(const CEntry& e);
  std::optional<std::uint64_t> seed_of(const CEntry& e);
  bool expect_table(const CEntry& e, const std::string& what);
  const std::string* string_of(const CEntry& e, const std::string& where);
  void check_value(const ParamSpec& spec, const CNode& value, const std::string& where,
                   Params& out);

  void validate_model(const CEntry& model, ValidatedPoint& out);
  Params script_options(const CNode& model, bool is_script);
  const ScenarioInfo* find_scenario(const CEntry& scenario, ExperimentConfig& out);
  void validate_host_model(const CEntry& host, bool has_other_keys, ExperimentConfig& out);
  void resolve_script(const CEntry& script, ExperimentConfig& out);
  void model_params(const CEntry& model, const CEntry* params, const ScenarioInfo* info,
                    bool is_script, ModelSpec& spec);

  void validate_solvers(const CEntry& solver, ValidatedPoint& out);
  SolverEntry validate_solver(const CNode& t, const std::vector<std::string>& solver_names);
  void check_label_unique(const CNode& t, const SolverEntry& entry, const ValidatedPoint& out);

  const Registry& registry_;
  Diags& diags_;
  std::string source_;
  std::filesystem::path base_dir_;
  Loc file_start_;
  bool records_only_;  // ConfigInput::records_only: the model is never built
};

}  // namespace labecop::config_detail
