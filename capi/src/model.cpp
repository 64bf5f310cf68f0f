// Models of the C ABI.
#include <cmath>
#include <memory>
#include <mutex>
#include <vector>

#include "factories.hpp"
#include "labecop/config.hpp"

using namespace lbc_detail;

namespace {

int check_len(std::size_t got, int want, const char* what) {
  if (got != static_cast<std::size_t>(want))
    return invalid(std::string(what) + " has " + std::to_string(got) + " values; the model's is " +
                   std::to_string(want));
  return LBC_OK;
}

int check_action(const labecop::Model& m, int action) {
  if (action < 0 || action >= m.num_actions())
    return invalid("action " + std::to_string(action) + " is out of range 0.." +
                   std::to_string(m.num_actions() - 1));
  return LBC_OK;
}

}  // namespace

extern "C" {

LBC_API int lbc_model_create(lbc_model** out, const char* scenario, const char* toml_params) {
  return guard([&] {
    if (!out) return invalid("lbc_model_create: out is NULL");
    *out = nullptr;
    if (!scenario) return invalid("lbc_model_create: scenario is NULL");
    const labecop::ScenarioInfo& info = scenario_named(scenario);
    labecop::ModelSpec spec;
    spec.scenario = scenario;
    spec.params = labecop::parse_params_toml(toml_params ? toml_params : "", info.params,
                                             "params of scenario " + info.name);
    return make_model(out, spec);
  });
}

LBC_API int lbc_model_create_script(lbc_model** out, const char* script_path,
                                    const char* toml_params) {
  return guard([&] {
    if (!out) return invalid("lbc_model_create_script: out is NULL");
    *out = nullptr;
    if (!script_path) return invalid("lbc_model_create_script: script_path is NULL");
    const labecop::ScriptLoader& loader = script_loader_or_throw();
    labecop::ModelSpec spec;
    spec.script_path = script_path;
    // Script parameters are free-form: take every key as written.
    spec.params = labecop::parse_free_params_toml(toml_params ? toml_params : "",
                                                  std::string("params of ") + script_path);
    spec.script_options = labecop::Params{}.resolved(loader.options, "script options");
    return make_model(out, spec);
  });
}

LBC_API int lbc_model_create_script_text(lbc_model** out, const char* script_text, const char* name,
                                         const char* toml_params, const char* toml_options) {
  return guard([&] {
    if (!out) return invalid("lbc_model_create_script_text: out is NULL");
    *out = nullptr;
    if (!script_text) return invalid("lbc_model_create_script_text: script_text is NULL");
    if (!*script_text) return invalid("lbc_model_create_script_text: script_text is empty");
    const labecop::ScriptLoader& loader = script_loader_or_throw();
    labecop::ModelSpec spec;
    spec.script_path = name && *name ? name : "script";
    spec.script_source = script_text;
    spec.params = labecop::parse_free_params_toml(toml_params ? toml_params : "",
                                                  "params of " + spec.script_path);
    spec.script_options =
        labecop::parse_params_toml(toml_options ? toml_options : "", loader.options,
                                   "options of " + spec.script_path)
            .resolved(loader.options, "options of " + spec.script_path);
    return make_model(out, spec);
  });
}

LBC_API void lbc_model_free(lbc_model* model) { delete model; }

LBC_API int lbc_model_info_init(lbc_model_info* info, size_t size) {
  return init_struct("lbc_model_info_init", info, size);
}

LBC_API int lbc_model_get_info(const lbc_model* model, lbc_model_info* info) {
  return guard([&] {
    if (!model) return invalid("lbc_model_get_info: model is NULL");
    if (int s = check_struct("lbc_model_get_info", info, "info")) return s;
    std::lock_guard<std::mutex> lock(model->mutex);
    const labecop::Model& m = *model->instance;
    info->state_dim = m.state_dim();
    info->obs_dim = m.obs_dim();
    info->num_actions = m.num_actions();
    info->discount = m.discount();
    info->max_steps = m.max_steps();
    info->has_heuristic = m.find<labecop::LeafHeuristic>() ? 1 : 0;
    return LBC_OK;
  });
}

LBC_API int lbc_model_name(const lbc_model* model, char* buf, size_t capacity, size_t* needed) {
  return guard([&] {
    if (!model) return invalid("lbc_model_name: model is NULL");
    std::lock_guard<std::mutex> lock(model->mutex);
    return copy_text(model->instance->name(), buf, capacity, needed);
  });
}

LBC_API int lbc_model_action_name(const lbc_model* model, int action, char* buf, size_t capacity,
                                  size_t* needed) {
  return guard([&] {
    if (!model) return invalid("lbc_model_action_name: model is NULL");
    std::lock_guard<std::mutex> lock(model->mutex);
    if (int s = check_action(*model->instance, action)) return s;
    return copy_text(model->instance->action_name(action), buf, capacity, needed);
  });
}

LBC_API int lbc_model_sample_initial_state(const lbc_model* model, lbc_rng* rng, double* state,
                                           size_t state_len) {
  return guard([&] {
    if (!model || !rng || !state)
      return invalid("lbc_model_sample_initial_state: model, rng or state is NULL");
    std::lock_guard<std::mutex> lock(model->mutex);
    const labecop::Model& m = *model->instance;
    if (int s = check_len(state_len, m.state_dim(), "state")) return s;
    m.sample_initial_state(*rng->stream, {state, state_len});
    return LBC_OK;
  });
}

LBC_API int lbc_model_step(const lbc_model* model, const double* state, size_t state_len,
                           int action, lbc_rng* rng, double* next_state, size_t next_state_len,
                           double* obs, size_t obs_len, double* reward, int* terminal) {
  return guard([&] {
    if (!model || !state || !rng || !next_state || !obs)
      return invalid("lbc_model_step: model, state, rng, next_state or obs is NULL");
    std::lock_guard<std::mutex> lock(model->mutex);
    const labecop::Model& m = *model->instance;
    if (int s = check_len(state_len, m.state_dim(), "state")) return s;
    if (int s = check_len(next_state_len, m.state_dim(), "next_state")) return s;
    if (int s = check_len(obs_len, m.obs_dim(), "obs")) return s;
    if (int s = check_action(m, action)) return s;
    if (int s = check_states("lbc_model_step", "state", m, state, 1)) return s;
    const labecop::StepResult r = m.step({state, state_len}, action, *rng->stream,
                                         {next_state, next_state_len}, {obs, obs_len});
    if (!std::isfinite(r.reward))
      return set_error(LBC_EMODEL, "model '" + m.name() + "' returned a non-finite reward");
    if (reward) *reward = r.reward;
    if (terminal) *terminal = r.terminal ? 1 : 0;
    return LBC_OK;
  });
}

LBC_API int lbc_model_obs_log_density(const lbc_model* model, const double* next_state,
                                      size_t state_len, int action, const double* obs,
                                      size_t obs_len, double* out) {
  return guard([&] {
    if (!model || !next_state || !obs || !out)
      return invalid("lbc_model_obs_log_density: model, next_state, obs or out is NULL");
    std::lock_guard<std::mutex> lock(model->mutex);
    const labecop::Model& m = *model->instance;
    if (int s = check_len(state_len, m.state_dim(), "next_state")) return s;
    if (int s = check_len(obs_len, m.obs_dim(), "obs")) return s;
    if (int s = check_action(m, action)) return s;
    if (int s = check_states("lbc_model_obs_log_density", "next_state", m, next_state, 1)) return s;
    // Not observation_error: Z of an observation outside the model's set is 0 (log -inf).
    if (int s = check_finite("lbc_model_obs_log_density", "obs", obs, obs_len)) return s;
    *out = labecop::checked_log_density(
        m.obs_log_density({next_state, state_len}, action, {obs, obs_len}), m, action);
    return LBC_OK;
  });
}

LBC_API int lbc_model_is_terminal(const lbc_model* model, const double* state, size_t state_len,
                                  int* terminal) {
  return guard([&] {
    if (!model || !state || !terminal)
      return invalid("lbc_model_is_terminal: model, state or terminal is NULL");
    std::lock_guard<std::mutex> lock(model->mutex);
    const labecop::Model& m = *model->instance;
    if (int s = check_len(state_len, m.state_dim(), "state")) return s;
    if (int s = check_states("lbc_model_is_terminal", "state", m, state, 1)) return s;
    *terminal = m.is_terminal({state, state_len}) ? 1 : 0;
    return LBC_OK;
  });
}

}  // extern "C"
