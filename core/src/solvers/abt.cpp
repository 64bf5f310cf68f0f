#include "abt.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "labecop/error.hpp"
#include "solver_info.hpp"

namespace labecop {

int AbtPlanner::Tree::add_node() {
  const int id = size++;
  const auto node = static_cast<std::size_t>(id);
  if (value.size() <= node) {
    value.push_back(0.0);
    edge_visits.push_back(0);
    first_particle.push_back(-1);
    block.push_back(-1);
  } else {
    value[node] = 0.0;
    edge_visits[node] = 0;
    first_particle[node] = -1;
    block[node] = -1;
  }
  return id;
}

void AbtPlanner::Tree::add_block(int node, Rng* rng) {
  const int b = blocks++;
  block[static_cast<std::size_t>(node)] = b;
  const auto actions = static_cast<std::size_t>(num_actions);
  const std::size_t first = static_cast<std::size_t>(b) * actions, end = first + actions;
  if (untried_left.size() <= static_cast<std::size_t>(b))
    untried_left.resize(static_cast<std::size_t>(b) + 1);
  untried_left[static_cast<std::size_t>(b)] = num_actions;
  if (visits.size() < end) {
    visits.resize(end);
    total_q.resize(end);
    untried.resize(end);
    branches.resize(end);
  }
  for (std::size_t i = first; i < end; ++i) {
    visits[i] = 0;
    total_q[i] = 0.0;
    branches[i].clear();
    untried[i] = static_cast<std::int32_t>(i - first);
  }
  if (!rng) return;
  // The untried actions in random order (Fisher-Yates), drawn once per node.
  for (std::size_t i = actions; i > 1; --i) {
    const auto j = static_cast<std::size_t>(rng->below(i));
    std::swap(untried[first + i - 1], untried[first + j]);
  }
}

bool AbtPlanner::Tree::copy_block(const Tree& src, int from, int to) {
  if (!src.expanded(from)) return false;
  add_block(to, nullptr);
  untried_left[static_cast<std::size_t>(block[static_cast<std::size_t>(to)])] =
      src.untried_left[static_cast<std::size_t>(src.block[static_cast<std::size_t>(from)])];
  return true;
}

void AbtPlanner::Histories::clear() {
  states.clear();
  observations.clear();
  node.clear();
  action.clear();
  next_at_node.clear();
  reward.clear();
  sequence_start.clear();
}

AbtPlanner::AbtPlanner(const Model& model, const AbtOptions& options, std::uint64_t seed)
    : model_(model),
      options_(options),
      num_actions_(model.num_actions()),
      max_depth_(options.max_depth > 0 ? options.max_depth : default_max_depth(model.discount())),
      discount_(model.discount()),
      rng_(seed),
      discretiser_(options.discretisation, model),
      leaf_(model, max_depth_),
      exploration_(model, options.c, options.c_rel, "abt") {
  if (num_actions_ < 1) throw Error(ErrorCode::invalid, "abt: the model has no actions");
  tree_.num_actions = spare_.num_actions = num_actions_;
  state_.resize(static_cast<std::size_t>(model.state_dim()));
  next_state_.resize(state_.size());
  obs_.resize(static_cast<std::size_t>(model.obs_dim()));
}

void AbtPlanner::reset() {
  tree_.clear();
  histories_.clear();
  have_root_ = false;
}

int AbtPlanner::add_entry(std::span<const double> s, int node) {
  const auto e = static_cast<std::int32_t>(histories_.node.size());
  histories_.states.insert(histories_.states.end(), s.begin(), s.end());
  histories_.observations.resize(histories_.observations.size() + obs_.size(), 0.0);
  histories_.node.push_back(node);
  histories_.action.push_back(-1);
  histories_.reward.push_back(0.0);
  // Register the entry as a particle of its belief node.
  auto& head = tree_.first_particle[static_cast<std::size_t>(node)];
  histories_.next_at_node.push_back(head);
  head = e;
  return e;
}

double AbtPlanner::leaf_value(std::span<const double> s, int a_prev, int depth) {
  // Past the run's last step the run really ends: 0 (docs/solvers.md §Shared.3, decision J1).
  if (depth > steps_left_) return 0.0;
  return leaf_(s, a_prev, depth, rng_);
}

double AbtPlanner::estimate(int node) const {
  if (!tree_.expanded(node)) return 0.0;
  if (options_.estimator == AbtEstimator::mean) {
    double total = 0.0;
    std::int64_t n = 0;
    for (int a = 0; a < num_actions_; ++a) {
      total += tree_.total_q[tree_.slot(node, a)];
      n += tree_.visits[tree_.slot(node, a)];
    }
    return n > 0 ? total / static_cast<double>(n) : 0.0;
  }
  double best = -std::numeric_limits<double>::infinity(), total = 0.0;
  std::int64_t n = 0;
  bool any = false;
  for (int a = 0; a < num_actions_; ++a) {
    const std::size_t ba = tree_.slot(node, a);
    total += tree_.total_q[ba];
    n += tree_.visits[ba];
    if (tree_.visits[ba] == 0 || tree_.visits[ba] < options_.min_action_visits) continue;
    best = std::max(best, tree_.total_q[ba] / static_cast<double>(tree_.visits[ba]));
    any = true;
  }
  // No action with min_action_visits samples yet: the mean of all samples,
  // which is 0 with none (OPPT's value of an unvisited belief).
  if (any) return best;
  return n > 0 ? total / static_cast<double>(n) : 0.0;
}

double AbtPlanner::action_q(int node, int a) const {
  const std::int64_t n = action_visits(node, a);
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  return tree_.total_q[tree_.slot(node, a)] / static_cast<double>(n);
}

int AbtPlanner::select_action(int node) {
  std::int64_t total = 0;
  for (int a = 0; a < num_actions_; ++a) total += tree_.visits[tree_.slot(node, a)];
  const double log_total = std::log(static_cast<double>(total));
  tree_search::RandomArgmax best;
  for (int a = 0; a < num_actions_; ++a) {
    const std::size_t ba = tree_.slot(node, a);
    const std::int64_t n = tree_.visits[ba];
    if (n == 0) continue;  // only visited actions compete once the queue is empty
    best.offer(a,
               tree_search::ucb1(tree_.total_q[ba] / static_cast<double>(n), n, log_total,
                                 exploration_.value()),
               rng_);
  }
  return best.best();
}

void AbtPlanner::single_search(int root_particle) {
  const auto dim = state_.size();
  const auto* root_state = histories_.states.data() + static_cast<std::size_t>(root_particle) * dim;
  std::copy(root_state, root_state + dim, state_.begin());
  const int first = add_entry(state_, 0);
  histories_.sequence_start.push_back(first);
  int node = 0, depth = 1, a_prev = -1;
  double last_value = 0.0;
  for (;;) {
    if (depth > depth_limit_) {
      last_value = leaf_value(state_, a_prev, depth);
      break;
    }
    if (!tree_.expanded(node)) tree_.add_block(node, &rng_);
    const auto block = static_cast<std::size_t>(tree_.block[static_cast<std::size_t>(node)]);
    std::int32_t& left = tree_.untried_left[block];
    const bool unvisited = left > 0;
    const int a = unvisited ? tree_.untried[block * static_cast<std::size_t>(num_actions_) +
                                            static_cast<std::size_t>(--left)]
                            : select_action(node);
    const StepResult r = model_.step(state_, a, rng_, next_state_, obs_);
    const auto current = histories_.node.size() - 1;
    histories_.action[current] = a;
    histories_.reward[current] = r.reward;
    std::copy(obs_.begin(), obs_.end(),
              histories_.observations.end() - static_cast<std::ptrdiff_t>(obs_.size()));
    const std::size_t ba = tree_.slot(node, a);
    const auto found = tree_.branches[ba].find_or_add(discretiser_, a, obs_);
    int child;
    if (found.created) {
      child = tree_.add_node();
      tree_.branches[ba].set_child(found.index, child);
    } else {
      child = tree_.branches[ba].child(found.index);
    }
    node = child;
    ++depth;
    stats_.max_depth_reached = std::max(stats_.max_depth_reached, depth);
    add_entry(next_state_, node);
    if (r.terminal) {
      last_value = 0.0;
      break;
    }
    if (unvisited) {  // the step after an untried action ends the search
      last_value = leaf_value(next_state_, a, depth);
      break;
    }
    state_.swap(next_state_);
    a_prev = a;
  }
  backup(first, last_value);
}

void AbtPlanner::backup(int first_entry, double last_value) {
  double q = last_value;
  for (auto e = static_cast<std::ptrdiff_t>(histories_.node.size()) - 2; e >= first_entry; --e) {
    const auto i = static_cast<std::size_t>(e);
    q = histories_.reward[i] + discount_ * q;
    if (e == first_entry) exploration_.observe_return(q);
    const auto b = static_cast<std::size_t>(histories_.node[i]);
    const std::size_t ba = tree_.slot(static_cast<int>(b), histories_.action[i]);
    ++tree_.visits[ba];
    tree_.total_q[ba] += q;
    ++tree_.edge_visits[static_cast<std::size_t>(histories_.node[i + 1])];
    tree_.value[b] = estimate(static_cast<int>(b));
    q = tree_.value[b];  // the parent's sample uses this belief's current value
  }
}

bool AbtPlanner::register_root_particles(const ParticleBelief& belief) {
  // The histories of earlier steps were dropped when the root moved; the
  // root's particles are this belief's, each a one-entry sequence (docs/solvers.md §ABT.4).
  histories_.clear();
  std::fill_n(tree_.first_particle.begin(), tree_.size, -1);
  root_particles_.clear();
  root_cumulative_.clear();
  const bool weighted = belief.is_weighted();
  double max_log_weight = -std::numeric_limits<double>::infinity();
  for (double w : belief.log_weights()) max_log_weight = std::max(max_log_weight, w);
  double cumulative = 0.0;
  for (std::size_t i = 0; i < belief.size(); ++i) {
    const int e = add_entry(belief.state(i), 0);
    histories_.sequence_start.push_back(e);
    if (model_.is_terminal(belief.state(i))) continue;
    if (weighted) {
      const double w = std::exp(belief.log_weight(i) - max_log_weight);
      if (!(w > 0.0)) continue;
      root_cumulative_.push_back(cumulative += w);
    }
    root_particles_.push_back(e);
  }
  return weighted;
}

int AbtPlanner::draw_root_particle(bool weighted) {
  std::size_t k;
  if (weighted) {
    const double u = rng_.uniform() * root_cumulative_.back();
    k = std::min(static_cast<std::size_t>(
                     std::upper_bound(root_cumulative_.begin(), root_cumulative_.end(), u) -
                     root_cumulative_.begin()),
                 root_particles_.size() - 1);
  } else {
    k = static_cast<std::size_t>(rng_.below(root_particles_.size()));
  }
  return root_particles_[k];
}

int AbtPlanner::plan(const ParticleBelief& belief, const Budget& budget, int steps_left) {
  const BudgetClock clock(budget);
  if (belief.empty()) throw Error(ErrorCode::invalid, "abt: the belief has no particles");
  stats_ = PlanStats{};
  steps_left_ = steps_left;
  depth_limit_ = std::min(max_depth_, steps_left);
  leaf_.set_max_depth(depth_limit_);
  if (!have_root_) {
    tree_.clear();
    tree_.add_node();
    have_root_ = true;
  }
  const bool weighted = register_root_particles(belief);
  exploration_.start_search();
  std::int64_t episodes = 0;
  while (!clock.exhausted(episodes)) {
    ++episodes;  // one single_search (docs/solvers.md §Shared.1)
    if (root_particles_.empty()) {
      ++stats_.terminal_samples;  // every root particle is terminal: nothing to search
      continue;
    }
    single_search(draw_root_particle(weighted));
  }

  stats_.episodes = episodes;
  stats_.root_q.assign(static_cast<std::size_t>(num_actions_),
                       std::numeric_limits<double>::quiet_NaN());
  stats_.root_weight.assign(static_cast<std::size_t>(num_actions_), 0.0);
  tree_search::choose_root_action(
      stats_, num_actions_, rng_,
      [&](int a) { return tree_.expanded(0) ? tree_.visits[tree_.slot(0, a)] : std::int64_t{0}; },
      [&](int a) {
        const std::size_t ba = tree_.slot(0, a);
        return tree_.total_q[ba] / static_cast<double>(tree_.visits[ba]);
      });
  stats_.plan_time_s = clock.elapsed_s();
  return stats_.action;
}

void AbtPlanner::update(int action, std::span<const double> o, const ParticleBelief&) {
  if (!options_.reuse_tree || !have_root_ || !tree_.expanded(0) || action < 0 ||
      action >= num_actions_) {
    have_root_ = false;
    return;
  }
  ObservationBranches& branches = tree_.branches[tree_.slot(0, action)];
  const auto found = branches.find_or_add(discretiser_, action, o);
  if (found.created) {
    // A real observation no search produced: the new root starts empty.
    have_root_ = false;
    return;
  }
  keep_subtree(branches.child(found.index));
}

void AbtPlanner::keep_subtree(int new_root) {
  // Every stored sequence passes through the old root, so none survives: the
  // statistics stay, the particle lists empty (docs/solvers.md §ABT.4 step 3).
  tree_search::reroot(tree_, spare_, new_root, num_actions_, queue_);
  histories_.clear();
}

namespace {

const ParamBinder<AbtOptions>& abt_params() {
  static const ParamBinder<AbtOptions> binder =
      ParamBinder<AbtOptions>()
          .real(&AbtOptions::c, "c",
                "UCB1 exploration constant; -1: c_rel times the spread of returns (the paper's "
                "tuned values: 10 LightDark1D, 550 "
                "Passage, 20 4DOF-Factory)",
                ExplorationConstant::kRelative)
          .integer(&AbtOptions::max_depth, "max_depth",
                   "search depth cap; 0 = ceil(ln 0.01 / ln discount)", 0)
          .choice(&AbtOptions::estimator, "estimator",
                  {{"max", AbtEstimator::max}, {"mean", AbtEstimator::mean}},
                  "belief value in backups: max over visited actions of mean Q (OPPT), or the "
                  "visit-weighted mean of all samples (TAPIR's examples)")
          .integer(&AbtOptions::min_action_visits, "min_action_visits",
                   "the max estimator takes only actions with at least this many visits (the "
                   "mean of all samples while none has); 1 = OPPT's",
                   1)
          .boolean(&AbtOptions::reuse_tree, "reuse_tree",
                   "keep the subtree of the real action and observation across steps (OPPT); "
                   "false rebuilds the tree at every step")
          .group(&AbtOptions::discretisation, discretisation_params())
          .real(&AbtOptions::c_rel, "c_rel", kRelativeExplorationDoc, 0.0);
  return binder;
}

}  // namespace

SolverInfo abt_solver_info() {
  return make_solver_info<AbtPlanner>(
      "abt",
      "ABT (Kurniawati & Yadav 2013; OPPT's version): stored histories, UCB1 with an untried-"
      "action queue, frozen Bellman backups, tree reused across steps",
      abt_params);
}

}  // namespace labecop
