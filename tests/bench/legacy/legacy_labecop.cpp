#include "legacy_labecop.hpp"

#include <algorithm>
#include <cmath>

#include "labecop/error.hpp"

namespace labecop::legacy {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr double kHalfLog2Pi = 0.91893853320467274178;
}  // namespace

void BeliefStats::reset(int num_actions) {
  shift = kNegInf;
  wsum.assign(static_cast<std::size_t>(num_actions), 0.0);
  ssum.assign(static_cast<std::size_t>(num_actions), 0.0);
  wtot = 0.0;
  nplus = 0;
}

ActionChoice select_action(const BeliefStats& stats, double c, Rng& rng, std::vector<int>& ties) {
  const int num_actions = static_cast<int>(stats.wsum.size());
  ties.clear();
  // U = actions without weight; N+ = 0 makes every action unvisited.
  for (int a = 0; a < num_actions; ++a)
    if (stats.nplus == 0 || stats.wsum[static_cast<std::size_t>(a)] <= 0.0) ties.push_back(a);
  if (!ties.empty()) return {ties[rng.below(ties.size())], true};

  const double log_n = std::log(static_cast<double>(stats.nplus));
  const double n_over_w = static_cast<double>(stats.nplus) / stats.wtot;
  double best = kNegInf;
  for (int a = 0; a < num_actions; ++a) {
    const auto i = static_cast<std::size_t>(a);
    const double scaled_weight = stats.wsum[i] * n_over_w;  // W̃(b, a)
    const double score = stats.ssum[i] / stats.wsum[i] + c * std::sqrt(log_n / scaled_weight);
    if (score > best) {
      best = score;
      ties.clear();
      ties.push_back(a);
    } else if (score == best) {
      ties.push_back(a);
    }
  }
  return {ties[rng.below(ties.size())], false};
}

double backed_up_max(const BeliefStats& stats, int self_action, double self_logw,
                     double self_value) {
  // Rescale to the larger of the stored shift and the own weight: the own
  // state generated the observation, so exp(self_logw - shift) can overflow.
  const double shift = std::max(stats.shift, self_logw);
  if (shift == kNegInf) return self_value;
  const double scale = stats.shift == kNegInf ? 0.0 : std::exp(stats.shift - shift);
  const double own = self_logw == kNegInf ? 0.0 : std::exp(self_logw - shift);
  double best = kNegInf;
  for (std::size_t a = 0; a < stats.wsum.size(); ++a) {
    double w = stats.wsum[a] * scale;
    double s = stats.ssum[a] * scale;
    if (static_cast<int>(a) == self_action) {
      w += own;
      s += own * self_value;
    }
    if (w > 0.0) best = std::max(best, s / w);
  }
  return best == kNegInf ? self_value : best;
}

LabecopPlanner::LabecopPlanner(const Model& model, const LabecopOptions& options,
                               std::uint64_t seed)
    : model_(model),
      options_(options),
      rng_(seed),
      leaf_(model, options.max_depth > 0 ? options.max_depth : default_max_depth(model.discount())),
      dim_(static_cast<std::size_t>(model.state_dim())),
      obs_dim_(static_cast<std::size_t>(model.obs_dim())),
      num_actions_(model.num_actions()) {
  if (options_.max_depth <= 0) options_.max_depth = default_max_depth(model.discount());
  gaussian_ = model.find<GaussianObservation>();
  const auto* belief_leaves = model.find<BeliefLeafFactory>();
  if (options_.belief_leaf && belief_leaves) belief_leaf_ = belief_leaves->make_belief_leaf();
  if (num_actions_ < 1 || num_actions_ >= kNoAction)
    throw Error(ErrorCode::unsupported, "labecop: the model must have 1..65534 actions");
  next_state_.resize(dim_);
  obs_.resize(obs_dim_);
  pred_mean_scratch_.resize(obs_dim_);
  pred_std_scratch_.resize(obs_dim_);
  root_wsum_.assign(static_cast<std::size_t>(num_actions_), 0.0);
  root_ssum_.assign(static_cast<std::size_t>(num_actions_), 0.0);
  clear();
}

