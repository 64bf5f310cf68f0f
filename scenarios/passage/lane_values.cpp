#include "passage/lane_values.hpp"

#include <algorithm>
#include <limits>

namespace labecop::passage {

double path_return(const PassageConfig& config, int moves, bool goal) {
  double value = 0.0, discount = 1.0;
  for (int t = 1; t < moves; ++t) {
    value += discount * config.step_reward;
    discount *= config.discount;
  }
  return value + discount * (goal ? config.goal_reward : config.collision_reward);
}

struct LaneValues::Scratch {
  std::vector<double> survival;    // S_t, t = 0..n
  std::vector<double> xs, ys;      // compressed coordinates
  std::vector<double> covered_by;  // area first covered at move t
};

LaneValues::LaneValues(const Lattice& lattice, const PassageConfig& config)
    : lanes_(lattice.num_lanes()) {
  path_offset_.assign(1, 0);
  Scratch scratch;
  for (int c = 0; c < lattice.num_cells(); ++c) {
    double best = -std::numeric_limits<double>::infinity();
    int best_lane = 0;
    for (int lane = 0; lane < lanes_; ++lane) {
      const bool goal = trace_path(lattice, c, lane);
      const std::span<const int> moves = path(c, lane);
      const auto n = moves.size();
      survival(lattice, config, moves, scratch);
      std::vector<double>& s = scratch.survival;
      // A path that ends on the border collides on its last move for sure.
      if (!goal) s[n] = 0.0;
      double value = goal ? s[n] * path_return(config, static_cast<int>(n), true) : 0.0;
      for (std::size_t t = 1; t <= n; ++t)
        value += (s[t - 1] - s[t]) * path_return(config, static_cast<int>(t), false);
      value_.push_back(value);
      success_.push_back(goal ? s[n] : 0.0);
      if (value > best) {
        best = value;
        best_lane = lane;
      }
    }
    best_value_.push_back(best);
    best_lane_.push_back(best_lane);
  }
}

bool LaneValues::trace_path(const Lattice& lattice, int cell, int lane) {
  // The open-loop lane policy: sideways in this row to the lane, then FORWARD.
  const int column = lattice.lane_column(lane);
  bool goal = false;
  for (int cur = cell;;) {
    const int i = lattice.cell_column(cur);
    const int slot = i < column ? kSlotRight : i > column ? kSlotLeft : kSlotForward;
    path_moves_.push_back(cur * lattice.num_moves() + slot);
    const int target = lattice.move_target(cur, slot);
    if (target == Lattice::kMoveToGoal) goal = true;
    if (target < 0) break;
    cur = target;
  }
  path_offset_.push_back(static_cast<int>(path_moves_.size()));
  return goal;
}

void LaneValues::survival(const Lattice& lattice, const PassageConfig& config,
                          std::span<const int> path, Scratch& scratch) const {
  // S_t = P(no obstacle collision in moves 1..t) = Π_i (1 - P_i(X_i, Y_i in
  // the union of the expanded boxes of moves 1..t)). The union's area is
  // exact: compress the box edges, and record for every compressed cell
  // the first move whose box covers it.
  const double h = config.obstacle_half_width;
  const auto n = path.size();
  std::vector<double>&xs = scratch.xs, &ys = scratch.ys, &covered_by = scratch.covered_by;
  scratch.survival.assign(n + 1, 1.0);
  for (std::size_t u = 0; u < config.obstacle_x_min.size(); ++u) {
    const double ax = config.obstacle_x_min[u], bx = config.obstacle_x_max[u];
    const double ay = config.obstacle_y_min[u], by = config.obstacle_y_max[u];
    xs.assign({ax, bx});
    ys.assign({ay, by});
    for (int id : path) {
      const Box& b = lattice.move_box(id);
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
        for (std::size_t t = 0; t < n; ++t)
          if (box_hits_obstacle(lattice.move_box(path[t]), h, mx, my)) {
            covered_by[t + 1] += (xs[gx + 1] - xs[gx]) * (ys[gy + 1] - ys[gy]);
            break;
          }
      }
    }
    const double area = (bx - ax) * (by - ay);
    double covered = 0.0;
    for (std::size_t t = 1; t <= n; ++t) {
      covered += covered_by[t];
      scratch.survival[t] *= std::max(0.0, 1.0 - covered / area);
    }
  }
}

std::span<const int> LaneValues::path(int cell, int lane) const {
  const auto k = index(cell, lane);
  const auto begin = static_cast<std::size_t>(path_offset_[k]);
  const auto end = static_cast<std::size_t>(path_offset_[k + 1]);
  return {path_moves_.data() + begin, end - begin};
}

}  // namespace labecop::passage
