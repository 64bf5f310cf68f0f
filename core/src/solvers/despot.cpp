#include "despot.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <string>

#include "labecop/error.hpp"
#include "solver_info.hpp"

namespace labecop {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

DespotPlanner::DespotPlanner(const Model& model, const DespotOptions& options, std::uint64_t seed)
    : model_(model),
      bounds_(model),
      options_(options),
      discretiser_(options.discretisation, model),
      rng_(seed),
      step_rng_(0),
      num_actions_(model.num_actions()),
      state_dim_(model.state_dim()),
      obs_dim_(model.obs_dim()),
      discount_(model.discount()),
      lower_bound_action_(bounds_.particle_lower_bound_action()),
      has_default_policy_(true),
      // A rollout's sub-call from depth t + 1 has taken one step already; it
      // equals a fresh rollout there unless max_policy_sim_len cuts it first.
      reuse_first_step_(options.max_policy_sim_len >= options.search_depth) {
  if (options.num_scenarios < 1 || options.search_depth < 1 || options.lambda < 0.0 ||
      options.max_policy_sim_len < 0 || !(options.xi >= 0.0 && options.xi <= 1.0))
    throw Error(ErrorCode::invalid,
                "despot: need num_scenarios >= 1, search_depth >= 1, lambda >= 0, "
                "max_policy_sim_len >= 0 and 0 <= xi <= 1");
  if (lower_bound_action_ < 0 || lower_bound_action_ >= num_actions_)
    throw Error(ErrorCode::model, "despot: model '" + model.name() +
                                      "' gives an invalid particle_lower_bound_action");
  const auto k = static_cast<std::size_t>(options.num_scenarios);
  weights_.assign(k, 1.0 / static_cast<double>(options.num_scenarios));
  discount_pow_.resize(static_cast<std::size_t>(options.search_depth) + 2);
  for (std::size_t t = 0; t < discount_pow_.size(); ++t)
    discount_pow_[t] = std::pow(discount_, static_cast<double>(t));
  // The default-policy recursion is at most one level per depth; sizing the
  // levels once keeps references into them valid across the recursion.
  levels_.resize(static_cast<std::size_t>(options.search_depth) + 2);
  obs_.resize(static_cast<std::size_t>(obs_dim_));
  particles_.reset(static_cast<std::size_t>(state_dim_), k);
  last_obs_.resize(obs_.size());
}

void DespotPlanner::seed_scenario(std::int32_t scenario) {
  const auto d = static_cast<std::size_t>(options_.search_depth);
  Rng* row = seeded_.data() + static_cast<std::size_t>(scenario) * d;
  for (std::size_t t = 0; t < d; ++t)
    row[t].reseed(std::bit_cast<std::uint64_t>(phi(scenario, static_cast<int>(t))));
  seeded_ready_[static_cast<std::size_t>(scenario)] = 1;
}

// Inlined into the stepping loops: a call with spans passed on the stack cost
// as much as the generator copy it wraps.
[[gnu::always_inline]] inline StepResult DespotPlanner::step_det(std::span<const double> s,
                                                                 int action, std::int32_t scenario,
                                                                 int depth,
                                                                 std::span<double> s_next,
                                                                 std::span<double> o) {
  // step_det(s, a, φ): every random draw of the step comes from a generator
  // seeded by the bits of φ, so the same scenario at the same depth always
  // takes the same outcome (docs/solvers.md §DESPOT.2).
  if (!seeded_ready_[static_cast<std::size_t>(scenario)]) seed_scenario(scenario);
  step_rng_ =
      seeded_[static_cast<std::size_t>(scenario) * static_cast<std::size_t>(options_.search_depth) +
              static_cast<std::size_t>(depth)];
  return model_.step(s, action, step_rng_, s_next, o);
}

void DespotPlanner::draw_streams(int steps_left) {
  steps_left_ = std::max(steps_left, 1);
  streams_.resize(static_cast<std::size_t>(options_.num_scenarios) *
                  static_cast<std::size_t>(options_.search_depth));
  for (double& u : streams_) u = rng_.uniform();
  seeded_.resize(streams_.size());
  seeded_ready_.assign(static_cast<std::size_t>(options_.num_scenarios), 0);
}

void DespotPlanner::partition(std::size_t count, std::span<const std::int32_t> keys, int partitions,
                              std::vector<std::int32_t>& order,
                              std::vector<std::int32_t>& offsets) {
  // Counting sort: particles of one partition become contiguous, each in its
  // original (scenario) order; terminal particles (key -1) are dropped.
  offsets.assign(static_cast<std::size_t>(partitions) + 1, 0);
  for (std::size_t i = 0; i < count; ++i)
    if (keys[i] >= 0) ++offsets[static_cast<std::size_t>(keys[i]) + 1];
  for (int p = 0; p < partitions; ++p)
    offsets[static_cast<std::size_t>(p) + 1] += offsets[static_cast<std::size_t>(p)];
  order.resize(static_cast<std::size_t>(offsets.back()));
  std::vector<std::int32_t>& cursor = partition_cursor_;
  cursor.assign(offsets.begin(), offsets.end() - 1);
  for (std::size_t i = 0; i < count; ++i)
    if (keys[i] >= 0)
      order[static_cast<std::size_t>(cursor[static_cast<std::size_t>(keys[i])]++)] =
          static_cast<std::int32_t>(i);
}

int DespotPlanner::observation_key(ObservationBranches& branches, int action) {
  // Runs of equal observations are the rule (one robot cell in Tag, the null
  // observation of a move): the previous particle's key is reused when the
  // observation is bit-for-bit the same, which gives the discretiser's answer.
  if (last_key_ >= 0 &&
      std::equal(obs_.begin(), obs_.end(), last_obs_.begin(), [](double a, double b) {
        return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
      }))
    return last_key_;
  last_key_ = branches.find_or_add(discretiser_, action, obs_).index;
  std::copy(obs_.begin(), obs_.end(), last_obs_.begin());
  return last_key_;
}

double DespotPlanner::policy_value(int level, std::size_t count, int depth, int steps,
                                   int& first_action) {
  const auto sd = static_cast<std::size_t>(state_dim_);
  RolloutLevel& here = levels_[static_cast<std::size_t>(level)];
  const std::span<const double> states(here.states.data(), count * sd);
  const std::span<const double> w(weights_.data(), count);
  auto particle_bound = [&] {
    double v = 0.0;
    for (std::size_t i = 0; i < count; ++i)
      v += w[i] * bounds_.particle_lower_bound(states.subspan(i * sd, sd));
    return v;
  };
  first_action = lower_bound_action_;
  if (level == 0) first_step_action_ = -1;
  // The run ends here: nothing more is earned (docs/solvers.md §Shared.3, decision J1).
  if (depth >= steps_left_) return 0.0;
  // The streams are exhausted, or the policy has run long enough.
  if (depth >= options_.search_depth || steps >= options_.max_policy_sim_len)
    return particle_bound();
  const int action = bounds_.default_policy_action(states, w);
  if (action < 0) {
    has_default_policy_ = false;
    return particle_bound();
  }
  if (action >= num_actions_)
    throw Error(ErrorCode::model, "model '" + model_.name() + "' default policy returned action " +
                                      std::to_string(action));
  first_action = action;
  if (level == 0) {
    first_step_action_ = action;
    first_step_values_.clear();
    first_step_actions_.clear();
  }

  here.next_states.resize(count * sd);
  here.keys.resize(count);
  here.branches.clear();
  last_key_ = -1;
  double value = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    const StepResult r = step_det(states.subspan(i * sd, sd), action, here.scenarios[i], depth,
                                  {here.next_states.data() + i * sd, sd}, obs_);
    value += w[i] * r.reward;
    here.keys[i] = r.terminal ? -1 : observation_key(here.branches, action);
  }
  const int partitions = here.branches.size();
  RolloutLevel& next = levels_[static_cast<std::size_t>(level) + 1];
  if (partitions == 1 && std::find(here.keys.begin(), here.keys.end(), -1) == here.keys.end()) {
    // The common case: one observation, nobody terminated. This level's data
    // is not needed after the recursion, so hand the buffers down.
    next.states.swap(here.next_states);
    next.scenarios.swap(here.scenarios);
    int sub_action;
    const double sub = policy_value(level + 1, count, depth + 1, steps + 1, sub_action);
    if (level == 0) record_first_step(sub, sub_action);
    return value + discount_ * sub;
  }
  partition(count, here.keys, partitions, here.order, here.offsets);
  for (int p = 0; p < partitions; ++p) {
    const auto from = static_cast<std::size_t>(here.offsets[static_cast<std::size_t>(p)]);
    const auto to = static_cast<std::size_t>(here.offsets[static_cast<std::size_t>(p) + 1]);
    next.states.resize((to - from) * sd);
    next.scenarios.resize(to - from);
    for (std::size_t j = from; j < to; ++j) {
      const auto i = static_cast<std::size_t>(here.order[j]);
      std::copy_n(here.next_states.begin() + static_cast<std::ptrdiff_t>(i * sd), sd,
                  next.states.begin() + static_cast<std::ptrdiff_t>((j - from) * sd));
      next.scenarios[j - from] = here.scenarios[i];
    }
    int sub_action;
    const double sub = policy_value(level + 1, to - from, depth + 1, steps + 1, sub_action);
    if (level == 0) record_first_step(sub, sub_action);
    value += discount_ * sub;
  }
  return value;
}

