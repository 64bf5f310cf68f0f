// Scenarios and solvers by name. core knows its solvers; the layers above it
// (scenarios/, lua/) add their models, and capi/ assembles the full registry.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "labecop/model.hpp"
#include "labecop/params.hpp"
#include "labecop/planner.hpp"

namespace labecop {

struct ScenarioInfo {
  std::string name;
  std::string doc;
  ParamTable params;
  // params are resolved (defaults filled in) before this is called.
  std::function<std::shared_ptr<const ModelFactory>(const Params& params)> make_factory;
};

// What a model section of an experiment names: a native scenario, a script,
// or a host model bound to the registry by name (Registry::add_host_model).
struct ModelSpec {
  std::string scenario;       // native scenario name, or empty
  std::string host;           // a host model's bound name, or empty
  std::string script_path;    // a Lua script file (absolute, or relative to the cwd)
  std::string script_source;  // or the script's text itself (script_path names it in errors)
  Params params;              // [model.params]
  Params script_options;      // limits of the script engine ([model] keys)
};

// Loads a script model (provided by lua/). `params` are free-form.
struct ScriptLoader {
  ParamTable options;  // e.g. memory and instruction limits, declared by the loader
  std::function<std::shared_ptr<const ModelFactory>(const ModelSpec& spec)> load;
};

class Registry {
 public:
  // A registry with the built-in solvers and no scenario.
  Registry();

  void add_scenario(ScenarioInfo info);
  void add_solver(SolverInfo info);
  void set_script_loader(ScriptLoader loader) { script_loader_ = std::move(loader); }
  // A model the embedding program made (a C ABI callback model), under a name
  // that [model] host = "NAME" refers to; a name bound again is replaced.
  void add_host_model(const std::string& name, std::shared_ptr<const ModelFactory> factory);

  const ScenarioInfo* find_scenario(const std::string& name) const;
  const SolverInfo* find_solver(const std::string& name) const;
  const std::vector<ScenarioInfo>& scenarios() const { return scenarios_; }
  const std::vector<SolverInfo>& solvers() const { return solvers_; }
  const ModelFactory* find_host_model(const std::string& name) const;
  std::vector<std::string> host_model_names() const;
  const ScriptLoader* script_loader() const {
    return script_loader_.load ? &script_loader_ : nullptr;
  }

  // Throws Error(not_found / config / script) with a message naming the problem.
  std::shared_ptr<const ModelFactory> make_model(const ModelSpec& spec) const;
  std::unique_ptr<Planner> make_planner(const std::string& solver, const Model& model,
                                        const Params& params, std::uint64_t seed) const;

 private:
  std::vector<ScenarioInfo> scenarios_;
  std::vector<SolverInfo> solvers_;
  ScriptLoader script_loader_;
  std::vector<std::pair<std::string, std::shared_ptr<const ModelFactory>>> host_models_;
};

// The comma-separated names, for "valid names are ..." messages.
std::string join_names(const std::vector<std::string>& names);

}  // namespace labecop
