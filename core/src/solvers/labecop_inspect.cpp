// LABECOP's introspection for tests and tools: the store's invariants, the
// entries and statistics of the belief after a given prefix, and one stored
// episode (docs/labecop.md). Nothing here runs while planning.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "labecop/error.hpp"
#include "labecop/solvers/labecop.hpp"

namespace labecop {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
}  // namespace

std::string LabecopPlanner::check_invariants() const {
  if (episode_end_.size() != episode_log_w0_.size())
    return "the store does not hold one end record per episode";
  // Episodes through each class: those ending there plus those of its child classes.
  std::vector<std::vector<double>> through(num_nodes_);
  through[0].assign(root_log_w0_.size(), 0.0);
  for (std::size_t u = 1; u < num_nodes_; ++u) through[u].assign(nodes_[u].parent.size(), 0.0);
  double ended = static_cast<double>(root_ended_);
  for (std::size_t u = 1; u < num_nodes_; ++u) {
    const Node& n = nodes_[u];
    const std::string where = "node " + std::to_string(u);
    if (n.parent_node < 0 || static_cast<std::size_t>(n.parent_node) >= num_nodes_)
      return where + ": no parent node";
    const Node& p = nodes_[static_cast<std::size_t>(n.parent_node)];
    if (p.child[static_cast<std::size_t>(n.via_action)] != static_cast<std::int32_t>(u))
      return where + ": not the child of its parent for its action";
    if (n.depth != p.depth + 1) return where + ": depth is not the parent's depth + 1";
    std::set<std::pair<std::uint32_t, std::vector<std::uint64_t>>> keys;
    for (std::size_t k = 0; k < n.parent.size(); ++k) {
      if (n.parent[k] >= through[static_cast<std::size_t>(n.parent_node)].size())
        return where + ": class with a parent class that does not exist";
      if (!(n.count[k] >= 1.0) || n.ended[k] > n.count[k])
        return where + ": class with no episode or more ended episodes than episodes";
      through[static_cast<std::size_t>(n.parent_node)][n.parent[k]] += n.count[k];
      ended += n.ended[k];
      std::vector<std::uint64_t> bits;
      for (double x : stored_state(n.state[k])) bits.push_back(std::bit_cast<std::uint64_t>(x));
      if (!keys.emplace(n.parent[k], bits).second && options_.merge_histories)
        return where + ": two classes with the same parent class and state";
    }
  }
  for (std::size_t u = 1; u < num_nodes_; ++u)
    for (std::size_t k = 0; k < nodes_[u].parent.size(); ++k)
      if (through[u][k] + nodes_[u].ended[k] != nodes_[u].count[k])
        return "node " + std::to_string(u) + ": class count is not its ended + children's";
  double from_root = static_cast<double>(root_ended_);
  for (double c : through[0]) from_root += c;
  if (from_root != static_cast<double>(episode_log_w0_.size()) ||
      ended != static_cast<double>(episode_log_w0_.size()))
    return "the root's children do not hold every episode once";
  return check_root_weights();
}

std::string LabecopPlanner::check_root_weights() const {
  // The incremental root aggregates against the store, with w0 per root class (unequal once
  // episodes are reused, docs/solvers.md §LABECOP.8).
  const auto close = [](double x, double y) {
    return std::abs(x - y) <= 1e-9 * std::max({1.0, std::abs(x), std::abs(y)});
  };
  if (root_entries_ != episode_log_w0_.size()) return "root entries are not the episode count";
  double wtot = 0.0;
  for (std::size_t e = 0; e < episode_end_.size(); ++e) {
    std::size_t u = episode_end_[e].node;
    std::uint32_t k = episode_end_[e].cls;
    for (; u != 0; u = static_cast<std::size_t>(nodes_[u].parent_node)) k = nodes_[u].parent[k];
    if (k >= root_log_w0_.size() || episode_log_w0_[e] != root_log_w0_[k])
      return "episode " + std::to_string(e) + ": w0 is not its root class's";
    wtot += std::exp(episode_log_w0_[e]);
  }
  if (!close(wtot, root_wtot_)) return "W(b) at the root is not the sum of the episodes' w0";
  for (std::size_t a = 0; a < root_wsum_.size(); ++a) {
    double wsum = 0.0, ssum = 0.0, count = 0.0;
    if (nodes_[0].child[a] >= 0) {
      const Node& c = nodes_[static_cast<std::size_t>(nodes_[0].child[a])];
      for (std::size_t j = 0; j < c.parent.size(); ++j) {
        const double w0 = std::exp(root_log_w0_[c.parent[j]]);
        wsum += w0 * c.count[j];
        ssum += w0 * c.parent_value[j];
        count += c.count[j];
      }
    }
    const std::string where = "root action " + std::to_string(a);
    if (count != static_cast<double>(root_count_[a])) return where + ": entry count";
    if (!close(wsum, root_wsum_[a]) || !close(ssum, root_ssum_[a]))
      return where + ": W(b, a) or the sum of w0·V is not the store's";
  }
  return {};
}