DespotPlanner::ValuedAction DespotPlanner::lower_bound_value(
    std::span<const double> states, std::span<const std::int32_t> scenarios, int depth) {
  RolloutLevel& first = levels_[0];
  first.states.assign(states.begin(), states.end());
  first.scenarios.assign(scenarios.begin(), scenarios.end());
  int action = lower_bound_action_;
  const double value = policy_value(0, scenarios.size(), depth, 0, action);
  return {action, value};
}

double DespotPlanner::upper_bound_value(std::span<const double> states) const {
  const auto sd = static_cast<std::size_t>(state_dim_);
  double u = 0.0;
  for (std::size_t i = 0; i < states.size() / sd; ++i)
    u += weights_[0] * bounds_.upper_bound(states.subspan(i * sd, sd));
  return u;
}

int DespotPlanner::new_vnode(int depth, int parent_q, std::size_t particle_begin,
                             std::size_t count) {
  const auto id = static_cast<int>(v_depth_.size());
  v_depth_.push_back(depth);
  v_parent_q_.push_back(parent_q);
  v_first_q_.push_back(-1);
  v_particle_begin_.push_back(particle_begin);
  v_particle_count_.push_back(count);
  v_lower_.push_back(0.0);
  v_upper_.push_back(0.0);
  v_utility_upper_.push_back(0.0);
  v_default_value_.push_back(0.0);
  v_default_action_.push_back(lower_bound_action_);
  v_rollout_action_.push_back(-1);
  v_rollout_begin_.push_back(0);
  return id;
}

