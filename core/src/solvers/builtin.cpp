// The solvers that ship with core, in the order `labecop-cli list` shows them:
// labecop (LABECOP), pomcpow, pomcp, abt, despot. Each solver's file defines
// its <name>_solver_info().
#include "abt.hpp"
#include "despot.hpp"
#include "despot_bounds.hpp"
#include "labecop/capabilities.hpp"
#include "labecop/discretiser.hpp"
#include "labecop/planner.hpp"
#include "labecop/solvers/labecop.hpp"
#include "pomcp.hpp"
#include "pomcpow.hpp"

namespace labecop {

namespace {

// Every solver estimates leaves with the model's heuristic, else rollouts with
// its rollout policy (leaf.hpp); the discretising ones use the discretiser's
// observation bounds. The four UCB solvers take the spread of returns of their
// relative exploration constant from the reward bounds (exploration.hpp).
const std::vector<Capability> kLeafUses = {Capability::leaf_heuristic, Capability::rollout_policy,
                                           Capability::reward_bounds};

std::vector<Capability> joined(std::vector<Capability> a, const std::vector<Capability>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The solver's declaration of what it needs, checked before every creation.
SolverInfo with_needs(SolverInfo info, CapabilityNeeds needs) {
  info.needs = std::move(needs);
  info.create = [name = info.name, needs = info.needs, create = std::move(info.create)](
                    const Model& model, const Params& p, std::uint64_t seed) {
    require_capabilities(name, needs, model);
    return create(model, p, seed);
  };
  return info;
}

}  // namespace

const std::vector<SolverInfo>& builtin_solvers() {
  static const std::vector<SolverInfo> all = {
      with_needs(
          labecop_solver_info(),
          {{}, joined({Capability::gaussian_observation, Capability::belief_leaf}, kLeafUses)}),
      with_needs(pomcpow_solver_info(), {{}, kLeafUses}),
      with_needs(pomcp_solver_info(), {{},
                                       joined(joined(kLeafUses, kDiscretiserNeeds.optional),
                                              {Capability::history_policy})}),
      with_needs(abt_solver_info(), {{}, joined(kLeafUses, kDiscretiserNeeds.optional)}),
      with_needs(despot_solver_info(), kDespotNeeds),
  };
  return all;
}

}  // namespace labecop
