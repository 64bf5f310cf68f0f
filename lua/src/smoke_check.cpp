// `labecop-cli check` for script models. Loading the script already fails on
// a syntax error, a top-level error or a bad model table; this then runs the
// generic smoke check of model_check.hpp on one instance (every action
// stepped once from one initial state, the densities of the results, and each
// optional function the script defines called once with a fixed seed), so a
// function that fails on those inputs fails here with its message. A run can
// still reach states this check never visits. It then lists the optional
// functions the script defines, its deprecated names, and the memory the
// instance holds.
#include <string>
#include <vector>

#include "labecop/error.hpp"
#include "labecop/lua_model.hpp"

namespace labecop {

std::vector<std::string> smoke_check(const ModelSpec& spec) {
  if (spec.script_path.empty() && spec.script_source.empty())
    throw Error(ErrorCode::invalid, "smoke_check(ModelSpec) checks script models only");
  const auto factory = load_lua_model(spec);
  const auto model = factory->create_lua();
  std::vector<std::string> lines = smoke_check(*model, 1);
  std::string optional;
  if (model->has(Capability::leaf_heuristic)) optional += " heuristic";
  if (model->has_is_terminal()) optional += " is_terminal";
  if (model->has_batch_density()) optional += " obs_log_density_batch";
  if (model->has_consistent_states()) optional += " sample_consistent_states";
  if (model->has_gaussian_prediction()) optional += " predict_gaussian_observation";
  if (model->has(Capability::despot_upper_bound)) optional += " despot_upper_bound";
  if (model->has(Capability::particle_lower_bound)) optional += " particle_lower_bound";
  lines.push_back("optional functions:" + (optional.empty() ? std::string(" none") : optional));
  for (const std::string& note : model->deprecation_notes()) lines.push_back("deprecated: " + note);
  lines.push_back("memory in use: " + std::to_string(model->memory_in_use() / 1024) + " KiB");
  return lines;
}

}  // namespace labecop