double DespotPlanner::weight(int v) const {
  return static_cast<double>(v_particle_count_[static_cast<std::size_t>(v)]) * weights_[0];
}

int DespotPlanner::parent_v(int v) const {
  const int q = v_parent_q_[static_cast<std::size_t>(v)];
  return q < 0 ? -1 : q_parent_v_[static_cast<std::size_t>(q)];
}

void DespotPlanner::record_first_step(double value, int action) {
  first_step_values_.push_back(value);
  first_step_actions_.push_back(action);
}

void DespotPlanner::init_bounds(int v, const CachedBound* cached) {
  const auto i = static_cast<std::size_t>(v);
  const int t = v_depth_[i];
  if (t >= steps_left_) {
    // Past the end of the run: the value is exactly 0.
    v_lower_[i] = v_upper_[i] = v_utility_upper_[i] = v_default_value_[i] = 0.0;
    return;
  }
  const auto sd = static_cast<std::size_t>(state_dim_);
  const std::size_t count = v_particle_count_[i];
  const std::span<const double> states(levels_[0].states.data(), count * sd);
  const double g = discount_pow_[static_cast<std::size_t>(t)];
  const double upper = upper_bound_value(states) * g;
  int action = lower_bound_action_;
  double lower;
  if (cached != nullptr) {
    lower = cached->value;
    action = cached->action;
  } else {
    lower = policy_value(0, count, t, 0, action);
    if (reuse_first_step_ && first_step_action_ >= 0) {
      // Keep the rollout's per-branch values for this node's expansion.
      v_rollout_action_[i] = first_step_action_;
      v_rollout_begin_[i] = static_cast<std::int32_t>(rollout_values_.size());
      rollout_values_.insert(rollout_values_.end(), first_step_values_.begin(),
                             first_step_values_.end());
      rollout_actions_.insert(rollout_actions_.end(), first_step_actions_.begin(),
                              first_step_actions_.end());
    }
  }
  v_default_action_[i] = action;
  v_default_value_[i] = lower * g;
  v_lower_[i] = v_default_value_[i];
  v_utility_upper_[i] = upper;
  v_upper_[i] = upper - options_.lambda;
  // No search below D - 1: close the gap there (and wherever the bounds cross).
  if (v_upper_[i] < v_lower_[i] || t == options_.search_depth - 1) v_upper_[i] = v_lower_[i];
}

