// Passage's lattice of robot positions: the cells the robot
// can stand on, the moves between them with their swept boxes, the lanes
// (lattice columns), and the collision tests of a move.
#pragma once

#include <cmath>
#include <span>
#include <vector>

#include "passage/config.hpp"

namespace labecop::passage {

// Move slots: FORWARD, LEFT and RIGHT are also their action indices.
inline constexpr int kSlotForward = 0, kSlotLeft = 1, kSlotRight = 2, kSlotBackward = 3;

struct MoveDelta {
  int di, dj;
};
// Indexed by move slot: FORWARD, LEFT, RIGHT, BACKWARD.
inline constexpr MoveDelta kSlotDelta[4] = {{0, 1}, {-1, 0}, {1, 0}, {0, -1}};

struct Box {  // an axis-aligned box by centre and half-widths
  double cx, cy, hx, hy;
};

// The box the robot sweeps moving its centre from (x, y) to (x_next, y_next).
Box swept_box(double robot_half_width, double x, double y, double x_next, double y_next);

// Whether a move of the robot leaves the free area F.
bool move_hits_border(const PassageConfig& config, double x, double y, double x_next,
                      double y_next);

// Whether `box` overlaps the open interior of an obstacle of half width `h`
// centred at (ox, oy). Strict inequalities: touching is not a collision.
inline bool box_hits_obstacle(const Box& box, double h, double ox, double oy) {
  return std::abs(box.cx - ox) < box.hx + h && std::abs(box.cy - oy) < box.hy + h;
}

// The same for any of `count` obstacles whose centres `obstacles` holds as
// (X_i, Y_i) pairs.
inline bool box_hits_obstacles(const Box& box, double h, std::span<const double> obstacles,
                               int count) {
  for (int i = 0; i < count; ++i) {
    const auto k = static_cast<std::size_t>(2 * i);
    if (box_hits_obstacle(box, h, obstacles[k], obstacles[k + 1])) return true;
  }
  return false;
}

// The robot centre stays on start + step * (i, j). Cells are the lattice
// points reachable from the start without touching the border that are not
// goal points; lanes are the lattice columns. A move id is cell * num_moves()
// + slot.
class Lattice {
 public:
  // The cell a move slot leads to, or kMoveToGoal / kMoveToBorder.
  static constexpr int kMoveToGoal = -1, kMoveToBorder = -2;

  // `config` must have passed validated().
  explicit Lattice(const PassageConfig& config);

  int num_cells() const { return static_cast<int>(cells_.size()); }
  int num_lanes() const { return static_cast<int>(lane_columns_.size()); }
  int num_moves() const { return num_moves_; }  // move slots
  double cell_x(int cell) const;
  double cell_y(int cell) const;
  double lane_x(int lane) const;
  // The lattice column of a cell and of a lane.
  int cell_column(int cell) const { return cell_i_[static_cast<std::size_t>(cell)]; }
  int lane_column(int lane) const { return lane_columns_[static_cast<std::size_t>(lane)]; }
  int cell_of(double x, double y) const;  // -1 when (x, y) is not a cell
  int move_target(int cell, int slot) const {
    return move_target_[static_cast<std::size_t>(cell * num_moves_ + slot)];
  }
  const Box& move_box(int move_id) const { return move_box_[static_cast<std::size_t>(move_id)]; }
  // Whether a move collides for these obstacles (border moves always do).
  bool move_id_collides(int move_id, std::span<const double> obstacles) const;
  // The fewest moves from `start` to the goal that collide with none of the
  // obstacles, or -1 when no such path exists. `distance` and `queue` are
  // scratch, kept by the caller to save allocations.
  int moves_to_goal(int start, std::span<const double> obstacles, std::vector<int>& distance,
                    std::vector<int>& queue) const;

 private:
  void build(const PassageConfig& config);
  void index_grid();

  double start_x_, start_y_, step_length_, obstacle_half_width_;
  int num_obstacles_, num_moves_;
  std::vector<int> cell_i_, cell_j_;
  std::vector<int> cells_;  // cell -> lattice grid index
  int grid_i_min_ = 0, grid_j_min_ = 0, grid_width_ = 0, grid_height_ = 0;
  std::vector<int> grid_cell_;    // lattice grid index -> cell or -1
  std::vector<int> move_target_;  // move id -> target
  std::vector<Box> move_box_;     // the swept box of each move id
  std::vector<int> lane_columns_;
};

}  // namespace labecop::passage
