#include "pomcpow.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "labecop/error.hpp"
#include "solver_info.hpp"
#include "tree_search_util.hpp"

namespace labecop {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Above this log-ratio the stored weights are rebased (exp(700) is near the
// largest double).
constexpr double kRebaseLogRatio = 600.0;
}  // namespace

PomcpowPlanner::PomcpowPlanner(const Model& model, const PomcpowOptions& options,
                               std::uint64_t seed)
    : model_(model),
      options_(options),
      exploration_(model, options.c, options.c_rel, "pomcpow"),
      rng_(seed),
      leaf_(model, 1),
      num_actions_(model.num_actions()),
      state_dim_(model.state_dim()),
      obs_dim_(model.obs_dim()),
      max_depth_(options.max_depth > 0 ? options.max_depth : default_max_depth(model.discount())),
      discount_(model.discount()) {
  if (num_actions_ < 1) throw Error(ErrorCode::invalid, "pomcpow: the model has no action");
  const auto depth_slots = static_cast<std::size_t>(max_depth_ + 2);
  scratch_next_.resize(depth_slots * static_cast<std::size_t>(state_dim_));
  scratch_resampled_.resize(depth_slots * static_cast<std::size_t>(state_dim_));
  scratch_obs_.resize(depth_slots * static_cast<std::size_t>(std::max(obs_dim_, 1)));
}

void PomcpowPlanner::clear_tree() {
  h_total_n_.clear();
  h_first_action_.clear();
  h_particles_.clear();
  h_observation_.clear();
  a_n_.clear();
  a_v_.clear();
  a_children_.clear();
  a_generated_.clear();
  particles_used_ = 0;
  generated_used_ = 0;
  std::fill(slots_.begin(), slots_.end(), Slot{});
  slots_used_ = 0;
}

std::span<const double> PomcpowPlanner::observation(int h) const {
  return {h_observation_.data() + static_cast<std::size_t>(h) * static_cast<std::size_t>(obs_dim_),
          static_cast<std::size_t>(obs_dim_)};
}

int PomcpowPlanner::new_observation_node(std::span<const double> o) {
  const auto id = static_cast<int>(h_total_n_.size());
  h_total_n_.push_back(0);
  h_first_action_.push_back(-1);
  h_observation_.insert(h_observation_.end(), o.begin(), o.end());
  if (id == 0) {
    h_particles_.push_back(-1);  // the root uses the real belief
  } else {
    if (particles_used_ == particle_pool_.size()) particle_pool_.emplace_back();
    particle_pool_[particles_used_].clear();
    h_particles_.push_back(static_cast<std::int32_t>(particles_used_++));
  }
  return id;
}

void PomcpowPlanner::expand_actions(int h) {
  h_first_action_[static_cast<std::size_t>(h)] = static_cast<std::int32_t>(a_n_.size());
  for (int a = 0; a < num_actions_; ++a) {
    a_n_.push_back(0);
    a_v_.push_back(0.0);
    a_children_.push_back(0);
    if (generated_used_ == generated_pool_.size()) generated_pool_.emplace_back();
    generated_pool_[generated_used_].clear();
    a_generated_.push_back(static_cast<std::int32_t>(generated_used_++));
  }
}

int PomcpowPlanner::select_action_node(int h) {
  const int first = h_first_action_[static_cast<std::size_t>(h)];
  const double log_n = std::log(static_cast<double>(h_total_n_[static_cast<std::size_t>(h)]));
  double best = -kInf;
  int chosen = first, ties = 0;
  for (int ha = first; ha < first + num_actions_; ++ha) {
    const auto i = static_cast<std::size_t>(ha);
    double score;
    if (std::isinf(a_v_[i]))
      score = a_v_[i];
    else if (a_n_[i] == 0)
      score = kInf;
    else
      score = a_v_[i] + exploration_.value() * std::sqrt(log_n / static_cast<double>(a_n_[i]));
    if (score > best) {
      best = score;
      chosen = ha;
      ties = 1;
    } else if (score == best && rng_.below(static_cast<std::uint64_t>(++ties)) == 0) {
      chosen = ha;  // reservoir sampling: uniform among the maximisers
    }
  }
  return chosen;
}

std::uint64_t PomcpowPlanner::observation_hash(int ha, std::span<const double> o) const {
  std::uint64_t h = splitmix64(static_cast<std::uint64_t>(ha));
  for (double x : o) h = splitmix64(h ^ std::bit_cast<std::uint64_t>(x));
  return h;
}

int PomcpowPlanner::find_child(int ha, std::span<const double> o) const {
  if (slots_.empty()) return -1;
  const std::uint64_t hash = observation_hash(ha, o);
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t i = hash & mask;; i = (i + 1) & mask) {
    const Slot& slot = slots_[i];
    if (slot.child < 0) return -1;
    if (slot.hash != hash || slot.ha != ha) continue;
    const auto stored = observation(slot.child);
    bool same = true;
    for (std::size_t k = 0; k < o.size() && same; ++k)
      same = std::bit_cast<std::uint64_t>(stored[k]) == std::bit_cast<std::uint64_t>(o[k]);
    if (same) return slot.child;
  }
}

