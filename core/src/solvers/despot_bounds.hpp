// DESPOT's bounds and default policy on a model (docs/solvers.md §DESPOT.3,
// §DESPOT.4): the model's own when it has them, else the fallbacks that its
// reward bounds and state policy allow.
#pragma once

#include <span>

#include "labecop/capabilities.hpp"
#include "labecop/model.hpp"

namespace labecop {

// DESPOT needs an upper and a particle lower bound, each the model's own or
// the reward-bound fallback; it uses a default or a state policy when present.
inline const CapabilityNeeds kDespotNeeds{
    {{Capability::despot_upper_bound, Capability::reward_bounds},
     {Capability::particle_lower_bound, Capability::reward_bounds}},
    {Capability::default_policy, Capability::state_policy, Capability::observation_bounds}};

// The model's default policy for a particle set, else the weighted majority
// of its state policy over the set (DESPOT's MajorityActionPolicy); -1 when
// neither gives an action.
int default_policy_action(const Model& model, std::span<const double> states,
                          std::span<const double> weights);

class DespotBounds {
 public:
  // Throws Error(unsupported) when the model does not meet kDespotNeeds.required.
  explicit DespotBounds(const Model& model);

  double upper_bound(std::span<const double> s) const;
  double particle_lower_bound(std::span<const double> s) const;
  int particle_lower_bound_action() const {
    return lower_ ? lower_->particle_lower_bound_action() : 0;
  }
  // One action for a particle set, or -1 when there is no default policy.
  int default_policy_action(std::span<const double> states, std::span<const double> weights) const;

 private:
  const Model& model_;
  const DespotUpperBound* upper_;
  const ParticleLowerBound* lower_;
  const DefaultPolicy* default_policy_;
  const StatePolicy* state_policy_;
  double r_min_ = 0.0, r_max_ = 0.0;
};

}  // namespace labecop