void LabecopPlanner::clear() {
  num_nodes_ = 0;
  arena_.clear();
  episode_log_w0_.clear();
  std::fill(root_wsum_.begin(), root_wsum_.end(), 0.0);
  std::fill(root_ssum_.begin(), root_ssum_.end(), 0.0);
  root_wtot_ = 0.0;
  root_entries_ = root_ended_ = 0;
  new_node(1);
}

std::int32_t LabecopPlanner::new_node(std::uint32_t depth) {
  if (num_nodes_ == nodes_.size()) nodes_.emplace_back();
  Node& n = nodes_[num_nodes_];
  n.depth = depth;
  n.state.clear();
  n.action.clear();
  n.value.clear();
  n.child_slot.clear();
  n.episode.clear();
  n.child.assign(static_cast<std::size_t>(num_actions_), -1);
  n.pred.clear();
  n.pred_ok.clear();
  return static_cast<std::int32_t>(num_nodes_++);
}

std::uint32_t LabecopPlanner::store_state(std::span<const double> s) {
  const auto id = static_cast<std::uint32_t>(arena_.size() / dim_);
  arena_.insert(arena_.end(), s.begin(), s.end());
  return id;
}

void LabecopPlanner::append_entry(Node& node, std::uint32_t state, std::uint16_t action,
                                  double value, std::uint32_t child_slot, std::uint32_t episode,
                                  int produced_by) {
  node.state.push_back(state);
  node.action.push_back(action);
  node.value.push_back(value);
  node.child_slot.push_back(child_slot);
  node.episode.push_back(episode);
  const std::size_t stride = 2 * obs_dim_ + 1;
  const std::size_t at = node.pred.size();
  node.pred.resize(at + stride, 0.0);
  const bool ok = produced_by >= 0 && model_.is_observation_informative(produced_by) && gaussian_ &&
                  gaussian_->predict_gaussian_observation(stored_state(state), produced_by,
                                                         pred_mean_scratch_, pred_std_scratch_);
  if (ok) {
    double log_norm = 0.0;
    for (std::size_t k = 0; k < obs_dim_; ++k) {
      const double sd = pred_std_scratch_[k];
      if (!(sd > 0.0) || !std::isfinite(sd) || !std::isfinite(pred_mean_scratch_[k]))
        throw Error(ErrorCode::model, "model '" + model_.name() +
                                          "' predicted a non-finite observation or a "
                                          "non-positive observation std");
      node.pred[at + k] = pred_mean_scratch_[k];
      node.pred[at + obs_dim_ + k] = 1.0 / sd;
      log_norm -= std::log(sd) + kHalfLog2Pi;
    }
    node.pred[at + 2 * obs_dim_] = log_norm;
  }
  node.pred_ok.push_back(ok ? 1 : 0);
}

double LabecopPlanner::cached_log_density(const Node& node, std::size_t slot,
                                          std::span<const double> o) const {
  const double* p = node.pred.data() + slot * (2 * obs_dim_ + 1);
  double q = 0.0;
  for (std::size_t k = 0; k < obs_dim_; ++k) {
    const double z = (o[k] - p[k]) * p[obs_dim_ + k];
    q += z * z;
  }
  return p[2 * obs_dim_] - 0.5 * q;
}

void LabecopPlanner::begin(const ParticleBelief& belief, int steps_left) {
  if (belief.empty()) throw Error(ErrorCode::invalid, "labecop: empty belief");
  if (belief.state_dim() != model_.state_dim())
    throw Error(ErrorCode::invalid, "labecop: belief and model state sizes differ");
  clear();
  root_ = &belief;
  // Root weights w0 relative to the heaviest particle, so Σ w0 cannot overflow.
  const auto lw = belief.log_weights();
  const double top = *std::max_element(lw.begin(), lw.end());
  root_log_w0_.resize(lw.size());
  for (std::size_t i = 0; i < lw.size(); ++i) root_log_w0_[i] = lw[i] - top;

  steps_left_ = std::max(1, steps_left);
  depth_limit_ = std::min(options_.max_depth, steps_left_);
  if (depth_.size() < static_cast<std::size_t>(depth_limit_) + 2)
    depth_.resize(static_cast<std::size_t>(depth_limit_) + 2);
  for (auto& d : depth_) d.stats.reset(num_actions_);
  episode_states_.reserve((static_cast<std::size_t>(depth_limit_) + 2) * dim_);
  episode_obs_.reserve((static_cast<std::size_t>(depth_limit_) + 1) * obs_dim_);
  episode_actions_.reserve(static_cast<std::size_t>(depth_limit_) + 1);
  if (belief_leaf_) belief_leaf_->prepare(belief);

  stats_ = PlanStats{};
  stats_.root_q.assign(static_cast<std::size_t>(num_actions_), std::nan(""));
  stats_.root_weight.assign(static_cast<std::size_t>(num_actions_), 0.0);
}