void PomcpowPlanner::insert_child(int ha, int child) {
  if (2 * (slots_used_ + 1) > slots_.size()) {
    std::vector<Slot> old;
    old.swap(slots_);
    slots_.assign(std::max<std::size_t>(64, 2 * old.size()), Slot{});
    slots_used_ = 0;
    for (const Slot& s : old)
      if (s.child >= 0) insert_child(s.ha, s.child);
  }
  const std::uint64_t hash = observation_hash(ha, observation(child));
  const std::size_t mask = slots_.size() - 1;
  std::size_t i = hash & mask;
  while (slots_[i].child >= 0) i = (i + 1) & mask;
  slots_[i] = Slot{hash, ha, child};
  ++slots_used_;
}

void PomcpowPlanner::add_particle(int hao, std::span<const double> s, const StepResult& step,
                                  double log_z) {
  ParticleSet& set =
      particle_pool_[static_cast<std::size_t>(h_particles_[static_cast<std::size_t>(hao)])];
  if (set.cumulative.empty()) {
    set.log_ref = log_z;
  } else if (log_z - set.log_ref > kRebaseLogRatio) {
    const double scale = std::exp(set.log_ref - log_z);
    for (double& c : set.cumulative) c *= scale;
    set.log_ref = log_z;
  }
  const double w = std::exp(log_z - set.log_ref);
  set.states.insert(set.states.end(), s.begin(), s.end());
  set.rewards.push_back(step.reward);
  set.terminal.push_back(step.terminal ? 1 : 0);
  set.cumulative.push_back((set.cumulative.empty() ? 0.0 : set.cumulative.back()) + w);
}

std::size_t PomcpowPlanner::sample_particle(int hao) {
  const ParticleSet& set =
      particle_pool_[static_cast<std::size_t>(h_particles_[static_cast<std::size_t>(hao)])];
  const double u = rng_.uniform() * set.cumulative.back();
  const auto it = std::upper_bound(set.cumulative.begin(), set.cumulative.end(), u);
  return std::min(static_cast<std::size_t>(it - set.cumulative.begin()), set.cumulative.size() - 1);
}

