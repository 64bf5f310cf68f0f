#include "passage/config.hpp"

#include "labecop/error.hpp"

namespace labecop::passage {

void config_error(const std::string& what) { throw Error(ErrorCode::config, "passage: " + what); }

const PassageConfig& validated(const PassageConfig& config) {
  const auto n = config.obstacle_x_min.size();
  if (n == 0) config_error("there must be at least one obstacle");
  if (config.obstacle_x_max.size() != n || config.obstacle_y_min.size() != n ||
      config.obstacle_y_max.size() != n)
    config_error(
        "obstacle_x_min, obstacle_x_max, obstacle_y_min and obstacle_y_max must have "
        "the same length");
  for (std::size_t i = 0; i < n; ++i)
    if (!(config.obstacle_x_min[i] < config.obstacle_x_max[i]) ||
        !(config.obstacle_y_min[i] < config.obstacle_y_max[i]))
      config_error("obstacle " + std::to_string(i + 1) +
                   ": each region must have min < max (the prior is uniform over it)");
  if (!(config.area_width > 0.0) || !(config.area_height > 0.0))
    config_error("the free area must have positive width and height");
  if (!(config.step_length > 0.0)) config_error("step_length must be positive");
  if (config.robot_half_width < 0.0 || config.obstacle_half_width < 0.0)
    config_error("half-widths must not be negative");
  if (!(config.noise_sigma0 > 0.0) || config.noise_sigma2 < 0.0)
    config_error("noise needs noise_sigma0 > 0 and noise_sigma2 >= 0");
  if (!(config.discount > 0.0 && config.discount <= 1.0))
    config_error("discount must lie in (0, 1]");
  if (config.max_steps < 1) config_error("max_steps must be at least 1");
  const double r = config.robot_half_width;
  if (config.start_x - r < 0.0 || config.start_x + r > config.area_width ||
      config.start_y - r < 0.0 || config.start_y + r > config.area_height)
    config_error("the robot must start inside the free area");
  if (config.start_y >= config.goal_y) config_error("the robot must not start in the goal area");
  return config;
}

}  // namespace labecop::passage