void LabecopPlanner::compute_stats(const Node& node, DepthScratch& at) {
  BeliefStats& st = at.stats;
  st.reset(num_actions_);
  for (double lw : at.logw) st.shift = std::max(st.shift, lw);
  std::size_t with_action = 0;
  for (std::size_t i = 0; i < at.slots.size(); ++i) {
    const std::uint32_t j = at.slots[i];
    const double diff = at.logw[i] - st.shift;
    // Below -746 exp is exactly 0 in double; skipping it avoids libm's slow
    // underflow path without changing any sum.
    const double w = diff < -746.0 ? 0.0 : std::exp(diff);
    st.wtot += w;
    const std::uint16_t a = node.action[j];
    if (a == kNoAction) continue;
    ++with_action;
    st.wsum[a] += w;
    st.ssum[a] += w * node.value[j];
  }
  st.nplus = options_.count_ended_in_nplus ? at.slots.size() : with_action;
}

void LabecopPlanner::extract_into(const Node& from, const DepthScratch& at, const Node& to,
                                  int action, std::span<const double> o, DepthScratch& next) {
  next.slots.clear();
  next.logw.clear();
  if (from.depth == 1) {
    // Every root entry with this action is an entry of `to`, in the same order.
    for (std::size_t k = 0; k < to.state.size(); ++k) {
      next.slots.push_back(static_cast<std::uint32_t>(k));
      next.logw.push_back(episode_log_w0_[to.episode[k]]);
    }
  } else {
    for (std::size_t i = 0; i < at.slots.size(); ++i) {
      const std::uint32_t j = at.slots[i];
      if (from.action[j] != action) continue;
      next.slots.push_back(from.child_slot[j]);
      next.logw.push_back(at.logw[i]);
    }
  }
  if (next.slots.empty()) return;
  reweight(to, action, o, next);
  drop_negligible(next);
  if (options_.max_extracted > 0 && next.slots.size() > options_.max_extracted) subsample(next);
}

void LabecopPlanner::reweight(const Node& to, int action, std::span<const double> o,
                              DepthScratch& next) {
  const std::size_t n = next.slots.size();
  if (model_.is_observation_informative(action) && to.pred_ok[next.slots[0]]) {
    // Cached predictions: no model call in the hot loop.
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t k = next.slots[i];
      next.logw[i] +=
          to.pred_ok[k]
              ? cached_log_density(to, k, o)
              : checked_log_density(model_.obs_log_density(stored_state(to.state[k]), action, o),
                                    model_, action);
    }
    reweighted_ += n;
  } else if (model_.is_observation_informative(action)) {
    batch_states_.resize(n * dim_);
    batch_logz_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto s = stored_state(to.state[next.slots[i]]);
      std::copy(s.begin(), s.end(), batch_states_.begin() + static_cast<std::ptrdiff_t>(i * dim_));
    }
    model_.obs_log_density_batch(batch_states_, action, o, batch_logz_);
    check_log_densities(batch_logz_, model_, action);
    for (std::size_t i = 0; i < n; ++i) next.logw[i] += batch_logz_[i];
    reweighted_ += n;
  }
}

void LabecopPlanner::drop_negligible(DepthScratch& next) const {
  const std::size_t n = next.slots.size();
  // Entries with weight 0 leave the active list for the rest of this episode.
  // The depth's maximum is needed here only for the optional truncation;
  // compute_stats takes it anyway, so skip the extra pass when it is off.
  double floor = kNegInf;
  if (!std::isinf(options_.trunc)) {
    double top = kNegInf;
    for (double lw : next.logw) top = std::max(top, lw);
    floor = top - options_.trunc;
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (next.logw[i] == kNegInf || next.logw[i] < floor) continue;
    next.slots[kept] = next.slots[i];
    next.logw[kept] = next.logw[i];
    ++kept;
  }
  next.slots.resize(kept);
  next.logw.resize(kept);
}