std::size_t LabecopPlanner::walk_prefix(std::span<const int> actions,
                                        std::span<const double> observations) {
  if (depth_.size() < actions.size() + 2) depth_.resize(actions.size() + 2);
  std::size_t node = 0;
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const std::int32_t child = nodes_[node].child[static_cast<std::size_t>(actions[i])];
    if (child < 0) return kNoNode;
    extract_into(i == 0 ? root_logw() : std::span<const double>(depth_[i].logw),
                 nodes_[static_cast<std::size_t>(child)], actions[i],
                 observations.subspan(i * obs_dim_, obs_dim_), depth_[i + 1]);
    node = static_cast<std::size_t>(child);
  }
  return node;
}

std::vector<std::pair<std::uint32_t, double>> LabecopPlanner::extract(
    std::span<const int> actions, std::span<const double> observations) {
  std::vector<std::pair<std::uint32_t, double>> out;
  const std::size_t node = walk_prefix(actions, observations);
  if (node == kNoNode) return out;
  const DepthScratch& last = depth_[actions.size()];
  for (std::uint32_t e = 0; e < episode_end_.size(); ++e) {
    if (actions.empty()) {
      out.emplace_back(e, episode_log_w0_[e]);
      continue;
    }
    // The episode's class at the prefix's depth, if the episode reaches it.
    std::size_t u = episode_end_[e].node;
    std::uint32_t k = episode_end_[e].cls;
    while (nodes_[u].depth > nodes_[node].depth) {
      k = nodes_[u].parent[k];
      u = static_cast<std::size_t>(nodes_[u].parent_node);
    }
    if (u == node && last.logw[k] != kNegInf) out.emplace_back(e, last.logw[k]);
  }
  return out;
}

BeliefStats LabecopPlanner::belief_stats(std::span<const int> actions,
                                         std::span<const double> observations) {
  const std::size_t node = walk_prefix(actions, observations);
  if (node == kNoNode) return {};
  DepthScratch& last = depth_[actions.size()];
  if (actions.empty())
    load_root_stats(last.stats);
  else
    compute_stats(nodes_[node], last);
  return last.stats;
}

void LabecopPlanner::stored_episode(std::uint32_t episode, std::vector<double>& states,
                                    std::vector<int>& actions) const {
  states.clear();
  actions.clear();
  if (episode >= episode_end_.size())
    throw Error(ErrorCode::not_found, "no stored episode " + std::to_string(episode));
  // Walk up from the class the episode ends in, then reverse.
  std::size_t u = episode_end_[episode].node;
  std::uint32_t k = episode_end_[episode].cls;
  for (; u != 0; u = static_cast<std::size_t>(nodes_[u].parent_node)) {
    const auto s = stored_state(nodes_[u].state[k]);
    states.insert(states.begin(), s.begin(), s.end());
    actions.insert(actions.begin(), nodes_[u].via_action);
    k = nodes_[u].parent[k];
  }
  const auto s0 = root_states_.begin() + static_cast<std::ptrdiff_t>(k * dim_);
  states.insert(states.begin(), s0, s0 + static_cast<std::ptrdiff_t>(dim_));
}

}  // namespace labecop
