#include "factory_4dof/cost_to_go.hpp"

#include <algorithm>
#include <cmath>

#include "factory_4dof/vector_math.hpp"

namespace labecop::factory4dof {

CostToGo::CostToGo(const CollisionChecker& collision, const std::array<double, 3>& goal_centre,
                   double goal_radius, const std::array<double, kJoints>& goal_configuration,
                   double cell)
    : cell_(cell) {
  std::size_t total = 1;
  for (std::size_t i = 0; i < kJoints; ++i) {
    const int joint = static_cast<int>(i);
    size_[i] = static_cast<int>(std::ceil((soft_upper(joint) - soft_lower(joint)) / cell));
    origin_[i] = soft_lower(joint);
  }
  for (std::size_t i = kJoints; i-- > 0;) {
    stride_[i] = total;
    total *= static_cast<std::size_t>(size_[i]);
  }
  distance_.assign(total, kUnreachable);
  std::vector<std::uint8_t> free(total, 0);
  auto frontier =
      mark_free_and_goal_cells(collision, goal_centre, goal_radius, goal_configuration, free);
  search_from_goal(collision, free, std::move(frontier));
  for (std::size_t index = 0; index < total; ++index)
    reachable_cells_ += free[index] && distance_[index] != kUnreachable;
  fill_blocked_cells(free);
}

CostToGo::Joints CostToGo::cell_centre(std::size_t index) const {
  Joints q{};
  for (std::size_t i = 0; i < kJoints; ++i)
    q[i] = origin_[i] +
           (static_cast<double>(index / stride_[i] % static_cast<std::size_t>(size_[i])) + 0.5) *
               cell_;
  return q;
}

template <class Visit>
void CostToGo::for_each_neighbour(std::size_t index, Visit&& visit) const {
  // Every joint moves by -1, 0 or +1 cell: 3⁴ - 1 neighbours.
  std::array<int, kJoints> c{};
  for (std::size_t i = 0; i < kJoints; ++i)
    c[i] = static_cast<int>(index / stride_[i] % static_cast<std::size_t>(size_[i]));
  for (int k = 0; k < 81; ++k) {
    if (k == 40) continue;  // (0, 0, 0, 0)
    std::size_t neighbour = 0;
    bool inside = true;
    for (int i = 0, code = k; i < kJoints; ++i, code /= 3) {
      const int ci = c[static_cast<std::size_t>(i)] + code % 3 - 1;
      if (ci < 0 || ci >= size_[static_cast<std::size_t>(i)]) {
        inside = false;
        break;
      }
      neighbour += static_cast<std::size_t>(ci) * stride_[static_cast<std::size_t>(i)];
    }
    if (inside) visit(neighbour);
  }
}

std::vector<std::size_t> CostToGo::mark_free_and_goal_cells(
    const CollisionChecker& collision, const std::array<double, 3>& goal_centre, double goal_radius,
    const Joints& goal_configuration, std::vector<std::uint8_t>& free) {
  std::vector<std::size_t> goal_cells;
  for (std::size_t index = 0; index < distance_.size(); ++index) {
    const Joints q = cell_centre(index);
    if (collision.in_collision(body_poses(q))) continue;
    free[index] = 1;
    ++free_cells_;
    if (distance_squared(tip_position(q), goal_centre) < goal_radius * goal_radius) {
      distance_[index] = 0;
      goal_cells.push_back(index);
    }
  }
  const std::size_t goal_cell = index_of(goal_configuration);
  if (free[goal_cell] && distance_[goal_cell] != 0) {
    distance_[goal_cell] = 0;
    goal_cells.push_back(goal_cell);
  }
  return goal_cells;
}

void CostToGo::search_from_goal(const CollisionChecker& collision,
                                const std::vector<std::uint8_t>& free,
                                std::vector<std::size_t> frontier) {
  // An outer link sweeps up to 0.56 m per move of joint 1 and more with the
  // other joints, more than box2 is thick (0.4 m), so a move is also checked
  // at kEdgeChecks - 1 points in between.
  constexpr int kEdgeChecks = 4;
  auto move_is_free = [&](const Joints& from, const Joints& to) {
    for (int k = 1; k < kEdgeChecks; ++k) {
      Joints between{};
      const double f = static_cast<double>(k) / kEdgeChecks;
      for (std::size_t i = 0; i < kJoints; ++i) between[i] = from[i] + f * (to[i] - from[i]);
      if (collision.in_collision(body_poses(between))) return false;
    }
    return true;
  };
  std::vector<std::size_t> next;
  for (std::uint8_t depth = 1; !frontier.empty() && depth < kUnreachable; ++depth) {
    next.clear();
    for (std::size_t index : frontier) {
      const Joints from = cell_centre(index);
      for_each_neighbour(index, [&](std::size_t n) {
        if (!free[n] || distance_[n] != kUnreachable) return;
        if (!move_is_free(from, cell_centre(n))) return;
        distance_[n] = depth;
        next.push_back(n);
      });
    }
    frontier.swap(next);
  }
}

void CostToGo::fill_blocked_cells(const std::vector<std::uint8_t>& free) {
  // A state can sit in a cell whose centre collides: one more than the best
  // free neighbour (no further propagation through blocked cells).
  std::vector<std::uint8_t> filled = distance_;
  for (std::size_t index = 0; index < distance_.size(); ++index) {
    if (free[index]) continue;
    int best = kUnreachable;
    for_each_neighbour(index, [&](std::size_t n) {
      if (free[n] && distance_[n] != kUnreachable) best = std::min(best, distance_[n] + 1);
    });
    filled[index] = static_cast<std::uint8_t>(std::min<int>(best, kUnreachable));
  }
  distance_.swap(filled);
}

std::size_t CostToGo::index_of(std::span<const double> q) const {
  std::size_t index = 0;
  for (std::size_t i = 0; i < kJoints; ++i) {
    const int c =
        std::clamp(static_cast<int>(std::floor((q[i] - origin_[i]) / cell_)), 0, size_[i] - 1);
    index += static_cast<std::size_t>(c) * stride_[i];
  }
  return index;
}

int CostToGo::moves(std::span<const double> q) const { return distance_[index_of(q)]; }

}  // namespace labecop::factory4dof
