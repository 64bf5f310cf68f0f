// LABECOP's double_max backup (docs/solvers.md §LABECOP.5). The maximum over
// actions of weighted averages is biased upwards, and below an informative
// observation each action's average rests on a few heavy entries, different
// ones per action: the backed-up value of a SCAN is optimistic
// (docs/results.md §"Does LABECOP get worse with more episodes?"). The double
// estimator (van Hasselt, "Double Q-learning", NeurIPS 2010) picks the action on
// one half of the samples and values it on the other, which removes that
// selection bias (its own is downwards); both directions are averaged.
#include <algorithm>
#include <cmath>
#include <limits>

#include "labecop/solvers/labecop.hpp"

namespace labecop {

double LabecopPlanner::double_max(const DepthScratch& at, double self_value) {
  constexpr double kNegInf = -std::numeric_limits<double>::infinity();
  const Node& node = nodes_[static_cast<std::size_t>(at.node)];
  const auto actions = static_cast<std::size_t>(num_actions_);
  // Per action: W and Σ w·V of half 0 and of half 1, on the scale of the larger of the
  // depth's shift and the own weight (the own state generated the observation).
  halves_.assign(4 * actions, 0.0);
  const double shift = std::max(at.shift, at.self_logw);
  if (shift == kNegInf) return self_value;
  for (std::size_t a = 0; a < actions; ++a) {
    if (node.child[a] < 0) continue;
    const Node& c = nodes_[static_cast<std::size_t>(node.child[a])];
    // Halves by class: a class's episodes share one history, so they stay together.
    for (std::size_t j = 0; j < c.parent.size(); ++j) {
      const double lw = at.logw[c.parent[j]];
      if (lw == kNegInf) continue;
      const double w = std::exp(lw - shift);
      double* h = halves_.data() + 4 * a + 2 * (j & 1);
      h[0] += w * c.count[j];
      h[1] += w * c.parent_value[j];
    }
  }
  if (at.self_logw > kNegInf) {  // the own sample joins half 0, as backed_up_max folds it in
    const double own = std::exp(at.self_logw - shift);
    double* h = halves_.data() + 4 * static_cast<std::size_t>(at.action);
    h[0] += own;
    h[1] += own * self_value;
  }
  double best0 = kNegInf, best1 = kNegInf;
  std::size_t arg0 = actions, arg1 = actions;
  for (std::size_t a = 0; a < actions; ++a) {
    const double* h = halves_.data() + 4 * a;
    if (!(h[0] > 0.0 && h[2] > 0.0)) continue;  // an action valued on both halves only
    if (h[1] / h[0] > best0) best0 = h[1] / h[0], arg0 = a;
    if (h[3] / h[2] > best1) best1 = h[3] / h[2], arg1 = a;
  }
  if (arg0 == actions) return backed_up_max(at.stats, at.action, at.self_logw, self_value);
  const double* h0 = halves_.data() + 4 * arg1;  // half 1's choice valued on half 0
  const double* h1 = halves_.data() + 4 * arg0;  // half 0's choice valued on half 1
  return 0.5 * (h0[1] / h0[0] + h1[3] / h1[2]);
}

}  // namespace labecop
