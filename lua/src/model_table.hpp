// The schema of a model script (internal to lua/): the script returns one
// table, and this reads and validates it once per model instance into a
// ModelTable (docs/lua-models.md lists the fields and functions).
//
// The function names are those of the C++ Model interface; three have an
// older spelling that still loads, as a deprecated alias:
//   obs_log_density        (was obs_log_likelihood)
//   obs_density            (was obs_likelihood)
//   obs_log_density_batch  (was obs_log_likelihood_batch)
// A table that defines both spellings of one function is an error naming both.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "lua_engine.hpp"

namespace labecop::lua_detail {

// One function of the model table: a registry reference (LUA_NOREF when the
// script does not define it) and the key the script defined it under, which
// messages name so that they match the script's text.
struct ScriptFunction {
  int ref = LUA_NOREF;
  const char* key = nullptr;
  bool defined() const { return ref != LUA_NOREF; }
};

struct ModelTable {
  std::string name;  // the `name` field, else the script's file name without extension
  int state_dim = 0;
  int obs_dim = 0;
  std::vector<std::string> actions;
  double discount = 0.0;
  int max_steps = 100;
  bool stochastic_transitions = true;
  std::vector<double> obs_lo, obs_hi;  // observation_bounds, ±inf by default
  bool has_reward_bounds = false;
  double reward_min = 0.0, reward_max = 0.0;
  int lower_bound_action = 0;  // 0-based

  ScriptFunction initial_state, step;
  // Exactly one of the two densities is defined.
  ScriptFunction obs_log_density, obs_density, obs_log_density_batch;
  ScriptFunction heuristic, is_terminal, is_observation_informative, sample_consistent_states,
      predict_gaussian_observation;
  // DESPOT's bounds and default policy.
  ScriptFunction despot_upper_bound, particle_lower_bound, default_policy_action,
      state_policy_action;

  // The density the script defines (log or plain).
  const ScriptFunction& density() const {
    return obs_log_density.defined() ? obs_log_density : obs_density;
  }
};

// A deprecated key the table used and the name that replaces it.
struct DeprecatedKey {
  const char* used;
  const char* replacement;
};

// Runs the script's main chunk in `engine` and reads the table it returns.
// `file_name` gives the default model name. Throws Error(script) naming the
// problem: not one table, an unknown key, a missing or ill-typed field.
ModelTable load_model_table(Engine& engine, std::string_view source, const std::string& file_name);

// The deprecated keys `table` was defined with (for `labecop-cli check`).
std::vector<DeprecatedKey> deprecated_keys(const ModelTable& table);

}  // namespace labecop::lua_detail
