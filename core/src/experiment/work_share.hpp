// Which (point, run) pairs a session runs: its shard, its run range and its
// sweep points (RunOptions, docs/cluster.md). Shards of one experiment take
// disjoint pairs that together are all of them, so merging their result
// files gives the unsharded experiment.
#pragma once

#include <cstdint>
#include <vector>

#include "labecop/experiment.hpp"

namespace labecop::experiment_detail {

class WorkShare {
 public:
  // Throws Error(config) for a shard or run range out of range and
  // Error(not_found) for a point that is neither an index nor a label.
  WorkShare(const ExperimentPlan& plan, const RunOptions& options);

  bool point_selected(std::size_t point) const { return selected_points_[point]; }
  bool includes(std::size_t point, std::int64_t run) const;
  // Whether the options select less than the whole experiment.
  bool partial() const { return partial_; }

 private:
  std::vector<bool> selected_points_;
  std::vector<std::int64_t> first_pair_;  // the number of each selected point's run 0
  std::int64_t shard_index_;
  std::int64_t shard_count_;
  std::int64_t run_from_;
  std::int64_t run_to_;
  bool partial_;
};

}  // namespace labecop::experiment_detail
