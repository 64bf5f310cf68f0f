#include "passage/passage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <utility>

#include "labecop/belief.hpp"
#include "labecop/error.hpp"

namespace labecop {

namespace {

constexpr double kHalfLog2Pi = 0.91893853320467274178;
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
// Beyond this the lattice tables (cells x lanes x particles) stop being cheap.
constexpr std::size_t kMaxCells = 20000;

struct MoveDelta {
  int di, dj;
};
// Indexed by move slot: FORWARD, LEFT, RIGHT, BACKWARD.
constexpr MoveDelta kSlotDelta[4] = {{0, 1}, {-1, 0}, {1, 0}, {0, -1}};

// The range robot centre -> obstacle centre. Coordinates are a few metres, so
// the plain formula cannot overflow and is several times faster than hypot.
inline double range(double x, double y, double ox, double oy) {
  const double dx = x - ox, dy = y - oy;
  return std::sqrt(dx * dx + dy * dy);
}

[[noreturn]] void config_error(const std::string& what) {
  throw Error(ErrorCode::config, "passage: " + what);
}

}  // namespace

Passage::Passage(const PassageConfig& config) : config_(config) {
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
  num_obstacles_ = static_cast<int>(n);
  build_lattice();
  build_lane_values();
}

std::string Passage::action_name(int action) const {
  static const char* names[] = {"FORWARD", "LEFT", "RIGHT", "SCAN", "BACKWARD"};
  if (action < 0 || action >= num_actions())
    throw Error(ErrorCode::invalid, "passage: bad action index " + std::to_string(action));
  return names[action];
}

// ---- geometry --------------------------------------------------------------

Passage::Box Passage::swept_box(double x, double y, double x_next, double y_next) const {
  const double r = config_.robot_half_width;
  return {0.5 * (x + x_next), 0.5 * (y + y_next), 0.5 * std::abs(x_next - x) + r,
          0.5 * std::abs(y_next - y) + r};
}

bool Passage::move_hits_border(double x, double y, double x_next, double y_next) const {
  const double r = config_.robot_half_width;
  return std::min(x, x_next) - r < 0.0 || std::max(x, x_next) + r > config_.area_width ||
         std::min(y, y_next) - r < 0.0 || std::max(y, y_next) + r > config_.area_height;
}

bool Passage::move_hits_obstacle(double x, double y, double x_next, double y_next,
                                 std::span<const double> obstacles) const {
  const Box b = swept_box(x, y, x_next, y_next);
  const double h = config_.obstacle_half_width;
  for (int i = 0; i < num_obstacles_; ++i) {
    const auto k = static_cast<std::size_t>(2 * i);
    // Strict inequalities: touching an obstacle is not a collision.
    if (std::abs(b.cx - obstacles[k]) < b.hx + h && std::abs(b.cy - obstacles[k + 1]) < b.hy + h)
      return true;
  }
  return false;
}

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
  const auto obstacles = s.subspan(2, static_cast<std::size_t>(2 * num_obstacles_));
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
  const MoveDelta delta = kSlotDelta[slot_of_action(action)];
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
  return scan_log_likelihood(s_next[0], s_next[1],
                             s_next.subspan(2, static_cast<std::size_t>(2 * num_obstacles_)), o) -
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

// ---- lattice ---------------------------------------------------------------

double Passage::cell_x(int cell) const {
  return config_.start_x + cell_i_[static_cast<std::size_t>(cell)] * config_.step_length;
}
double Passage::cell_y(int cell) const {
  return config_.start_y + cell_j_[static_cast<std::size_t>(cell)] * config_.step_length;
}
double Passage::lane_x(int lane) const {
  return config_.start_x + lane_columns_[static_cast<std::size_t>(lane)] * config_.step_length;
}

int Passage::cell_of_state(std::span<const double> s) const {
  const int cell = cell_of(s[0], s[1]);
  if (cell < 0)
    throw Error(ErrorCode::invalid, "passage: the robot position is not a lattice cell");
  return cell;
}

int Passage::cell_of(double x, double y) const {
  const double fi = (x - config_.start_x) / config_.step_length;
  const double fj = (y - config_.start_y) / config_.step_length;
  const double i = std::round(fi), j = std::round(fj);
  // step() accumulates x + k * step, so allow for rounding, not for other positions.
  if (std::abs(fi - i) > 1e-6 || std::abs(fj - j) > 1e-6) return -1;
  const double gi = i - grid_i_min_, gj = j - grid_j_min_;
  if (gi < 0 || gj < 0 || gi >= grid_width_ || gj >= grid_height_) return -1;
  return grid_cell_[static_cast<std::size_t>(gj * grid_width_ + gi)];
}

void Passage::build_lattice() {
  // Breadth-first search over lattice offsets; only the border stops a move
  // here, obstacles depend on the configuration and are checked per move id.
  std::map<std::pair<int, int>, int> index;
  const int moves = num_moves();
  auto add = [&](int i, int j) {
    const auto [it, inserted] = index.emplace(std::make_pair(i, j), num_cells());
    if (inserted) {
      cell_i_.push_back(i);
      cell_j_.push_back(j);
      cells_.push_back(0);
      if (cells_.size() > kMaxCells)
        config_error("the lattice has more than " + std::to_string(kMaxCells) +
                     " cells; use a longer step_length");
    }
    return it->second;
  };
  add(0, 0);
  for (int c = 0; c < num_cells(); ++c) {
    const double x = cell_x(c), y = cell_y(c);
    for (int slot = 0; slot < moves; ++slot) {
      const MoveDelta d = kSlotDelta[slot];
      const int ni = cell_i_[static_cast<std::size_t>(c)] + d.di;
      const int nj = cell_j_[static_cast<std::size_t>(c)] + d.dj;
      const double x_next = config_.start_x + ni * config_.step_length;
      const double y_next = config_.start_y + nj * config_.step_length;
      move_box_.push_back(swept_box(x, y, x_next, y_next));
      int target;
      if (move_hits_border(x, y, x_next, y_next))
        target = kMoveToBorder;
      else if (y_next >= config_.goal_y)
        target = kMoveToGoal;
      else
        target = add(ni, nj);
      move_target_.push_back(target);
    }
  }
  const auto [i_lo, i_hi] = std::minmax_element(cell_i_.begin(), cell_i_.end());
  const auto [j_lo, j_hi] = std::minmax_element(cell_j_.begin(), cell_j_.end());
  grid_i_min_ = *i_lo;
  grid_j_min_ = *j_lo;
  grid_width_ = *i_hi - *i_lo + 1;
  grid_height_ = *j_hi - *j_lo + 1;
  grid_cell_.assign(static_cast<std::size_t>(grid_width_) * grid_height_, -1);
  for (int c = 0; c < num_cells(); ++c) {
    const int g = (cell_j_[static_cast<std::size_t>(c)] - grid_j_min_) * grid_width_ +
                  cell_i_[static_cast<std::size_t>(c)] - grid_i_min_;
    cells_[static_cast<std::size_t>(c)] = g;
    grid_cell_[static_cast<std::size_t>(g)] = c;
  }
  lane_columns_ = cell_i_;
  std::sort(lane_columns_.begin(), lane_columns_.end());
  lane_columns_.erase(std::unique(lane_columns_.begin(), lane_columns_.end()), lane_columns_.end());
}

bool Passage::move_id_collides(int move_id, std::span<const double> obstacles) const {
  const auto id = static_cast<std::size_t>(move_id);
  if (move_target_[id] == kMoveToBorder) return true;
  const Box& b = move_box_[id];
  const double h = config_.obstacle_half_width;
  for (int i = 0; i < num_obstacles_; ++i) {
    const auto k = static_cast<std::size_t>(2 * i);
    if (std::abs(b.cx - obstacles[k]) < b.hx + h && std::abs(b.cy - obstacles[k + 1]) < b.hy + h)
      return true;
  }
  return false;
}

std::span<const int> Passage::lane_path(int cell, int lane) const {
  const auto k = static_cast<std::size_t>(cell * num_lanes() + lane);
  const auto begin = static_cast<std::size_t>(lane_path_offset_[k]);
  const auto end = static_cast<std::size_t>(lane_path_offset_[k + 1]);
  return {lane_path_moves_.data() + begin, end - begin};
}

double Passage::path_return(int moves, bool goal) const {
  double value = 0.0, discount = 1.0;
  for (int t = 1; t < moves; ++t) {
    value += discount * config_.step_reward;
    discount *= config_.discount;
  }
  return value + discount * (goal ? config_.goal_reward : config_.collision_reward);
}

void Passage::build_lane_values() {
  const int lanes = num_lanes(), moves = num_moves();
  const double h = config_.obstacle_half_width;
  lane_path_offset_.assign(1, 0);
  lane_value_.clear();
  lane_success_.clear();
  best_lane_value_.clear();
  best_lane_.clear();
  std::vector<double> survival;    // S_t, t = 0..n
  std::vector<double> xs, ys;      // compressed coordinates
  std::vector<int> first_cover;    // per compressed cell
  std::vector<double> covered_by;  // area first covered at move t
  for (int c = 0; c < num_cells(); ++c) {
    double best = -std::numeric_limits<double>::infinity();
    int best_lane = 0;
    for (int lane = 0; lane < lanes; ++lane) {
      // The open-loop lane policy: sideways in this row to the lane, then FORWARD.
      const int column = lane_columns_[static_cast<std::size_t>(lane)];
      const auto path_begin = lane_path_moves_.size();
      bool goal = false;
      for (int cur = c;;) {
        const int i = cell_i_[static_cast<std::size_t>(cur)];
        const int slot = i < column ? kRight : i > column ? kLeft : kForward;
        lane_path_moves_.push_back(cur * moves + slot);
        const int target = move_target(cur, slot);
        if (target == kMoveToGoal) goal = true;
        if (target < 0) break;
        cur = target;
      }
      const std::span<const int> path(lane_path_moves_.data() + path_begin,
                                      lane_path_moves_.size() - path_begin);
      const auto n = path.size();
      lane_path_offset_.push_back(static_cast<int>(lane_path_moves_.size()));

      // S_t = P(no obstacle collision in moves 1..t) = Π_i (1 - P_i(X_i, Y_i in
      // the union of the expanded boxes of moves 1..t)). The union's area is
      // exact: compress the box edges, and record for every compressed cell
      // the first move whose box covers it.
      survival.assign(n + 1, 1.0);
      for (int ob = 0; ob < num_obstacles_; ++ob) {
        const auto u = static_cast<std::size_t>(ob);
        const double ax = config_.obstacle_x_min[u], bx = config_.obstacle_x_max[u];
        const double ay = config_.obstacle_y_min[u], by = config_.obstacle_y_max[u];
        xs.assign({ax, bx});
        ys.assign({ay, by});
        for (int id : path) {
          const Box& b = move_box_[static_cast<std::size_t>(id)];
          xs.push_back(std::clamp(b.cx - b.hx - h, ax, bx));
          xs.push_back(std::clamp(b.cx + b.hx + h, ax, bx));
          ys.push_back(std::clamp(b.cy - b.hy - h, ay, by));
          ys.push_back(std::clamp(b.cy + b.hy + h, ay, by));
        }
        std::sort(xs.begin(), xs.end());
        xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
        std::sort(ys.begin(), ys.end());
        ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
        covered_by.assign(n + 1, 0.0);
        for (std::size_t gx = 0; gx + 1 < xs.size(); ++gx) {
          const double mx = 0.5 * (xs[gx] + xs[gx + 1]);
          for (std::size_t gy = 0; gy + 1 < ys.size(); ++gy) {
            const double my = 0.5 * (ys[gy] + ys[gy + 1]);
            for (std::size_t t = 0; t < n; ++t) {
              const Box& b = move_box_[static_cast<std::size_t>(path[t])];
              if (std::abs(b.cx - mx) < b.hx + h && std::abs(b.cy - my) < b.hy + h) {
                covered_by[t + 1] += (xs[gx + 1] - xs[gx]) * (ys[gy + 1] - ys[gy]);
                break;
              }
            }
          }
        }
        const double area = (bx - ax) * (by - ay);
        double covered = 0.0;
        for (std::size_t t = 1; t <= n; ++t) {
          covered += covered_by[t];
          survival[t] *= std::max(0.0, 1.0 - covered / area);
        }
      }
      // A path that ends on the border collides on its last move for sure.
      if (!goal) survival[n] = 0.0;
      double value = goal ? survival[n] * path_return(static_cast<int>(n), true) : 0.0;
      for (std::size_t t = 1; t <= n; ++t)
        value += (survival[t - 1] - survival[t]) * path_return(static_cast<int>(t), false);
      lane_value_.push_back(value);
      lane_success_.push_back(goal ? survival[n] : 0.0);
      if (value > best) {
        best = value;
        best_lane = lane;
      }
    }
    best_lane_value_.push_back(best);
    best_lane_.push_back(best_lane);
  }
}

bool Passage::reward_bounds(double& r_min, double& r_max) const {
  const double rewards[] = {config_.collision_reward, config_.goal_reward, config_.step_reward,
                            config_.scan_reward};
  r_min = *std::min_element(std::begin(rewards), std::end(rewards));
  r_max = *std::max_element(std::begin(rewards), std::end(rewards));
  return true;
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
  const std::span<const double> obstacles =
      s.subspan(2, static_cast<std::size_t>(2 * num_obstacles_));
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
  const int cell = cell_of_state(s);
  return best_lane_value_[static_cast<std::size_t>(cell)];
}

double Passage::fully_observed_value(std::span<const double> s) const {
  if (is_terminal(s)) return 0.0;
  const int start = cell_of_state(s);
  const auto obstacles = s.subspan(2, static_cast<std::size_t>(2 * num_obstacles_));
  // Breadth-first search: the first goal move found from the nearest cells is
  // a shortest path, and with a constant step reward it is the best path.
  std::vector<int>& distance = bfs_distance_;
  std::vector<int>& queue = bfs_queue_;
  distance.assign(cells_.size(), -1);
  queue.clear();
  queue.push_back(start);
  distance[static_cast<std::size_t>(start)] = 0;
  const int moves = num_moves();
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int c = queue[head];
    for (int slot = 0; slot < moves; ++slot) {
      const int id = c * moves + slot;
      if (move_id_collides(id, obstacles)) continue;
      const int target = move_target_[static_cast<std::size_t>(id)];
      if (target == kMoveToGoal)
        return path_return(distance[static_cast<std::size_t>(c)] + 1, true);
      if (distance[static_cast<std::size_t>(target)] < 0) {
        distance[static_cast<std::size_t>(target)] = distance[static_cast<std::size_t>(c)] + 1;
        queue.push_back(target);
      }
    }
  }
  return config_.collision_reward;  // no collision-free path to the goal
}

