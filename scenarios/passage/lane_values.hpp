// The lane values behind Passage's `lane` leaf and DESPOT's lower bound
// (docs/passage.md): for every cell and lane, the open-loop lane policy
// (sideways to the lane, then FORWARD), its moves and its return exactly
// averaged over the obstacle prior.
#pragma once

#include <span>
#include <vector>

#include "passage/config.hpp"
#include "passage/lattice.hpp"

namespace labecop::passage {

// The return of a path of `moves` moves ending at the goal or in a collision.
double path_return(const PassageConfig& config, int moves, bool goal);

class LaneValues {
 public:
  LaneValues(const Lattice& lattice, const PassageConfig& config);

  double value(int cell, int lane) const { return value_[index(cell, lane)]; }
  double success_probability(int cell, int lane) const { return success_[index(cell, lane)]; }
  // The first lane of the best value, and that value.
  int best_lane(int cell) const { return best_lane_[static_cast<std::size_t>(cell)]; }
  double best_value(int cell) const { return best_value_[static_cast<std::size_t>(cell)]; }
  // The lane policy's moves as move ids. The last move reaches the goal
  // unless it hits the border (then it collides whatever the obstacles).
  std::span<const int> path(int cell, int lane) const;

 private:
  struct Scratch;
  std::size_t index(int cell, int lane) const {
    return static_cast<std::size_t>(cell * lanes_ + lane);
  }
  // Appends the lane policy's moves from `cell` to lane `lane`; returns
  // whether the last reaches the goal.
  bool trace_path(const Lattice& lattice, int cell, int lane);
  // S_t, t = 0..n: the prior probability that moves 1..t hit no obstacle.
  void survival(const Lattice& lattice, const PassageConfig& config, std::span<const int> path,
                Scratch& scratch) const;

  int lanes_;
  std::vector<double> value_, success_, best_value_;
  std::vector<int> best_lane_;
  std::vector<int> path_offset_, path_moves_;
};

}  // namespace labecop::passage