double DespotPlanner::step_particles(std::size_t begin, std::size_t count, int depth, int action) {
  const auto sd = static_cast<std::size_t>(state_dim_);
  next_states_.resize(count * sd);
  keys_.resize(count);
  branches_.clear();
  last_key_ = -1;
  const double w = weights_[0];
  double reward = 0.0;
  const double* states = particles_.states(begin);
  const std::int32_t* scenarios = particles_.scenarios(begin);
  for (std::size_t k = 0; k < count; ++k) {
    const StepResult r = step_det({states + k * sd, sd}, action, scenarios[k], depth,
                                  {next_states_.data() + k * sd, sd}, obs_);
    reward += r.reward * w;
    keys_[k] = r.terminal ? -1 : observation_key(branches_, action);
  }
  partition(count, keys_, branches_.size(), order_, offsets_);
  return reward;
}

void DespotPlanner::gather_partition(const std::int32_t* scenarios, std::size_t from,
                                     std::size_t to, double* states_out,
                                     std::int32_t* scenarios_out) const {
  // The particles order_[from, to) of the last step_particles call, whose
  // scenario ids were `scenarios`.
  const auto sd = static_cast<std::size_t>(state_dim_);
  for (std::size_t j = from; j < to; ++j) {
    const auto k = static_cast<std::size_t>(order_[j]);
    scenarios_out[j - from] = scenarios[k];
    std::copy_n(next_states_.data() + k * sd, sd, states_out + (j - from) * sd);
  }
}

void DespotPlanner::materialise(int v) {
  // The children of an expansion keep only their particle count: most are
  // never expanded, and storing every child's particles made the tree grow
  // by num_actions x count states per trial. Stepping the parent's particles
  // again under the same action gives the same states and the same partition
  // (step_det is a function of state, action and φ; branches are numbered in
  // particle order).
  const auto i = static_cast<std::size_t>(v);
  const int q = v_parent_q_[i];
  const int parent = q_parent_v_[static_cast<std::size_t>(q)];
  const auto pi = static_cast<std::size_t>(parent);
  const std::size_t begin = v_particle_begin_[pi];
  step_particles(begin, v_particle_count_[pi], v_depth_[pi], q - v_first_q_[pi]);
  const auto part = static_cast<std::size_t>(v - q_child_begin_[static_cast<std::size_t>(q)]);
  const std::size_t stored = particles_.allocate(v_particle_count_[i]);
  v_particle_begin_[i] = stored;
  gather_partition(particles_.scenarios(begin), static_cast<std::size_t>(offsets_[part]),
                   static_cast<std::size_t>(offsets_[part + 1]), particles_.states(stored),
                   particles_.scenarios(stored));
}

