// LuaModel: the labecop::Model whose functions are those of a script's model
// table. It owns one sandboxed engine per instance; the table's schema is in
// model_table.*, the calls into the script in script_calls.*, and this file
// adds the defaults of the optional functions.
#include "labecop/lua_model.hpp"

#include <algorithm>

#include "labecop/error.hpp"
#include "lua_engine.hpp"
#include "model_table.hpp"
#include "script_calls.hpp"

namespace labecop {

using lua_detail::Engine;
using lua_detail::ModelTable;
using lua_detail::ScriptCalls;

namespace {

std::string script_name(const LuaScript& s) { return s.path.empty() ? "script" : s.path; }

}  // namespace

struct LuaModel::Impl {
  explicit Impl(std::shared_ptr<const LuaScript> s)
      : script(std::move(s)),
        engine(script_name(*script), script->limits, script->params),
        table(lua_detail::load_model_table(engine, script->source, script_name(*script))),
        calls(engine, table) {
    // Asked once per action at load time: solvers query it in their hot loops.
    informative.assign(table.actions.size(), 1);
    if (table.is_observation_informative.defined())
      for (std::size_t a = 0; a < table.actions.size(); ++a)
        informative[a] = calls.is_observation_informative(static_cast<int>(a)) ? 1 : 0;
  }

  std::shared_ptr<const LuaScript> script;
  Engine engine;
  ModelTable table;
  ScriptCalls calls;
  std::vector<char> informative;
};

LuaModel::LuaModel(std::shared_ptr<const LuaScript> script)
    : impl_(std::make_unique<Impl>(std::move(script))) {}

LuaModel::~LuaModel() = default;

std::string LuaModel::name() const { return impl_->table.name; }
int LuaModel::state_dim() const { return impl_->table.state_dim; }
int LuaModel::obs_dim() const { return impl_->table.obs_dim; }
int LuaModel::num_actions() const { return static_cast<int>(impl_->table.actions.size()); }
double LuaModel::discount() const { return impl_->table.discount; }
int LuaModel::max_steps() const { return impl_->table.max_steps; }
bool LuaModel::has_batch_density() const { return impl_->table.obs_log_density_batch.defined(); }
bool LuaModel::has_is_terminal() const { return impl_->table.is_terminal.defined(); }
bool LuaModel::has_consistent_states() const {
  return impl_->table.sample_consistent_states.defined();
}
bool LuaModel::has_gaussian_prediction() const {
  return impl_->table.predict_gaussian_observation.defined();
}

bool LuaModel::offers(Capability c) const {
  const ModelTable& t = impl_->table;
  switch (c) {
    case Capability::gaussian_observation:
      return t.predict_gaussian_observation.defined();
    case Capability::leaf_heuristic:
      return t.heuristic.defined();
    case Capability::consistent_states:
      return t.sample_consistent_states.defined();
    case Capability::deterministic_transitions:
      return !t.stochastic_transitions;
    case Capability::reward_bounds:
      return t.has_reward_bounds;
    case Capability::despot_upper_bound:
      return t.despot_upper_bound.defined();
    case Capability::particle_lower_bound:
      return t.particle_lower_bound.defined();
    case Capability::default_policy:
      return t.default_policy_action.defined();
    case Capability::state_policy:
      return t.state_policy_action.defined();
    default:
      return true;
  }
}
int LuaModel::particle_lower_bound_action() const { return impl_->table.lower_bound_action; }

std::vector<std::string> LuaModel::deprecation_notes() const {
  std::vector<std::string> notes;
  for (const auto& key : lua_detail::deprecated_keys(impl_->table)) {
    std::string note = "'";
    note.append(key.used).append("' is a deprecated name; call it '").append(key.replacement);
    notes.push_back(note + "'");
  }
  return notes;
}

std::size_t LuaModel::memory_in_use() const { return impl_->engine.memory_in_use(); }
std::uint64_t LuaModel::allocations() const { return impl_->engine.allocations(); }

void LuaModel::reward_bounds(double& r_min, double& r_max) const {
  r_min = impl_->table.reward_min;
  r_max = impl_->table.reward_max;
}

std::string LuaModel::action_name(int action) const {
  if (action < 0 || action >= num_actions())
    throw Error(ErrorCode::invalid,
                "model '" + impl_->table.name + "': no action " + std::to_string(action));
  return impl_->table.actions[static_cast<std::size_t>(action)];
}

bool LuaModel::is_observation_informative(int action) const {
  return impl_->informative.at(static_cast<std::size_t>(action)) != 0;
}

void LuaModel::observation_bounds(std::span<double> lo, std::span<double> hi) const {
  std::copy(impl_->table.obs_lo.begin(), impl_->table.obs_lo.end(), lo.begin());
  std::copy(impl_->table.obs_hi.begin(), impl_->table.obs_hi.end(), hi.begin());
}

void LuaModel::sample_initial_state(Rng& rng, std::span<double> s) const {
  impl_->calls.initial_state(rng, s);
}

StepResult LuaModel::step(std::span<const double> s, int action, Rng& rng, std::span<double> s_next,
                          std::span<double> o) const {
  return impl_->calls.step(s, action, rng, s_next, o);
}

double LuaModel::obs_log_density(std::span<const double> s_next, int action,
                                 std::span<const double> o) const {
  return impl_->calls.obs_log_density(s_next, action, o);
}

void LuaModel::obs_log_density_batch(std::span<const double> states, int action,
                                     std::span<const double> o, std::span<double> out) const {
  if (out.empty()) return;
  impl_->calls.obs_log_density_batch(states, action, o, out);
}

bool LuaModel::is_terminal(std::span<const double> s) const {
  if (!impl_->table.is_terminal.defined()) return false;
  return impl_->calls.is_terminal(s);
}

bool LuaModel::predict_gaussian_observation(std::span<const double> s_next, int action,
                                            std::span<double> mean, std::span<double> std) const {
  if (!impl_->table.predict_gaussian_observation.defined()) return false;
  return impl_->calls.predict_gaussian_observation(s_next, action, mean, std);
}

double LuaModel::heuristic(std::span<const double> s, int a_prev, int depth) const {
  return impl_->calls.heuristic(s, a_prev, depth);
}

std::size_t LuaModel::sample_consistent_states(int action, std::span<const double> o, std::size_t n,
                                               Rng& rng, std::span<double> out) const {
  if (!impl_->table.sample_consistent_states.defined() || n == 0) return 0;
  return impl_->calls.sample_consistent_states(action, o, n, rng, out);
}

double LuaModel::despot_upper_bound(std::span<const double> s) const {
  return impl_->calls.state_value(impl_->table.despot_upper_bound, s);
}

double LuaModel::particle_lower_bound(std::span<const double> s) const {
  return impl_->calls.state_value(impl_->table.particle_lower_bound, s);
}

int LuaModel::state_policy_action(std::span<const double> s) const {
  if (!impl_->table.state_policy_action.defined()) return -1;
  return impl_->calls.state_policy_action(s);
}

int LuaModel::default_policy_action(std::span<const double> states,
                                    std::span<const double> weights) const {
  if (!impl_->table.default_policy_action.defined()) return -1;  // "none", as offers() says
  return impl_->calls.default_policy_action(states, weights);
}

}  // namespace labecop