double PomcpowPlanner::simulate(int h, std::span<const double> s, int a_prev, int depth) {
  if (depth > steps_left_) return 0.0;  // the run ends here: nothing more to earn
  if (depth > max_depth_) return leaf_(s, a_prev, depth, rng_);  // the solver's own cap
  stats_.max_depth_reached = std::max(stats_.max_depth_reached, depth);

  if (h_first_action_[static_cast<std::size_t>(h)] < 0) expand_actions(h);
  const int ha = select_action_node(h);
  const int action = ha - h_first_action_[static_cast<std::size_t>(h)];
  const auto sd = static_cast<std::size_t>(state_dim_);
  const auto od = static_cast<std::size_t>(obs_dim_);
  const auto d = static_cast<std::size_t>(depth);
  std::span<double> s_next(scratch_next_.data() + d * sd, sd);
  std::span<double> o(scratch_obs_.data() + d * od, od);
  const StepResult step = model_.step(s, action, rng_, s_next, o);

  const auto iha = static_cast<std::size_t>(ha);
  bool widened = false, created = false;
  int hao = -1;
  // Observation widening; the counts are taken before this visit's increment.
  if (static_cast<double>(a_children_[iha]) <=
      options_.k_o * std::pow(static_cast<double>(a_n_[iha]), options_.alpha_o)) {
    widened = true;
    hao = find_child(ha, o);
    if (hao < 0) {
      const double log_z =
          checked_log_density(model_.obs_log_density(s_next, action, o), model_, action);
      if (log_z == -kInf)
        throw Error(ErrorCode::model,
                    "model '" + model_.name() +
                        "': Z(o | s') = 0 for the state that generated o (action " +
                        model_.action_name(action) + ")");
      hao = new_observation_node(o);
      add_particle(hao, s_next, step, log_z);
      ++a_children_[iha];
      insert_child(ha, hao);
      created = true;
    }
    generated_pool_[static_cast<std::size_t>(a_generated_[iha])].push_back(hao);
  }

  double total;
  if (created) {
    const int child_depth = depth + 1;
    const bool ends = step.terminal || child_depth > steps_left_;
    const double leaf = ends ? 0.0 : leaf_(s_next, action, child_depth, rng_);
    total = step.reward + discount_ * leaf;
  } else {
    if (!widened || options_.resample_repeat) {
      const auto& generated = generated_pool_[static_cast<std::size_t>(a_generated_[iha])];
      hao = generated[rng_.below(generated.size())];
    }
    // Otherwise (the repeat case) hao is the child the generated observation matched.
    const double log_z = checked_log_density(
        model_.obs_log_density(s_next, action, observation(hao)), model_, action);
    add_particle(hao, s_next, step, log_z);
    const std::size_t k = sample_particle(hao);
    const ParticleSet& set =
        particle_pool_[static_cast<std::size_t>(h_particles_[static_cast<std::size_t>(hao)])];
    std::span<double> resampled(scratch_resampled_.data() + d * sd, sd);
    std::copy_n(set.states.begin() + static_cast<std::ptrdiff_t>(k * sd), sd, resampled.begin());
    // Decision D11 (docs/solvers.md §POMCPOW.4): the reward stored with the resampled pair.
    const double stored_reward = set.rewards[k];
    const bool ends = set.terminal[k] != 0;
    total = stored_reward + (ends ? 0.0 : discount_ * simulate(hao, resampled, action, depth + 1));
  }

  ++a_n_[iha];
  ++h_total_n_[static_cast<std::size_t>(h)];
  if (std::isfinite(a_v_[iha])) a_v_[iha] += (total - a_v_[iha]) / static_cast<double>(a_n_[iha]);
  return total;
}

int PomcpowPlanner::pick_root_particle(const ParticleBelief& belief) {
  if (root_cumulative_.empty()) return static_cast<int>(rng_.below(belief.size()));
  const double u = rng_.uniform() * root_cumulative_.back();
  const auto it = std::upper_bound(root_cumulative_.begin(), root_cumulative_.end(), u);
  return static_cast<int>(std::min(static_cast<std::size_t>(it - root_cumulative_.begin()),
                                   root_cumulative_.size() - 1));
}

