// Leaf value estimates shared by the tree solvers (docs/solvers.md §Shared.4).
#pragma once

#include <span>
#include <vector>

#include "labecop/history_policy.hpp"
#include "labecop/model.hpp"
#include "labecop/rng.hpp"

namespace labecop {

// The model's heuristic when it has one; otherwise a rollout of at most
// max(0, max_depth - depth + 1) steps, discounted, with the model's rollout
// policy (uniformly random by default). Terminal: 0.
class LeafEstimator {
 public:
  LeafEstimator(const Model& model, int max_depth);
  double operator()(std::span<const double> s, int a_prev, int depth, Rng& rng);
  // A rollout of the same length whose every action is drawn uniformly from
  // the policy's preferred actions (when `preferred`), else from its legal
  // actions (when `legal`), else from all actions: the paper's code's SMART
  // and LEGAL rollouts for POMCP's domain knowledge (docs/solvers.md
  // §POMCP.5). `summary` is the history so far; it is extended along the
  // rollout.
  double history_rollout(const HistoryPolicy& policy, bool preferred, bool legal,
                         std::span<const double> s, std::span<double> summary, int depth, Rng& rng);
  void set_max_depth(int max_depth) { max_depth_ = max_depth; }

 private:
  template <class ChooseAction, class Observe>
  double rollout(std::span<const double> s, int depth, Rng& rng, ChooseAction choose,
                 Observe observe);

  const Model& model_;
  const LeafHeuristic* heuristic_;
  const RolloutPolicy* rollout_;
  int max_depth_;
  std::vector<double> s_, s_next_, o_;
  std::vector<int> preferred_;
};

}  // namespace labecop
