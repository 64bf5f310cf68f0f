#include "passage/passage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "labecop/error.hpp"
#include "labecop/params.hpp"

namespace labecop {

namespace {

constexpr double kHalfLog2Pi = 0.91893853320467274178;
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
// The range robot centre -> obstacle centre. Coordinates are a few metres, so
// the plain formula cannot overflow and is several times faster than hypot.
inline double range(double x, double y, double ox, double oy) {
  const double dx = x - ox, dy = y - oy;
  return std::sqrt(dx * dx + dy * dy);
}

}  // namespace

Passage::Passage(const PassageConfig& config)
    : config_(passage::validated(config)),
      num_obstacles_(static_cast<int>(config.obstacle_x_min.size())),
      lattice_(config_),
      lane_values_(lattice_, config_) {}

std::string Passage::action_name(int action) const {
  static const char* names[] = {"FORWARD", "LEFT", "RIGHT", "SCAN", "BACKWARD"};
  if (action < 0 || action >= num_actions())
    throw Error(ErrorCode::invalid, "passage: bad action index " + std::to_string(action));
  return names[action];
}

// ---- sensor --------------------------------------------------------------

double Passage::scan_log_likelihood(double x, double y, std::span<const double> obstacles,
                                    std::span<const double> o) const {
  // One log for the product of the σ (the hot loop of the belief leaf); it is
  // folded into log_sum before it could leave the range of a double.
  double quadratic = 0.0, sd_product = 1.0, log_sum = 0.0;
  for (int i = 0; i < num_obstacles_; ++i) {
    const auto k = static_cast<std::size_t>(2 * i);
    const double d = range(x, y, obstacles[k], obstacles[k + 1]);
    const double sd = noise_sigma(d);
    const double z = (o[static_cast<std::size_t>(i)] - d) / sd;
    quadratic += z * z;
    sd_product *= sd;
    if (sd_product > 1e150 || sd_product < 1e-150) {
      log_sum += std::log(sd_product);
      sd_product = 1.0;
    }
  }
  return -0.5 * quadratic - log_sum - std::log(sd_product);
}

// ---- model -----------------------------------------------------------------

void Passage::sample_initial_state(Rng& rng, std::span<double> s) const {
  s[0] = config_.start_x;
  s[1] = config_.start_y;
  for (int i = 0; i < num_obstacles_; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const auto k = static_cast<std::size_t>(2 + 2 * i);
    s[k] = config_.obstacle_x_min[u] +
           (config_.obstacle_x_max[u] - config_.obstacle_x_min[u]) * rng.uniform();
    s[k + 1] = config_.obstacle_y_min[u] +
               (config_.obstacle_y_max[u] - config_.obstacle_y_min[u]) * rng.uniform();
  }
  s[status_index()] = kAlive;
}

StepResult Passage::step(std::span<const double> s, int action, Rng& rng, std::span<double> s_next,
                         std::span<double> o) const {
  if (action < 0 || action >= num_actions())
    throw Error(ErrorCode::invalid, "passage: bad action index " + std::to_string(action));
  std::copy(s.begin(), s.end(), s_next.begin());
  const auto obstacles = obstacles_of(s);
  if (is_terminal(s)) {  // absorbing; no solver should step from here
    std::fill(o.begin(), o.end(), kNullObservation);
    return {0.0, true};
  }
  if (action == kScan) {
    for (int i = 0; i < num_obstacles_; ++i) {
      const auto k = static_cast<std::size_t>(2 * i);
      const double d = range(s[0], s[1], obstacles[k], obstacles[k + 1]);
      o[static_cast<std::size_t>(i)] = d + noise_sigma(d) * rng.normal();
    }
    return {config_.scan_reward, false};
  }
  std::fill(o.begin(), o.end(), kNullObservation);
  const passage::MoveDelta delta = passage::kSlotDelta[slot_of_action(action)];
  const double x_next = s[0] + delta.di * config_.step_length;
  const double y_next = s[1] + delta.dj * config_.step_length;
  s_next[0] = x_next;
  s_next[1] = y_next;
  if (move_collides(s[0], s[1], x_next, y_next, obstacles)) {
    s_next[status_index()] = kCollided;
    return {config_.collision_reward, true};
  }
  if (y_next >= config_.goal_y) {
    s_next[status_index()] = kGoal;
    return {config_.goal_reward, true};
  }
  return {config_.step_reward, false};
}

double Passage::obs_log_density(std::span<const double> s_next, int action,
                                std::span<const double> o) const {
  if (action != kScan) {
    // Z(s', a, NONE) = 1 and 0 for any other observation.
    for (double x : o)
      if (x != kNullObservation) return kNegInf;
    return 0.0;
  }
  return scan_log_likelihood(s_next[0], s_next[1], obstacles_of(s_next), o) -
         num_obstacles_ * kHalfLog2Pi;
}

void Passage::obs_log_density_batch(std::span<const double> states, int action,
                                    std::span<const double> o, std::span<double> out) const {
  const auto dim = static_cast<std::size_t>(state_dim());
  if (out.empty()) return;
  if (action != kScan) {
    std::fill(out.begin(), out.end(), obs_log_density(states.first(dim), action, o));
    return;
  }
  const double constant = num_obstacles_ * kHalfLog2Pi;
  const auto span = static_cast<std::size_t>(2 * num_obstacles_);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double* s = states.data() + i * dim;
    out[i] = scan_log_likelihood(s[0], s[1], {s + 2, span}, o) - constant;
  }
}

