#include "despot_bounds.hpp"

#include <algorithm>
#include <vector>

namespace labecop {

DespotBounds::DespotBounds(const Model& model)
    : model_(model),
      upper_(model.find<DespotUpperBound>()),
      lower_(model.find<ParticleLowerBound>()),
      default_policy_(model.find<DefaultPolicy>()),
      state_policy_(model.find<StatePolicy>()) {
  require_capabilities("despot", kDespotNeeds, model);
  if (const auto* rewards = model.find<RewardBounds>()) rewards->reward_bounds(r_min_, r_max_);
}

double DespotBounds::upper_bound(std::span<const double> s) const {
  if (upper_) return upper_->despot_upper_bound(s);
  if (model_.is_terminal(s)) return 0.0;
  return std::max(r_max_, 0.0) / (1.0 - model_.discount());
}

double DespotBounds::particle_lower_bound(std::span<const double> s) const {
  if (lower_) return lower_->particle_lower_bound(s);
  if (model_.is_terminal(s)) return 0.0;
  return std::min(r_min_, 0.0) / (1.0 - model_.discount());
}

namespace {

int majority_action(const Model& model, const StatePolicy* state_policy,
                    std::span<const double> states, std::span<const double> weights) {
  const auto dim = static_cast<std::size_t>(model.state_dim());
  const int num_actions = model.num_actions();
  // Few actions: a fixed-size tally avoids allocating in DESPOT's rollouts.
  constexpr int kSmall = 64;
  double small[kSmall] = {};
  std::vector<double> large;
  double* tally = small;
  if (num_actions > kSmall) {
    large.assign(static_cast<std::size_t>(num_actions), 0.0);
    tally = large.data();
  }
  for (std::size_t i = 0; i < weights.size(); ++i) {
    const int a =
        state_policy ? state_policy->state_policy_action(states.subspan(i * dim, dim)) : -1;
    if (a < 0) return -1;
    tally[a] += weights[i];
  }
  int best = 0;
  for (int a = 1; a < num_actions; ++a)
    if (tally[a] > tally[best]) best = a;
  return best;
}

}  // namespace

int default_policy_action(const Model& model, std::span<const double> states,
                          std::span<const double> weights) {
  if (const auto* policy = model.find<DefaultPolicy>())
    return policy->default_policy_action(states, weights);
  return majority_action(model, model.find<StatePolicy>(), states, weights);
}

int DespotBounds::default_policy_action(std::span<const double> states,
                                        std::span<const double> weights) const {
  if (default_policy_) return default_policy_->default_policy_action(states, weights);
  return majority_action(model_, state_policy_, states, weights);
}

}  // namespace labecop