// ---- belief-level leaf -----------------------------------------------------

PassagePathBeliefLeaf::PassagePathBeliefLeaf(const Passage& model) : model_(model) {
  std::size_t longest = 0;
  for (int c = 0; c < model.num_cells(); ++c)
    for (int lane = 0; lane < model.num_lanes(); ++lane)
      longest = std::max(longest, model.lane_path(c, lane).size());
  if (2 * longest + 2 > std::numeric_limits<std::uint16_t>::max())
    config_error("lane paths are too long for the lane_path_belief leaf");
  return_of_code_.resize(2 * longest + 2);
  for (std::size_t t = 1; t <= longest; ++t) {
    return_of_code_[2 * t] = model.path_return(static_cast<int>(t), false);
    return_of_code_[2 * t + 1] = model.path_return(static_cast<int>(t), true);
  }
  words_ = (static_cast<std::size_t>(model.num_cells() * model.num_moves()) + 63) / 64;
  lane_sum_.resize(static_cast<std::size_t>(model.num_lanes()));
}

void PassagePathBeliefLeaf::prepare(const ParticleBelief& root) {
  const auto span = static_cast<std::size_t>(2 * model_.num_obstacles());
  root_cell_ = -1;
  order_.clear();
  for (std::size_t i = 0; i < root.size(); ++i) {
    const auto s = root.state(i);
    if (model_.is_terminal(s) || !(root.log_weight(i) > kNegInf)) continue;
    const int cell = model_.cell_of(s[0], s[1]);
    if (root_cell_ < 0) root_cell_ = cell;
    // The robot position is known, so every live particle shares it; any that
    // does not cannot be the true state.
    if (cell >= 0 && cell == root_cell_) order_.push_back(i);
  }
  // Resampled beliefs repeat configurations: merge them, summing weights.
  auto obstacles_of = [&](std::size_t i) { return root.state(i).subspan(2, span); };
  std::sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) {
    const auto oa = obstacles_of(a), ob = obstacles_of(b);
    return std::lexicographical_compare(oa.begin(), oa.end(), ob.begin(), ob.end());
  });
  obstacles_.clear();
  base_log_weight_.clear();
  for (std::size_t k = 0; k < order_.size(); ++k) {
    const auto o = obstacles_of(order_[k]);
    const double lw = root.log_weight(order_[k]);
    if (k > 0 && std::equal(o.begin(), o.end(), obstacles_of(order_[k - 1]).begin())) {
      double& merged = base_log_weight_.back();
      const double m = std::max(merged, lw);
      merged = m + std::log(std::exp(merged - m) + std::exp(lw - m));
      continue;
    }
    obstacles_.insert(obstacles_.end(), o.begin(), o.end());
    base_log_weight_.push_back(lw);
  }
  const std::size_t particles = base_log_weight_.size();
  const int move_ids = model_.num_cells() * model_.num_moves();
  collision_bits_.assign(particles * words_, 0);
  for (std::size_t p = 0; p < particles; ++p) {
    const std::span<const double> o(obstacles_.data() + p * span, span);
    for (int id = 0; id < move_ids; ++id)
      if (model_.move_id_collides(id, o))
        collision_bits_[p * words_ + static_cast<std::size_t>(id) / 64] |=
            std::uint64_t{1} << (static_cast<unsigned>(id) % 64);
  }
  outcome_.resize(static_cast<std::size_t>(model_.num_cells()) * particles *
                  static_cast<std::size_t>(model_.num_lanes()));
  cell_ready_.assign(static_cast<std::size_t>(model_.num_cells()), 0);
  log_weight_.resize(particles);
}

