#include "passage/lattice.hpp"

#include <algorithm>
#include <map>
#include <string>
#include <utility>

namespace labecop::passage {

namespace {
// Beyond this the lattice tables (cells x lanes x particles) stop being cheap.
constexpr std::size_t kMaxCells = 20000;
}  // namespace

Box swept_box(double robot_half_width, double x, double y, double x_next, double y_next) {
  const double r = robot_half_width;
  return {0.5 * (x + x_next), 0.5 * (y + y_next), 0.5 * std::abs(x_next - x) + r,
          0.5 * std::abs(y_next - y) + r};
}

bool move_hits_border(const PassageConfig& config, double x, double y, double x_next,
                      double y_next) {
  const double r = config.robot_half_width;
  return std::min(x, x_next) - r < 0.0 || std::max(x, x_next) + r > config.area_width ||
         std::min(y, y_next) - r < 0.0 || std::max(y, y_next) + r > config.area_height;
}

Lattice::Lattice(const PassageConfig& config)
    : start_x_(config.start_x),
      start_y_(config.start_y),
      step_length_(config.step_length),
      obstacle_half_width_(config.obstacle_half_width),
      num_obstacles_(static_cast<int>(config.obstacle_x_min.size())),
      num_moves_(config.backward_action ? 4 : 3) {
  build(config);
  index_grid();
}

double Lattice::cell_x(int cell) const {
  return start_x_ + cell_i_[static_cast<std::size_t>(cell)] * step_length_;
}
double Lattice::cell_y(int cell) const {
  return start_y_ + cell_j_[static_cast<std::size_t>(cell)] * step_length_;
}
double Lattice::lane_x(int lane) const {
  return start_x_ + lane_columns_[static_cast<std::size_t>(lane)] * step_length_;
}

int Lattice::cell_of(double x, double y) const {
  const double fi = (x - start_x_) / step_length_;
  const double fj = (y - start_y_) / step_length_;
  const double i = std::round(fi), j = std::round(fj);
  // step() accumulates x + k * step, so allow for rounding, not for other positions.
  if (std::abs(fi - i) > 1e-6 || std::abs(fj - j) > 1e-6) return -1;
  const double gi = i - grid_i_min_, gj = j - grid_j_min_;
  if (gi < 0 || gj < 0 || gi >= grid_width_ || gj >= grid_height_) return -1;
  return grid_cell_[static_cast<std::size_t>(gj * grid_width_ + gi)];
}

void Lattice::build(const PassageConfig& config) {
  // Breadth-first search over lattice offsets; only the border stops a move
  // here, obstacles depend on the configuration and are checked per move id.
  std::map<std::pair<int, int>, int> index;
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
    for (int slot = 0; slot < num_moves_; ++slot) {
      const MoveDelta d = kSlotDelta[slot];
      const int ni = cell_i_[static_cast<std::size_t>(c)] + d.di;
      const int nj = cell_j_[static_cast<std::size_t>(c)] + d.dj;
      const double x_next = start_x_ + ni * step_length_;
      const double y_next = start_y_ + nj * step_length_;
      move_box_.push_back(swept_box(config.robot_half_width, x, y, x_next, y_next));
      int target;
      if (move_hits_border(config, x, y, x_next, y_next))
        target = kMoveToBorder;
      else if (y_next >= config.goal_y)
        target = kMoveToGoal;
      else
        target = add(ni, nj);
      move_target_.push_back(target);
    }
  }
}

void Lattice::index_grid() {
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

bool Lattice::move_id_collides(int move_id, std::span<const double> obstacles) const {
  const auto id = static_cast<std::size_t>(move_id);
  if (move_target_[id] == kMoveToBorder) return true;
  return box_hits_obstacles(move_box_[id], obstacle_half_width_, obstacles, num_obstacles_);
}

int Lattice::moves_to_goal(int start, std::span<const double> obstacles, std::vector<int>& distance,
                           std::vector<int>& queue) const {
  // Breadth-first search: the first goal move found from the nearest cells is
  // a shortest path.
  distance.assign(cells_.size(), -1);
  queue.clear();
  queue.push_back(start);
  distance[static_cast<std::size_t>(start)] = 0;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int c = queue[head];
    for (int slot = 0; slot < num_moves_; ++slot) {
      const int id = c * num_moves_ + slot;
      if (move_id_collides(id, obstacles)) continue;
      const int target = move_target_[static_cast<std::size_t>(id)];
      if (target == kMoveToGoal) return distance[static_cast<std::size_t>(c)] + 1;
      if (distance[static_cast<std::size_t>(target)] < 0) {
        distance[static_cast<std::size_t>(target)] = distance[static_cast<std::size_t>(c)] + 1;
        queue.push_back(target);
      }
    }
  }
  return -1;
}

}  // namespace labecop::passage
