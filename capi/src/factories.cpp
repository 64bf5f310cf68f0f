// Models and planners by name, for the TOML-text and the typed constructors.
#include "factories.hpp"

#include <memory>
#include <vector>

#include "labecop/config.hpp"
#include "labecop/simulator.hpp"  // RunSeeds

namespace lbc_detail {

void throw_unknown_name(const char* what, const std::string& name,
                        const std::vector<std::string>& names) {
  std::string msg = std::string("unknown ") + what + " '" + name + "'";
  if (auto guess = labecop::closest_name(name, names)) msg += "; did you mean '" + *guess + "'?";
  throw labecop::Error(labecop::ErrorCode::not_found,
                       msg + " (valid " + what + "s: " + labecop::join_names(names) + ")");
}

namespace {

template <class Entry>
[[noreturn]] void throw_unknown(const char* what, const char* name,
                                const std::vector<Entry>& entries) {
  std::vector<std::string> names;
  for (const auto& e : entries) names.push_back(e.name);
  throw_unknown_name(what, name, names);
}

}  // namespace

const labecop::ScenarioInfo& scenario_named(const char* name) {
  if (const labecop::ScenarioInfo* info = registry().find_scenario(name)) return *info;
  throw_unknown("scenario", name, registry().scenarios());
}

const labecop::SolverInfo& solver_named(const char* name) {
  if (const labecop::SolverInfo* info = registry().find_solver(name)) return *info;
  throw_unknown("solver", name, registry().solvers());
}

const labecop::ScriptLoader& script_loader_or_throw() {
  if (const labecop::ScriptLoader* loader = registry().script_loader()) return *loader;
  throw labecop::Error(labecop::ErrorCode::unsupported,
                       "this build of labecop has no script models (Lua)");
}

int make_model(lbc_model** out, const labecop::ModelSpec& spec) {
  std::unique_ptr<lbc_model> m(new lbc_model);
  m->factory = registry().make_model(spec);
  m->instance = m->factory->create();
  *out = m.release();
  return LBC_OK;
}

int make_planner(lbc_planner** out, const lbc_model& model, const labecop::SolverInfo& solver,
                 const labecop::Params& params, std::uint64_t seed) {
  std::unique_ptr<labecop::Model> instance = model.factory->create();
  // The same seed streams as a run of the experiment runner with this seed.
  const labecop::RunSeeds seeds = labecop::RunSeeds::of(seed);
  std::unique_ptr<labecop::Planner> planner =
      registry().make_planner(solver.name, *instance, params, seeds.planner);
  *out = new lbc_planner{model.factory,
                         labecop::Agent(std::move(instance), std::move(planner), seeds.filter),
                         solver.name, params, seeds.planner};
  return LBC_OK;
}

}  // namespace lbc_detail
