// LightDark1D, Sunberg's SimpleLightDark (docs/scenarios.md §LightDark).
#pragma once

#include <vector>

#include "labecop/registry.hpp"

namespace labecop {

struct LightDark1DConfig {
  double light = 10.0;      // where the noise is smallest
  double sigma_min = 1e-4;  // σ(s) = |s - light| + sigma_min
  int init_min = -30;       // b0 uniform over the integers init_min..init_max
  int init_max = 30;
  int clamp = 60;  // positions stay in [-clamp, clamp]
  int max_steps = 100;
  double discount = 0.95;
  bool rollout_leaf = false;         // random rollouts instead of V*(s) at leaves
  bool constant_upper_bound = true;  // DESPOT upper bound 100 (Sunberg) instead of V*(s)
  bool qmdp_default_policy = false;  // DESPOT lower bound: QMDP rollouts before the bound
};

class LightDark1D final : public Model,
                          public GaussianObservation,
                          public LeafHeuristic,
                          public ObservationBounds,
                          public ConsistentStateSampler,
                          public DeterministicTransitions,
                          public RewardBounds,
                          public DespotUpperBound,
                          public ParticleLowerBound,
                          public DefaultPolicy {
 public:
  static constexpr int kActions[5] = {-10, -1, 0, 1, 10};
  static constexpr int kDeclare = 2;  // the index of action 0

  explicit LightDark1D(const LightDark1DConfig& config = {});

  std::string name() const override { return "light_dark_1d"; }
  int state_dim() const override { return 1; }
  int obs_dim() const override { return 1; }
  int num_actions() const override { return 5; }
  std::string action_name(int action) const override;
  double discount() const override { return config_.discount; }
  int max_steps() const override { return config_.max_steps; }

  void sample_initial_state(Rng& rng, std::span<double> s) const override;
  StepResult step(std::span<const double> s, int action, Rng& rng, std::span<double> s_next,
                  std::span<double> o) const override;
  double obs_log_density(std::span<const double> s_next, int action,
                         std::span<const double> o) const override;
  void obs_log_density_batch(std::span<const double> states, int action, std::span<const double> o,
                             std::span<double> out) const override;
  bool predict_gaussian_observation(std::span<const double> s_next, int action,
                                    std::span<double> mean, std::span<double> std) const override;
  bool is_terminal(std::span<const double> s) const override { return s[0] == terminal_; }
  // Positions are integers in -clamp..clamp; clamp + 1 is the terminal state.
  std::string state_error(std::span<const double> s) const override;
  bool is_observation_informative(int action) const override { return action != kDeclare; }
  double heuristic(std::span<const double> s, int a_prev, int depth) const override;
  void observation_bounds(std::span<double> lo, std::span<double> hi) const override;
  std::size_t sample_consistent_states(int action, std::span<const double> o, std::size_t n,
                                       Rng& rng, std::span<double> out) const override;

  void reward_bounds(double& r_min, double& r_max) const override;
  // V*(s), or the constant 100 (docs/scenarios.md §LightDark.2): no policy does better.
  double despot_upper_bound(std::span<const double> s) const override;
  // The blind policy "declare now": +100 at 0, -100 elsewhere.
  double particle_lower_bound(std::span<const double> s) const override;
  int particle_lower_bound_action() const override { return kDeclare; }
  // QMDP over the set, argmax_a Σ w_i Q*(s_i, a) (Sunberg's DESPOT lower
  // bound), when configured; otherwise -1 (the bound alone).
  int default_policy_action(std::span<const double> states,
                            std::span<const double> weights) const override;
  double fully_observed_q(double s, int action) const;

  double sigma(double s) const { return std::abs(s - config_.light) + config_.sigma_min; }
  // V*(s) of the fully observable problem: fewest moves n to 0, then declare.
  double fully_observed_value(double s) const;
  double terminal_state() const { return terminal_; }

 protected:
  bool offers(Capability c) const override {
    if (c == Capability::leaf_heuristic) return !config_.rollout_leaf;
    if (c == Capability::default_policy) return config_.qmdp_default_policy;
    return true;
  }

 private:
  LightDark1DConfig config_;
  double terminal_;            // ⊥ is stored as clamp + 1
  std::vector<double> value_;  // V* indexed by s + clamp
};

ScenarioInfo light_dark_1d_info();

}  // namespace labecop