void LabecopPlanner::subsample(DepthScratch& next) {
  // Stratified subsample; each kept entry stands for kept / m entries.
  const std::size_t kept = next.slots.size();
  const std::size_t m = options_.max_extracted;
  const double stride = static_cast<double>(kept) / static_cast<double>(m);
  const double offset = rng_.uniform() * stride;
  const double boost = std::log(stride);
  for (std::size_t i = 0; i < m; ++i) {
    const auto src =
        std::min(kept - 1, static_cast<std::size_t>(offset + stride * static_cast<double>(i)));
    next.slots[i] = next.slots[src];
    next.logw[i] = next.logw[src] + boost;
  }
  next.slots.resize(m);
  next.logw.resize(m);
}

void LabecopPlanner::sample_episode() {
  ++stats_.episodes;
  const std::size_t particle = rng_.below(root_->size());
  const auto s0 = root_->state(particle);
  if (model_.is_terminal(s0)) {
    ++stats_.terminal_samples;
    return;
  }
  const double log_w0 = root_log_w0_[particle];
  episode_states_.assign(s0.begin(), s0.end());
  episode_obs_.clear();
  episode_actions_.clear();

  Leaf leaf = descend(log_w0);
  const int length = static_cast<int>(episode_actions_.size());
  if (length >= steps_left_) leaf = Leaf::end_of_run;  // the run really ends there
  back_up(length, leaf_value(leaf, length));
  insert_episode(length, log_w0);
}

LabecopPlanner::Leaf LabecopPlanner::descend(double log_w0) {
  std::int32_t node = 0;
  double self_logw = log_w0;
  // Past depth_limit_ the leaf rule of sample_episode decides between 0 and the heuristic.
  for (int d = 1; d <= depth_limit_; ++d) {
    DepthScratch& at = depth_[static_cast<std::size_t>(d - 1)];
    if (d == 1)
      load_root_stats(at.stats);
    else
      compute_stats(nodes_[static_cast<std::size_t>(node)], at);
    stats_.max_depth_reached = std::max(stats_.max_depth_reached, d);
    const ActionChoice choice = select_action(at.stats, options_.c, rng_, ties_);
    at.action = choice.action;
    at.self_logw = self_logw;
    const StepResult r = step_episode(choice.action, self_logw);
    at.reward = r.reward;
    if (r.terminal) return Leaf::terminal;
    if (choice.unvisited) return Leaf::heuristic;
    const std::int32_t child =
        nodes_[static_cast<std::size_t>(node)].child[static_cast<std::size_t>(choice.action)];
    extract_into(nodes_[static_cast<std::size_t>(node)], at,
                 nodes_[static_cast<std::size_t>(child)], choice.action, obs_,
                 depth_[static_cast<std::size_t>(d)]);
    node = child;
  }
  return Leaf::heuristic;
}

void LabecopPlanner::load_root_stats(BeliefStats& stats) const {
  // Root statistics are kept incrementally: selection is O(|A|).
  stats.shift = 0.0;
  stats.wsum = root_wsum_;
  stats.ssum = root_ssum_;
  stats.wtot = root_wtot_;
  stats.nplus = options_.count_ended_in_nplus ? root_entries_ : root_entries_ - root_ended_;
}

StepResult LabecopPlanner::step_episode(int action, double& self_logw) {
  const std::span<const double> s(episode_states_.data() + (episode_states_.size() - dim_), dim_);
  const StepResult r = model_.step(s, action, rng_, next_state_, obs_);
  if (!std::isfinite(r.reward))
    throw Error(ErrorCode::model, "model '" + model_.name() + "' returned a non-finite reward");
  episode_actions_.push_back(action);
  episode_states_.insert(episode_states_.end(), next_state_.begin(), next_state_.end());
  episode_obs_.insert(episode_obs_.end(), obs_.begin(), obs_.end());
  if (model_.is_observation_informative(action))
    self_logw +=
        checked_log_density(model_.obs_log_density(next_state_, action, obs_), model_, action);
  return r;
}

