// AR-DESPOT (Somani et al. 2013; Ye et al. 2017) following the control flow of
// the C++ code the paper ran (docs/solvers.md §DESPOT, decision D15): K sampled scenarios
// with a fresh table of uniforms per step, weighted and discounted bounds,
// λ-regularisation with blocker pruning, WEU-guided trials.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "despot_bounds.hpp"
#include "despot_particles.hpp"
#include "labecop/discretiser.hpp"
#include "labecop/planner.hpp"
#include "labecop/rng.hpp"

namespace labecop {

struct DespotOptions {
  int num_scenarios = 500;      // K
  int search_depth = 90;        // D; the root has depth t = 0
  double lambda = 0.01;         // regularisation (pruning constant)
  double xi = 0.95;             // target gap fraction of WEU
  int max_policy_sim_len = 90;  // steps of the default policy before its particle bound
  DiscretiserConfig discretisation;
};

class DespotPlanner final : public Planner {
 public:
  // Throws Error(unsupported) when the model has neither bounds nor reward bounds.
  DespotPlanner(const Model& model, const DespotOptions& options, std::uint64_t seed);

  int plan(const ParticleBelief& belief, const Budget& budget, int steps_left) override;
  const PlanStats& last_stats() const override { return stats_; }

  // Inspection of the last tree (tests and diagnostics); values are weighted
  // and discounted as the tree stores them.
  double root_lower() const { return v_lower_.empty() ? 0.0 : v_lower_[0]; }
  double root_upper() const { return v_upper_.empty() ? 0.0 : v_upper_[0]; }
  double root_default_value() const { return v_default_value_.empty() ? 0.0 : v_default_value_[0]; }
  double root_q_upper(int action) const;
  std::size_t num_belief_nodes() const { return v_depth_.size(); }

  // The two bound functions of InitBounds on an explicit particle set (each
  // particle weight 1/K), evaluated at tree depth t without the γ^t factor:
  // the default-policy value (with its first action) and Σ w_i U(s_i).
  // Exposed so tests can check that bounds scale with node weight.
  struct ValuedAction {
    int action;
    double value;
  };
  ValuedAction lower_bound_value(std::span<const double> states,
                                 std::span<const std::int32_t> scenarios, int depth);
  double upper_bound_value(std::span<const double> states) const;
  // Prepares the scenario streams for a standalone bound evaluation (tests).
  void draw_streams(int steps_left);

 private:
  // Scratch of one level of the default-policy recursion.
  struct RolloutLevel {
    std::vector<double> states, next_states;
    std::vector<std::int32_t> scenarios, keys, order, offsets;
    ObservationBranches branches;
  };

  // φ[k][t], stored depth-major: the particles of a node are in scenario
  // order, so one depth's draws are read nearly sequentially.
  double phi(std::int32_t scenario, int depth) const {
    return streams_[static_cast<std::size_t>(depth) *
                        static_cast<std::size_t>(options_.num_scenarios) +
                    static_cast<std::size_t>(scenario)];
  }
  [[gnu::noinline]] void seed_scenario(std::int32_t scenario);
  StepResult step_det(std::span<const double> s, int action, std::int32_t scenario, int depth,
                      std::span<double> s_next, std::span<double> o);
  // Steps a node's particles under `action` into next_states_ and partitions
  // them by observation into order_ / offsets_; returns the summed weighted reward.
  double step_particles(std::size_t begin, std::size_t count, int depth, int action);
  int observation_key(ObservationBranches& branches, int action);
  double policy_value(int level, std::size_t count, int depth, int steps, int& first_action);
  void partition(std::size_t count, std::span<const std::int32_t> keys, int partitions,
                 std::vector<std::int32_t>& order, std::vector<std::int32_t>& offsets);

  void clear_tree();
  // Fills the root's K particles; false when every belief particle is terminal.
  bool sample_scenarios(const ParticleBelief& belief);
  std::int64_t run_trials(const Budget& budget, const BudgetClock& clock);
  int best_root_action();  // also fills the root statistics of stats_

