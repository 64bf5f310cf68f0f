// The entry points: read the file, parse it once, apply the overrides, expand
// the sweep, validate every point (and, deep, build them), report.
#include <filesystem>
#include <memory>

#include "deep_check.hpp"
#include "diagnostics.hpp"
#include "labecop/config.hpp"
#include "labecop/error.hpp"
#include "labecop/input_file.hpp"
#include "overrides.hpp"
#include "sweeps.hpp"
#include "toml_tree.hpp"
#include "validator.hpp"

namespace labecop {

namespace fs = std::filesystem;
using namespace config_detail;

namespace {

// Script paths are relative to the experiment file (or the working directory
// for text without a file).
fs::path base_dir_of(const std::string& path) {
  fs::path base_dir = path.empty() ? fs::current_path() : fs::path(path).parent_path();
  if (base_dir.empty()) base_dir = ".";
  return base_dir;
}

}  // namespace

ConfigCheck check_experiment(const Registry& registry, const ConfigInput& input, bool deep) {
  ConfigCheck check;
  check.source_text = input.text ? *input.text : read_input_file(input.path, kExperimentFile);
  check.source_path = input.path;
  const auto file =
      std::make_shared<const std::string>(input.path.empty() ? "<input>" : input.path);
  Diags diags;

  CNode root;
  try {
    root = parse_toml_document(check.source_text, file);
  } catch (const TomlSyntaxError& e) {
    diags.add(e.loc, e.description);
    check.diagnostics = std::move(diags.list());
    return check;
  }

  for (const auto& o : input.overrides) apply_override(root, o, diags);
  const std::vector<SweepSpec> sweeps = extract_sweeps(root, diags);

  Validator validator(registry, diags, input.path, base_dir_of(input.path), Loc{file, 1, 1, {}},
                      input.records_only);
  ExperimentPlan plan;
  ValidatedPoint base = validator.validate(root);
  plan.base = base.config;
  for (const auto& s : sweeps) plan.sweep.push_back(s.axis);
  std::vector<ValidatedPoint> points;
  if (sweeps.empty())
    points.push_back(std::move(base));
  else
    points = sweep_points(root, sweeps, validator, diags);

  if (deep && diags.count() == 0) deep_check(registry, points, diags);

  check.truncated = diags.truncated();
  check.diagnostics = std::move(diags.list());
  sort_diagnostics(check.diagnostics);
  if (check.diagnostics.empty()) {
    for (auto& p : points) plan.points.push_back(std::move(p.config));
    check.plan = std::move(plan);
  }
  return check;
}

ExperimentPlan load_experiment(const Registry& registry, const ConfigInput& input) {
  ConfigCheck check = check_experiment(registry, input, false);
  if (check.ok()) return std::move(*check.plan);
  throw_config_error(check);
}

}  // namespace labecop
