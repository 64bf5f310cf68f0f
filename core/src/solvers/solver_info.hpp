// The registry entry of a solver: its name, its one-line doc, the parameter
// table its binder declares, and a factory that fills the solver's options
// from resolved parameters. Every built-in solver is registered this way.
#pragma once

#include <memory>
#include <string>

#include "labecop/params.hpp"
#include "labecop/registry.hpp"

namespace labecop {

template <class PlannerT, class Options>
SolverInfo make_solver_info(std::string name, std::string doc,
                            const ParamBinder<Options>& (*params)()) {
  SolverInfo info;
  info.name = std::move(name);
  info.doc = std::move(doc);
  info.params = params().table();
  info.create = [params](const Model& model, const Params& p,
                         std::uint64_t seed) -> std::unique_ptr<Planner> {
    return std::make_unique<PlannerT>(model, params().options(p), seed);
  };
  return info;
}

}  // namespace labecop
