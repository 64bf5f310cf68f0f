// Small pieces shared by the UCB tree solvers (POMCP, ABT, POMCPOW).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "labecop/belief.hpp"
#include "labecop/planner.hpp"
#include "labecop/rng.hpp"

namespace labecop::tree_search {

// Draws particle indices of a root belief: uniform when it is unweighted (the
// SIR output), by weight otherwise. prepare() is O(n) once per planning step.
class RootSampler {
 public:
  void prepare(const ParticleBelief& belief) {
    size_ = belief.size();
    cumulative_.clear();
    if (!belief.is_weighted()) return;
    const auto lw = belief.log_weights();
    const double m = *std::max_element(lw.begin(), lw.end());
    double total = 0.0;
    for (double w : lw) cumulative_.push_back(total += std::exp(w - m));
  }
  std::size_t draw(Rng& rng) const {
    if (cumulative_.empty()) return static_cast<std::size_t>(rng.below(size_));
    const double u = rng.uniform() * cumulative_.back();
    const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), u);
    return std::min(static_cast<std::size_t>(it - cumulative_.begin()), size_ - 1);
  }

 private:
  std::size_t size_ = 0;
  std::vector<double> cumulative_;
};

// Arg-max with uniformly random tie-breaking in one pass: the k-th maximiser
// seen replaces the current choice with probability 1/k.
class RandomArgmax {
 public:
  void offer(int index, double score, Rng& rng) {
    if (best_ < 0 || score > best_score_) {
      best_score_ = score;
      best_ = index;
      ties_ = 1;
    } else if (score == best_score_) {
      ++ties_;
      if (rng.below(static_cast<std::uint64_t>(ties_)) == 0) best_ = index;
    }
  }
  int best() const { return best_; }
  double best_score() const { return best_score_; }

 private:
  int best_ = -1;
  int ties_ = 0;
  double best_score_ = -std::numeric_limits<double>::infinity();
};

// UCB1 score of an action with n visits, mean q, under a node with total
// visits: +inf when unvisited (docs/solvers.md §Shared.5), ln is the natural log.
inline double ucb1(double q, std::int64_t n, double log_total, double c) {
  if (n == 0) return std::numeric_limits<double>::infinity();
  return q + c * std::sqrt(log_total / static_cast<double>(n));
}

// The final action of a tree search: the largest mean return among the
// visited root actions, ties at random; a uniformly random action, flagged as
// a fallback, when no action was visited. Fills stats.root_q and root_weight
// (already sized to num_actions: NaN and 0 stay for unvisited actions).
// visits(a) and q(a) read the solver's root statistics; q is asked only when
// visits(a) > 0.
template <class Visits, class MeanReturn>
void choose_root_action(PlanStats& stats, int num_actions, Rng& rng, Visits visits, MeanReturn q) {
  RandomArgmax best;
  for (int a = 0; a < num_actions; ++a) {
    const std::int64_t n = visits(a);
    const auto i = static_cast<std::size_t>(a);
    stats.root_weight[i] = static_cast<double>(n);
    if (n == 0) continue;
    const double value = q(a);
    stats.root_q[i] = value;
    best.offer(a, value, rng);
  }
  stats.action = best.best();
  if (stats.action < 0) {
    stats.fallback_action = true;
    stats.action = static_cast<int>(rng.below(static_cast<std::uint64_t>(num_actions)));
  }
}

}  // namespace labecop::tree_search
