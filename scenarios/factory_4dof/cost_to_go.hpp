// The moves-to-goal table behind the `path_distance` leaf: a breadth-first
// search over a grid of the arm's free joint space.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "factory_4dof/fcl_collision.hpp"
#include "factory_4dof/kinematics.hpp"

namespace labecop::factory4dof {

// Moves to the goal through free joint space: a grid over the soft joint
// limits with cells of `cell` rad, where one move changes every joint by at
// most one cell (the distance heuristic's 0.14 rad per step). A cell is free
// when its centre configuration is collision-free; goal cells have their tip
// inside the goal sphere, plus the cell of the goal configuration. Breadth-
// first search from the goal cells gives each free cell its move count;
// blocked cells get one more than their best free neighbour. Ignores dynamics
// and gravity, like OPPT's RRT heuristic, which it stands in for.
class CostToGo {
 public:
  static constexpr std::uint8_t kUnreachable = 255;
  CostToGo(const CollisionChecker& collision, const std::array<double, 3>& goal_centre,
           double goal_radius, const std::array<double, kJoints>& goal_configuration, double cell);
  // Moves from q (clamped into the grid); kUnreachable when none is known.
  int moves(std::span<const double> q) const;
  std::size_t cells() const { return distance_.size(); }
  std::size_t free_cells() const { return free_cells_; }
  std::size_t reachable_cells() const { return reachable_cells_; }

 private:
  using Joints = std::array<double, kJoints>;
  std::size_t index_of(std::span<const double> q) const;
  Joints cell_centre(std::size_t index) const;
  // Calls visit(neighbour) for the up to 80 cells one move away.
  template <class Visit>
  void for_each_neighbour(std::size_t index, Visit&& visit) const;
  // Marks the free cells and gives the goal cells distance 0; returns those.
  std::vector<std::size_t> mark_free_and_goal_cells(const CollisionChecker& collision,
                                                    const std::array<double, 3>& goal_centre,
                                                    double goal_radius,
                                                    const Joints& goal_configuration,
                                                    std::vector<std::uint8_t>& free);
  void search_from_goal(const CollisionChecker& collision, const std::vector<std::uint8_t>& free,
                        std::vector<std::size_t> frontier);
  void fill_blocked_cells(const std::vector<std::uint8_t>& free);

  double cell_;
  Joints origin_{};
  std::array<int, kJoints> size_{};
  std::array<std::size_t, kJoints> stride_{};
  std::vector<std::uint8_t> distance_;
  std::size_t free_cells_ = 0, reachable_cells_ = 0;
};

}  // namespace labecop::factory4dof
