#include "labecop/registry.hpp"

#include <cmath>

#include "labecop/error.hpp"

namespace labecop {

std::string join_names(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

int default_max_depth(double discount, double eps) {
  if (discount <= 0.0 || discount >= 1.0) return 100;
  return static_cast<int>(std::ceil(std::log(eps) / std::log(discount)));
}

Registry::Registry() {
  for (const auto& s : builtin_solvers()) solvers_.push_back(s);
}

void Registry::add_scenario(ScenarioInfo info) {
  for (auto& s : scenarios_)
    if (s.name == info.name) {
      s = std::move(info);
      return;
    }
  scenarios_.push_back(std::move(info));
}

void Registry::add_solver(SolverInfo info) {
  for (auto& s : solvers_)
    if (s.name == info.name) {
      s = std::move(info);
      return;
    }
  solvers_.push_back(std::move(info));
}

const ScenarioInfo* Registry::find_scenario(const std::string& name) const {
  for (const auto& s : scenarios_)
    if (s.name == name) return &s;
  return nullptr;
}

const SolverInfo* Registry::find_solver(const std::string& name) const {
  for (const auto& s : solvers_)
    if (s.name == name) return &s;
  return nullptr;
}

void Registry::add_host_model(const std::string& name,
                              std::shared_ptr<const ModelFactory> factory) {
  for (auto& [bound, f] : host_models_)
    if (bound == name) {
      f = std::move(factory);
      return;
    }
  host_models_.emplace_back(name, std::move(factory));
}

const ModelFactory* Registry::find_host_model(const std::string& name) const {
  for (const auto& [bound, f] : host_models_)
    if (bound == name) return f.get();
  return nullptr;
}

std::vector<std::string> Registry::host_model_names() const {
  std::vector<std::string> names;
  for (const auto& h : host_models_) names.push_back(h.first);
  return names;
}

std::shared_ptr<const ModelFactory> Registry::make_model(const ModelSpec& spec) const {
  if (!spec.host.empty()) {
    for (const auto& [bound, f] : host_models_)
      if (bound == spec.host) return f;
    throw Error(ErrorCode::not_found,
                "unknown host model '" + spec.host +
                    "'; bound host models: " + join_names(host_model_names()));
  }
  if (!spec.script_path.empty() || !spec.script_source.empty()) {
    if (!script_loader_.load)
      throw Error(ErrorCode::unsupported, "this build of labecop has no script models (Lua)");
    return script_loader_.load(spec);
  }
  const ScenarioInfo* info = find_scenario(spec.scenario);
  if (!info) {
    std::vector<std::string> names;
    for (const auto& s : scenarios_) names.push_back(s.name);
    throw Error(ErrorCode::not_found,
                "unknown scenario '" + spec.scenario + "'; valid scenarios: " + join_names(names));
  }
  return info->make_factory(spec.params.resolved(info->params, "scenario " + info->name));
}

std::unique_ptr<Planner> Registry::make_planner(const std::string& solver, const Model& model,
                                                const Params& params, std::uint64_t seed) const {
  const SolverInfo* info = find_solver(solver);
  if (!info) {
    std::vector<std::string> names;
    for (const auto& s : solvers_) names.push_back(s.name);
    throw Error(ErrorCode::not_found,
                "unknown solver '" + solver + "'; valid solvers: " + join_names(names));
  }
  return info->create(model, params.resolved(info->params, "solver " + info->name), seed);
}

}  // namespace labecop