void LabecopPlanner::back_up(int length, double leaf) {
  double value = leaf;
  const double gamma = model_.discount();
  // Backup (docs/solvers.md §LABECOP.5): V_L = r_L + γ V_leaf; above it Bellman-max over the
  // belief this episode extracted at the next depth, own sample included.
  for (int i = length; i >= 1; --i) {
    DepthScratch& at = depth_[static_cast<std::size_t>(i - 1)];
    double next = value;
    if (i < length && options_.bellman_max) {
      const DepthScratch& below = depth_[static_cast<std::size_t>(i)];
      next = backed_up_max(below.stats, below.action, below.self_logw, value);
    }
    value = at.reward + gamma * next;
    at.value = value;
  }
}

double LabecopPlanner::leaf_value(Leaf leaf, int length) {
  if (leaf != Leaf::heuristic) return 0.0;
  const std::span<const double> s_last(
      episode_states_.data() + static_cast<std::size_t>(length) * dim_, dim_);
  if (model_.is_terminal(s_last)) return 0.0;
  if (belief_leaf_) return belief_leaf_->value(s_last, episode_actions_, episode_obs_, length + 1);
  return leaf_(s_last, episode_actions_.back(), length + 1, rng_);
}

void LabecopPlanner::insert_episode(int length, double log_w0) {
  const auto episode = static_cast<std::uint32_t>(episode_log_w0_.size());
  episode_log_w0_.push_back(log_w0);
  std::int32_t node = 0;
  for (int d = 1; d <= length; ++d) {
    const DepthScratch& at = depth_[static_cast<std::size_t>(d - 1)];
    const auto a = static_cast<std::size_t>(at.action);
    if (nodes_[static_cast<std::size_t>(node)].child[a] < 0) {
      const std::int32_t created = new_node(static_cast<std::uint32_t>(d + 1));
      nodes_[static_cast<std::size_t>(node)].child[a] = created;
    }
    const std::int32_t child = nodes_[static_cast<std::size_t>(node)].child[a];
    const auto slot =
        static_cast<std::uint32_t>(nodes_[static_cast<std::size_t>(child)].state.size());
    const std::uint32_t id =
        store_state({episode_states_.data() + static_cast<std::size_t>(d - 1) * dim_, dim_});
    const int produced_by = d == 1 ? -1 : depth_[static_cast<std::size_t>(d - 2)].action;
    append_entry(nodes_[static_cast<std::size_t>(node)], id, static_cast<std::uint16_t>(a),
                 at.value, slot, episode, produced_by);
    node = child;
  }
  const std::uint32_t id =
      store_state({episode_states_.data() + static_cast<std::size_t>(length) * dim_, dim_});
  append_entry(nodes_[static_cast<std::size_t>(node)], id, kNoAction, 0.0, 0, episode,
               length == 0 ? -1 : depth_[static_cast<std::size_t>(length - 1)].action);
  if (length == 0) ++root_ended_;
  ++root_entries_;
  const double w0 = std::exp(log_w0);
  root_wtot_ += w0;
  if (length > 0) {
    const auto a = static_cast<std::size_t>(depth_[0].action);
    root_wsum_[a] += w0;
    root_ssum_[a] += w0 * depth_[0].value;
  }
}

int LabecopPlanner::plan(const ParticleBelief& belief, const Budget& budget, int steps_left) {
  BudgetClock clock(budget);
  begin(belief, steps_left);
  while (!clock.exhausted(stats_.episodes)) sample_episode();

  int best_action = -1;
  double best = kNegInf;
  ties_.clear();
  for (int a = 0; a < num_actions_; ++a) {
    const auto i = static_cast<std::size_t>(a);
    stats_.root_weight[i] = root_wsum_[i];
    if (root_wsum_[i] <= 0.0) continue;
    stats_.root_q[i] = root_ssum_[i] / root_wsum_[i];
    const double score = options_.final_max_visits ? root_wsum_[i] : stats_.root_q[i];
    if (score > best) {
      best = score;
      ties_.clear();
    }
    if (score == best) ties_.push_back(a);
  }
  if (!ties_.empty()) {
    best_action = ties_[rng_.below(ties_.size())];
  } else {
    best_action = static_cast<int>(rng_.below(static_cast<std::uint64_t>(num_actions_)));
    stats_.fallback_action = true;
  }
  stats_.action = best_action;
  stats_.plan_time_s = clock.elapsed_s();
  return best_action;
}

