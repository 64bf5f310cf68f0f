// Tag's preferred actions over the action–observation history, our reading
// of POMCP's domain knowledge for Tag (docs/scenarios.md §Tag): TAG only right
// after the robot saw the opponent in its cell; otherwise the moves that leave
// the robot's cell (a move into a wall wastes a step).
#pragma once

#include <vector>

#include "labecop/history_policy.hpp"

namespace labecop {

class TagPreferredActions final : public HistoryPolicy {
 public:
  // next_cell[c * 4 + d]: the robot's cell after move d from cell c (the map,
  // which the agent knows).
  TagPreferredActions(int num_cells, std::vector<int> next_cell);

  // Summary: the robot's cell (-1 before the first observation), and 1 when
  // the last observation was "same cell".
  int summary_size() const override { return 2; }
  void start(std::span<double> summary) const override;
  void extend(std::span<double> summary, int action, std::span<const double> o) const override;
  int preferred_actions(std::span<const double> summary, std::span<int> out) const override;

 private:
  int num_cells_;
  std::vector<int> next_cell_;
};

}  // namespace labecop
