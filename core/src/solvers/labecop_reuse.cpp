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
#include "labecop_kernels.hpp"

namespace labecop {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr std::uint32_t kDroppedClass = std::numeric_limits<std::uint32_t>::max();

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
  const double log_scale = std::log(reuse_ess_ * mean_w0) - std::log(sum1) - top;
  // Step 8: over the cap, systematic resampling of the kept units (docs/solvers.md §LABECOP.8).
  const std::int64_t cap = options_.max_reused_episodes == LabecopOptions::kCapFreshEpisodes
                               ? stats_.episodes
                               : options_.max_reused_episodes;
  const double kept = sum_kept(vn);
  reuse_before_cap_ = static_cast<std::size_t>(kept);
  const bool thin = cap > 0 && kept > static_cast<double>(cap);
  if (thin) thin_units(v, log_scale, std::log(reuse_ess_ * mean_w0), cap);
  rebuild_from(v, updated, log_scale, thin);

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

double LabecopPlanner::sum_kept(const Node& v) const {
  double kept = 0.0;
  for (std::size_t k = 0; k < v.parent.size(); ++k)
    if (reuse_logw_[k] != kNegInf) kept += v.count[k] - v.ended[k];
  return kept;
}

void LabecopPlanner::thin_units(std::int32_t v, double log_scale, double log_total,
                                std::int64_t cap) {
  // The units are the classes of v's children (the new depth-2 classes), a unit of count n
  // standing for n episodes of weight w. The cap's points (u + t) · W / cap fall on the units'
  // masses n w laid end to end; a unit with m points keeps p = min(m, n) of its episodes
  // (pick_classes), each with w' = m · W / (cap · p): E[m] W / cap = n w, and Σ m = cap keeps
  // the mass W exactly (docs/solvers.md §LABECOP.8 step 8).
  const Node& vn = nodes_[static_cast<std::size_t>(v)];
  unit_base_.assign(static_cast<std::size_t>(num_actions_) + 1, 0);
  unit_mass_.clear();
  for (std::size_t a = 0; a < vn.child.size(); ++a) {
    if (vn.child[a] >= 0) {
      const Node& c = nodes_[static_cast<std::size_t>(vn.child[a])];
      for (std::size_t j = 0; j < c.parent.size(); ++j)  // n w / W
        unit_mass_.push_back(c.count[j] *
                             std::exp(reuse_logw_[c.parent[j]] + log_scale - log_total));
    }
    unit_base_[a + 1] = unit_mass_.size();
  }
  unit_log_w0_.assign(unit_mass_.size(), kNegInf);
  unit_points_.assign(unit_mass_.size(), 0.0);
  double total = 0.0;
  for (double x : unit_mass_) total += x;
  const double points = static_cast<double>(cap), u = rng_.uniform();
  const double log_point = log_total - std::log(points);  // W / cap
  double cum = 0.0, taken = 0.0;
  for (std::size_t a = 0; a < vn.child.size(); ++a) {
    if (vn.child[a] < 0) continue;
    const Node& c = nodes_[static_cast<std::size_t>(vn.child[a])];
    for (std::size_t j = 0; j < c.parent.size(); ++j) {
      const std::size_t i = unit_base_[a] + j;
      cum += unit_mass_[i];
      // Points below cum; the last unit takes what rounding left over.
      const double below = i + 1 == unit_mass_.size()
                               ? points
                               : std::min(points, std::ceil(cum * points / total - u));
      const double m = std::max(0.0, below - taken);
      taken += m;
      unit_points_[i] = m;
      if (m > 0.0) unit_log_w0_[i] = std::log(m / std::min(m, c.count[j])) + log_point;
    }
  }
}

void LabecopPlanner::pick_classes(std::int32_t v, bool thin) {
  // Per old node of v's subtree, per class: the episodes kept through it (pick_), of them
  // those that end there (pick_ended_), and its new index or kDroppedClass. Without thinning
  // everything is kept. With it a unit keeps p = min(m, n) episodes, and a class keeping p of
  // its c episodes hands them down by systematic sampling with its own offset over its ended
  // episodes, then its child classes in order: each episode is kept with probability p / c,
  // so the deeper beliefs stay unbiased too. The store sums episodes' values per class, so a
  // kept class keeps the share p / c of its value sum (its mean value, an unbiased estimate).
  class_base_.assign(num_nodes_ + 1, 0);
  class_new_.clear();
  pick_.clear();
  pick_ended_.clear();
  pick_cursor_.clear();
  pick_offset_.clear();
  kept_classes_.assign(num_nodes_, 0);
  // Kept among the first x of a class's c episodes, p kept, offset off: ceil(x p / c - off).
  const auto kept_below = [](double x, double p, double c, double off) {
    return p == c ? x : std::clamp(std::ceil(x * p / c - off), 0.0, p);
  };
  for (const std::int32_t u : node_order_) {
    const Node& n = nodes_[static_cast<std::size_t>(u)];
    class_base_[static_cast<std::size_t>(u)] = class_new_.size();
    const bool unit = n.parent_node == v;
    const std::size_t pb = class_base_[static_cast<std::size_t>(n.parent_node)];
    std::uint32_t kept = 0;
    for (std::size_t k = 0; k < n.parent.size(); ++k) {
      double p = n.count[k];
      if (thin && unit) {
        p = std::min(unit_points_[unit_base_[static_cast<std::size_t>(n.via_action)] + k], p);
      } else if (thin) {
        const std::size_t q = pb + n.parent[k];
        const double c = nodes_[static_cast<std::size_t>(n.parent_node)].count[n.parent[k]];
        const double from = pick_cursor_[q];
        pick_cursor_[q] += n.count[k];
        p = pick_[q] == 0.0 ? 0.0
                            : kept_below(pick_cursor_[q], pick_[q], c, pick_offset_[q]) -
                                  kept_below(from, pick_[q], c, pick_offset_[q]);
      }
      // This class's own offset, drawn only when it hands down part of its episodes.
      const double offset = p > 0.0 && p < n.count[k] ? rng_.uniform() : 0.0;
      pick_.push_back(p);
      pick_ended_.push_back(p == 0.0 ? 0.0 : kept_below(n.ended[k], p, n.count[k], offset));
      pick_cursor_.push_back(n.ended[k]);
      pick_offset_.push_back(offset);
      class_new_.push_back(p > 0.0 ? kept++ : kDroppedClass);
    }
    kept_classes_[static_cast<std::size_t>(u)] = kept;
  }
}

void LabecopPlanner::compact_classes(Node& n, std::size_t base) {
  // Moves the kept classes to their new indices, in order, with their kept episodes.
  constexpr std::size_t lanes = kernels::kPredLanes;
  const std::size_t block = kernels::pred_block(obs_dim_);
  std::size_t kept = 0;
  n.all_pred_ok = true;
  n.unit_count = true;
  n.ended_classes.clear();
  const std::size_t classes = n.parent.size();
  for (std::size_t k = 0; k < classes; ++k) {
    if (class_new_[base + k] == kDroppedClass) continue;
    const std::size_t to = kept++;
    const double p = pick_[base + k];
    n.parent[to] = n.parent[k];
    n.state[to] = n.state[k];
    n.parent_value[to] = p == n.count[k] ? n.parent_value[k] : n.parent_value[k] * p / n.count[k];
    n.count[to] = p;
    n.ended[to] = pick_ended_[base + k];
    n.pred_ok[to] = n.pred_ok[k];
    for (std::size_t row = 0; row < 2 * obs_dim_ + 1; ++row)
      n.pred[(to / lanes) * block + row * lanes + to % lanes] =
          n.pred[(k / lanes) * block + row * lanes + k % lanes];
    n.all_pred_ok = n.all_pred_ok && n.pred_ok[to] != 0;
    if (n.count[to] > 1.0) n.unit_count = false;
    if (n.ended[to] > 0.0) n.ended_classes.push_back(static_cast<std::uint32_t>(to));
  }
  for (auto* x : {&n.count, &n.ended, &n.parent_value}) x->resize(kept);
  n.parent.resize(kept);
  n.state.resize(kept);
  n.pred_ok.resize(kept);
  // Whole blocks; the lanes past the last class are zero so the kernels read finite values.
  n.pred.resize((kept + lanes - 1) / lanes * block);
  for (std::size_t k = kept; k % lanes != 0; ++k)
    for (std::size_t row = 0; row < 2 * obs_dim_ + 1; ++row)
      n.pred[(k / lanes) * block + row * lanes + k % lanes] = 0.0;
}

void LabecopPlanner::rebuild_from(std::int32_t v, const ParticleBelief& updated, double log_scale,
                                  bool thin) {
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
  const auto add_root = [&](double log_w0, std::uint32_t state) {
    reused_root_log_w0_.push_back(log_w0);
    const auto s = stored_state(state);
    reused_root_states_.insert(reused_root_states_.end(), s.begin(), s.end());
  };
  if (!thin) {
    for (std::size_t k = 0; k < vn.parent.size(); ++k) {
      if (reuse_logw_[k] == kNegInf) continue;
      class_map_[k] = static_cast<std::uint32_t>(particles + reused_root_log_w0_.size());
      add_root(reuse_logw_[k] + log_scale, vn.state[k]);
    }
  } else {
    // One root class per kept unit, its state the unit's s_2: units from one class of v got
    // different weights.
    for (std::size_t a = 0; a < vn.child.size(); ++a) {
      if (vn.child[a] < 0) continue;
      const Node& c = nodes_[static_cast<std::size_t>(vn.child[a])];
      for (std::size_t j = 0; j < c.parent.size(); ++j)
        if (const double w = unit_log_w0_[unit_base_[a] + j]; w != kNegInf)
          add_root(w, vn.state[c.parent[j]]);
    }
  }
  root_log_w0_.insert(root_log_w0_.end(), reused_root_log_w0_.begin(), reused_root_log_w0_.end());
  root_states_.insert(root_states_.end(), reused_root_states_.begin(), reused_root_states_.end());

  // Breadth-first order of v's subtree without v and without the nodes thinning emptied:
  // node_order_[i] becomes node i + 1.
  node_map_.assign(num_nodes_, -1);
  node_order_.clear();
  for (const std::int32_t c : vn.child)
    if (c >= 0) node_order_.push_back(c);
  for (std::size_t i = 0; i < node_order_.size(); ++i)
    for (const std::int32_t c : nodes_[static_cast<std::size_t>(node_order_[i])].child)
      if (c >= 0) node_order_.push_back(c);
  pick_classes(v, thin);
  std::erase_if(node_order_,
                [&](std::int32_t u) { return kept_classes_[static_cast<std::size_t>(u)] == 0; });
  for (std::size_t i = 0; i < node_order_.size(); ++i)
    node_map_[static_cast<std::size_t>(node_order_[i])] = static_cast<std::int32_t>(i + 1);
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
    if (thin) {
      // Parent classes first, while the parent node still has its old numbering in class_new_.
      if (below_v) {
        for (std::uint32_t& p : n.parent) p = 0;  // set below, per kept unit
      } else {
        const std::size_t pb = class_base_[static_cast<std::size_t>(n.parent_node)];
        for (std::uint32_t& p : n.parent)
          if (class_new_[pb + p] != kDroppedClass) p = class_new_[pb + p];
      }
      compact_classes(n, class_base_[old]);
    }
    n.depth -= 1;  // never past the new depth limit: see docs/solvers.md §LABECOP.8
    n.parent_node = below_v ? 0 : node_map_[static_cast<std::size_t>(n.parent_node)];
    for (std::int32_t& c : n.child)
      if (c >= 0) c = node_map_[static_cast<std::size_t>(c)];  // -1 if thinning emptied it
    for (std::uint32_t& id : n.state) {
      const auto s = stored_state(id);
      id = static_cast<std::uint32_t>(spare_arena_.size() / dim_);
      spare_arena_.insert(spare_arena_.end(), s.begin(), s.end());
    }
    if (below_v) {
      const auto a = static_cast<std::size_t>(n.via_action);
      root.child[a] = static_cast<std::int32_t>(i + 1);
      if (!thin) {
        for (std::uint32_t& p : n.parent) p = class_map_[p];
      } else {
        // The kept units in the order the root classes were made (action, then class).
        std::uint32_t first = static_cast<std::uint32_t>(particles);
        for (std::size_t b = 0; b < a; ++b)
          for (std::size_t j = unit_base_[b]; j < unit_base_[b + 1]; ++j)
            first += unit_log_w0_[j] != kNegInf ? 1 : 0;
        for (std::size_t j = 0; j < n.parent.size(); ++j)
          n.parent[j] = first + static_cast<std::uint32_t>(j);
      }
    }
  }
  std::swap(nodes_, spare_nodes_);
  std::swap(arena_, spare_arena_);
  num_nodes_ = kept_nodes;
  if (options_.merge_histories)
    for (std::size_t u = 1; u < num_nodes_; ++u)  // their parent classes (or classes) changed
      if (thin || nodes_[u].parent_node == 0) rehash(nodes_[u]);

  // The kept episodes, in their old order; each one's w0 is that of its new root class.
  spare_log_w0_.clear();
  spare_end_.clear();
  for (const EpisodeEnd& e : episode_end_) {
    if (e.node >= node_map_.size() || node_map_[e.node] < 0) continue;
    std::size_t u = static_cast<std::size_t>(node_map_[e.node]);
    std::uint32_t k = e.cls;
    if (thin) {
      // The first pick_ended_ of the episodes that end in the class stay (they are alike).
      const std::size_t q = class_base_[e.node] + e.cls;
      if (class_new_[q] == kDroppedClass || !(pick_ended_[q] > 0.0)) continue;
      pick_ended_[q] -= 1.0;
      k = class_new_[q];
    }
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
