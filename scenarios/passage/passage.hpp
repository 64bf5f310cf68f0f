// Passage (docs/scenarios.md §Passage; docs/passage.md): a holonomic robot on a lattice walks
// through a band of three obstacles whose positions are hidden; SCAN measures noisy ranges.
//
// The model; its parts are config.hpp (the parameters), lattice.hpp (cells,
// moves and their collision tests), lane_values.hpp (the lane policy's values)
// and belief_leaf.hpp (the belief-level leaf).
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "labecop/registry.hpp"
#include "passage/belief_leaf.hpp"
#include "passage/config.hpp"
#include "passage/lane_values.hpp"
#include "passage/lattice.hpp"

namespace labecop {

class Passage final : public Model,
                      public GaussianObservation,
                      public LeafHeuristic,
                      public BeliefLeafFactory,
                      public ObservationBounds,
                      public DeterministicTransitions,
                      public RewardBounds,
                      public DespotUpperBound,
                      public ParticleLowerBound,
                      public DefaultPolicy,
                      public StatePolicy,
                      public BeliefRejuvenation {
 public:
  static constexpr int kForward = 0, kLeft = 1, kRight = 2, kScan = 3, kBackward = 4;
  static constexpr double kAlive = 0.0, kCollided = 1.0, kGoal = 2.0;
  static constexpr double kNullObservation = 0.0;  // every component, for non-SCAN actions

  explicit Passage(const PassageConfig& config = {});

  std::string name() const override { return "passage"; }
  int state_dim() const override { return 3 + 2 * num_obstacles_; }
  int obs_dim() const override { return num_obstacles_; }
  int num_actions() const override { return config_.backward_action ? 5 : 4; }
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
  bool is_terminal(std::span<const double> s) const override { return s[status_index()] != kAlive; }
  // The status is alive, collided or goal, and an alive robot stands on a lattice cell.
  std::string state_error(std::span<const double> s) const override;
  bool is_observation_informative(int action) const override { return action == kScan; }
  double heuristic(std::span<const double> s, int a_prev, int depth) const override;
  std::unique_ptr<BeliefLeaf> make_belief_leaf() const override;
  void observation_bounds(std::span<double> lo, std::span<double> hi) const override;

  // DESPOT's bounds (docs/solvers.md §DESPOT.3, §DESPOT.4). Upper: V_FO, the value with the
  // obstacles known; where no path reaches the goal, V_FO's -1000 is not a
  // bound (crashing later, or never, is worth more), so the bound there is the
  // best any goal-less run can earn. Lower: the prior lane policy of the robot's cell (the
  // `lane` leaf's policy); it reads the position only, which every particle
  // of a node shares, so its value on each particle's own obstacles is a
  // valid particle bound and its action a valid default policy.
  void reward_bounds(double& r_min, double& r_max) const override;
  double despot_upper_bound(std::span<const double> s) const override;
  double particle_lower_bound(std::span<const double> s) const override;
  // The policy's first action depends on the cell; DESPOT asks for it through
  // state_policy_action, so this fixed one is only its fallback.
  int particle_lower_bound_action() const override { return kForward; }
  int state_policy_action(std::span<const double> s) const override;
  int default_policy_action(std::span<const double> states,
                            std::span<const double> weights) const override;

  // Resample-move of the obstacle centres (rejuvenation.cpp): `moves` MH
  // steps per obstacle of every live particle, invariant for the exact
  // posterior given the run's history from the known start.
  void rejuvenate(ParticleBelief& belief, std::span<const int> actions,
                  std::span<const double> observations, int moves, Rng& rng) const override;
  // The factor of that posterior for obstacle i at (ox, oy), in logs up to a
  // constant (-inf outside its support), after replay_history.
  struct RejuvenationScratch {
    std::vector<double> scan_x, scan_y, scan_obs;  // robot position and readings per SCAN
    std::vector<passage::Box> moves;               // swept boxes of the survived moves
  };
  void replay_history(std::span<const int> actions, std::span<const double> observations,
                      RejuvenationScratch& history) const;
  double obstacle_log_target(int i, double ox, double oy, const RejuvenationScratch& history) const;

  const PassageConfig& config() const { return config_; }
  int num_obstacles() const { return num_obstacles_; }
  std::size_t status_index() const { return static_cast<std::size_t>(2 + 2 * num_obstacles_); }

  // ---- geometry -----------------------------------------------------------
  double noise_sigma(double distance) const {
    return config_.noise_sigma0 + config_.noise_sigma2 * distance * distance;
  }
  // Swept-box test of docs/scenarios.md §Passage.3 for a translation (x, y) -> (x_next, y_next):
  // leaving F, or overlapping an obstacle's open interior, is a collision.
  // `obstacles` holds (X_i, Y_i) pairs.
  bool move_hits_border(double x, double y, double x_next, double y_next) const {
    return passage::move_hits_border(config_, x, y, x_next, y_next);
  }
  bool move_hits_obstacle(double x, double y, double x_next, double y_next,
                          std::span<const double> obstacles) const {
    return passage::box_hits_obstacles(
        passage::swept_box(config_.robot_half_width, x, y, x_next, y_next),
        config_.obstacle_half_width, obstacles, num_obstacles_);
  }
  bool move_collides(double x, double y, double x_next, double y_next,
                     std::span<const double> obstacles) const {
    return move_hits_border(x, y, x_next, y_next) ||
           move_hits_obstacle(x, y, x_next, y_next, obstacles);
  }
  // log Z of a SCAN reading `o` taken at (x, y), dropping the constant -n/2 ln 2π.
  double scan_log_likelihood(double x, double y, std::span<const double> obstacles,
                             std::span<const double> o) const;

  // ---- lattice of robot positions (lattice.hpp) ---------------------------
  const passage::Lattice& lattice() const { return lattice_; }
  int num_cells() const { return lattice_.num_cells(); }
  int num_lanes() const { return lattice_.num_lanes(); }
  int num_moves() const { return lattice_.num_moves(); }  // move slots
  double cell_x(int cell) const { return lattice_.cell_x(cell); }
  double cell_y(int cell) const { return lattice_.cell_y(cell); }
  double lane_x(int lane) const { return lattice_.lane_x(lane); }
  int cell_of(double x, double y) const { return lattice_.cell_of(x, y); }  // -1: not a cell
  int cell_of_state(std::span<const double> s) const;  // throws when not a cell
  // The cell a move slot leads to, or kMoveToGoal / kMoveToBorder.
  static constexpr int kMoveToGoal = passage::Lattice::kMoveToGoal;
  static constexpr int kMoveToBorder = passage::Lattice::kMoveToBorder;
  int move_target(int cell, int slot) const { return lattice_.move_target(cell, slot); }
  static int slot_of_action(int action) {
    return action == kBackward ? passage::kSlotBackward : action;
  }
  // Whether the move id cell * num_moves() + slot collides for these obstacles.
  bool move_id_collides(int move_id, std::span<const double> obstacles) const {
    return lattice_.move_id_collides(move_id, obstacles);
  }

  // ---- leaf values (lane_values.hpp) ------------------------------------
  double path_return(int moves, bool goal) const {
    return passage::path_return(config_, moves, goal);
  }
  // The open-loop lane policy from `cell` to lane `lane` (sideways, then
  // FORWARD), exactly averaged over the obstacle prior.
  double lane_value(int cell, int lane) const { return lane_values_.value(cell, lane); }
  int best_lane(int cell) const { return lane_values_.best_lane(cell); }
  double lane_success_probability(int cell, int lane) const {
    return lane_values_.success_probability(cell, lane);
  }
  // The moves of that lane policy, as move ids.
  std::span<const int> lane_path(int cell, int lane) const { return lane_values_.path(cell, lane); }
  // V_lane(s): the best lane value of the robot's cell; 0 when terminal.
  double prior_lane_value(std::span<const double> s) const;
  // V_FO(s): the fully observed optimal return for s's own obstacles (BFS).
  double fully_observed_value(std::span<const double> s) const;

 protected:
  bool offers(Capability c) const override {
    return c != Capability::belief_leaf || config_.leaf == PassageLeaf::lane_path_belief;
  }

 private:
  std::span<const double> obstacles_of(std::span<const double> s) const {
    return s.subspan(2, static_cast<std::size_t>(2 * num_obstacles_));
  }

  PassageConfig config_;
  int num_obstacles_ = 0;
  passage::Lattice lattice_;
  passage::LaneValues lane_values_;
  // Scratch of fully_observed_value (one thread uses a model at a time).
  mutable std::vector<int> bfs_distance_, bfs_queue_;
  mutable RejuvenationScratch rejuvenation_scratch_;  // of rejuvenate, buffers only grow
};

ScenarioInfo passage_info();

}  // namespace labecop
