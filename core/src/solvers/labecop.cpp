#include "labecop/solvers/labecop.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "labecop/error.hpp"
#include "labecop_kernels.hpp"
#include "solver_info.hpp"

namespace labecop {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr double kHalfLog2Pi = 0.91893853320467274178;
}  // namespace

void BeliefStats::reset(int num_actions) {
  const auto n = static_cast<std::size_t>(num_actions);
  shift = kNegInf;
  wtot = 0.0;
  nplus = 0;
  if (wsum.size() == n && ssum.size() == n && underflowed.size() == n) {
    // Per depth of every episode: no reallocation, no new size.
    std::fill(wsum.begin(), wsum.end(), 0.0);
    std::fill(ssum.begin(), ssum.end(), 0.0);
    std::fill(underflowed.begin(), underflowed.end(), std::uint8_t{0});
    return;
  }
  wsum.assign(n, 0.0);
  ssum.assign(n, 0.0);
  underflowed.assign(n, 0);
}

ActionChoice select_action(const BeliefStats& stats, double c, Rng& rng, std::vector<int>& ties) {
  const int num_actions = static_cast<int>(stats.wsum.size());
  ties.clear();
  // U = actions without weight; N+ = 0 makes every action unvisited.
  const auto is_underflowed = [&](std::size_t a) {
    return a < stats.underflowed.size() && stats.underflowed[a] != 0;
  };
  for (int a = 0; a < num_actions; ++a) {
    const auto i = static_cast<std::size_t>(a);
    if (stats.nplus == 0 || (stats.wsum[i] <= 0.0 && !is_underflowed(i))) ties.push_back(a);
  }
  if (!ties.empty()) return {ties[rng.below(ties.size())], true};
  // W̃(b, a) > 0 too small for a double: the bonus c·sqrt(ln N+ / W̃) is unbounded.
  for (int a = 0; a < num_actions; ++a)
    if (stats.wsum[static_cast<std::size_t>(a)] <= 0.0) ties.push_back(a);
  if (!ties.empty()) return {ties[rng.below(ties.size())], false};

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
      exploration_(model, options.c, options.c_rel, "labecop"),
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
  root_count_.assign(static_cast<std::size_t>(num_actions_), 0);
  clear();
}

void LabecopPlanner::clear() {
  num_nodes_ = 0;
  arena_.clear();
  episode_log_w0_.clear();
  episode_end_.clear();
  std::fill(root_wsum_.begin(), root_wsum_.end(), 0.0);
  std::fill(root_ssum_.begin(), root_ssum_.end(), 0.0);
  std::fill(root_count_.begin(), root_count_.end(), 0);
  root_wtot_ = 0.0;
  root_entries_ = root_ended_ = 0;
  new_node(1, -1, -1);
}

std::int32_t LabecopPlanner::new_node(std::uint32_t depth, std::int32_t parent_node,
                                      int via_action) {
  if (num_nodes_ == nodes_.size()) nodes_.emplace_back();
  init_node(nodes_[num_nodes_], depth, parent_node, via_action);
  return static_cast<std::int32_t>(num_nodes_++);
}

void LabecopPlanner::init_node(Node& n, std::uint32_t depth, std::int32_t parent_node,
                               int via_action) const {
  n.depth = depth;
  n.parent_node = parent_node;
  n.via_action = via_action;
  n.child.assign(static_cast<std::size_t>(num_actions_), -1);
  n.parent.clear();
  n.state.clear();
  n.count.clear();
  n.ended.clear();
  n.parent_value.clear();
  n.pred.clear();
  n.pred_ok.clear();
  n.all_pred_ok = true;
  n.unit_count = true;
  n.ended_classes.clear();
  n.table.clear();
}

std::uint32_t LabecopPlanner::store_state(std::span<const double> s) {
  const auto id = static_cast<std::uint32_t>(arena_.size() / dim_);
  arena_.insert(arena_.end(), s.begin(), s.end());
  return id;
}

std::uint64_t LabecopPlanner::class_hash(std::uint32_t parent, std::span<const double> s) const {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL * (static_cast<std::uint64_t>(parent) + 1);
  for (double x : s) {
    h ^= std::bit_cast<std::uint64_t>(x);
    h *= 0xff51afd7ed558ccdULL;
    h ^= h >> 33;
  }
  return h;
}

void LabecopPlanner::grow_table(Node& node) {
  node.table.resize(std::max<std::size_t>(8, 2 * node.table.size()));
  rehash(node);
}

