#include "pomcp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "labecop/error.hpp"
#include "solver_info.hpp"

namespace labecop {

int PomcpPlanner::Tree::add_node() {
  const int id = size++;
  const auto node = static_cast<std::size_t>(id);
  if (visits.size() <= node) {
    visits.push_back(0);
    block.push_back(-1);
  } else {
    visits[node] = 0;
    block[node] = -1;
  }
  return id;
}

void PomcpPlanner::Tree::add_block(int node) {
  const int b = blocks++;
  block[static_cast<std::size_t>(node)] = b;
  const auto first = static_cast<std::size_t>(b) * static_cast<std::size_t>(num_actions);
  const auto end = first + static_cast<std::size_t>(num_actions);
  if (action_visits.size() < end) {
    // Fresh slots come value-initialised; resize grows geometrically.
    action_visits.resize(end);
    action_value.resize(end);
    branches.resize(end);
  }
  for (std::size_t i = first; i < end; ++i) {
    action_visits[i] = 0;
    action_value[i] = 0.0;
    branches[i].clear();
  }
}

bool PomcpPlanner::Tree::copy_block(const Tree& src, int from, int to) {
  const bool expanded = src.block[static_cast<std::size_t>(from)] >= 0;
  if (expanded || to == 0) add_block(to);  // the new root always has its action children
  return expanded;
}

PomcpPlanner::PomcpPlanner(const Model& model, const PomcpOptions& options, std::uint64_t seed)
    : model_(model),
      options_(options),
      num_actions_(model.num_actions()),
      max_depth_(options.max_depth > 0 ? options.max_depth : default_max_depth(model.discount())),
      discount_(model.discount()),
      rng_(seed),
      discretiser_(options.discretisation, model),
      leaf_(model, max_depth_),
      exploration_(model, options.c, options.c_rel, "pomcp") {
  if (num_actions_ < 1) throw Error(ErrorCode::invalid, "pomcp: the model has no actions");
  if (options.preferred_actions || options.legal_actions) {
    if (const auto* preferred = model.find<PreferredActions>())
      policy_ = preferred->history_policy();
    if (!policy_)
      throw Error(ErrorCode::config,
                  std::string("pomcp: ") +
                      (options.preferred_actions ? "preferred_actions" : "legal_actions") +
                      " = true needs a model with a history policy; '" + model.name() +
                      "' has none (rock_sample and tag have one)");
    real_summary_.resize(static_cast<std::size_t>(policy_->summary_size()));
    summary_.resize(real_summary_.size());
    preferred_.resize(static_cast<std::size_t>(num_actions_));
    policy_->start(real_summary_);
  }
  tree_.num_actions = spare_.num_actions = num_actions_;
  state_.resize(static_cast<std::size_t>(model.state_dim()));
  next_state_.resize(state_.size());
  obs_.resize(static_cast<std::size_t>(model.obs_dim()));
}

void PomcpPlanner::reset() {
  tree_.clear();
  have_root_ = false;
  if (policy_) policy_->start(real_summary_);
}

void PomcpPlanner::expand(int node, std::span<const double> summary) {
  tree_.add_block(node);
  set_prior(node, summary);
}

void PomcpPlanner::set_prior(int node, std::span<const double> summary) {
  if (!policy_) return;
  if (options_.legal_actions) {
    // Silver & Veness's code gives an illegal action the value −inf, so that
    // it is never chosen; select_action skips it, and its N(ha) stays 0.
    if (const int n = policy_->legal_actions(summary, preferred_); n > 0) {
      for (int a = 0; a < num_actions_; ++a)
        tree_.action_value[tree_.slot(node, a)] = -std::numeric_limits<double>::infinity();
      for (int i = 0; i < n; ++i)
        tree_.action_value[tree_.slot(node, preferred_[static_cast<std::size_t>(i)])] = 0.0;
    }
  }
  if (!options_.preferred_actions) return;
  // Silver & Veness's tree prior: the preferred actions of a new node start
  // as if already visited preferred_count times with mean preferred_value.
  const int n = policy_->preferred_actions(summary, preferred_);
  for (int i = 0; i < n; ++i) {
    const std::size_t ha = tree_.slot(node, preferred_[static_cast<std::size_t>(i)]);
    tree_.action_visits[ha] = options_.preferred_count;
    tree_.action_value[ha] = options_.preferred_value;
  }
}

double PomcpPlanner::leaf_value(std::span<const double> s, int a_prev, int depth) {
  // Past the run's last step the run really ends: 0 (docs/solvers.md §Shared.3, decision J1).
  if (depth > steps_left_) return 0.0;
  if (policy_)
    return leaf_.history_rollout(*policy_, options_.preferred_actions, options_.legal_actions, s,
                                 summary_, depth, rng_);
  return leaf_(s, a_prev, depth, rng_);
}

int PomcpPlanner::select_action(int node) {
  if (tree_.block[static_cast<std::size_t>(node)] < 0) expand(node, summary_);
  // N(h) = 0 only at a node's first visit, where every action without a
  // prior scores +inf; the floor keeps prior actions' scores finite.
  const double log_total = std::log(
      static_cast<double>(std::max<std::int64_t>(tree_.visits[static_cast<std::size_t>(node)], 1)));
  tree_search::RandomArgmax best;
  for (int a = 0; a < num_actions_; ++a) {
    const std::size_t ha = tree_.slot(node, a);
    if (tree_.action_value[ha] == -std::numeric_limits<double>::infinity()) continue;  // illegal
    best.offer(a,
               tree_search::ucb1(tree_.action_value[ha], tree_.action_visits[ha], log_total,
                                 exploration_.value()),
               rng_);
  }
  return best.best();
}

void PomcpPlanner::simulate(std::span<const double> root_state) {
  std::copy(root_state.begin(), root_state.end(), state_.begin());
  path_.clear();
  if (policy_) std::copy(real_summary_.begin(), real_summary_.end(), summary_.begin());
  int node = 0, depth = 1, a_prev = -1;
  double tail = 0.0;
  for (;;) {
    if (depth > depth_limit_) {
      tail = leaf_value(state_, a_prev, depth);
      break;
    }
    const int a = select_action(node);
    const std::size_t ha = tree_.slot(node, a);
    const StepResult r = model_.step(state_, a, rng_, next_state_, obs_);
    path_.push_back({node, a, r.reward});
    if (policy_) policy_->extend(summary_, a, obs_);
    const auto found = tree_.branches[ha].find_or_add(discretiser_, a, obs_);
    stats_.max_depth_reached = std::max(stats_.max_depth_reached, depth + 1);
    if (found.created) {
      const int child = tree_.add_node();  // may reallocate: index branches afresh
      tree_.branches[ha].set_child(found.index, child);
      tail = r.terminal ? 0.0 : leaf_value(next_state_, a, depth + 1);
      break;
    }
    if (r.terminal) {
      tail = 0.0;
      break;
    }
    node = tree_.branches[ha].child(found.index);
    state_.swap(next_state_);
    a_prev = a;
    ++depth;
  }
  double value = tail;
  for (auto it = path_.rbegin(); it != path_.rend(); ++it) {
    value = it->reward + discount_ * value;
    const std::size_t ha = tree_.slot(it->node, it->action);
    ++tree_.visits[static_cast<std::size_t>(it->node)];
    const std::int64_t n = ++tree_.action_visits[ha];
    tree_.action_value[ha] += (value - tree_.action_value[ha]) / static_cast<double>(n);
  }
  exploration_.observe_return(value);
}

int PomcpPlanner::plan(const ParticleBelief& belief, const Budget& budget, int steps_left) {
  const BudgetClock clock(budget);
  if (belief.empty()) throw Error(ErrorCode::invalid, "pomcp: the belief has no particles");
  stats_ = PlanStats{};
  steps_left_ = steps_left;
  depth_limit_ = std::min(max_depth_, steps_left);
  leaf_.set_max_depth(depth_limit_);
  if (!options_.reuse_tree || !have_root_) {
    tree_.clear();
    expand(tree_.add_node(),
           real_summary_);  // the root, with all its action children (docs/solvers.md §POMCP.2)
    have_root_ = true;
  }
  sampler_.prepare(belief);
  exploration_.start_search();

  std::int64_t episodes = 0;
  while (!clock.exhausted(episodes)) {
    const auto s = belief.state(sampler_.draw(rng_));
    ++episodes;  // a terminal root sample still counts as an iteration (docs/solvers.md §Shared.1)
    if (model_.is_terminal(s)) {
      ++stats_.terminal_samples;
      continue;
    }
    if (depth_limit_ >= 1) simulate(s);
  }

  stats_.episodes = episodes;
  stats_.root_q.assign(static_cast<std::size_t>(num_actions_),
                       std::numeric_limits<double>::quiet_NaN());
  stats_.root_weight.assign(static_cast<std::size_t>(num_actions_), 0.0);
  tree_search::choose_root_action(
      stats_, num_actions_, rng_, [&](int a) { return tree_.action_visits[tree_.slot(0, a)]; },
      [&](int a) { return tree_.action_value[tree_.slot(0, a)]; });
  stats_.plan_time_s = clock.elapsed_s();
  return stats_.action;
}

void PomcpPlanner::update(int action, std::span<const double> o, const ParticleBelief&) {
  // The root particles of the next step are always the SIR belief handed to
  // plan(); reuse keeps only the matched subtree's statistics (docs/solvers.md §POMCP.4).
  if (policy_ && action >= 0 && action < num_actions_) policy_->extend(real_summary_, action, o);
  if (!options_.reuse_tree || !have_root_ || action < 0 || action >= num_actions_) {
    have_root_ = false;
    return;
  }
  const ObservationBranches& branches = tree_.branches[tree_.slot(0, action)];
  const int index = branches.find(discretiser_, action, o);
  if (index < 0) {
    have_root_ = false;
    return;
  }
  const int child = branches.child(index);
  const bool searched = tree_.block[static_cast<std::size_t>(child)] >= 0;
  keep_subtree(child);
  // A child never searched from gets a bare block as the new root: give it
  // the prior it would have had as a new node.
  if (!searched) set_prior(0, real_summary_);
}

void PomcpPlanner::keep_subtree(int new_root) {
  tree_search::reroot(tree_, spare_, new_root, num_actions_, queue_);
}

namespace {

const ParamBinder<PomcpOptions>& pomcp_params() {
  static const ParamBinder<PomcpOptions> binder =
      ParamBinder<PomcpOptions>()
          .real(&PomcpOptions::c, "c",
                "UCB1 exploration constant; -1: c_rel times the spread of returns (the paper's "
                "tuned values: 40 LightDark1D, 400 Passage, 20 4DOF-Factory)",
                ExplorationConstant::kRelative)
          .integer(&PomcpOptions::max_depth, "max_depth",
                   "search depth cap; 0 = ceil(ln 0.01 / ln discount)", 0)
          .boolean(&PomcpOptions::reuse_tree, "reuse_tree",
                   "keep the subtree of the executed action and observation between steps (its "
                   "statistics only; root particles always come from the belief filter)")
          .group(&PomcpOptions::discretisation, discretisation_params())
          .real(&PomcpOptions::c_rel, "c_rel", kRelativeExplorationDoc, 0.0)

          .boolean(&PomcpOptions::preferred_actions, "preferred_actions",
                   "Silver & Veness's domain knowledge from the model's history policy: "
                   "rollouts among its preferred actions and a prior on new nodes (needs a "
                   "model with one: rock_sample, tag)")
          .integer(&PomcpOptions::preferred_count, "preferred_count",
                   "prior visit count of a new node's preferred actions (n_init)", 0)
          .real(&PomcpOptions::preferred_value, "preferred_value",
                "prior mean value of a new node's preferred actions (v_init)")
          .boolean(&PomcpOptions::legal_actions, "legal_actions",
                   "the model's history policy's legal actions only: the others are never "
                   "tried in the tree, and rollouts without a preferred action draw a legal one "
                   "(needs a model with a history policy: rock_sample)");
  return binder;
}

}  // namespace

SolverInfo pomcp_solver_info() {
  return make_solver_info<PomcpPlanner>(
      "pomcp",
      "POMCP (Silver & Veness 2010): UCB1 tree search over histories with discretised "
      "observation branches",
      pomcp_params);
}

}  // namespace labecop
