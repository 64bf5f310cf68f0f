// Leaf value estimates shared by the tree solvers (solvers.md §1.5).
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "labecop/model.hpp"
#include "labecop/rng.hpp"

namespace labecop {

// The model's state leaf when it makes one (prepared from each planning
// step's root belief), else its heuristic; otherwise a rollout of at most
// max(0, max_depth - depth + 1) steps, discounted, with the model's rollout
// policy (uniformly random by default). Terminal: 0.
class LeafEstimator {
 public:
  LeafEstimator(const Model& model, int max_depth);
  // Once per planning step, before the first estimate.
  void prepare(const ParticleBelief& root) {
    if (state_leaf_) state_leaf_->prepare(root);
  }
  double operator()(std::span<const double> s, int a_prev, int depth, Rng& rng);
  void set_max_depth(int max_depth) { max_depth_ = max_depth; }

 private:
  const Model& model_;
  int max_depth_;
  std::unique_ptr<StateLeaf> state_leaf_;
  std::vector<double> s_, s_next_, o_;
};

}  // namespace labecop