void PassagePathBeliefLeaf::fill_outcomes(int cell) {
  // Outcome code of each particle's lane policy: 2 * (moves made) + reached goal.
  const std::size_t particles = base_log_weight_.size();
  const auto lanes = static_cast<std::size_t>(model_.num_lanes());
  std::uint16_t* out = outcome_.data() + static_cast<std::size_t>(cell) * particles * lanes;
  for (std::size_t p = 0; p < particles; ++p)
    for (std::size_t lane = 0; lane < lanes; ++lane) {
      const auto path = model_.lane_path(cell, static_cast<int>(lane));
      std::size_t code = 2 * path.size() + 1;
      for (std::size_t t = 0; t < path.size(); ++t)
        if (collides(p, path[t])) {
          code = 2 * (t + 1);
          break;
        }
      out[p * lanes + lane] = static_cast<std::uint16_t>(code);
    }
  cell_ready_[static_cast<std::size_t>(cell)] = 1;
}

double PassagePathBeliefLeaf::value(std::span<const double> s_last, std::span<const int> actions,
                                    std::span<const double> observations, int) {
  if (model_.is_terminal(s_last)) return 0.0;
  const int last_cell = model_.cell_of(s_last[0], s_last[1]);
  if (last_cell < 0)
    throw Error(ErrorCode::invalid, "passage: the robot position is not a lattice cell");
  const std::size_t particles = base_log_weight_.size();
  if (particles == 0) return model_.prior_lane_value(s_last);
  const auto obs_dim = static_cast<std::size_t>(model_.obs_dim());
  if (observations.size() < actions.size() * obs_dim)
    throw Error(ErrorCode::invalid, "passage: fewer observations than actions in a leaf history");
  const auto span = static_cast<std::size_t>(2 * model_.num_obstacles());

  std::copy(base_log_weight_.begin(), base_log_weight_.end(), log_weight_.begin());
  int cell = root_cell_;
  for (std::size_t t = 0; t < actions.size(); ++t) {
    const int a = actions[t];
    if (a == Passage::kScan) {
      const double x = model_.cell_x(cell), y = model_.cell_y(cell);
      const auto o = observations.subspan(t * obs_dim, obs_dim);
      for (std::size_t p = 0; p < particles; ++p)
        if (log_weight_[p] > kNegInf)
          log_weight_[p] +=
              model_.scan_log_likelihood(x, y, {obstacles_.data() + p * span, span}, o);
      continue;
    }
    const int slot = Passage::slot_of_action(a);
    const int id = cell * model_.num_moves() + slot;
    for (std::size_t p = 0; p < particles; ++p)
      if (collides(p, id)) log_weight_[p] = kNegInf;
    cell = model_.move_target(cell, slot);
    if (cell < 0)
      throw Error(ErrorCode::invalid,
                  "passage: a leaf history ends at the goal or the border but s_last is alive");
  }
  if (cell != last_cell)
    throw Error(ErrorCode::invalid, "passage: the leaf history does not lead to s_last");

  const double m = *std::max_element(log_weight_.begin(), log_weight_.end());
  if (m == kNegInf) return model_.prior_lane_value(s_last);  // no root particle fits
  if (!cell_ready_[static_cast<std::size_t>(cell)]) fill_outcomes(cell);
  const auto lanes = lane_sum_.size();
  const std::uint16_t* codes = outcome_.data() + static_cast<std::size_t>(cell) * particles * lanes;
  std::fill(lane_sum_.begin(), lane_sum_.end(), 0.0);
  double total = 0.0;
  for (std::size_t p = 0; p < particles; ++p) {
    const double w = std::exp(log_weight_[p] - m);
    if (w == 0.0) continue;
    total += w;
    for (std::size_t lane = 0; lane < lanes; ++lane)
      lane_sum_[lane] += w * return_of_code_[codes[p * lanes + lane]];
  }
  return *std::max_element(lane_sum_.begin(), lane_sum_.end()) / total;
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

}  // namespace