void LabecopPlanner::rehash(Node& node) {
  // Re-inserts every class at the table's current size (grown, or parents renumbered by reuse).
  const std::size_t size = node.table.size();
  if (size == 0) return;
  std::fill(node.table.begin(), node.table.end(), 0);
  const std::size_t mask = size - 1;
  for (std::size_t k = 0; k < node.parent.size(); ++k) {
    std::size_t i = class_hash(node.parent[k], stored_state(node.state[k])) & mask;
    while (node.table[i] != 0) i = (i + 1) & mask;
    node.table[i] = static_cast<std::uint32_t>(k + 1);
  }
}

std::uint32_t LabecopPlanner::find_or_add_class(Node& node, std::uint32_t parent,
                                                std::span<const double> s) {
  if (!options_.merge_histories) return add_class(node, parent, s);
  if (2 * (node.parent.size() + 1) > node.table.size()) grow_table(node);
  const std::size_t mask = node.table.size() - 1;
  // Same parent class and bit-identical state: the same weight in every belief.
  for (std::size_t i = class_hash(parent, s) & mask;; i = (i + 1) & mask) {
    if (node.table[i] == 0) {
      const std::uint32_t k = add_class(node, parent, s);
      node.table[i] = k + 1;
      return k;
    }
    const std::uint32_t k = node.table[i] - 1;
    if (node.parent[k] == parent &&
        std::memcmp(stored_state(node.state[k]).data(), s.data(), dim_ * sizeof(double)) == 0)
      return k;
  }
}

std::uint32_t LabecopPlanner::add_class(Node& node, std::uint32_t parent,
                                        std::span<const double> s) {
  const auto k = static_cast<std::uint32_t>(node.parent.size());
  const std::uint32_t id = store_state(s);
  node.parent.push_back(parent);
  node.state.push_back(id);
  node.count.push_back(0.0);
  node.ended.push_back(0.0);
  node.parent_value.push_back(0.0);
  cache_prediction(node, id);
  return k;
}

void LabecopPlanner::add_episodes(Node& node, std::uint32_t cls, double episodes, double ended,
                                  double value_sum) {
  node.count[cls] += episodes;
  node.parent_value[cls] += value_sum;
  if (node.count[cls] > 1.0) node.unit_count = false;
  if (ended > 0.0) {
    if (node.ended[cls] == 0.0) node.ended_classes.push_back(cls);
    node.ended[cls] += ended;
  }
}

void LabecopPlanner::cache_prediction(Node& node, std::uint32_t state) {
  const std::size_t cls = node.pred_ok.size();
  const std::size_t block = kernels::pred_block(obs_dim_);
  // A new block of kPredLanes classes, zero-filled: the padding lanes stay finite.
  if (cls % kernels::kPredLanes == 0) node.pred.resize(node.pred.size() + block, 0.0);
  double* p = node.pred.data() + (cls / kernels::kPredLanes) * block + cls % kernels::kPredLanes;
  const int action = node.via_action;
  const bool ok = model_.is_observation_informative(action) && gaussian_ &&
                  gaussian_->predict_gaussian_observation(stored_state(state), action,
                                                          pred_mean_scratch_, pred_std_scratch_);
  if (ok) {
    double log_norm = 0.0;
    for (std::size_t k = 0; k < obs_dim_; ++k) {
      const double sd = pred_std_scratch_[k];
      if (!(sd > 0.0) || !std::isfinite(sd) || !std::isfinite(pred_mean_scratch_[k]))
        throw Error(ErrorCode::model, "model '" + model_.name() +
                                          "' predicted a non-finite observation or a "
                                          "non-positive observation std");
      p[kernels::kPredLanes * k] = pred_mean_scratch_[k];
      p[kernels::kPredLanes * (obs_dim_ + k)] = 1.0 / sd;
      log_norm -= std::log(sd) + kHalfLog2Pi;
    }
    p[kernels::kPredLanes * 2 * obs_dim_] = log_norm;
  }
  node.pred_ok.push_back(ok ? 1 : 0);
  node.all_pred_ok = node.all_pred_ok && ok;
}

double LabecopPlanner::class_log_density(const Node& node, std::size_t cls,
                                         std::span<const double> o) const {
  constexpr std::size_t lanes = kernels::kPredLanes;
  const double* p = node.pred.data() + (cls / lanes) * kernels::pred_block(obs_dim_) + cls % lanes;
  double q = 0.0;
  for (std::size_t k = 0; k < obs_dim_; ++k) {
    const double z = (o[k] - p[lanes * k]) * p[lanes * (obs_dim_ + k)];
    q += z * z;
  }
  return p[lanes * 2 * obs_dim_] - 0.5 * q;
}