void DespotPlanner::expand(int v) {
  const auto vi = static_cast<std::size_t>(v);
  if (v_particle_begin_[vi] == kNotStored) materialise(v);
  const int t = v_depth_[vi];
  const std::size_t begin = v_particle_begin_[vi], count = v_particle_count_[vi];
  v_first_q_[vi] = static_cast<std::int32_t>(q_parent_v_.size());
  for (int a = 0; a < num_actions_; ++a) {
    const auto q = static_cast<std::size_t>(q_parent_v_.size());
    q_parent_v_.push_back(v);
    q_child_begin_.push_back(0);
    q_child_count_.push_back(0);
    q_step_reward_.push_back(0.0);
    q_lower_.push_back(0.0);
    q_upper_.push_back(0.0);
    q_utility_upper_.push_back(0.0);

    const double reward = step_particles(begin, count, t, a);
    const double step_reward =
        discount_pow_[static_cast<std::size_t>(t)] * reward - options_.lambda;
    const int partitions = branches_.size();
    // The default policy's first step from v took this action: its branches
    // are these children, and their default-policy values are already known.
    const bool reuse = v_rollout_action_[vi] == a;

    double lower = step_reward, upper = step_reward;
    q_child_begin_[q] = static_cast<std::int32_t>(v_depth_.size());
    q_child_count_[q] = partitions;
    for (int part = 0; part < partitions; ++part) {
      const auto from = static_cast<std::size_t>(offsets_[static_cast<std::size_t>(part)]);
      const auto to = static_cast<std::size_t>(offsets_[static_cast<std::size_t>(part) + 1]);
      RolloutLevel& first = levels_[0];
      first.states.resize((to - from) * static_cast<std::size_t>(state_dim_));
      first.scenarios.resize(to - from);
      gather_partition(particles_.scenarios(begin), from, to, first.states.data(),
                       first.scenarios.data());
      const int child = new_vnode(t + 1, static_cast<int>(q), kNotStored, to - from);
      if (reuse) {
        const auto r = static_cast<std::size_t>(v_rollout_begin_[vi] + part);
        const CachedBound cached{rollout_values_[r], rollout_actions_[r]};
        init_bounds(child, &cached);
      } else {
        init_bounds(child, nullptr);
      }
      lower += v_lower_[static_cast<std::size_t>(child)];
      upper += v_upper_[static_cast<std::size_t>(child)];
    }
    q_step_reward_[q] = step_reward;
    q_lower_[q] = lower;
    q_upper_[q] = upper;
    q_utility_upper_[q] = upper + options_.lambda;
  }
}

void DespotPlanner::update_v(int v) {
  const auto i = static_cast<std::size_t>(v);
  const int first = v_first_q_[i];
  if (first < 0) return;  // a leaf keeps its initial bounds
  double lower = v_default_value_[i], upper = v_default_value_[i], utility = -kInf;
  for (int q = first; q < first + num_actions_; ++q) {
    const auto j = static_cast<std::size_t>(q);
    lower = std::max(lower, q_lower_[j]);
    upper = std::max(upper, q_upper_[j]);
    utility = std::max(utility, q_utility_upper_[j]);
  }
  if (lower > v_lower_[i]) v_lower_[i] = lower;
  if (upper < v_upper_[i]) v_upper_[i] = upper;
  if (utility < v_utility_upper_[i]) v_utility_upper_[i] = utility;
}

void DespotPlanner::update_q(int q) {
  const auto j = static_cast<std::size_t>(q);
  double lower = q_step_reward_[j], upper = q_step_reward_[j];
  double utility = q_step_reward_[j] + options_.lambda;
  for (int c = q_child_begin_[j]; c < q_child_begin_[j] + q_child_count_[j]; ++c) {
    const auto i = static_cast<std::size_t>(c);
    lower += v_lower_[i];
    upper += v_upper_[i];
    utility += v_utility_upper_[i];
  }
  if (lower > q_lower_[j]) q_lower_[j] = lower;
  if (upper < q_upper_[j]) q_upper_[j] = upper;
  if (utility < q_utility_upper_[j]) q_utility_upper_[j] = utility;
}

void DespotPlanner::backup(int v) {
  while (true) {
    update_v(v);
    const int q = v_parent_q_[static_cast<std::size_t>(v)];
    if (q < 0) break;
    update_q(q);
    v = q_parent_v_[static_cast<std::size_t>(q)];
  }
}

int DespotPlanner::find_blocker(int v) const {
  int count = 1;
  for (int cur = v; cur >= 0; cur = parent_v(cur), ++count) {
    const auto i = static_cast<std::size_t>(cur);
    if (v_utility_upper_[i] - count * options_.lambda <= v_default_value_[i]) return cur;
  }
  return -1;
}

void DespotPlanner::set_to_default(int v) {
  const auto i = static_cast<std::size_t>(v);
  v_lower_[i] = v_upper_[i] = v_utility_upper_[i] = v_default_value_[i];
}