ScenarioInfo passage_info() {
  const PassageConfig d;
  ScenarioInfo info;
  info.name = "passage";
  info.doc =
      "Hoerger & Kurniawati's Passage (scenarios.md §3): a robot passes three obstacles with "
      "uncertain positions; FORWARD/LEFT/RIGHT/SCAN, SCAN returns noisy ranges";
  info.params = {
      real_param("area_width", d.area_width, "free area F = [0, area_width] x [0, area_height]",
                 1e-9),
      real_param("area_height", d.area_height, "height of the free area", 1e-9),
      real_param("goal_y", d.goal_y, "the goal is reached when the robot centre has y >= goal_y"),
      real_param("robot_half_width", d.robot_half_width, "half side of the square robot", 0.0),
      real_param("start_x", d.start_x, "start position x (known)"),
      real_param("start_y", d.start_y, "start position y (known)"),
      real_param("step_length", d.step_length, "length of a FORWARD/LEFT/RIGHT move", 1e-9),
      real_param("obstacle_half_width", d.obstacle_half_width, "half side of a square obstacle",
                 0.0),
      real_list_param("obstacle_x_min", d.obstacle_x_min,
                      "per obstacle: lowest centre x (the prior is uniform)"),
      real_list_param("obstacle_x_max", d.obstacle_x_max, "per obstacle: highest centre x"),
      real_list_param("obstacle_y_min", d.obstacle_y_min, "per obstacle: lowest centre y"),
      real_list_param("obstacle_y_max", d.obstacle_y_max, "per obstacle: highest centre y"),
      real_param("noise_sigma0", d.noise_sigma0,
                 "SCAN noise std at range d is noise_sigma0 + noise_sigma2 * d^2", 1e-12),
      real_param("noise_sigma2", d.noise_sigma2, "quadratic coefficient of the SCAN noise std",
                 0.0),
      real_param("collision_reward", d.collision_reward, "reward of a collision (terminal)"),
      real_param("goal_reward", d.goal_reward, "reward of reaching the goal (terminal)"),
      real_param("step_reward", d.step_reward, "reward of any other move"),
      real_param("scan_reward", d.scan_reward, "reward of SCAN (sensor cost plus step cost)"),
      real_param("discount", d.discount, "discount factor", 1e-9, 1.0),
      int_param("max_steps", d.max_steps, "steps per run", 1),
      choice_param("leaf", "lane", {"lane", "fo_value", "lane_path_belief", "lane_rollout"},
                   "leaf estimate: the open-loop lane value under the prior (reads only the "
                   "robot position); fo_value: the fully observed value (reads the hidden "
                   "obstacles); lane_path_belief: the lane value over the root particles "
                   "re-weighted by the episode's own history (belief-level leaf; the per-state "
                   "heuristic stays the lane value); lane_rollout: a rollout of the lane policy "
                   "the prior picks for the robot's cell, on the state's own obstacles"),
      bool_param("backward_action", d.backward_action,
                 "add a 5th action BACKWARD (0, -1); the paper lists 4"),
  };
  info.make_factory = [](const Params& p) -> std::shared_ptr<const ModelFactory> {
    PassageConfig c;
    c.area_width = p.real("area_width");
    c.area_height = p.real("area_height");
    c.goal_y = p.real("goal_y");
    c.robot_half_width = p.real("robot_half_width");
    c.start_x = p.real("start_x");
    c.start_y = p.real("start_y");
    c.step_length = p.real("step_length");
    c.obstacle_half_width = p.real("obstacle_half_width");
    c.obstacle_x_min = p.real_list("obstacle_x_min");
    c.obstacle_x_max = p.real_list("obstacle_x_max");
    c.obstacle_y_min = p.real_list("obstacle_y_min");
    c.obstacle_y_max = p.real_list("obstacle_y_max");
    c.noise_sigma0 = p.real("noise_sigma0");
    c.noise_sigma2 = p.real("noise_sigma2");
    c.collision_reward = p.real("collision_reward");
    c.goal_reward = p.real("goal_reward");
    c.step_reward = p.real("step_reward");
    c.scan_reward = p.real("scan_reward");
    c.discount = p.real("discount");
    c.max_steps = static_cast<int>(p.integer("max_steps"));
    const std::string& leaf = p.string("leaf");
    c.leaf = leaf == "fo_value"           ? PassageLeaf::fo_value
             : leaf == "lane_path_belief" ? PassageLeaf::lane_path_belief
             : leaf == "lane_rollout"     ? PassageLeaf::lane_rollout
                                          : PassageLeaf::lane;
    c.backward_action = p.boolean("backward_action");
    Passage check(c);  // reject bad combinations at configuration time
    return std::make_shared<PassageFactory>(std::move(c));
  };
  return info;
}

}  // namespace labecop