bool Passage::predict_gaussian_observation(std::span<const double> s_next, int action,
                                           std::span<double> mean, std::span<double> std) const {
  if (action != kScan) return false;
  for (int i = 0; i < num_obstacles_; ++i) {
    const auto k = static_cast<std::size_t>(2 + 2 * i);
    const double d = range(s_next[0], s_next[1], s_next[k], s_next[k + 1]);
    mean[static_cast<std::size_t>(i)] = d;
    std[static_cast<std::size_t>(i)] = noise_sigma(d);
  }
  return true;
}

std::string Passage::state_error(std::span<const double> s) const {
  const std::size_t k = status_index();
  if (std::string e = integer_error(k, s[k], 0, 2, "a status (0 alive, 1 collided, 2 goal)");
      !e.empty())
    return e;
  // A move that ends the run (into a wall or past the goal row) may leave the lattice.
  if (s[k] == kAlive && cell_of(s[0], s[1]) < 0)
    return "[0..1] = (" + std::to_string(s[0]) + ", " + std::to_string(s[1]) +
           ") is not a cell of the lattice, and the robot is alive";
  return {};
}

void Passage::observation_bounds(std::span<double> lo, std::span<double> hi) const {
  // Ranges from any robot centre in F to any centre in an obstacle's region;
  // noisy readings can fall outside, the bounds only scale distances.
  const double r = config_.robot_half_width;
  const double rx[2] = {r, config_.area_width - r}, ry[2] = {r, config_.area_height - r};
  for (int i = 0; i < num_obstacles_; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const double ox[2] = {config_.obstacle_x_min[u], config_.obstacle_x_max[u]};
    const double oy[2] = {config_.obstacle_y_min[u], config_.obstacle_y_max[u]};
    double far = 0.0;
    for (double ax : rx)
      for (double ay : ry)
        for (double bx : ox)
          for (double by : oy) far = std::max(far, std::hypot(ax - bx, ay - by));
    lo[u] = 0.0;
    hi[u] = far;
  }
}

double Passage::heuristic(std::span<const double> s, int, int) const {
  switch (config_.leaf) {
    case PassageLeaf::fo_value:
      return fully_observed_value(s);
    case PassageLeaf::lane_rollout:
      return particle_lower_bound(s);
    default:
      return prior_lane_value(s);
  }
}

std::unique_ptr<BeliefLeaf> Passage::make_belief_leaf() const {
  if (config_.leaf != PassageLeaf::lane_path_belief) return nullptr;
  return std::make_unique<PassagePathBeliefLeaf>(*this);
}

int Passage::cell_of_state(std::span<const double> s) const {
  const int cell = cell_of(s[0], s[1]);
  if (cell < 0)
    throw Error(ErrorCode::invalid, "passage: the robot position is not a lattice cell");
  return cell;
}

// ---- leaf values and DESPOT bounds -----------------------------------------

void Passage::reward_bounds(double& r_min, double& r_max) const {
  const double rewards[] = {config_.collision_reward, config_.goal_reward, config_.step_reward,
                            config_.scan_reward};
  r_min = *std::min_element(std::begin(rewards), std::end(rewards));
  r_max = *std::max_element(std::begin(rewards), std::end(rewards));
}

double Passage::despot_upper_bound(std::span<const double> s) const {
  if (is_terminal(s)) return 0.0;
  const double value = fully_observed_value(s);
  if (value > config_.collision_reward) return value;
  // No goal path: every step earns at most `per_step` until a collision ends
  // the run (or nothing does), a mix of per_step/(1-γ) and the collision.
  const double per_step = std::max(config_.step_reward, config_.scan_reward);
  return std::max(per_step / (1.0 - config_.discount), config_.collision_reward);
}

double Passage::particle_lower_bound(std::span<const double> s) const {
  if (is_terminal(s)) return 0.0;
  const int cell = cell_of_state(s);
  const std::span<const double> obstacles = obstacles_of(s);
  const std::span<const int> path = lane_path(cell, best_lane(cell));
  for (std::size_t t = 0; t < path.size(); ++t)
    if (move_id_collides(path[t], obstacles)) return path_return(static_cast<int>(t + 1), false);
  // A path that does not collide ends at the goal (one ending on the border collides).
  return path_return(static_cast<int>(path.size()), true);
}

int Passage::state_policy_action(std::span<const double> s) const {
  if (is_terminal(s)) return kForward;
  const int cell = cell_of_state(s);
  // Lane paths are sideways moves and FORWARD only, whose slots are their actions.
  return lane_path(cell, best_lane(cell)).front() % num_moves();
}