void DespotPlanner::exploit_blockers(int v) {
  if (options_.lambda <= 0.0) return;
  int cur = v;
  while (cur >= 0) {
    const int blocker = find_blocker(cur);
    if (blocker < 0) break;
    const int q = v_parent_q_[static_cast<std::size_t>(cur)];
    if (q < 0 || blocker == cur) {
      set_to_default(cur);
    } else {
      // Prune the whole observation branching below the parent action.
      const auto j = static_cast<std::size_t>(q);
      for (int c = q_child_begin_[j]; c < q_child_begin_[j] + q_child_count_[j]; ++c)
        set_to_default(c);
    }
    backup(cur);
    cur = parent_v(cur);
  }
}

int DespotPlanner::trial() {
  int cur = 0;
  do {
    trial_depth_ = std::max(trial_depth_, v_depth_[static_cast<std::size_t>(cur)]);
    exploit_blockers(cur);
    if (gap(cur) == 0.0) break;
    if (v_first_q_[static_cast<std::size_t>(cur)] < 0) expand(cur);
    const int first = v_first_q_[static_cast<std::size_t>(cur)];
    int qstar = first;
    for (int q = first + 1; q < first + num_actions_; ++q)
      if (q_upper_[static_cast<std::size_t>(q)] > q_upper_[static_cast<std::size_t>(qstar)])
        qstar = q;
    const auto j = static_cast<std::size_t>(qstar);
    int next = -1;
    double best = -kInf;
    for (int c = q_child_begin_[j]; c < q_child_begin_[j] + q_child_count_[j]; ++c) {
      const double e = weu(c);
      if (e >= best) {
        best = e;
        next = c;
      }
    }
    if (next < 0) break;  // every scenario terminated under a*
    if (cur == 0) ++root_trials_[static_cast<std::size_t>(qstar - first)];
    cur = next;
  } while (v_depth_[static_cast<std::size_t>(cur)] < options_.search_depth && weu(cur) > 0.0);
  trial_depth_ = std::max(trial_depth_, v_depth_[static_cast<std::size_t>(cur)]);
  return cur;
}

double DespotPlanner::root_q_upper(int action) const {
  if (v_first_q_.empty() || v_first_q_[0] < 0) return kNaN;
  return q_upper_[static_cast<std::size_t>(v_first_q_[0] + action)];
}

void DespotPlanner::clear_tree() {
  v_depth_.clear();
  v_parent_q_.clear();
  v_first_q_.clear();
  v_particle_begin_.clear();
  v_particle_count_.clear();
  v_lower_.clear();
  v_upper_.clear();
  v_utility_upper_.clear();
  v_default_value_.clear();
  v_default_action_.clear();
  v_rollout_action_.clear();
  v_rollout_begin_.clear();
  rollout_values_.clear();
  rollout_actions_.clear();
  q_parent_v_.clear();
  q_child_begin_.clear();
  q_child_count_.clear();
  q_step_reward_.clear();
  q_lower_.clear();
  q_upper_.clear();
  q_utility_upper_.clear();
  particles_.clear();
}

bool DespotPlanner::sample_scenarios(const ParticleBelief& belief) {
  // K scenarios: systematic resampling of the non-terminal particles, then
  // shuffled (ParticleBelief::Sample in the C++ code), each of weight 1/K.
  root_log_weights_.assign(belief.log_weights().begin(), belief.log_weights().end());
  bool any = false;
  for (std::size_t i = 0; i < belief.size(); ++i) {
    if (model_.is_terminal(belief.state(i))) root_log_weights_[i] = -kInf;
    any = any || root_log_weights_[i] > -kInf;
  }
  if (!any) return false;
  const auto k = static_cast<std::size_t>(options_.num_scenarios);
  systematic_resample(root_log_weights_, k, rng_, sample_index_);
  for (std::size_t i = k; i > 1; --i) std::swap(sample_index_[i - 1], sample_index_[rng_.below(i)]);
  const std::size_t root = particles_.allocate(k);
  double* states = particles_.states(root);
  std::int32_t* scenarios = particles_.scenarios(root);
  const auto sd = static_cast<std::size_t>(state_dim_);
  for (std::size_t i = 0; i < k; ++i) {
    const auto s = belief.state(sample_index_[i]);
    std::copy(s.begin(), s.end(), states + i * sd);
    scenarios[i] = static_cast<std::int32_t>(i);
  }
  return true;
}