void LabecopPlanner::begin(const ParticleBelief& belief, int steps_left) {
  if (belief.empty()) throw Error(ErrorCode::invalid, "labecop: empty belief");
  if (belief.state_dim() != model_.state_dim())
    throw Error(ErrorCode::invalid, "labecop: belief and model state sizes differ");
  // With reuse, update() has set up the store for this belief: keep it.
  const bool reused = take_reused(belief, steps_left);
  if (!reused) clear();
  exploration_.start_search();
  root_ = &belief;
  // Root weights w0 relative to the heaviest particle, so Σ w0 cannot overflow.
  const auto lw = belief.log_weights();
  const double top = *std::max_element(lw.begin(), lw.end());
  root_log_w0_.resize(lw.size());
  root_states_.clear();
  for (std::size_t i = 0; i < lw.size(); ++i) {
    root_log_w0_[i] = lw[i] - top;
    const auto s = belief.state(i);
    root_states_.insert(root_states_.end(), s.begin(), s.end());
  }
  if (reused) append_reused_roots();
  store_is_search_ = true;

  steps_left_ = std::max(1, steps_left);
  depth_limit_ = std::min(options_.max_depth, steps_left_);
  leaf_.set_max_depth(depth_limit_);  // rollouts end with the run, as in POMCP
  if (depth_.size() < static_cast<std::size_t>(depth_limit_) + 2)
    depth_.resize(static_cast<std::size_t>(depth_limit_) + 2);
  for (auto& d : depth_) d.stats.reset(num_actions_);
  episode_states_.reserve((static_cast<std::size_t>(depth_limit_) + 2) * dim_);
  episode_obs_.reserve((static_cast<std::size_t>(depth_limit_) + 1) * obs_dim_);
  episode_actions_.reserve(static_cast<std::size_t>(depth_limit_) + 1);
  if (belief_leaf_) belief_leaf_->prepare(belief);

  stats_ = PlanStats{};
  stats_.reused_episodes = reused ? static_cast<std::int64_t>(root_entries_) : 0;
  stats_.root_q.assign(static_cast<std::size_t>(num_actions_), std::nan(""));
  stats_.root_weight.assign(static_cast<std::size_t>(num_actions_), 0.0);
}

void LabecopPlanner::compute_stats(const Node& node, DepthScratch& at) {
  BeliefStats& st = at.stats;
  st.reset(num_actions_);
  st.shift = at.shift;
  // W(b, a), Σ w·V and the share of N+ of an action are sums over the classes of its child
  // node, each weighted by its parent class; W(b) and N+ add the episodes that end here
  // (docs/labecop.md §Kernels). The exp is taken per child class in the same pass, unless
  // the children hold more classes than the node (merged classes that took several
  // actions): then once per class of the node, into at.weight. Both give the same bits.
  std::size_t child_classes = 0;
  for (const std::int32_t c : node.child)
    if (c >= 0) child_classes += nodes_[static_cast<std::size_t>(c)].parent.size();
  const std::size_t n = node.parent.size();
  const bool per_class = child_classes > n;
  if (per_class) {
    if (at.weight.size() < n) at.weight.resize(n);
    kernels::exp_weights(at.logw.data(), at.shift, n, at.weight.data());
  }
  double wtot = 0.0, nplus = 0.0;
  for (std::size_t a = 0; a < node.child.size(); ++a) {
    if (node.child[a] < 0) continue;
    const Node& c = nodes_[static_cast<std::size_t>(node.child[a])];
    const double* count = c.unit_count ? nullptr : c.count.data();
    const kernels::ClassSums sums =
        per_class ? kernels::weighted_sums(at.weight.data(), c.parent.data(), count,
                                           c.parent_value.data(), c.parent.size())
                  : kernels::action_sums(at.logw.data(), at.shift, c.parent.data(), count,
                                         c.parent_value.data(), c.parent.size());
    st.wsum[a] = sums.wsum;
    st.ssum[a] = sums.ssum;
    wtot += sums.wsum;
    nplus += sums.finite;
    // Entries with weight, every one below e^-708 of the maximum.
    st.underflowed[a] = sums.wsum <= 0.0 && sums.finite > 0.0 ? 1 : 0;
  }
  const kernels::ClassSums ended =
      kernels::ended_sums(at.logw.data(), at.shift, node.ended_classes.data(), node.ended.data(),
                          node.ended_classes.size());
  st.wtot = wtot + ended.wsum;
  if (options_.count_ended_in_nplus) nplus += ended.finite;
  st.nplus = static_cast<std::size_t>(nplus);
}

