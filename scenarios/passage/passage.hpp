// Passage (scenarios.md §3): a holonomic robot on a lattice walks through a band
// of three obstacles whose positions are hidden; SCAN measures noisy ranges.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "labecop/registry.hpp"

namespace labecop {

// Leaf estimates of §3.5. `lane` and `lane_path_belief` read only the robot
// position (the latter adds the episode's own history at belief level);
// `fo_value` reads the hidden obstacles and is kept as a documented variant.
// `lane_rollout` is a rollout of that same blind lane policy: it reads the
// obstacles only through the simulation, as any rollout does, so unlike
// `lane` it knows that a state past a move has survived it.
enum class PassageLeaf { lane, fo_value, lane_path_belief, lane_rollout };

struct PassageConfig {
  // Free area F = [0, area_width] x [0, area_height]; outside is the border.
  double area_width = 8.0;
  double area_height = 6.0;
  double goal_y = 5.0;  // goal when the robot centre has y >= goal_y
  double robot_half_width = 0.2;
  double start_x = 4.0;
  double start_y = 0.5;
  double step_length = 1.0;
  double obstacle_half_width = 0.5;
  // Obstacle i's centre is uniform over [x_min[i], x_max[i]] x [y_min[i], y_max[i]].
  std::vector<double> obstacle_x_min{1.25, 3.00, 4.75};
  std::vector<double> obstacle_x_max{3.25, 5.00, 6.75};
  std::vector<double> obstacle_y_min{2.5, 2.5, 2.5};
  std::vector<double> obstacle_y_max{3.5, 3.5, 3.5};
  // SCAN noise std as a function of the range d: sigma0 + sigma2 * d^2.
  double noise_sigma0 = 0.02;
  double noise_sigma2 = 0.04;
  double collision_reward = -1000.0;
  double goal_reward = 1000.0;
  double step_reward = -1.0;   // FORWARD / LEFT / RIGHT (/ BACKWARD)
  double scan_reward = -51.0;  // the -50 sensor cost plus the -1 step cost
  double discount = 0.95;
  int max_steps = 50;
  PassageLeaf leaf = PassageLeaf::lane;
  bool backward_action = false;  // a 5th action BACKWARD (0, -1), off as in §6 2.1
};

class Passage final : public Model {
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
  bool is_observation_informative(int action) const override { return action == kScan; }
  bool has_heuristic() const override { return true; }
  double heuristic(std::span<const double> s, int a_prev, int depth) const override;
  std::unique_ptr<BeliefLeaf> make_belief_leaf() const override;
  void observation_bounds(std::span<double> lo, std::span<double> hi) const override;
  bool has_stochastic_transitions() const override { return false; }

  // DESPOT's bounds (solvers.md §6.3, §6.5). Upper: V_FO, the value with the
  // obstacles known; where no path reaches the goal, V_FO's -1000 is not a
  // bound (crashing later, or never, is worth more), so the bound there is the
  // best any goal-less run can earn. Lower: the prior lane policy of the robot's cell (the
  // `lane` leaf's policy); it reads the position only, which every particle
  // of a node shares, so its value on each particle's own obstacles is a
  // valid particle bound and its action a valid default policy.
  bool reward_bounds(double& r_min, double& r_max) const override;
  bool has_despot_upper_bound() const override { return true; }
  double despot_upper_bound(std::span<const double> s) const override;
  bool has_particle_lower_bound() const override { return true; }
  double particle_lower_bound(std::span<const double> s) const override;
  // The policy's first action depends on the cell; DESPOT asks for it through
  // state_policy_action, so this fixed one is only its fallback.
  int particle_lower_bound_action() const override { return kForward; }
  int state_policy_action(std::span<const double> s) const override;
  int default_policy_action(std::span<const double> states,
                            std::span<const double> weights) const override;

  const PassageConfig& config() const { return config_; }
  int num_obstacles() const { return num_obstacles_; }
  std::size_t status_index() const { return static_cast<std::size_t>(2 + 2 * num_obstacles_); }

  // ---- geometry -----------------------------------------------------------
  double noise_sigma(double distance) const {
    return config_.noise_sigma0 + config_.noise_sigma2 * distance * distance;
  }
  // Swept-box test of §3.3 for a translation (x, y) -> (x_next, y_next):
  // leaving F, or overlapping an obstacle's open interior, is a collision.
  // `obstacles` holds (X_i, Y_i) pairs.
  bool move_hits_border(double x, double y, double x_next, double y_next) const;
  bool move_hits_obstacle(double x, double y, double x_next, double y_next,
                          std::span<const double> obstacles) const;
  bool move_collides(double x, double y, double x_next, double y_next,
                     std::span<const double> obstacles) const {
    return move_hits_border(x, y, x_next, y_next) ||
           move_hits_obstacle(x, y, x_next, y_next, obstacles);
  }
  // log Z of a SCAN reading `o` taken at (x, y), dropping the constant -n/2 ln 2π.
  double scan_log_likelihood(double x, double y, std::span<const double> obstacles,
                             std::span<const double> o) const;