std::int64_t DespotPlanner::run_trials(const Budget& budget, const BudgetClock& clock) {
  std::int64_t trials = 0;
  const bool unlimited = budget.episodes <= 0 && budget.time_s <= 0.0;
  do {
    backup(trial());
    ++trials;
    if (unlimited || (budget.episodes > 0 && trials >= budget.episodes)) break;
    // The C++ stop rule: stop when one more trial of average cost would overrun.
    if (budget.time_s > 0.0 &&
        clock.elapsed_s() * static_cast<double>(trials + 1) / static_cast<double>(trials) >=
            budget.time_s)
      break;
  } while (gap(0) > 1e-6);
  return trials;
}

int DespotPlanner::best_root_action() {
  // The best lower bound among the root's actions, unless the default move is better.
  int action = -1;
  double best = -kInf;
  const int first = v_first_q_[0];
  if (first >= 0) {
    for (int a = 0; a < num_actions_; ++a) {
      const double lower = q_lower_[static_cast<std::size_t>(first + a)];
      stats_.root_q[static_cast<std::size_t>(a)] = lower;
      stats_.root_weight[static_cast<std::size_t>(a)] =
          static_cast<double>(root_trials_[static_cast<std::size_t>(a)]);
      if (lower > best) {
        best = lower;
        action = a;
      }
    }
  } else {
    stats_.fallback_action = true;  // no trial expanded the root: the default move decides
  }
  if (v_default_value_[0] > best) action = v_default_action_[0];
  return action;
}

int DespotPlanner::plan(const ParticleBelief& belief, const Budget& budget, int steps_left) {
  BudgetClock clock(budget);  // covers sampling, the streams and the root bounds too
  stats_ = PlanStats{};
  stats_.root_q.assign(static_cast<std::size_t>(num_actions_), kNaN);
  stats_.root_weight.assign(static_cast<std::size_t>(num_actions_), 0.0);
  root_trials_.assign(static_cast<std::size_t>(num_actions_), 0);
  trial_depth_ = 0;
  if (belief.empty()) throw Error(ErrorCode::invalid, "despot: empty belief");

  clear_tree();
  if (!sample_scenarios(belief)) {
    stats_.action = static_cast<int>(rng_.below(static_cast<std::uint64_t>(num_actions_)));
    stats_.fallback_action = true;
    stats_.terminal_samples = static_cast<std::int64_t>(belief.size());
    stats_.plan_time_s = clock.elapsed_s();
    return stats_.action;
  }
  draw_streams(steps_left);  // a fresh K x D table of uniforms every step
  new_vnode(0, -1, 0, static_cast<std::size_t>(options_.num_scenarios));
  const auto k = static_cast<std::size_t>(options_.num_scenarios);
  levels_[0].states.assign(particles_.states(0),
                           particles_.states(0) + k * static_cast<std::size_t>(state_dim_));
  levels_[0].scenarios.assign(particles_.scenarios(0), particles_.scenarios(0) + k);
  init_bounds(0, nullptr);

  stats_.episodes = run_trials(budget, clock);
  stats_.action = best_root_action();
  stats_.max_depth_reached = trial_depth_ + 1;  // section-0 depth: the root is 1
  stats_.plan_time_s = clock.elapsed_s();
  return stats_.action;
}

namespace {

const ParamBinder<DespotOptions>& despot_params() {
  static const ParamBinder<DespotOptions> binder =
      ParamBinder<DespotOptions>()
          .integer(&DespotOptions::num_scenarios, "num_scenarios",
                   "K, scenarios sampled from the belief each step", 1)
          .integer(&DespotOptions::search_depth, "search_depth",
                   "D, the depth of the tree (the root has depth 0)", 1)
          .real(&DespotOptions::lambda, "lambda", "regularisation constant (pruning_constant)", 0.0)
          .real(&DespotOptions::xi, "xi", "target gap fraction in WEU", 0.0, 1.0)
          .integer(&DespotOptions::max_policy_sim_len, "max_policy_sim_len",
                   "steps of the default policy before its particle bound", 0)
          .group(&DespotOptions::discretisation, discretisation_params());
  return binder;
}

}  // namespace

SolverInfo despot_solver_info() {
  return make_solver_info<DespotPlanner>(
      "despot",
      "AR-DESPOT as in the C++ code (Ye et al. 2017): K scenarios, weighted discounted bounds, "
      "lambda regularisation, WEU trials; observations branch by the discretiser",
      despot_params);
}

}  // namespace labecop
