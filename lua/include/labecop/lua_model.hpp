// Models written as Lua 5.4 scripts (docs/lua-models.md).
//
// A script returns a table describing the model (dimensions, actions, discount
// and the functions initial_state, step, obs_log_density, ...). Each Model
// instance owns one sandboxed lua_State: the factory reads the script text once
// and every create() loads it into a fresh state, so instances on different
// threads share nothing.
//
// Lua is the C build (errors are longjmps): C functions registered with Lua
// never hold C++ objects with destructors across a Lua error, and C++
// exceptions are only thrown after the protected call has returned.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "labecop/model.hpp"
#include "labecop/model_check.hpp"
#include "labecop/registry.hpp"

namespace labecop {

// Engine limits, the ScriptLoader options ([model] keys of a TOML file).
struct LuaLimits {
  std::int64_t memory_limit_mb = 256;         // per lua_State, including the script's data
  std::int64_t instruction_limit = 10000000;  // VM instructions per model-function call; 0 = none
  std::int64_t time_limit_ms = 10000;         // wall-clock time per model-function call; 0 = none
};

// The ParamTable of the limits (memory_limit_mb, instruction_limit, time_limit_ms).
ParamTable lua_limit_params();
LuaLimits lua_limits_from(const Params& resolved_options);

// What the loader needs to build instances: the script text, the name used in
// messages, the model parameters and the limits.
struct LuaScript {
  std::string path;    // shown in messages; empty for a script given as text
  std::string source;  // the script text
  Params params;       // the global table `params`
  LuaLimits limits;
};

class LuaModel;

class LuaModelFactory final : public ModelFactory {
 public:
  // Loads the script once into a throwaway state, so a broken script fails
  // here (Error(script) naming the file and line) instead of in a worker.
  explicit LuaModelFactory(LuaScript script);
  std::unique_ptr<Model> create() const override;
  std::unique_ptr<LuaModel> create_lua() const;
  const LuaScript& script() const { return *script_; }

 private:
  std::shared_ptr<const LuaScript> script_;
};

// A Model whose functions are those of the script's model table.
// It inherits every capability a script can supply; offers() says which the
// script's table really defines.
class LuaModel final : public Model,
                       public GaussianObservation,
                       public LeafHeuristic,
                       public ObservationBounds,
                       public ConsistentStateSampler,
                       public DeterministicTransitions,
                       public RewardBounds,
                       public DespotUpperBound,
                       public ParticleLowerBound,
                       public DefaultPolicy,
                       public StatePolicy {
 public:
  explicit LuaModel(std::shared_ptr<const LuaScript> script);
  ~LuaModel() override;
  LuaModel(const LuaModel&) = delete;
  LuaModel& operator=(const LuaModel&) = delete;

  std::string name() const override;
  int state_dim() const override;
  int obs_dim() const override;
  int num_actions() const override;
  std::string action_name(int action) const override;
  double discount() const override;
  int max_steps() const override;

  void sample_initial_state(Rng& rng, std::span<double> s) const override;
  StepResult step(std::span<const double> s, int action, Rng& rng, std::span<double> s_next,
                  std::span<double> o) const override;
  double obs_log_density(std::span<const double> s_next, int action,
                         std::span<const double> o) const override;
  void obs_log_density_batch(std::span<const double> states, int action, std::span<const double> o,
                             std::span<double> out) const override;
  bool is_terminal(std::span<const double> s) const override;
  bool predict_gaussian_observation(std::span<const double> s_next, int action,
                                    std::span<double> mean, std::span<double> std) const override;

  bool is_observation_informative(int action) const override;
  double heuristic(std::span<const double> s, int a_prev, int depth) const override;
  void observation_bounds(std::span<double> lo, std::span<double> hi) const override;
  std::size_t sample_consistent_states(int action, std::span<const double> o, std::size_t n,
                                       Rng& rng, std::span<double> out) const override;

  void reward_bounds(double& r_min, double& r_max) const override;
  double despot_upper_bound(std::span<const double> s) const override;
  double particle_lower_bound(std::span<const double> s) const override;
  int particle_lower_bound_action() const override;
  int default_policy_action(std::span<const double> states,
                            std::span<const double> weights) const override;
  int state_policy_action(std::span<const double> s) const override;

  // Which optional functions the script defines (for `check` and the docs).
  bool has_batch_density() const;
  bool has_is_terminal() const;
  bool has_consistent_states() const;
  bool has_gaussian_prediction() const;
  // One note per deprecated name the script uses ("'obs_log_likelihood' is a
  // deprecated name; call it 'obs_log_density'"), for `check`.
  std::vector<std::string> deprecation_notes() const;
  // Bytes currently held by this instance's lua_State, and how many blocks it
  // has allocated or grown so far (a script that allocates per call is slow).
  std::size_t memory_in_use() const;
  std::uint64_t allocations() const;

  struct Impl;

 protected:
  bool offers(Capability c) const override;

 private:
  std::unique_ptr<Impl> impl_;
};

// The loader of script models, to install with Registry::set_script_loader.
ScriptLoader lua_script_loader();
void register_lua_loader(Registry& registry);

// Builds the factory for a ModelSpec naming a script (reads script_path unless
// script_source is given). Throws Error(not_found / io / config / script).
std::shared_ptr<const LuaModelFactory> load_lua_model(const ModelSpec& spec);

// For `labecop-cli check`: loads the script and calls each of its functions
// once (every action once for step), with a fixed seed (the Model overload in
// model_check.hpp), then lists the optional functions it defines and the
// deprecated names it uses. Returns one line per call describing what came
// back; throws the first Error it meets.
std::vector<std::string> smoke_check(const ModelSpec& spec);

}  // namespace labecop
