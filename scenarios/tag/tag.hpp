// Tag as in the DESPOT C++ examples (docs/scenarios.md §Tag): 29 free cells, the
// opponent steps away from the robot's position before the robot moves, the
// robot sees its own cell, or "same cell" when it stands on the opponent.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "labecop/registry.hpp"
#include "tag/preferred_actions.hpp"

namespace labecop {

struct TagConfig {
  double discount = 0.95;
  int max_steps = 90;
};

// State: (robot cell, opponent cell, terminal). Observation: one number, the
// robot's cell index, or num_cells() when robot and opponent share a cell.
class Tag final : public Model,
                  public ObservationBounds,
                  public RewardBounds,
                  public DespotUpperBound,
                  public ParticleLowerBound,
                  public DefaultPolicy,
                  public StatePolicy,
                  public PreferredActions {
 public:
  static constexpr int kNorth = 0, kEast = 1, kSouth = 2, kWest = 3, kTag = 4;

  explicit Tag(const TagConfig& config = {});

  std::string name() const override { return "tag"; }
  int state_dim() const override { return 3; }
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
  bool is_terminal(std::span<const double> s) const override { return s[2] != 0.0; }
  std::string state_error(std::span<const double> s) const override;
  std::string observation_error(std::span<const double> o) const override;
  void observation_bounds(std::span<double> lo, std::span<double> hi) const override;

  void reward_bounds(double& r_min, double& r_max) const override;
  // SP: the value of reaching the opponent along the shortest path and
  // tagging at once, as if it stood still (DESPOT's default upper bound).
  double despot_upper_bound(std::span<const double> s) const override;
  // TRIVIAL: moving forever, -1 / (1 - γ) (DESPOT's default particle bound).
  double particle_lower_bound(std::span<const double> s) const override;
  int particle_lower_bound_action() const override { return kNorth; }
  // MODE-MDP: the MDP action of the most likely state of the set.
  int default_policy_action(std::span<const double> states,
                            std::span<const double> weights) const override;
  int state_policy_action(std::span<const double> s) const override;
  // TAG only on "same cell", otherwise moves off the cell (preferred_actions.hpp),
  // for POMCP's `preferred_actions` option.
  const HistoryPolicy* history_policy() const override { return preferred_.get(); }

  int num_cells() const { return static_cast<int>(cells_.size()); }
  std::pair<int, int> cell(int index) const { return cells_[static_cast<std::size_t>(index)]; }
  int cell_index(int x, int y) const;  // -1 off the floor
  int distance(int a, int b) const;    // shortest path on the floor
  int next_robot_cell(int rob, int action) const;
  // The opponent's next-cell distribution, sorted by cell index (the order the
  // DESPOT code walks its std::map when it inverts a uniform number).
  struct Move {
    int cell;
    double p;
  };
  std::span<const Move> opponent_moves(int rob, int opp) const;
  double observation_of(int rob, int opp) const;
  double mdp_value(int rob, int opp) const;
  int mdp_action(int rob, int opp) const;

 private:
  struct Tables {
    // The moves of state rob * n + opp are moves[move_begin[i] .. move_begin[i + 1]):
    // one flat table, as the planners step this in their inner loops.
    std::vector<Move> moves;
    std::vector<std::uint32_t> move_begin;
    std::vector<double> upper_bound;  // despot_upper_bound per shortest distance
    std::vector<int> dist;            // per a * n + b
    std::vector<double> value;        // MDP V per state
    std::vector<int> action;          // MDP policy per state
  };

  TagConfig config_;
  std::vector<std::pair<int, int>> cells_;
  std::vector<int> index_of_;  // y * width + x -> cell or -1
  std::shared_ptr<const Tables> tables_;
  std::shared_ptr<const TagPreferredActions> preferred_;  // shared by copies
  mutable std::vector<double> mode_scratch_;              // per-state weights for the mode
};

ScenarioInfo tag_info();

}  // namespace labecop
