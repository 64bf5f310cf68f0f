// Calls of a model table's functions (internal to lua/): each pushes the
// arguments, calls the script in a protected call, reads what came back and
// checks it (count, types and lengths; then no NaN or infinite number, no
// negative density). A problem becomes Error(script) for a wrong shape and
// Error(model) for a bad number, naming the function as the script spells it
// and where it is defined; a Lua error inside the call is Error(script) with
// the line and the traceback (Engine::protected_call).
//
// Every function called here must be defined; LuaModel supplies the defaults
// of the optional ones.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "labecop/model.hpp"
#include "lua_engine.hpp"
#include "marshal.hpp"
#include "model_table.hpp"

namespace labecop::lua_detail {

struct Frame;

class ScriptCalls {
 public:
  // Creates the scratch tables in `engine`; both arguments must outlive this.
  ScriptCalls(Engine& engine, const ModelTable& table);

  void initial_state(Rng& rng, std::span<double> s);
  StepResult step(std::span<const double> s, int action, Rng& rng, std::span<double> s_next,
                  std::span<double> o);
  // log Z from obs_log_density, or the log of obs_density.
  double obs_log_density(std::span<const double> s_next, int action, std::span<const double> o);
  // Through obs_log_density_batch when defined, else n single calls in one
  // protected call.
  void obs_log_density_batch(std::span<const double> states, int action, std::span<const double> o,
                             std::span<double> out);
  bool is_terminal(std::span<const double> s);
  bool is_observation_informative(int action);
  bool predict_gaussian_observation(std::span<const double> s_next, int action,
                                    std::span<double> mean, std::span<double> std);
  double heuristic(std::span<const double> s, int a_prev, int depth);
  std::size_t sample_consistent_states(int action, std::span<const double> o, std::size_t n,
                                       Rng& rng, std::span<double> out);
  // despot_upper_bound(s) or particle_lower_bound(s): a finite number.
  double state_value(const ScriptFunction& function, std::span<const double> s);
  int state_policy_action(std::span<const double> s);
  int default_policy_action(std::span<const double> states, std::span<const double> weights);

 private:
  Frame frame();
  // Runs body with f in a protected call of `function`; a shape problem the
  // body found is thrown as Error(script).
  void call(lua_CFunction body, Frame& f, const ScriptFunction& function, Rng* rng,
            std::int64_t budget_scale = 1);
  [[noreturn]] void fail_result(ErrorCode code, const ScriptFunction& function,
                                const std::string& what) const;
  void check_vector(const ScriptFunction& function, const char* what,
                    std::span<const double> v) const;
  void check_finite(const ScriptFunction& function, double value) const;
  double checked_density(double value, std::size_t entry) const;

  Engine& engine_;
  const ModelTable& table_;
  Scratch scratch_;
};

}  // namespace labecop::lua_detail
