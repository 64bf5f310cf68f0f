// RockSample's preferred actions over the action–observation history, after
// Silver & Veness's POMCP (2010, §"Domain knowledge"; docs/scenarios.md
// §RockSample): sample a rock whose CHECKs read more GOOD than BAD; head EAST
// when every remaining rock reads bad; otherwise move towards a rock not yet
// read bad, and CHECK rocks that are still unclear.
#pragma once

#include <utility>
#include <vector>

#include "labecop/history_policy.hpp"

namespace labecop {

class RockSamplePreferredActions final : public HistoryPolicy {
 public:
  // The agent knows the map: the grid size, the start and the rock cells.
  RockSamplePreferredActions(int size, std::pair<int, int> start,
                             std::vector<std::pair<int, int>> rocks);

  // Summary: robot x, y, then per rock: collected (0/1), net readings
  // (GOOD - BAD), number of CHECKs.
  int summary_size() const override { return 2 + 3 * static_cast<int>(rocks_.size()); }
  void start(std::span<double> summary) const override;
  void extend(std::span<double> summary, int action, std::span<const double> o) const override;
  int preferred_actions(std::span<const double> summary, std::span<int> out) const override;
  // The paper's code's legal actions: N, S, W when they stay on the grid,
  // EAST always (it exits from the east edge), SAMPLE on an unsampled rock,
  // CHECK of every unsampled rock.
  int legal_actions(std::span<const double> summary, std::span<int> out) const override;

 private:
  int rock_at(int x, int y) const;

  int size_;
  std::pair<int, int> start_;
  std::vector<std::pair<int, int>> rocks_;
};

}  // namespace labecop
