// What the TOML-text and the typed constructors of models and planners share:
// finding a scenario, solver or script loader by name, and making the handles.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "handles.hpp"
#include "internal.hpp"

namespace lbc_detail {

// Throws Error(not_found): "unknown solver 'pomcpp'; did you mean 'pomcp'?
// (valid solvers: ...)".
[[noreturn]] void throw_unknown_name(const char* what, const std::string& name,
                                     const std::vector<std::string>& names);

// Throw Error(not_found) naming the valid names and a likely typo.
const labecop::ScenarioInfo& scenario_named(const char* name);
const labecop::SolverInfo& solver_named(const char* name);
// Throws Error(unsupported) in a build without Lua.
const labecop::ScriptLoader& script_loader_or_throw();

int make_model(lbc_model** out, const labecop::ModelSpec& spec);

// A planner of `solver` with its own instance of `model`; params are checked
// against the solver's table already.
int make_planner(lbc_planner** out, const lbc_model& model, const labecop::SolverInfo& solver,
                 const labecop::Params& params, std::uint64_t seed);

}  // namespace lbc_detail
