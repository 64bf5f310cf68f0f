// LABECOP's episode reuse across real steps, an opt-in extension (docs/solvers.md §LABECOP.8):
// after the real step (a*, o*) the episodes under root.child[a*] become an importance sample
// of the new belief, each re-weighted by Z(o* | s_2, a*), and stay in the store, one depth
// shallower, for the next plan() on that belief. Runs once per real step, never while planning.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "labecop/error.hpp"
#include "labecop/solvers/labecop.hpp"

namespace labecop {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();

// Identifies the belief update() prepared the store for: plan() on any other one starts afresh.
std::uint64_t belief_fingerprint(const ParticleBelief& b) {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL ^ b.size();
  const auto mix = [&h](double x) {
    h ^= std::bit_cast<std::uint64_t>(x);
    h *= 0xff51afd7ed558ccdULL;
    h ^= h >> 33;
  };
  for (double x : b.states()) mix(x);
  for (double x : b.log_weights()) mix(x);
  return h;
}
}  // namespace

void LabecopPlanner::update(int action, std::span<const double> o, const ParticleBelief& updated) {
  const bool from_search = store_is_search_;
  store_is_search_ = reuse_ready_ = false;
  reuse_ess_ = 0.0;
  if (!options_.reuse_episodes || !from_search) return;
  if (action < 0 || action >= num_actions_ || o.size() != obs_dim_ || updated.empty() ||
      updated.state_dim() != model_.state_dim())
    return;
  // Nothing of the store can be used when the run has no step left to plan for.
  if (steps_left_ <= 1) return;
  const std::int32_t v = nodes_[0].child[static_cast<std::size_t>(action)];
  if (v < 0) return;

  // Step 3-4: one SIR correction with the real observation, normalised over kept episodes.
  const double top = reuse_log_weights(nodes_[static_cast<std::size_t>(v)], action, o);
  if (top == kNegInf) return;
  const Node& vn = nodes_[static_cast<std::size_t>(v)];
  double sum1 = 0.0, sum2 = 0.0;
  for (std::size_t k = 0; k < vn.parent.size(); ++k) {
    if (reuse_logw_[k] == kNegInf) continue;
    const double w = std::exp(reuse_logw_[k] - top);
    const double n = vn.count[k] - vn.ended[k];
    sum1 += n * w;
    sum2 += n * w * w;
  }
  reuse_ess_ = sum1 * sum1 / sum2;
  if (reuse_ess_ < options_.min_reuse_ess) return;

  // A fresh episode carries its particle's w0 = exp(lw - max lw), 1 for the SIR belief: the
  // reused set gets ESS times the mean fresh w0, as much mass as ESS fresh episodes.
  const auto lw = updated.log_weights();
  const double lw_top = *std::max_element(lw.begin(), lw.end());
  double mean_w0 = 0.0;
  for (double x : lw) mean_w0 += std::exp(x - lw_top);
  mean_w0 /= static_cast<double>(lw.size());
  // w0_k = ESS · m · exp(lw_k - top) / sum1, in logs.
  rebuild_from(v, updated, std::log(reuse_ess_ * mean_w0) - std::log(sum1) - top);

  reuse_ready_ = true;
  reuse_fingerprint_ = belief_fingerprint(updated);
  reuse_steps_left_ = steps_left_ - 1;
}

double LabecopPlanner::reuse_log_weights(const Node& v, int action, std::span<const double> o) {
  // ln w0 + ln Z(o* | s, a*) per class of v; -inf for classes all of whose episodes end at
  // depth 2 (terminal states among them: an episode stops at a terminal step).
  const bool informative = model_.is_observation_informative(action);
  reuse_logw_.assign(v.parent.size(), kNegInf);
  double top = kNegInf;
  for (std::size_t k = 0; k < v.parent.size(); ++k) {
    if (!(v.count[k] > v.ended[k])) continue;
    double log_z = 0.0;
    if (informative)
      log_z = v.pred_ok[k]
                  ? class_log_density(v, k, o)
                  : checked_log_density(model_.obs_log_density(stored_state(v.state[k]), action, o),
                                        model_, action);
    const double x = root_log_w0_[v.parent[k]] + log_z;
    reuse_logw_[k] = x;
    top = std::max(top, x);
  }
  return top;
}

