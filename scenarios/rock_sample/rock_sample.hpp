// RockSample(n, k) as in the DESPOT C++ examples (docs/scenarios.md §RockSample): a move
// into the north, south or west edge costs -100 and leaves the robot in place,
// EAST off the map earns +10 and ends the episode.
#pragma once

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "labecop/registry.hpp"
#include "rock_sample/preferred_actions.hpp"

namespace labecop {

struct RockSampleConfig {
  int size = 7;  // the grid is size x size
  int rocks = 8;
  double half_efficiency_distance = 20.0;
  double discount = 0.95;
  int max_steps = 90;
  // Sizes without a published layout place the rocks at random with this seed.
  std::uint64_t layout_seed = 1;
  enum class Leaf { rollout, legal_rollout, east };
  // rollout: uniformly random actions; legal_rollout: random among the moves
  // that stay on the grid or exit east, and SAMPLE on a rock cell (no CHECK,
  // which changes nothing a rollout can use); east: 10·γ^(size-1-x).
  Leaf leaf = Leaf::rollout;
};

// State: (x, y, rock mask, terminal). Bit i of the mask is 1 when rock i is
// good. Observations are one number: BAD = 0, GOOD = 1, NONE = 2.
class RockSample final : public Model,
                         public LeafHeuristic,
                         public RolloutPolicy,
                         public ObservationBounds,
                         public DeterministicTransitions,
                         public RewardBounds,
                         public DespotUpperBound,
                         public ParticleLowerBound,
                         public DefaultPolicy,
                         public PreferredActions {
 public:
  static constexpr int kNorth = 0, kEast = 1, kSouth = 2, kWest = 3, kSample = 4, kFirstCheck = 5;
  static constexpr double kBad = 0.0, kGood = 1.0, kNone = 2.0;

  explicit RockSample(const RockSampleConfig& config = {});

  std::string name() const override { return "rock_sample"; }
  int state_dim() const override { return 4; }
  int obs_dim() const override { return 1; }
  int num_actions() const override { return kFirstCheck + config_.rocks; }
  std::string action_name(int action) const override;
  double discount() const override { return config_.discount; }
  int max_steps() const override { return config_.max_steps; }

  void sample_initial_state(Rng& rng, std::span<double> s) const override;
  StepResult step(std::span<const double> s, int action, Rng& rng, std::span<double> s_next,
                  std::span<double> o) const override;
  double obs_log_density(std::span<const double> s_next, int action,
                         std::span<const double> o) const override;
  bool is_terminal(std::span<const double> s) const override { return s[3] != 0.0; }
  std::string state_error(std::span<const double> s) const override;
  std::string observation_error(std::span<const double> o) const override;
  bool is_observation_informative(int action) const override { return action >= kFirstCheck; }
  int rollout_action(std::span<const double> s, Rng& rng) const override;
  double heuristic(std::span<const double> s, int a_prev, int depth) const override;
  void observation_bounds(std::span<double> lo, std::span<double> hi) const override;

  void reward_bounds(double& r_min, double& r_max) const override;
  // The MDP value (rock states known), the DESPOT code's default upper bound.
  double despot_upper_bound(std::span<const double> s) const override;
  // Going EAST until the exit, the DESPOT code's default lower bound. It is
  // evaluated in closed form, as RockSampleEastScenarioLowerBound does, so
  // there is no default-policy rollout (default_policy_action gives -1).
  double particle_lower_bound(std::span<const double> s) const override;
  int particle_lower_bound_action() const override { return kEast; }
  int default_policy_action(std::span<const double>, std::span<const double>) const override {
    return -1;
  }
  // Silver & Veness's preferred actions (preferred_actions.hpp), for POMCP's
  // `preferred_actions` option.
  const HistoryPolicy* history_policy() const override { return preferred_.get(); }

  int size() const { return config_.size; }
  int rocks() const { return config_.rocks; }
  std::pair<int, int> rock_position(int rock) const {
    return rock_pos_[static_cast<std::size_t>(rock)];
  }
  std::pair<int, int> start() const { return start_; }
  int rock_at(int x, int y) const;  // -1 when no rock is there
  // Probability that CHECK rock reads the true status at robot cell (x, y).
  double efficiency(int x, int y, int rock) const;
  // 10·γ^(size-1-x): the value of going EAST from column x.
  double east_value(int x) const;
  double mdp_value(int x, int y, std::uint64_t mask) const;

 protected:
  bool offers(Capability c) const override {
    return c != Capability::leaf_heuristic || config_.leaf == RockSampleConfig::Leaf::east;
  }

 private:
  RockSampleConfig config_;
  std::pair<int, int> start_;
  std::vector<std::pair<int, int>> rock_pos_;
  std::vector<int> grid_;           // rock index per cell (y * size + x), -1 if none
  std::vector<double> efficiency_;  // per (cell, rock): the sensor is hot in planning loops
  std::vector<double> east_value_;  // per column
  std::shared_ptr<const std::vector<double>> mdp_value_;         // shared by copies
  std::shared_ptr<const RockSamplePreferredActions> preferred_;  // shared by copies
};

ScenarioInfo rock_sample_info();

}  // namespace labecop