int PomcpowPlanner::plan(const ParticleBelief& belief, const Budget& budget, int steps_left) {
  BudgetClock clock(budget);
  stats_ = PlanStats{};
  stats_.root_q.assign(static_cast<std::size_t>(num_actions_), kNaN);
  stats_.root_weight.assign(static_cast<std::size_t>(num_actions_), 0.0);
  if (belief.empty()) throw Error(ErrorCode::invalid, "pomcpow: empty belief");
  steps_left_ = std::max(steps_left, 1);
  leaf_.set_max_depth(std::min(max_depth_, steps_left_));

  clear_tree();
  exploration_.start_search();
  if (budget.episodes > 0) {
    // Every iteration adds at most one observation node and |A| action nodes.
    const auto expected = static_cast<std::size_t>(2 * budget.episodes + 1);
    h_total_n_.reserve(expected);
    h_first_action_.reserve(expected);
    h_particles_.reserve(expected);
    h_observation_.reserve(expected * static_cast<std::size_t>(obs_dim_));
  }
  root_observation_.assign(static_cast<std::size_t>(obs_dim_), 0.0);
  new_observation_node(root_observation_);

  root_cumulative_.clear();
  if (belief.is_weighted()) {
    double m = -kInf;
    for (double lw : belief.log_weights()) m = std::max(m, lw);
    double total = 0.0;
    for (double lw : belief.log_weights()) root_cumulative_.push_back(total += std::exp(lw - m));
  }

  std::int64_t iterations = 0;
  while (!clock.exhausted(iterations)) {
    const auto s = belief.state(static_cast<std::size_t>(pick_root_particle(belief)));
    ++iterations;
    if (model_.is_terminal(s)) {
      ++stats_.terminal_samples;
      continue;
    }
    exploration_.observe_return(simulate(0, s, -1, 1));
  }

  // MaxQ over the visited root actions (docs/solvers.md §POMCPOW.5, decision J4), ties at random;
  // when no simulation informed the choice (every root sample was terminal,
  // or no budget), say so instead of failing (docs/solvers.md §POMCPOW.5).
  const int first = h_first_action_[0];
  tree_search::choose_root_action(
      stats_, num_actions_, rng_,
      [&](int a) { return first >= 0 ? a_n_[static_cast<std::size_t>(first + a)] : 0; },
      [&](int a) { return a_v_[static_cast<std::size_t>(first + a)]; });
  stats_.episodes = iterations;
  stats_.plan_time_s = clock.elapsed_s();
  return stats_.action;
}

int PomcpowPlanner::root_observation_children(int action) const {
  if (h_first_action_.empty() || h_first_action_[0] < 0) return 0;
  return a_children_[static_cast<std::size_t>(h_first_action_[0] + action)];
}

int PomcpowPlanner::root_child(int action, int index) const {
  // Children are numbered in creation order, and node ids grow with creation.
  const int ha = h_first_action_[0] + action;
  std::vector<int> seen;
  for (int child :
       generated_pool_[static_cast<std::size_t>(a_generated_[static_cast<std::size_t>(ha)])])
    if (std::find(seen.begin(), seen.end(), child) == seen.end()) seen.push_back(child);
  std::sort(seen.begin(), seen.end());
  return seen.at(static_cast<std::size_t>(index));
}

std::int64_t PomcpowPlanner::root_generated_count(int action) const {
  if (h_first_action_.empty() || h_first_action_[0] < 0) return 0;
  const auto i = static_cast<std::size_t>(h_first_action_[0] + action);
  return static_cast<std::int64_t>(
      generated_pool_[static_cast<std::size_t>(a_generated_[i])].size());
}

namespace {

const ParamBinder<PomcpowOptions>& pomcpow_params() {
  static const ParamBinder<PomcpowOptions> binder =
      ParamBinder<PomcpowOptions>()
          .real(&PomcpowOptions::c, "c",
                "UCB exploration constant; -1: c_rel times the spread of returns (paper: "
                "LightDark1D 80, Passage 500)",
                ExplorationConstant::kRelative)
          .real(&PomcpowOptions::k_o, "k_o",
                "observation widening: a new child when n_children <= k_o * n^alpha_o", 0.0)
          .real(&PomcpowOptions::alpha_o, "alpha_o", "observation widening exponent", 0.0, 1.0)
          .integer(&PomcpowOptions::max_depth, "max_depth",
                   "search depth cap; 0 = ceil(ln 0.01 / ln gamma)", 0)
          .choice(&PomcpowOptions::resample_repeat, "repeat_observation",
                  {{"matched", false}, {"resample", true}},
                  "when widening repeats an observation: keep its child (the paper), or draw "
                  "from generated(ha) (POMCPOW.jl; unbiased for informative discrete "
                  "observations)")
          .real(&PomcpowOptions::c_rel, "c_rel", kRelativeExplorationDoc, 0.0);
  return binder;
}

}  // namespace

SolverInfo pomcpow_solver_info() {
  return make_solver_info<PomcpowPlanner>(
      "pomcpow",
      "POMCPOW: observation progressive widening over weighted particle collections "
      "(Sunberg & Kochenderfer 2018); discrete actions, no action widening",
      pomcpow_params);
}

}  // namespace labecop