int Passage::default_policy_action(std::span<const double> states,
                                   std::span<const double> weights) const {
  // Every live particle shares the robot position, so the lane policy's
  // action of the first is the whole set's (no tally over all of them).
  return weights.empty() ? -1
                         : state_policy_action(states.first(static_cast<std::size_t>(state_dim())));
}

double Passage::prior_lane_value(std::span<const double> s) const {
  if (is_terminal(s)) return 0.0;
  return lane_values_.best_value(cell_of_state(s));
}

double Passage::fully_observed_value(std::span<const double> s) const {
  if (is_terminal(s)) return 0.0;
  // With a constant step reward the shortest path to the goal is the best path.
  const int moves =
      lattice_.moves_to_goal(cell_of_state(s), obstacles_of(s), bfs_distance_, bfs_queue_);
  if (moves < 0) return config_.collision_reward;  // no collision-free path to the goal
  return path_return(moves, true);
}

// ---- registration ----------------------------------------------------------

namespace {

class PassageFactory final : public ModelFactory {
 public:
  explicit PassageFactory(PassageConfig config) : config_(std::move(config)) {}
  std::unique_ptr<Model> create() const override { return std::make_unique<Passage>(config_); }

 private:
  PassageConfig config_;
};

const ParamBinder<PassageConfig>& passage_params() {
  using C = PassageConfig;
  static const ParamBinder<C> binder =
      ParamBinder<C>()
          .real(&C::area_width, "area_width", "free area F = [0, area_width] x [0, area_height]",
                1e-9)
          .real(&C::area_height, "area_height", "height of the free area", 1e-9)
          .real(&C::goal_y, "goal_y", "the goal is reached when the robot centre has y >= goal_y")
          .real(&C::robot_half_width, "robot_half_width", "half side of the square robot", 0.0)
          .real(&C::start_x, "start_x", "start position x (known)")
          .real(&C::start_y, "start_y", "start position y (known)")
          .real(&C::step_length, "step_length", "length of a FORWARD/LEFT/RIGHT move", 1e-9)
          .real(&C::obstacle_half_width, "obstacle_half_width", "half side of a square obstacle",
                0.0)
          .real_list(&C::obstacle_x_min, "obstacle_x_min",
                     "per obstacle: lowest centre x (the prior is uniform)")
          .real_list(&C::obstacle_x_max, "obstacle_x_max", "per obstacle: highest centre x")
          .real_list(&C::obstacle_y_min, "obstacle_y_min", "per obstacle: lowest centre y")
          .real_list(&C::obstacle_y_max, "obstacle_y_max", "per obstacle: highest centre y")
          .real(&C::noise_sigma0, "noise_sigma0",
                "SCAN noise std at range d is noise_sigma0 + noise_sigma2 * d^2", 1e-12)
          .real(&C::noise_sigma2, "noise_sigma2", "quadratic coefficient of the SCAN noise std",
                0.0)
          .real(&C::collision_reward, "collision_reward", "reward of a collision (terminal)")
          .real(&C::goal_reward, "goal_reward", "reward of reaching the goal (terminal)")
          .real(&C::step_reward, "step_reward", "reward of any other move")
          .real(&C::scan_reward, "scan_reward", "reward of SCAN (sensor cost plus step cost)")
          .real(&C::discount, "discount", "discount factor", 1e-9, 1.0)
          .integer(&C::max_steps, "max_steps", "steps per run", 1)
          .choice(&C::leaf, "leaf",
                  {{"lane", PassageLeaf::lane},
                   {"fo_value", PassageLeaf::fo_value},
                   {"lane_path_belief", PassageLeaf::lane_path_belief},
                   {"lane_rollout", PassageLeaf::lane_rollout}},
                  "leaf estimate: the open-loop lane value under the prior (reads only the "
                  "robot position); fo_value: the fully observed value (reads the hidden "
                  "obstacles); lane_path_belief: the lane value over the root particles "
                  "re-weighted by the episode's own history (belief-level leaf; the per-state "
                  "heuristic stays the lane value); lane_rollout: a rollout of the lane policy "
                  "the prior picks for the robot's cell, on the state's own obstacles")
          .boolean(&C::backward_action, "backward_action",
                   "add a 5th action BACKWARD (0, -1); the paper lists 4");
  return binder;
}

}  // namespace

ScenarioInfo passage_info() {
  ScenarioInfo info;
  info.name = "passage";
  info.doc =
      "Hoerger & Kurniawati's Passage (docs/scenarios.md §Passage; docs/passage.md): a robot "
      "passes three obstacles with "
      "uncertain positions; FORWARD/LEFT/RIGHT/SCAN, SCAN returns noisy ranges";
  info.params = passage_params().table();
  info.make_factory = [](const Params& p) -> std::shared_ptr<const ModelFactory> {
    PassageConfig c = passage_params().options(p);
    Passage check(c);  // reject bad combinations at configuration time
    return std::make_shared<PassageFactory>(std::move(c));
  };
  return info;
}

}  // namespace labecop