void LabecopPlanner::rebuild_from(std::int32_t v, const ParticleBelief& updated, double log_scale) {
  // Step 5-6: the new root's classes are the particles of `updated`, then the kept classes of
  // v (their states: s_2 of the kept episodes) with w0_k; v's subtree moves up one depth.
  const Node& vn = nodes_[static_cast<std::size_t>(v)];
  const std::size_t particles = updated.size();
  const auto lw = updated.log_weights();
  const double lw_top = *std::max_element(lw.begin(), lw.end());
  root_log_w0_.resize(particles);
  root_states_.clear();
  for (std::size_t i = 0; i < particles; ++i) {
    root_log_w0_[i] = lw[i] - lw_top;
    const auto s = updated.state(i);
    root_states_.insert(root_states_.end(), s.begin(), s.end());
  }
  reused_root_log_w0_.clear();
  reused_root_states_.clear();
  class_map_.assign(vn.parent.size(), 0);
  for (std::size_t k = 0; k < vn.parent.size(); ++k) {
    if (reuse_logw_[k] == kNegInf) continue;
    class_map_[k] = static_cast<std::uint32_t>(particles + reused_root_log_w0_.size());
    reused_root_log_w0_.push_back(reuse_logw_[k] + log_scale);
    const auto s = stored_state(vn.state[k]);
    reused_root_states_.insert(reused_root_states_.end(), s.begin(), s.end());
  }
  root_log_w0_.insert(root_log_w0_.end(), reused_root_log_w0_.begin(), reused_root_log_w0_.end());
  root_states_.insert(root_states_.end(), reused_root_states_.begin(), reused_root_states_.end());

  // Breadth-first order of v's subtree without v: node_order_[i] becomes node i + 1.
  node_map_.assign(num_nodes_, -1);
  node_order_.clear();
  for (const std::int32_t c : vn.child)
    if (c >= 0) node_order_.push_back(c);
  for (std::size_t i = 0; i < node_order_.size(); ++i) {
    node_map_[static_cast<std::size_t>(node_order_[i])] = static_cast<std::int32_t>(i + 1);
    for (const std::int32_t c : nodes_[static_cast<std::size_t>(node_order_[i])].child)
      if (c >= 0) node_order_.push_back(c);
  }
  const std::size_t kept_nodes = node_order_.size() + 1;
  if (spare_nodes_.size() < kept_nodes) spare_nodes_.resize(kept_nodes);
  // The new root: an empty node 0 (its classes are root_log_w0_).
  Node& root = spare_nodes_[0];
  init_node(root, 1, -1, -1);

  spare_arena_.clear();
  for (std::size_t i = 0; i < node_order_.size(); ++i) {
    const auto old = static_cast<std::size_t>(node_order_[i]);
    const bool below_v = nodes_[old].parent_node == v;
    Node& n = spare_nodes_[i + 1];
    std::swap(n, nodes_[old]);  // keeps both buffers' capacity for later steps
    n.depth -= 1;               // never past the new depth limit: see docs/solvers.md §LABECOP.8
    n.parent_node = below_v ? 0 : node_map_[static_cast<std::size_t>(n.parent_node)];
    for (std::int32_t& c : n.child)
      if (c >= 0) c = node_map_[static_cast<std::size_t>(c)];
    for (std::uint32_t& id : n.state) {
      const auto s = stored_state(id);
      id = static_cast<std::uint32_t>(spare_arena_.size() / dim_);
      spare_arena_.insert(spare_arena_.end(), s.begin(), s.end());
    }
    if (below_v) {
      root.child[static_cast<std::size_t>(n.via_action)] = static_cast<std::int32_t>(i + 1);
      for (std::uint32_t& p : n.parent) p = class_map_[p];
    }
  }
  std::swap(nodes_, spare_nodes_);
  std::swap(arena_, spare_arena_);
  num_nodes_ = kept_nodes;
  if (options_.merge_histories)
    for (std::size_t u = 1; u < num_nodes_; ++u)
      if (nodes_[u].parent_node == 0) rehash(nodes_[u]);  // their parent classes changed

  // The kept episodes, in their old order; each one's w0 is that of its new root class.
  spare_log_w0_.clear();
  spare_end_.clear();
  for (const EpisodeEnd& e : episode_end_) {
    if (e.node >= node_map_.size() || node_map_[e.node] < 0) continue;
    std::size_t u = static_cast<std::size_t>(node_map_[e.node]);
    std::uint32_t k = e.cls;
    spare_end_.push_back({static_cast<std::uint32_t>(u), k});
    for (; nodes_[u].parent_node != 0; u = static_cast<std::size_t>(nodes_[u].parent_node))
      k = nodes_[u].parent[k];
    spare_log_w0_.push_back(root_log_w0_[nodes_[u].parent[k]]);
  }
  std::swap(episode_end_, spare_end_);
  std::swap(episode_log_w0_, spare_log_w0_);

  // Root aggregates as insert_episode() keeps them, now with unequal w0.
  std::fill(root_wsum_.begin(), root_wsum_.end(), 0.0);
  std::fill(root_ssum_.begin(), root_ssum_.end(), 0.0);
  std::fill(root_count_.begin(), root_count_.end(), 0);
  for (std::size_t a = 0; a < root_wsum_.size(); ++a) {
    if (nodes_[0].child[a] < 0) continue;
    const Node& c = nodes_[static_cast<std::size_t>(nodes_[0].child[a])];
    for (std::size_t j = 0; j < c.parent.size(); ++j) {
      const double w0 = std::exp(root_log_w0_[c.parent[j]]);
      root_wsum_[a] += w0 * c.count[j];
      root_ssum_[a] += w0 * c.parent_value[j];
      root_count_[a] += static_cast<std::size_t>(c.count[j]);
    }
  }
  root_wtot_ = 0.0;
  for (double x : episode_log_w0_) root_wtot_ += std::exp(x);
  root_entries_ = episode_log_w0_.size();
  root_ended_ = 0;  // a kept episode goes on past the new root
}

bool LabecopPlanner::take_reused(const ParticleBelief& belief, int steps_left) {
  if (!reuse_ready_) return false;
  reuse_ready_ = false;
  // Only the belief and step update() prepared for: else the store belongs to another search.
  return std::max(1, steps_left) == reuse_steps_left_ &&
         belief.size() + reused_root_log_w0_.size() == root_log_w0_.size() &&
         belief.state_dim() == model_.state_dim() &&
         belief_fingerprint(belief) == reuse_fingerprint_;
}

void LabecopPlanner::append_reused_roots() {
  root_log_w0_.insert(root_log_w0_.end(), reused_root_log_w0_.begin(), reused_root_log_w0_.end());
  root_states_.insert(root_states_.end(), reused_root_states_.begin(), reused_root_states_.end());
  // The relative c's spread of returns: the kept episodes' root returns, one mean per class.
  for (const std::int32_t c : nodes_[0].child) {
    if (c < 0) continue;
    const Node& n = nodes_[static_cast<std::size_t>(c)];
    for (std::size_t j = 0; j < n.parent.size(); ++j)
      exploration_.observe_return(n.parent_value[j] / n.count[j]);
  }
}

}  // namespace labecop
