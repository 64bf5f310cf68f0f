// POMCPOW (Sunberg & Kochenderfer, ICAPS 2018) as specified in docs/solvers.md §POMCPOW:
// observation progressive widening over weighted particle collections, with
// discrete actions (no action widening) and a fresh tree every planning step.
#pragma once

#include <cstdint>
#include <vector>

#include "labecop/leaf.hpp"
#include "labecop/planner.hpp"
#include "labecop/rng.hpp"
#include "labecop/solvers/exploration.hpp"

namespace labecop {

struct PomcpowOptions {
  double c = ExplorationConstant::kRelative;  // UCB constant (docs/solvers.md §Shared.5)
  double k_o = 3.25;                          // observation widening: n_children <= k_o * n^alpha_o
  double alpha_o = 0.01;
  int max_depth = 0;  // 0: ceil(ln 0.01 / ln gamma)
  // After widening generated an observation that already has a child: keep
  // that child (the paper, docs/solvers.md §POMCPOW.3), or draw a uniform element of
  // generated(ha) as POMCPOW.jl does. With informative discrete observations
  // the matched child weights its particles by Z twice (the observation was
  // already drawn from Z), i.e. by Z^2; the draw keeps B(h) unbiased.
  bool resample_repeat = false;
  double c_rel = ExplorationConstant::kDefaultRelative;
};

class PomcpowPlanner final : public Planner {
 public:
  PomcpowPlanner(const Model& model, const PomcpowOptions& options, std::uint64_t seed);

  int plan(const ParticleBelief& belief, const Budget& budget, int steps_left) override;
  const PlanStats& last_stats() const override { return stats_; }

  // Inspection of the tree the last plan() built (tests and diagnostics).
  int root_observation_children(int action) const;
  std::int64_t root_generated_count(int action) const;  // generation events, duplicates included
  // The normalised weight of the particles of B(child) for which `pred`
  // holds, for the root child of `action` created `index`-th (tests).
  template <class Pred>
  double root_child_weight_fraction(int action, int index, Pred pred) const {
    const int child = root_child(action, index);
    const ParticleSet& set =
        particle_pool_[static_cast<std::size_t>(h_particles_[static_cast<std::size_t>(child)])];
    double total = 0.0, hit = 0.0, prev = 0.0;
    const auto sd = static_cast<std::size_t>(state_dim_);
    for (std::size_t i = 0; i < set.cumulative.size(); ++i) {
      const double w = set.cumulative[i] - prev;
      prev = set.cumulative[i];
      total += w;
      if (pred(std::span<const double>(set.states.data() + i * sd, sd))) hit += w;
    }
    return hit / total;
  }
  int max_depth() const { return max_depth_; }

 private:
  // A weighted collection B(h) of (s', r) pairs with a running cumulative
  // weight; weights are stored as exp(log Z - log_ref) so that densities far
  // above or below 1 neither overflow nor underflow.
  struct ParticleSet {
    std::vector<double> states;
    std::vector<double> rewards;
    std::vector<char> terminal;  // step()'s flag for each state: the authority on terminality
    std::vector<double> cumulative;
    double log_ref = 0.0;
    void clear() {
      states.clear();
      rewards.clear();
      terminal.clear();
      cumulative.clear();
      log_ref = 0.0;
    }
  };

  void clear_tree();
  int new_observation_node(std::span<const double> o);
  void expand_actions(int h);
  int select_action_node(int h);
  double simulate(int h, std::span<const double> s, int a_prev, int depth);
  void add_particle(int hao, std::span<const double> s, const StepResult& step, double log_z);
  std::size_t sample_particle(int hao);
  int find_child(int ha, std::span<const double> o) const;
  void insert_child(int ha, int child);
  std::uint64_t observation_hash(int ha, std::span<const double> o) const;
  std::span<const double> observation(int h) const;
  int pick_root_particle(const ParticleBelief& belief);
  int root_child(int action, int index) const;

  const Model& model_;
  PomcpowOptions options_;
  ExplorationConstant exploration_;
  Rng rng_;
  LeafEstimator leaf_;
  int num_actions_, state_dim_, obs_dim_;
  int max_depth_;  // the solver's own depth cap (D_max)
  int steps_left_ = 0;
  double discount_;

  // Observation (belief) nodes, indexed by node id; node 0 is the root.
  std::vector<std::int64_t> h_total_n_;
  std::vector<std::int32_t> h_first_action_;  // -1 until the actions are created
  std::vector<std::int32_t> h_particles_;     // index into particle_pool_, -1 for the root
  std::vector<double> h_observation_;         // obs_dim values per node
  // Action nodes: the children of h are h_first_action_[h] + a.
  std::vector<std::int64_t> a_n_;
  std::vector<double> a_v_;
  std::vector<std::int32_t> a_children_;   // n_children(ha): distinct observations
  std::vector<std::int32_t> a_generated_;  // index into generated_pool_
  // Pools reused across planning steps so that steady-state planning does
  // not allocate: a fresh tree takes the first entries again.
  std::vector<ParticleSet> particle_pool_;
  std::size_t particles_used_ = 0;
  std::vector<std::vector<std::int32_t>> generated_pool_;
  std::size_t generated_used_ = 0;
  // Exact-equality map (ha, bits of o) -> child, open addressing.
  struct Slot {
    std::uint64_t hash = 0;
    std::int32_t ha = -1;
    std::int32_t child = -1;
  };
  std::vector<Slot> slots_;
  std::size_t slots_used_ = 0;

  // Per-depth scratch: next state, observation and resampled state.
  std::vector<double> scratch_next_, scratch_obs_, scratch_resampled_;
  std::vector<double> root_cumulative_;
  std::vector<double> root_observation_;  // placeholder: the root has no observation

  PlanStats stats_;
};

SolverInfo pomcpow_solver_info();

}  // namespace labecop
