// Typed parameters (lbc_params) and the model and planner constructors that
// take them: the values go through the same tables and checks as TOML text.
#include <algorithm>
#include <vector>

#include "factories.hpp"
#include "labecop/config.hpp"

struct lbc_params {
  std::vector<labecop::TypedParam> values;  // in the order first set
};

using namespace lbc_detail;

namespace {

int set_value(const char* fn, lbc_params* params, const char* name, labecop::ParamValue value) {
  return guard([&] {
    if (!params || !name) return invalid(std::string(fn) + ": params or name is NULL");
    if (!*name) return invalid(std::string(fn) + ": name is empty");
    const std::string origin = std::string(fn) + " " + name;
    auto same = [name](const labecop::TypedParam& p) { return p.name == name; };
    auto it = std::find_if(params->values.begin(), params->values.end(), same);
    if (it != params->values.end())
      *it = {name, std::move(value), origin};
    else
      params->values.push_back({name, std::move(value), origin});
    return LBC_OK;
  });
}

const std::vector<labecop::TypedParam>& values_of(const lbc_params* params) {
  static const std::vector<labecop::TypedParam> none;
  return params ? params->values : none;
}

// Script parameters are free-form: every value is taken as set.
labecop::Params free_params(const lbc_params* params) {
  labecop::Params out;
  for (const labecop::TypedParam& p : values_of(params)) out.set(p.name, p.value);
  return out;
}

}  // namespace

extern "C" {

LBC_API int lbc_params_create(lbc_params** out) {
  return guard([&] {
    if (!out) return invalid("lbc_params_create: out is NULL");
    *out = new lbc_params;
    return LBC_OK;
  });
}

LBC_API void lbc_params_free(lbc_params* params) { delete params; }

LBC_API int lbc_params_set_real(lbc_params* params, const char* name, double value) {
  return set_value("lbc_params_set_real", params, name, value);
}

LBC_API int lbc_params_set_int(lbc_params* params, const char* name, int64_t value) {
  return set_value("lbc_params_set_int", params, name, static_cast<std::int64_t>(value));
}

LBC_API int lbc_params_set_bool(lbc_params* params, const char* name, int value) {
  return set_value("lbc_params_set_bool", params, name, value != 0);
}

LBC_API int lbc_params_set_string(lbc_params* params, const char* name, const char* value) {
  if (!value) return invalid("lbc_params_set_string: value is NULL");
  return set_value("lbc_params_set_string", params, name, std::string(value));
}

LBC_API int lbc_params_set_real_list(lbc_params* params, const char* name, const double* values,
                                     size_t count) {
  if (!values && count > 0) return invalid("lbc_params_set_real_list: values is NULL");
  return guard([&] {
    std::vector<double> list(values, values + count);
    return set_value("lbc_params_set_real_list", params, name, std::move(list));
  });
}

LBC_API int lbc_model_create_params(lbc_model** out, const char* scenario,
                                    const lbc_params* params) {
  return guard([&] {
    if (!out) return invalid("lbc_model_create_params: out is NULL");
    *out = nullptr;
    if (!scenario) return invalid("lbc_model_create_params: scenario is NULL");
    const labecop::ScenarioInfo& info = scenario_named(scenario);
    labecop::ModelSpec spec;
    spec.scenario = scenario;
    spec.params = labecop::check_typed_params(values_of(params), info.params,
                                              "params of scenario " + info.name);
    return make_model(out, spec);
  });
}

LBC_API int lbc_model_create_script_params(lbc_model** out, const char* script_path,
                                           const lbc_params* params, const lbc_params* options) {
  return guard([&] {
    if (!out) return invalid("lbc_model_create_script_params: out is NULL");
    *out = nullptr;
    if (!script_path) return invalid("lbc_model_create_script_params: script_path is NULL");
    const labecop::ScriptLoader& loader = script_loader_or_throw();
    labecop::ModelSpec spec;
    spec.script_path = script_path;
    spec.params = free_params(params);
    const std::string where = std::string("options of ") + script_path;
    spec.script_options = labecop::check_typed_params(values_of(options), loader.options, where)
                              .resolved(loader.options, where);
    return make_model(out, spec);
  });
}

LBC_API int lbc_planner_create_params(lbc_planner** out, const lbc_model* model, const char* solver,
                                      const lbc_params* params, uint64_t seed) {
  return guard([&] {
    if (!out) return invalid("lbc_planner_create_params: out is NULL");
    *out = nullptr;
    if (!model || !solver) return invalid("lbc_planner_create_params: model or solver is NULL");
    const labecop::SolverInfo& info = solver_named(solver);
    const labecop::Params checked = labecop::check_typed_params(values_of(params), info.params,
                                                                "params of solver " + info.name);
    return make_planner(out, *model, info, checked, seed);
  });
}

}  // extern "C"