  int new_vnode(int depth, int parent_q, std::size_t particle_begin, std::size_t count);
  // The bounds of v from its particles (states in levels_[0]; the scenarios
  // are consumed by the default-policy recursion).
  struct CachedBound {
    double value;  // the default-policy value, without the γ^t factor
    int action;
  };
  void init_bounds(int v, const CachedBound* cached);
  void record_first_step(double value, int action);
  // Stores the particles of a node about to be expanded (see the notes in
  // docs/solvers.md §DESPOT.8): they are the parent's, stepped again.
  void materialise(int v);
  void gather_partition(const std::int32_t* scenarios, std::size_t from, std::size_t to,
                        double* states_out, std::int32_t* scenarios_out) const;
  void expand(int v);
  int trial();
  void backup(int v);
  void update_v(int v);
  void update_q(int q);
  void exploit_blockers(int v);
  int find_blocker(int v) const;
  double gap(int v) const {
    return v_upper_[static_cast<std::size_t>(v)] - v_lower_[static_cast<std::size_t>(v)];
  }
  double weight(int v) const;
  double weu(int v) const { return gap(v) - options_.xi * weight(v) * gap(0); }
  int parent_v(int v) const;  // the grandparent belief node, -1 for the root
  void set_to_default(int v);

  const Model& model_;
  DespotBounds bounds_;
  DespotOptions options_;
  ObservationDiscretiser discretiser_;
  Rng rng_;
  Rng step_rng_;  // reseeded from φ for every deterministic step
  int num_actions_, state_dim_, obs_dim_;
  double discount_;
  int steps_left_ = 0;
  int lower_bound_action_;
  bool has_default_policy_;  // the model's default_policy_action gives an action
  bool reuse_first_step_;    // see v_rollout_action_

  std::vector<double> streams_;  // K x D uniforms φ[k][t], see phi()
  // The step generator seeded by φ[k][t], scenario-major (a rollout steps one
  // scenario through consecutive depths), filled one scenario at a time when
  // first used: reseeding costs four dependent splitmix64 rounds, and each
  // (k, t) is stepped many times per plan.
  std::vector<Rng> seeded_;
  std::vector<char> seeded_ready_;
  std::vector<double> weights_;  // 1/K, K times (every particle has this weight)
  std::vector<double> discount_pow_;

  // Belief (V) nodes.
  std::vector<std::int32_t> v_depth_, v_parent_q_, v_first_q_;
  std::vector<std::size_t> v_particle_begin_, v_particle_count_;
  std::vector<double> v_lower_, v_upper_, v_utility_upper_, v_default_value_;
  std::vector<std::int32_t> v_default_action_;
  // The first action of v's default-policy rollout (-1: none, or v's value
  // came from its parent's rollout) and where the values and first actions of
  // the rollout's branches after that action start in rollout_values_ /
  // rollout_actions_: expanding v under that action reuses them for the
  // children instead of running their rollouts again (docs/solvers.md §DESPOT.8).
  std::vector<std::int32_t> v_rollout_action_, v_rollout_begin_;
  std::vector<double> rollout_values_;
  std::vector<std::int32_t> rollout_actions_;
  int first_step_action_ = -1;  // of the last level-0 policy_value call
  std::vector<double> first_step_values_;
  std::vector<std::int32_t> first_step_actions_;
  // Action (Q) nodes; the children of q are v ids child_begin .. child_begin + count - 1.
  std::vector<std::int32_t> q_parent_v_, q_child_begin_, q_child_count_;
  std::vector<double> q_step_reward_, q_lower_, q_upper_, q_utility_upper_;
  // The particles of the expanded belief nodes and the root, by v_particle_begin_;
  // a node that was never expanded has begin kNotStored.
  static constexpr std::size_t kNotStored = static_cast<std::size_t>(-1);
  DespotParticleStore particles_;

  // Expansion scratch.
  std::vector<double> next_states_, obs_, last_obs_;
  int last_key_ = -1;
  std::vector<double> root_log_weights_;
  std::vector<std::int32_t> keys_, order_, offsets_, partition_cursor_;
  ObservationBranches branches_;
  std::vector<RolloutLevel> levels_;
  std::vector<std::size_t> sample_index_;
  std::vector<std::int64_t> root_trials_;
  int trial_depth_ = 0;

  PlanStats stats_;
};

SolverInfo despot_solver_info();

}  // namespace labecop
