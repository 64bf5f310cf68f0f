// Passage's configuration: the problem's geometry, noise and rewards, and the
// leaf choice; validated() rejects those that define no problem.
#pragma once

#include <string>
#include <vector>

namespace labecop {

// Leaf estimates of docs/scenarios.md §Passage.5. `lane` and `lane_path_belief` read only the robot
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
  bool backward_action =
      false;  // a 5th action BACKWARD (0, -1), off as in docs/scenarios.md §Passage.8 item 1
};

namespace passage {

// Throws ErrorCode::config, the message prefixed with "passage: ".
[[noreturn]] void config_error(const std::string& what);

// Throws ErrorCode::config when the configuration does not define a problem;
// returns it unchanged otherwise.
const PassageConfig& validated(const PassageConfig& config);

}  // namespace passage

}  // namespace labecop