void LabecopPlanner::extract_into(std::span<const double> from_logw, const Node& to, int action,
                                  std::span<const double> o, DepthScratch& next) {
  // Grow only: resizing down and up would zero-fill the buffer every episode.
  next.n = to.parent.size();
  if (next.logw.size() < next.n) next.logw.resize(next.n);
  next.shift = reweight(from_logw, to, action, o, next);
  if (!std::isinf(options_.trunc)) drop_negligible(next);
  if (options_.max_extracted > 0) subsample(next);
}

double LabecopPlanner::reweight(std::span<const double> from_logw, const Node& to, int action,
                                std::span<const double> o, DepthScratch& next) {
  const std::size_t n = to.parent.size();
  double* out = next.logw.data();
  if (!model_.is_observation_informative(action))
    return kernels::gather_add_logw(from_logw.data(), to.parent.data(), nullptr, n, out);
  reweighted_ += n;
  if (to.all_pred_ok)  // cached predictions: no model call in the hot loop
    return kernels::gather_gaussian_logw(from_logw.data(), to.parent.data(), to.pred.data(),
                                         obs_dim_, o.data(), n, out);
  // Grow only (no zero-fill per episode); the first n values are this depth's.
  if (batch_logz_.size() < n) batch_logz_.resize(n);
  const std::span<double> log_z(batch_logz_.data(), n);
  if (to.pred_ok[0]) {
    for (std::size_t k = 0; k < n; ++k)
      log_z[k] = to.pred_ok[k] ? class_log_density(to, k, o)
                               : checked_log_density(
                                     model_.obs_log_density(stored_state(to.state[k]), action, o),
                                     model_, action);
  } else {
    if (batch_states_.size() < n * dim_) batch_states_.resize(n * dim_);
    for (std::size_t k = 0; k < n; ++k) {
      const auto s = stored_state(to.state[k]);
      std::copy(s.begin(), s.end(), batch_states_.begin() + static_cast<std::ptrdiff_t>(k * dim_));
    }
    model_.obs_log_density_batch({batch_states_.data(), n * dim_}, action, o, log_z);
    check_log_densities(log_z, model_, action);
  }
  return kernels::gather_add_logw(from_logw.data(), to.parent.data(), log_z.data(), n, out);
}

void LabecopPlanner::drop_negligible(DepthScratch& next) const {
  // Negligible classes get weight 0 (-inf) for the rest of this episode.
  const double floor = next.shift - options_.trunc;
  for (std::size_t k = 0; k < next.n; ++k)
    if (next.logw[k] < floor) next.logw[k] = kNegInf;
}