  // ---- lattice of robot positions -----------------------------------------
  // The robot centre stays on start + step * (i, j). Cells are the lattice
  // points reachable from the start without touching the border that are not
  // goal points; lanes are the lattice columns.
  int num_cells() const { return static_cast<int>(cells_.size()); }
  int num_lanes() const { return static_cast<int>(lane_columns_.size()); }
  int num_moves() const { return config_.backward_action ? 4 : 3; }  // move slots
  double cell_x(int cell) const;
  double cell_y(int cell) const;
  double lane_x(int lane) const;
  int cell_of(double x, double y) const;               // -1 when (x, y) is not a cell
  int cell_of_state(std::span<const double> s) const;  // throws when not a cell
  // The cell a move slot leads to, or kMoveToGoal / kMoveToBorder.
  static constexpr int kMoveToGoal = -1, kMoveToBorder = -2;
  int move_target(int cell, int slot) const {
    return move_target_[static_cast<std::size_t>(cell * num_moves() + slot)];
  }
  static int slot_of_action(int action) { return action == kBackward ? 3 : action; }

  // ---- leaf values (§3.5) -------------------------------------------------
  // The return of a path of `moves` moves ending at the goal or in a collision.
  double path_return(int moves, bool goal) const;
  // The open-loop lane policy from `cell` to lane `lane` (sideways, then
  // FORWARD), exactly averaged over the obstacle prior.
  double lane_value(int cell, int lane) const {
    return lane_value_[static_cast<std::size_t>(cell * num_lanes() + lane)];
  }
  int best_lane(int cell) const { return best_lane_[static_cast<std::size_t>(cell)]; }
  double lane_success_probability(int cell, int lane) const {
    return lane_success_[static_cast<std::size_t>(cell * num_lanes() + lane)];
  }
  // V_lane(s): the best lane value of the robot's cell; 0 when terminal.
  double prior_lane_value(std::span<const double> s) const;
  // V_FO(s): the fully observed optimal return for s's own obstacles (BFS).
  double fully_observed_value(std::span<const double> s) const;

  // The moves of the lane policy from `cell` to `lane`, as move ids
  // cell * num_moves() + slot. The last move reaches the goal unless it hits
  // the border (then it collides whatever the obstacles).
  std::span<const int> lane_path(int cell, int lane) const;
  // Move ids of every (cell, slot) whose move collides for these obstacles.
  bool move_id_collides(int move_id, std::span<const double> obstacles) const;

 private:
  struct Box {  // an axis-aligned box by centre and half-widths
    double cx, cy, hx, hy;
  };
  Box swept_box(double x, double y, double x_next, double y_next) const;
  void build_lattice();
  void build_lane_values();
  int lattice_index(double x, double y) const;

  PassageConfig config_;
  int num_obstacles_ = 0;
  std::vector<int> cell_i_, cell_j_;
  std::vector<int> cells_;  // cell -> lattice grid index
  int grid_i_min_ = 0, grid_j_min_ = 0, grid_width_ = 0, grid_height_ = 0;
  std::vector<int> grid_cell_;    // lattice grid index -> cell or -1
  std::vector<int> move_target_;  // cell * num_moves + slot -> target
  std::vector<Box> move_box_;     // the swept box of each move id
  std::vector<int> lane_columns_;
  std::vector<double> lane_value_, lane_success_, best_lane_value_;
  std::vector<int> best_lane_;  // the first lane of the best value, per cell
  std::vector<int> lane_path_offset_, lane_path_moves_;
  // Scratch of fully_observed_value (one thread uses a model at a time).
  mutable std::vector<int> bfs_distance_, bfs_queue_;
};

// §3.5 "lane_path_belief": the best lane value over the root particles, each
// re-weighted by the likelihood of the episode's own SCAN readings and by
// having survived the episode's moves.
class PassagePathBeliefLeaf final : public BeliefLeaf {
 public:
  explicit PassagePathBeliefLeaf(const Passage& model);
  void prepare(const ParticleBelief& root) override;
  double value(std::span<const double> s_last, std::span<const int> actions,
               std::span<const double> observations, int depth) override;

  std::size_t distinct_particles() const { return base_log_weight_.size(); }

 private:
  void fill_outcomes(int cell);
  bool collides(std::size_t particle, int move_id) const {
    const auto word = particle * words_ + static_cast<std::size_t>(move_id) / 64;
    return (collision_bits_[word] >> (static_cast<unsigned>(move_id) % 64)) & 1u;
  }

  const Passage& model_;
  int root_cell_ = -1;
  std::size_t words_ = 0;
  std::vector<double> obstacles_;        // distinct root obstacle configurations
  std::vector<double> base_log_weight_;  // their summed root weights
  std::vector<std::uint64_t> collision_bits_;
  std::vector<double> return_of_code_;  // code 2 * moves + goal -> return
  std::vector<std::uint16_t> outcome_;  // [cell][particle][lane] -> code
  std::vector<char> cell_ready_;
  // Scratch.
  std::vector<double> log_weight_, lane_sum_;
  std::vector<std::size_t> order_;
};

ScenarioInfo passage_info();

}  // namespace labecop
