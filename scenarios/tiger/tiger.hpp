// Tiger, the classic reset reading with a fixed horizon (docs/scenarios.md §Tiger).
#pragma once

#include "labecop/registry.hpp"

namespace labecop {

struct TigerConfig {
  int max_steps = 90;  // the horizon H; every run lasts exactly H steps
  double discount = 0.95;
  // Leaf estimate: false = random rollouts (the default of docs/solvers.md §Shared.4),
  // true = 0, which reads nothing; random rollouts open doors and are worth
  // about -100 per opening, which swamps the values near the root.
  bool zero_leaf = false;
};

// State: 0 TIGER-LEFT, 1 TIGER-RIGHT. Actions: 0 LISTEN, 1 OPEN-LEFT, 2 OPEN-RIGHT.
// Observation: one value, 0 = HEAR-LEFT, 1 = HEAR-RIGHT after LISTEN; after an
// opening the fixed NONE value -1 (not informative, one tree branch).
class Tiger final : public Model,
                    public LeafHeuristic,
                    public ObservationBounds,
                    public RewardBounds,
                    public DespotUpperBound,
                    public ParticleLowerBound {
 public:
  enum Action { kListen = 0, kOpenLeft = 1, kOpenRight = 2 };
  static constexpr int kTigerLeft = 0, kTigerRight = 1;
  static constexpr double kHearLeft = 0.0, kHearRight = 1.0, kNone = -1.0;
  static constexpr double kAccuracy = 0.85;
  static constexpr double kListenReward = -1.0, kEscapeReward = 10.0, kTigerReward = -100.0;

  explicit Tiger(const TigerConfig& config = {}) : config_(config) {}

  std::string name() const override { return "tiger"; }
  int state_dim() const override { return 1; }
  int obs_dim() const override { return 1; }
  int num_actions() const override { return 3; }
  std::string action_name(int action) const override;
  double discount() const override { return config_.discount; }
  int max_steps() const override { return config_.max_steps; }

  void sample_initial_state(Rng& rng, std::span<double> s) const override;
  StepResult step(std::span<const double> s, int action, Rng& rng, std::span<double> s_next,
                  std::span<double> o) const override;
  double obs_log_density(std::span<const double> s_next, int action,
                         std::span<const double> o) const override;
  bool is_terminal(std::span<const double>) const override { return false; }
  std::string state_error(std::span<const double> s) const override;
  std::string observation_error(std::span<const double> o) const override;
  double heuristic(std::span<const double>, int, int) const override { return 0.0; }
  bool is_observation_informative(int action) const override { return action == kListen; }
  void observation_bounds(std::span<double> lo, std::span<double> hi) const override;

  // DESPOT's bounds: the best reward (escaping) every step above, the blind
  // policy "listen forever" below; both over the infinite horizon, so valid
  // for any H.
  void reward_bounds(double& r_min, double& r_max) const override {
    r_min = kTigerReward;
    r_max = kEscapeReward;
  }
  double despot_upper_bound(std::span<const double>) const override {
    return kEscapeReward / (1.0 - config_.discount);
  }
  double particle_lower_bound(std::span<const double>) const override {
    return kListenReward / (1.0 - config_.discount);
  }
  int particle_lower_bound_action() const override { return kListen; }

  // R(s, a): the reward depends on the state before the action.
  static double reward(int state, int action);

 protected:
  bool offers(Capability c) const override {
    return c != Capability::leaf_heuristic || config_.zero_leaf;
  }

 private:
  TigerConfig config_;
};

ScenarioInfo tiger_info();

}  // namespace labecop