double LabecopPlanner::root_q(int action) const {
  const auto i = static_cast<std::size_t>(action);
  return root_wsum_[i] > 0.0 ? root_ssum_[i] / root_wsum_[i] : std::nan("");
}

std::string LabecopPlanner::check_invariants() const {
  if (nodes_[0].state.size() != episode_log_w0_.size())
    return "the root does not hold one entry per episode";
  for (std::size_t u = 0; u < num_nodes_; ++u) {
    const Node& n = nodes_[u];
    std::vector<std::size_t> per_action(static_cast<std::size_t>(num_actions_), 0);
    for (std::size_t j = 0; j < n.state.size(); ++j) {
      if (j > 0 && n.episode[j] <= n.episode[j - 1])
        return "node " + std::to_string(u) + ": entries are not in episode order";
      if (n.action[j] == kNoAction) continue;
      const std::int32_t c = n.child[n.action[j]];
      if (c < 0) return "node " + std::to_string(u) + ": entry with an action has no child";
      const Node& child = nodes_[static_cast<std::size_t>(c)];
      if (child.depth != n.depth + 1) return "child depth is not parent depth + 1";
      const std::uint32_t k = n.child_slot[j];
      if (k != per_action[n.action[j]]++)
        return "node " + std::to_string(u) + ": child slots are not consecutive";
      if (k >= child.state.size() || child.episode[k] != n.episode[j])
        return "node " + std::to_string(u) + ": child slot belongs to another episode";
      if (child.state[k] != n.state[j] + 1)  // an episode's states are stored consecutively
        return "node " + std::to_string(u) + ": child state is not the episode's next state";
    }
    for (int a = 0; a < num_actions_; ++a) {
      const std::int32_t c = n.child[static_cast<std::size_t>(a)];
      const std::size_t expected = per_action[static_cast<std::size_t>(a)];
      const std::size_t actual = c < 0 ? 0 : nodes_[static_cast<std::size_t>(c)].state.size();
      if (expected != actual)
        return "node " + std::to_string(u) + ": child entries do not match the parent's";
    }
  }
  return {};
}

std::vector<std::pair<std::uint32_t, double>> LabecopPlanner::extract(
    std::span<const int> actions, std::span<const double> observations) {
  if (depth_.size() < actions.size() + 2) depth_.resize(actions.size() + 2);
  std::size_t node = 0;
  for (std::size_t i = 0; i < actions.size(); ++i) {
    const std::int32_t child = nodes_[node].child[static_cast<std::size_t>(actions[i])];
    if (child < 0) return {};
    extract_into(nodes_[node], depth_[i], nodes_[static_cast<std::size_t>(child)], actions[i],
                 observations.subspan(i * obs_dim_, obs_dim_), depth_[i + 1]);
    node = static_cast<std::size_t>(child);
  }
  std::vector<std::pair<std::uint32_t, double>> out;
  const DepthScratch& last = depth_[actions.size()];
  if (actions.empty()) {
    for (std::size_t k = 0; k < nodes_[0].state.size(); ++k)
      out.emplace_back(nodes_[0].episode[k], episode_log_w0_[nodes_[0].episode[k]]);
    return out;
  }
  for (std::size_t i = 0; i < last.slots.size(); ++i)
    out.emplace_back(nodes_[node].episode[last.slots[i]], last.logw[i]);
  return out;
}

void LabecopPlanner::stored_episode(std::uint32_t episode, std::vector<double>& states,
                                    std::vector<int>& actions) const {
  states.clear();
  actions.clear();
  const Node* n = &nodes_[0];
  auto it = std::lower_bound(n->episode.begin(), n->episode.end(), episode);
  if (it == n->episode.end() || *it != episode)
    throw Error(ErrorCode::not_found, "no stored episode " + std::to_string(episode));
  auto j = static_cast<std::size_t>(it - n->episode.begin());
  for (;;) {
    const auto s = stored_state(n->state[j]);
    states.insert(states.end(), s.begin(), s.end());
    if (n->action[j] == kNoAction) return;
    actions.push_back(n->action[j]);
    const std::uint32_t k = n->child_slot[j];
    n = &nodes_[static_cast<std::size_t>(n->child[n->action[j]])];
    j = k;
  }
}

}  // namespace labecop::legacy
