#include "labecop/leaf.hpp"

#include <algorithm>

namespace labecop {

LeafEstimator::LeafEstimator(const Model& model, int max_depth)
    : model_(model),
      heuristic_(model.find<LeafHeuristic>()),
      rollout_(model.find<RolloutPolicy>()),
      max_depth_(max_depth) {
  s_.resize(static_cast<std::size_t>(model.state_dim()));
  s_next_.resize(s_.size());
  o_.resize(static_cast<std::size_t>(model.obs_dim()));
}

template <class ChooseAction, class Observe>
double LeafEstimator::rollout(std::span<const double> s, int depth, Rng& rng, ChooseAction choose,
                              Observe observe) {
  const int steps = std::max(0, max_depth_ - depth + 1);
  std::copy(s.begin(), s.end(), s_.begin());
  double value = 0.0, discount = 1.0;
  for (int t = 0; t < steps; ++t) {
    int a = choose();
    if (a < 0) a = static_cast<int>(rng.below(static_cast<std::uint64_t>(model_.num_actions())));
    const StepResult r = model_.step(s_, a, rng, s_next_, o_);
    value += discount * r.reward;
    discount *= model_.discount();
    if (r.terminal) break;
    observe(a);
    s_.swap(s_next_);
  }
  return value;
}

double LeafEstimator::operator()(std::span<const double> s, int a_prev, int depth, Rng& rng) {
  if (model_.is_terminal(s)) return 0.0;
  if (heuristic_) return heuristic_->heuristic(s, a_prev, depth);
  return rollout(
      s, depth, rng, [&] { return rollout_ ? rollout_->rollout_action(s_, rng) : -1; },
      [](int) {});
}

double LeafEstimator::history_rollout(const HistoryPolicy& policy, bool preferred, bool legal,
                                      std::span<const double> s, std::span<double> summary,
                                      int depth, Rng& rng) {
  if (model_.is_terminal(s)) return 0.0;
  preferred_.resize(static_cast<std::size_t>(model_.num_actions()));
  const auto draw = [&](int n) {
    return preferred_[static_cast<std::size_t>(rng.below(static_cast<std::uint64_t>(n)))];
  };
  return rollout(
      s, depth, rng,
      [&] {
        if (preferred)
          if (const int n = policy.preferred_actions(summary, preferred_); n > 0) return draw(n);
        if (legal)
          if (const int n = policy.legal_actions(summary, preferred_); n > 0) return draw(n);
        return -1;
      },
      [&](int a) { policy.extend(summary, a, o_); });
}

}  // namespace labecop