void LabecopPlanner::subsample(DepthScratch& next) {
  active_.clear();
  for (std::size_t k = 0; k < next.n; ++k)
    if (next.logw[k] != kNegInf) active_.push_back(static_cast<std::uint32_t>(k));
  const std::size_t kept = active_.size();
  const std::size_t m = options_.max_extracted;
  if (kept <= m) return;
  // Stratified subsample of the classes with weight; each kept one stands for kept / m.
  const double stride = static_cast<double>(kept) / static_cast<double>(m);
  const double offset = rng_.uniform() * stride;
  const double boost = std::log(stride);
  double top = kNegInf;
  std::size_t picked = 0;
  for (std::size_t j = 0; j < kept; ++j) {
    const std::size_t src =
        picked < m
            ? std::min(kept - 1,
                       static_cast<std::size_t>(offset + stride * static_cast<double>(picked)))
            : kept;
    double& lw = next.logw[active_[j]];
    if (j == src) {
      lw += boost;
      top = std::max(top, lw);
      ++picked;
    } else {
      lw = kNegInf;
    }
  }
  next.shift = top;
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
  if (length >= 1) exploration_.observe_return(depth_[0].value);
  insert_episode(length, static_cast<std::uint32_t>(particle));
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
    const ActionChoice choice = select_action(at.stats, exploration_.value(), rng_, ties_);
    at.action = choice.action;
    at.self_logw = self_logw;
    const StepResult r = step_episode(choice.action, self_logw);
    at.reward = r.reward;
    if (r.terminal) return Leaf::terminal;
    if (choice.unvisited) return Leaf::heuristic;
    const std::int32_t child =
        nodes_[static_cast<std::size_t>(node)].child[static_cast<std::size_t>(choice.action)];
    extract_into(d == 1 ? root_logw() : std::span<const double>(at.logw),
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
  stats.underflowed.resize(root_count_.size());
  for (std::size_t a = 0; a < root_count_.size(); ++a)
    stats.underflowed[a] = root_wsum_[a] <= 0.0 && root_count_[a] > 0 ? 1 : 0;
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

void LabecopPlanner::insert_episode(int length, std::uint32_t particle) {
  episode_log_w0_.push_back(root_log_w0_[particle]);
  std::int32_t node = 0;
  std::uint32_t cls = particle;  // the root's classes are the particles
  for (int d = 1; d <= length; ++d) {
    const DepthScratch& at = depth_[static_cast<std::size_t>(d - 1)];
    const auto a = static_cast<std::size_t>(at.action);
    if (nodes_[static_cast<std::size_t>(node)].child[a] < 0) {
      const std::int32_t created = new_node(static_cast<std::uint32_t>(d + 1), node, at.action);
      nodes_[static_cast<std::size_t>(node)].child[a] = created;
    }
    const std::int32_t child = nodes_[static_cast<std::size_t>(node)].child[a];
    Node& c = nodes_[static_cast<std::size_t>(child)];
    cls = find_or_add_class(c, cls,
                            {episode_states_.data() + static_cast<std::size_t>(d) * dim_, dim_});
    add_episodes(c, cls, 1.0, d == length ? 1.0 : 0.0, at.value);
    node = child;
  }
  if (length == 0) ++root_ended_;
  episode_end_.push_back({static_cast<std::uint32_t>(node), cls});
  ++root_entries_;
  const double w0 = std::exp(root_log_w0_[particle]);
  root_wtot_ += w0;
  if (length > 0) {
    const auto a = static_cast<std::size_t>(depth_[0].action);
    root_wsum_[a] += w0;
    root_ssum_[a] += w0 * depth_[0].value;
    ++root_count_[a];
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

std::size_t LabecopPlanner::num_classes() const {
  std::size_t n = 0;
  for (std::size_t u = 1; u < num_nodes_; ++u) n += nodes_[u].parent.size();
  return n;
}

namespace {

const ParamBinder<LabecopOptions>& labecop_params() {
  static const ParamBinder<LabecopOptions> binder =
      ParamBinder<LabecopOptions>()
          .real(&LabecopOptions::c, "c",
                "UCB1 exploration constant; -1: c_rel times the spread of returns",
                ExplorationConstant::kRelative)
          .integer(&LabecopOptions::max_depth, "max_depth",
                   "depth cap (0: ceil(ln 0.01 / ln gamma)); capped by the steps left", 0)
          .choice(&LabecopOptions::bellman_max, "backup",
                  {{"bellman_max", true}, {"monte_carlo", false}},
                  "value backup: Bellman max with frozen samples, or the Monte-Carlo return")
          .boolean(&LabecopOptions::count_ended_in_nplus, "count_ended_in_nplus",
                   "N+ and W(b) include episodes that end at the belief (the paper's definition)")
          .choice(&LabecopOptions::final_max_visits, "final_action",
                  {{"max_q", false}, {"max_visits", true}},
                  "final action: largest root Q, or largest root weight")
          .real(&LabecopOptions::trunc, "trunc",
                "drop entries whose log-weight is this far below the maximum (approximation)", 0.0)
          .integer(&LabecopOptions::max_extracted, "max_extracted",
                   "keep a stratified subsample of at most this many entries per depth (0: all)", 0)
          .boolean(&LabecopOptions::belief_leaf, "belief_leaf",
                   "use the model's belief-level leaf estimate when it has one (e.g. passage)")
          .real(&LabecopOptions::c_rel, "c_rel", kRelativeExplorationDoc, 0.0)
          .boolean(&LabecopOptions::merge_histories, "merge_histories",
                   "one class for the episodes with identical histories (exact up to rounding; "
                   "false: one entry per episode)")
          .boolean(&LabecopOptions::reuse_episodes, "reuse_episodes",
                   "keep the episodes of the executed action across a real step, re-weighted by "
                   "the real observation (an extension, not in the paper)")
          .real(&LabecopOptions::min_reuse_ess, "min_reuse_ess",
                "with reuse_episodes: keep nothing when the kept episodes' effective sample "
                "size is below this",
                0.0);
  return binder;
}

}  // namespace

SolverInfo labecop_solver_info() {
  return make_solver_info<LabecopPlanner>(
      "labecop",
      "LABECOP: lazy belief extraction over stored episodes, no observation discretisation",
      labecop_params);
}

}  // namespace labecop
